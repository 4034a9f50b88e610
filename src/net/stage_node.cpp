#include "net/stage_node.h"

#include <fmt/format.h>

#include "net/stage_keys.h"

namespace improv::net {

Result<std::unique_ptr<StageNode>> StageNode::open(NodeOptions options) {
  if (!valid_stage_name(options.stage)) {
    return Error{
        ErrorKind::invalid, 0,
        fmt::format("\"{}\" is not a stage's name: 1 to 64 of A-Z a-z 0-9 _ -", options.stage)};
  }
  std::unique_ptr<StageNode> node(new StageNode(std::move(options)));
  // After the link or the server comes back, what the minds here hold is written again: writes
  // made while it was gone failed, and a server that crashed may have lost its latest ones.
  StageNode* self = node.get();
  std::function<void()> reconnected = std::move(node->options_.connect.on_reconnected);
  node->options_.connect.on_reconnected = [self, reconnected] {
    if (reconnected) reconnected();
    if (world::LiveStage* live = self->live_.load()) {
      live->post([self] {
        if (self->minds_) self->minds_->rewrite();
      });
    }
  };
  const NodeOptions& o = node->options_;
  Result<Connection> connection = Connection::connect(o.connect);
  if (!connection) return connection.error();
  node->connection_.emplace(std::move(*connection));
  BucketOptions bucket;
  bucket.name = bucket_name(o.stage);
  bucket.storage = Storage::file;  // the stage outlives a restart of its server
  bucket.history = kHistory;
  bucket.domain = o.domain;
  Result<KeyValue> opened = KeyValue::open(*node->connection_, bucket);
  if (!opened) return opened.error();
  node->bucket_.emplace(std::move(*opened));
  Result<StageRecord> found =
      o.minds ? claim_stage(*node->bucket_, o.proposed) : await_stage(*node->bucket_, o.stage_wait);
  if (!found) return found.error();
  if (o.minds && (found->rate != o.proposed.rate || found->seed != o.proposed.seed)) {
    return Error{ErrorKind::invalid, 0,
                 fmt::format("the stage {} runs at rate {} with seed {}; give the same --rate "
                             "and --seed to run minds on it",
                             o.stage, found->rate, found->seed)};
  }
  if (found->scene != o.proposed.scene && found->reloaded > 0) {
    // Reloaded since it began: the files it runs now are in the bucket.
    if (Result<Entry> entry = node->bucket_->get(kSceneKey)) {
      std::optional<PublishedScene> published = PublishedScene::parse(entry->value);
      if (published && published->scene == found->scene) node->published_ = std::move(published);
    }
  }
  if (found->scene != o.proposed.scene && !node->published_) {
    return Error{ErrorKind::invalid, 0,
                 fmt::format("the stage {} runs another scene (its files hash to {}, these to {})",
                             o.stage, found->scene, o.proposed.scene)};
  }
  node->joined_ = !o.minds || found->epoch != o.proposed.epoch;
  node->record_ = *found;
  return node;
}

StageNode::~StageNode() {
  live_ = nullptr;
  minds_.reset();  // its last writes first
  holders_.reset();
  claims_.reset();
  forwarder_.reset();
  follower_.reset();
}

Status StageNode::attach(world::LiveStage& live, const std::vector<bool>& wanted) {
  live.set_epoch(record_.epoch, joined_);
  const std::string node = Claims::new_node_name();
  Result<std::unique_ptr<BodyNode>> follower = BodyNode::start(live, *bucket_, node, record_.scene);
  if (!follower) return follower.error();
  follower_ = std::move(*follower);
  // What the stage is now, before any mind here starts from it.
  if (!follower_->catch_up(options_.stage_wait)) {
    return Error{ErrorKind::timeout, 0,
                 fmt::format("the bucket {}'s values did not all arrive", bucket_->bucket())};
  }
  forwarder_ = std::make_unique<Forwarder>(live, *connection_, options_.stage);
  if (std::find(wanted.begin(), wanted.end(), true) == wanted.end()) {
    live_ = &live;
    return {};
  }
  Result<std::unique_ptr<Claims>> claims =
      Claims::start(live, *bucket_, node, wanted, options_.claims);
  if (!claims) return claims.error();
  claims_ = std::move(*claims);
  world::Stage& stage = live.stage();
  for (lang::Id a = 0; a < claims_->held().size(); ++a) {
    if (claims_->held()[a] && !claims_->resumed()[a]) stage.take_mind(a, false);
  }
  holders_ = std::make_unique<Holders>(live, *bucket_, node);
  Result<std::unique_ptr<MindNode>> minds =
      MindNode::start(live, *connection_, *bucket_, options_.stage, *claims_);
  if (!minds) return minds.error();
  minds_ = std::move(*minds);
  if (!joined_) minds_->publish_scene_properties();
  live_ = &live;
  return {};
}

Status StageNode::publish(const PublishedScene& scene, std::uint64_t step) {
  if (Result<std::uint64_t> put = bucket_->put(kSceneKey, scene.to_json()); !put) {
    return put.error();
  }
  Result<StageRecord> record = reload_stage(*bucket_, scene.scene, step);
  if (!record) return record.error();
  return {};
}

std::uint64_t StageNode::dropped_writes() const { return minds_ ? minds_->outbox().dropped() : 0; }

std::uint64_t StageNode::failed_writes() const { return minds_ ? minds_->outbox().failed() : 0; }

std::optional<Error> StageNode::last_write_error() const {
  return minds_ ? minds_->outbox().last_error() : std::nullopt;
}

}  // namespace improv::net
