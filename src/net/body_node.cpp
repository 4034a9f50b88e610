#include "net/body_node.h"

#include <thread>

#include "base/overloaded.h"
#include "net/stage_record.h"

namespace improv::net {

BodyNode::BodyNode(world::LiveStage& live, KeyValue& bucket, std::string node, std::string scene)
    : live_(live),
      bucket_(bucket),
      node_(std::move(node)),
      scene_(std::move(scene)),
      queue_(4096),
      heard_(std::chrono::steady_clock::now()) {
  keys_.emplace(live.scene());
  keys_->set_node(node_);
}

Result<std::unique_ptr<BodyNode>> BodyNode::start(world::LiveStage& live, KeyValue& bucket,
                                                  std::string node_name, std::string scene) {
  std::unique_ptr<BodyNode> node(
      new BodyNode(live, bucket, std::move(node_name), std::move(scene)));
  Result<std::unique_ptr<Watcher>> watcher = bucket.watch(">", node->queue_);
  if (!watcher) return watcher.error();
  node->watcher_ = std::move(*watcher);
  live.plug(node.get());
  return node;
}

BodyNode::~BodyNode() = default;

void BodyNode::stepped() {
  while (std::optional<WatchEvent> event = queue_.pop()) {
    std::visit(Overloaded{
                   [&](Entry& entry) {
                     heard_ = std::chrono::steady_clock::now();
                     if (entry.revision <= revision_)
                       return;  // taken already (a watch begun again)
                     revision_ = entry.revision;
                     if (entry.operation != Operation::put) return;
                     if (!reloading_) {
                       take(entry);
                     } else if (held_.size() < kMaxHeld) {
                       held_.push_back(std::move(entry));
                     } else {
                       ++unreadable_;
                     }
                   },
                   [&](InitialValuesDone&) {
                     heard_ = std::chrono::steady_clock::now();
                     caught_up_ = true;
                   },
                   [&](WatchEnded& end) { ended_ = end.error; },
               },
               *event);
  }
  if (caught_up_ && !ended_ && std::chrono::steady_clock::now() - heard_ > kQuiet) rewatch();
}

void BodyNode::take(Entry& entry) {
  if (entry.key == kSceneKey) {
    published_ = std::move(entry.value);
    return;
  }
  if (entry.key == kStageKey) return take_record(entry.value);
  if (entry.key.starts_with("claim.") || entry.key.starts_with("node.")) return;
  const std::size_t hash = std::hash<std::string>{}(entry.value);
  auto [taken, fresh] = taken_.try_emplace(entry.key, hash);
  if (!fresh && taken->second == hash) return;  // the same write, made again
  taken->second = hash;
  bool here = false;
  if (std::optional<world::Change> change = keys_->decode(entry.key, entry.value, &here)) {
    if (here) return;  // this node's own write, come back
    live_.stage().apply_remote(*change);
    ++applied_;
  } else {
    ++unreadable_;
  }
}

void BodyNode::take_record(const std::string& value) {
  const std::optional<StageRecord> record = StageRecord::parse(value);
  if (!record || record->scene == scene_ || !reload_) return;
  std::optional<PublishedScene> files = PublishedScene::parse(published_);
  if (files && files->scene != record->scene) files.reset();
  const bool follows = reload_(*record, files);
  scene_ = record->scene;  // a scene that cannot load here is not tried again
  if (follows) reloading_ = record->scene;
}

void BodyNode::reloaded(const lang::Renaming& names) {
  (void)names;
  keys_.emplace(live_.scene());
  keys_->set_node(node_);
  reloading_.reset();
  // What was written for the new scene meanwhile, until another reload is due.
  while (!held_.empty() && !reloading_) {
    Entry entry = std::move(held_.front());
    held_.pop_front();
    take(entry);
  }
}

void BodyNode::rewatch() {
  watcher_.reset();  // its thread has ended: the queue has no producer
  while (queue_.pop()) {
  }
  heard_ = std::chrono::steady_clock::now();
  Result<std::unique_ptr<Watcher>> watcher = bucket_.watch_from(revision_ + 1, ">", queue_);
  if (watcher) watcher_ = std::move(*watcher);  // else: tried again after kQuiet
}

bool BodyNode::catch_up(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!caught_up_ && !ended_) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    stepped();
    if (!caught_up_) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return caught_up_;
}

void BodyNode::stopping() { watcher_.reset(); }

}  // namespace improv::net
