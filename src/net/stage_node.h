#pragma once
// One node of a stage on NATS (docs/NETWORK.md), as `improv serve --nats` runs it: the
// connection, the stage's bucket and record, and the adapters it plugs into the live stage —
// the watch that gives the stage what other nodes' minds do (BodyNode), the claims of the minds
// it runs (Claims), the arbiter of their takes (Holders), the writer of what they do, which
// also answers directives (MindNode), and the sender of its page's directives to minds that run
// elsewhere (Forwarder).
//
// Two phases, since the stage's rate and seed come from the bucket: open() joins the stage
// before the program makes its Stage; attach() plugs into the live stage made with them.

#include <atomic>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "net/body_node.h"
#include "net/claims.h"
#include "net/connection.h"
#include "net/forwarder.h"
#include "net/holders.h"
#include "net/key_value.h"
#include "net/mind_node.h"
#include "net/published_scene.h"
#include "net/stage_record.h"
#include "world/live_stage.h"

namespace improv::net {

struct NodeOptions {
  ConnectOptions connect;
  std::string stage;     // its name (valid_stage_name)
  std::string domain;    // the JetStream domain of the bucket's server; "": the one reached
  bool minds = true;     // this node asks for minds (then it may begin the stage)
  StageRecord proposed;  // the stage it begins if none has begun: now, rate, seed, scene
  Claims::Timing claims = {};
  // How long a node that asks for no minds waits for one that does to begin the stage.
  std::chrono::milliseconds stage_wait{10000};
};

class StageNode {
 public:
  // The values the stage's bucket keeps of each key: what a body node cut off from the bucket
  // for a while is given of each key's changes when it is back (BodyNode); older ones are lost.
  static constexpr int kHistory = 16;

  // Connects, opens the stage's bucket, and begins the stage (proposed) or reads the one begun.
  // Refused (as invalid, with the reason) when the stage runs another scene, or — for a node that
  // asks for minds — another rate or seed.
  static Result<std::unique_ptr<StageNode>> open(NodeOptions options);
  ~StageNode();

  // The stage's record: its epoch, rate, seed and scene. `joined`: it had begun before.
  const StageRecord& record() const { return record_; }
  // When the stage runs a scene reloaded since it began, whose digest the files given to open()
  // do not have: that scene's files, as the `scene` key holds them, for the program to load
  // instead (lang::load_scene_from).
  const std::optional<PublishedScene>& published() const { return published_; }
  const std::string& name() const { return options_.stage; }  // the stage's
  bool joined() const { return joined_; }

  // Plugs into `live` (its stage made with record()'s rate and seed, every mind elsewhere:
  // StageOptions::minds_here all false, and not started): takes on the bucket's state as it is,
  // claims the minds of the actors `wanted` ([actor]) that no living node runs, then runs them
  // and follows the others. `live` must outlive this.
  Status attach(world::LiveStage& live, const std::vector<bool>& wanted);

  // Live reload on the network (docs/NETWORK.md, the `scene` key), once attached, on the
  // stage's thread. publish() makes `scene` (checked here, its actors those the stage has,
  // in the same order) the stage's scene from step `step` on, for every node: its files go to
  // the `scene` key, then its digest and `step` to the `stage` key. Every node — this one too
  // — then reloads it by `reload` (BodyNode::Reload) when its watch brings that record.
  Status publish(const PublishedScene& scene, std::uint64_t step);
  void on_reload(BodyNode::Reload reload) { follower_->on_reload(std::move(reload)); }

  // Writes to the bucket dropped because the server did not keep up; refused or failed for
  // good (a permission, say), and the last such error.
  std::uint64_t dropped_writes() const;
  std::uint64_t failed_writes() const;
  std::optional<Error> last_write_error() const;

 private:
  explicit StageNode(NodeOptions options) : options_(std::move(options)) {}

  NodeOptions options_;
  std::atomic<world::LiveStage*> live_{nullptr};  // once attached: for nats.c's threads
  std::optional<Connection> connection_;
  std::optional<KeyValue> bucket_;
  StageRecord record_;
  std::optional<PublishedScene> published_;
  bool joined_ = false;
  // In the order they are destroyed last to first: the minds' writer sends its last writes
  // before the claims are given up.
  std::unique_ptr<BodyNode> follower_;
  std::unique_ptr<Forwarder> forwarder_;
  std::unique_ptr<Claims> claims_;
  std::unique_ptr<Holders> holders_;
  std::unique_ptr<MindNode> minds_;
};

}  // namespace improv::net
