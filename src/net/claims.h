#pragma once
// Who runs each actor's mind, on a stage spread over nodes (docs/NETWORK.md, "Who runs a mind"):
// an adapter of a live stage that claims, for this node, the minds it was asked to run, keeps
// them while the node lives, and takes over one whose node has died.
//
// The bucket holds a key `claim.<A>` per actor, `{"node":N}`: the node N that runs A's mind. A
// node renews its own lease, the key `node.<N>`, `{"until":T}` (Unix nanoseconds), every
// Timing::renew, T a Timing::lease ahead. A claim is written with a compare-and-set — a create
// when the key is empty, an update of the revision seen when its node's lease has run out — so
// two nodes never both win it. A node that finds a claim it held taken by another gives the
// mind up; one that stops erases its claims, so that others take them at once.
//
// Threads. A thread of its own watches `claim.>` and `node.>`, renews and claims (each call a
// round trip to the server), and posts what it won or lost to the stage's thread, which takes
// the mind on (Stage::take_mind) or gives it up (Stage::give_up_mind) between steps.
//
// A live reload (reloaded()) may change the cast: the stage's thread hands the claims thread the
// new scene's actors, which it takes between two rounds — claiming new actors' minds when this
// node asked for every mind, giving up removed actors' claims. What it posted for the old cast
// and the stage's thread has not run yet is dropped (each post carries the cast's generation),
// and posted again for the new one.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <unordered_map>
#include <vector>

#include "net/key_value.h"
#include "net/watch_queue.h"
#include "net/watcher.h"
#include "world/live_stage.h"

namespace improv::net {

class Claims final : public world::LiveStage::Adapter {
 public:
  struct Timing {
    std::chrono::milliseconds lease{3000};  // how long a node's lease lasts unrenewed
    std::chrono::milliseconds renew{1000};  // how often a node renews it
    std::chrono::milliseconds poll{200};    // how often the claims are looked at
  };

  // A new node's name: 16 random lowercase hexadecimal digits.
  static std::string new_node_name();

  // Joins the claims of `bucket`'s stage as node `node`, asking for the minds of the actors
  // `wanted` ([actor]). Returns once the watch has brought the bucket's claims and each wanted
  // mind has been claimed once (held() says which were won); then goes on in the background.
  // `live` (its stage not started yet) and `bucket` must outlive it.
  static Result<std::unique_ptr<Claims>> start(world::LiveStage& live, KeyValue& bucket,
                                               std::string node, std::vector<bool> wanted,
                                               Timing timing);
  static Result<std::unique_ptr<Claims>> start(world::LiveStage& live, KeyValue& bucket,
                                               std::string node, std::vector<bool> wanted) {
    return start(live, bucket, std::move(node), std::move(wanted), Timing{});
  }
  ~Claims() override;

  const std::string& node() const { return node_; }

  // After start(), before the stage runs: the minds this node won ([actor]), and of those, the
  // ones that ran elsewhere before (their claim key had been written): the stage starts the
  // others from the beginning (StageOptions::minds_here) and resumes these at its first tick.
  const std::vector<bool>& held() const { return held_at_start_; }
  const std::vector<bool>& resumed() const { return resume_at_start_; }

  // The stage's thread: whether another node that lives holds the actor's mind.
  bool elsewhere(lang::Id actor) const { return elsewhere_[actor] != 0; }

  // --- world::LiveStage::Adapter (the stage's thread)
  void stepped() override;
  void reloaded(const lang::Renaming& names) override;
  // From now on nothing is posted to the stage. The claims are kept until the destructor, which
  // erases them (after the minds' last writes have gone: destroy the MindNode first).
  void stopping() override;

 private:
  struct Claim {
    std::string node;  // "" when the key is empty (never written, or erased)
    std::uint64_t revision = 0;
    bool written = false;  // the key has been written at some time (a mind ran somewhere)
  };

  Claims(world::LiveStage& live, KeyValue& bucket, std::string node, std::vector<bool> wanted,
         Timing timing);
  void run();
  // Takes what the watches brought into claims_ and leases_; true once both have brought the
  // bucket's initial values.
  bool drain();
  void renew();
  // Tries to win or keep every wanted mind, and posts each change to the stage's thread.
  void claim_all(bool starting);
  bool live_node(const std::string& node) const;
  std::string claim_value() const;
  // Hands `work` to the stage's thread, unless the stage has stopped; dropped there when the
  // cast has changed since (a reload).
  void post(std::function<void()> work);
  // The new cast of a reload, for the claims thread: [new actor] its id before (kNoId: new).
  struct Recast {
    std::vector<lang::Id> before;
    std::vector<std::string> names;
    std::uint64_t generation = 0;
  };
  void recast(Recast recast);

  world::LiveStage& live_;
  KeyValue& bucket_;
  std::string node_;
  std::vector<bool> wanted_;
  Timing timing_;
  // The claims thread's cast: [actor] its name and its claim key; by name, its id.
  void name_cast(std::vector<std::string> names);
  std::vector<std::string> names_, claim_keys_;
  std::unordered_map<std::string, lang::Id> actor_ids_;
  std::string node_key_;

  // The claims thread's.
  WatchQueue claim_queue_, lease_queue_;
  std::unique_ptr<Watcher> claim_watch_, lease_watch_;
  bool claims_caught_up_ = false, leases_caught_up_ = false;
  std::vector<Claim> claims_;                             // [actor], as last seen
  std::unordered_map<std::string, Claim> others_;         // of names the scene lacks, as last seen
  std::unordered_map<std::string, std::int64_t> leases_;  // node → until (Unix ns)
  std::vector<bool> held_;                                // [actor]
  std::vector<std::uint8_t> told_;  // [actor]: elsewhere_ as last posted to the stage's thread
  std::chrono::steady_clock::time_point next_renew_{};
  bool lost_ = false;                                    // the last renewal failed
  std::chrono::steady_clock::time_point quiet_until_{};  // no take-over before then

  std::vector<bool> held_at_start_, resume_at_start_;
  std::vector<std::uint8_t> elsewhere_;  // [actor], the stage's thread's
  std::uint64_t generation_ = 0;         // the stage's thread's: reloads of the cast so far
  std::uint64_t posted_generation_ = 0;  // the claims thread's: the cast it posts for
  std::optional<Recast> recast_;         // for the claims thread, under mutex_
  bool resumed_ = false;                 // the stage's thread: resume_at_start_ has been taken

  std::atomic<bool> posting_{true};
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
  std::thread thread_;
};

}  // namespace improv::net
