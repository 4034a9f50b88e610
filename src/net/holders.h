#pragma once
// Takes settled on the stage's bucket (docs/NETWORK.md, `holder.<P>`): the world::Arbiter of a
// node on NATS. "When two actors reach for the same object, the object itself must agree to be
// picked up": a take is a compare-and-set on the prop's holder key, so that of two actors on two
// nodes who grab the same tray at once exactly one holds it, and every node agrees which.
//
// Threads. The stage hands each step's takes over (requested(), the stage's thread); a Worker
// settles them one by one, each a round trip or two to the server, and posts each
// answer back to the stage's thread (Stage::answer_take), where it applies at the next commit.

#include <atomic>
#include <memory>
#include <optional>
#include <string>

#include "net/key_value.h"
#include "net/stage_keys.h"
#include "net/worker.h"
#include "world/arbiter.h"
#include "world/live_stage.h"

namespace improv::net {

// Makes `holder` (a name, as the scene spells it) the holder of the prop whose key is `key`
// unless another holds it: true when it now holds it (or did already), false when another
// does, or the bucket cannot be reached. `value` is the key's new value naming the holder.
bool take_holder(KeyValue& bucket, const std::string& key, const std::string& value,
                 std::string_view holder);

class Holders final : public world::Arbiter, public world::LiveStage::Adapter {
 public:
  // Arbitrates the takes of `live`'s stage (not started yet) on `bucket`, writing as node
  // `node`; both must outlive it.
  Holders(world::LiveStage& live, KeyValue& bucket, std::string node);
  ~Holders() override;

  // --- world::Arbiter (the stage's thread)
  void requested(world::Stage& stage, std::span<const world::TakeRequest> requests) override;
  // --- world::LiveStage::Adapter (the stage's thread)
  void stepped() override {}
  void stopping() override { posting_ = false; }
  void reloaded(const lang::Renaming& names) override;

 private:
  // The worker's: a compare-and-set of `key` (prop `prop`'s) to `value`, naming `holder`, and its
  // answer. Names, not ids: the worker must not read a scene that a live reload may replace.
  void settle(const std::string& key, const std::string& value, const std::string& prop,
              const std::string& holder);

  world::LiveStage& live_;
  KeyValue& bucket_;
  std::string node_;
  std::optional<StageKeys> keys_;                                // the live stage's scene's
  std::atomic<bool> posting_{true};                              // false once the stage stops
  std::unique_ptr<Worker> worker_ = std::make_unique<Worker>();  // last: it goes first
};

}  // namespace improv::net
