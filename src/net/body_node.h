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
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>

#include "net/key_value.h"
#include "net/stage_keys.h"
#include "net/watch_queue.h"
#include "net/watcher.h"
#include "world/live_stage.h"

namespace improv::net {

class BodyNode final : public world::LiveStage::Adapter {
 public:
  static constexpr std::chrono::seconds kQuiet{4};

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
  BodyNode(world::LiveStage& live, KeyValue& bucket);
  // Follows the bucket again from the revision after the last one taken.
  void rewatch();

  world::LiveStage& live_;
  KeyValue& bucket_;
  StageKeys keys_;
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
