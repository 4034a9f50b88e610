#pragma once
// A node that shows actors whose minds run elsewhere (docs/NETWORK.md): an adapter of a live
// stage that follows the stage's bucket — first its current values, then every change — and
// gives each change to the stage (Stage::apply_remote), which applies it at its next step.
//
// Threads. A Watcher pulls the bucket on a thread of its own into a WatchQueue; the stage's
// thread drains the queue after each tick without a lock.
//
// A watch can go quiet for good without a word: across a leaf link, when the hub that holds
// the bucket restarts, the watch's consumer there is gone while this node's own server stays
// up. A stage with minds is never quiet for long (every node that runs minds renews its lease
// each second), so a watch that has brought nothing for kQuiet is begun again from the revision
// after the last one taken: every write made meanwhile comes, in order, as the bucket still
// holds it (StageNode::kHistory a key).

#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>

#include "net/key_value.h"
#include "net/published_scene.h"
#include "net/stage_keys.h"
#include "net/stage_record.h"
#include "net/watch_queue.h"
#include "net/watcher.h"
#include "world/live_stage.h"

namespace improv::net {

class BodyNode final : public world::LiveStage::Adapter {
 public:
  static constexpr std::chrono::seconds kQuiet{4};
  // The most changes held while a reload is due (below); past it they are dropped.
  static constexpr std::size_t kMaxHeld = 65536;

  // What to do when the `stage` key says the stage runs another scene from a step on (a live
  // reload elsewhere, docs/NETWORK.md): given the record and the files the `scene` key holds
  // (nothing when it holds none of that scene). True when a stage of it will take over
  // (LiveStage::replace, before the record's step); the changes that come meanwhile, written for
  // the new scene, are held until then. False: it cannot, and the node goes on as it was.
  using Reload = std::function<bool(const StageRecord&, const std::optional<PublishedScene>&)>;

  // Watches `bucket` (the stage's, which must outlive this) and plugs into `live`, which runs
  // the scene whose digest is `scene`. Values that node `node` wrote (this one's own,
  // Claims::node(); "" for none) are not taken again.
  static Result<std::unique_ptr<BodyNode>> start(world::LiveStage& live, KeyValue& bucket,
                                                 std::string node, std::string scene);
  ~BodyNode() override;
  // The stage's thread: who reloads the stage when another scene is published. Without one, a
  // published scene is not followed.
  void on_reload(Reload reload) { reload_ = std::move(reload); }

  // --- world::LiveStage::Adapter (the stage's thread)
  void stepped() override;
  void stopping() override;
  void reloaded(const lang::Renaming& names) override;

  // The stage's thread: whether the bucket's values at the start have all been given to the
  // stage; how many changes were; how many keys could not be read (another scene's, malformed).
  bool caught_up() const { return caught_up_; }
  std::uint64_t applied() const { return applied_; }
  std::uint64_t unreadable() const { return unreadable_; }
  // The digest of the scene the stage runs (StageRecord::scene).
  const std::string& scene() const { return scene_; }
  // Before the stage starts: gives the stage the bucket's values as they are (what a node that
  // joins a running stage starts from), waiting at most `timeout` for them; false when they did
  // not all come in time.
  bool catch_up(std::chrono::milliseconds timeout);
  // Why the watch stopped, if it did.
  const std::optional<Error>& ended() const { return ended_; }

 private:
  BodyNode(world::LiveStage& live, KeyValue& bucket, std::string node, std::string scene);
  // Follows the bucket again from the revision after the last one taken.
  void rewatch();
  // Gives the stage what `entry` (a put) says; the `scene` and `stage` keys are for reloads.
  void take(Entry& entry);
  void take_record(const std::string& value);

  world::LiveStage& live_;
  KeyValue& bucket_;
  std::string node_;
  std::optional<StageKeys> keys_;  // the scene's that the stage runs
  std::string scene_;              // its digest
  Reload reload_;
  std::string published_;  // the `scene` key's latest value
  // A reload is due: the scene it brings and the changes held for it, in order.
  std::optional<std::string> reloading_;
  std::deque<Entry> held_;
  WatchQueue queue_;
  std::unique_ptr<Watcher> watcher_;
  bool caught_up_ = false;
  std::uint64_t applied_ = 0, unreadable_ = 0;
  std::uint64_t revision_ = 0;  // the latest revision taken: the watch delivers them in order
  // [key]: a hash of the value last taken, so that a write made twice (a writer that tried
  // again when the answer to its first try was lost with the link) is applied once.
  std::unordered_map<std::string, std::size_t> taken_;
  std::chrono::steady_clock::time_point heard_;  // when the watch last brought something
  std::optional<Error> ended_;
};

}  // namespace improv::net
