#pragma once
// Who answers a `take` (docs/LANGUAGE.md §8.9): "when two actors reach for the same object, the
// object itself must agree to be picked up". Taking is a compare-and-set on the prop's holder:
// granted when nobody holds the prop (or the taker does already), refused when another does.
//
// Without an arbiter the stage answers itself, at each step's commit, once the step's drops are
// in: the takes in the order they were asked (a step's directives first, then the actors in cast
// order), the first to ask for a free prop getting it. That is exact within one process. When the
// props are shared between nodes, an adapter plugs in an Arbiter instead: it is given each
// step's takes after the commit, settles them where every node agrees (a compare-and-set on the
// bucket's `holder.<P>` key, docs/NETWORK.md), and answers each with Stage::answer_take — now or
// later — which the stage applies at its next commit. Holder changes made elsewhere reach the
// stage as a HolderChange through Stage::apply_remote.

#include <span>

#include "lang/scene.h"

namespace improv::world {

class Stage;

// `actor` asked to hold `prop` (an actor or prop of the scene).
struct TakeRequest {
  lang::Id actor = lang::kNoId;
  lang::Id prop = lang::kNoId;
};

class Arbiter {
 public:
  virtual ~Arbiter() = default;
  // The takes of the step just committed, in the order asked (none is given twice). Each must be
  // answered once, with stage.answer_take(prop, actor, granted); until then its clause holds.
  // On the stage's thread, during Stage::step.
  virtual void requested(Stage& stage, std::span<const TakeRequest> requests) = 0;
};

}  // namespace improv::world
