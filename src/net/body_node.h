#pragma once
// A node that shows actors whose minds run elsewhere (docs/NETWORK.md): an adapter of a live
// stage that follows the stage's bucket — first its current values, then every change — and
// gives each change to the stage (Stage::apply_remote), which applies it at its next step.
//
// Threads. A Watcher pulls the bucket on a thread of its own into a WatchQueue; the stage's
// thread drains the queue after each tick without a lock.

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>

#include "net/key_value.h"
#include "net/stage_keys.h"
#include "net/watch_queue.h"
#include "net/watcher.h"
#include "world/live_stage.h"

namespace improv::net {

class BodyNode final : public world::LiveStage::Adapter {
 public:
  // Watches `bucket` (the stage's, which must outlive this) and plugs into `live`. Values that
  // node `node` wrote (this one's own, Claims::node(); "" for none) are not taken again.
  static Result<std::unique_ptr<BodyNode>> start(world::LiveStage& live, KeyValue& bucket,
                                                 std::string node);
  ~BodyNode() override;

  // --- world::LiveStage::Adapter (the stage's thread)
  void stepped() override;
  void stopping() override;

  // The stage's thread: whether the bucket's values at the start have all been given to the
  // stage; how many changes were; how many keys could not be read (another scene's, malformed).
  bool caught_up() const { return caught_up_; }
  std::uint64_t applied() const { return applied_; }
  std::uint64_t unreadable() const { return unreadable_; }
  // Before the stage starts: gives the stage the bucket's values as they are (what a node that
  // joins a running stage starts from), waiting at most `timeout` for them; false when they did
  // not all come in time.
  bool catch_up(std::chrono::milliseconds timeout);
  // Why the watch stopped, if it did.
  const std::optional<Error>& ended() const { return ended_; }

 private:
  explicit BodyNode(world::LiveStage& live);

  world::LiveStage& live_;
  StageKeys keys_;
  WatchQueue queue_;
  std::unique_ptr<Watcher> watcher_;
  bool caught_up_ = false;
  std::uint64_t applied_ = 0, unreadable_ = 0;
  std::optional<Error> ended_;
};

}  // namespace improv::net
