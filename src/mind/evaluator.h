#pragma once
// Evaluating what scripts and decision rules say: value programs, fuzzy conditions (Appendix B)
// and the subjects they are about.

#include <deque>
#include <vector>

#include "base/random.h"
#include "mind/environment.h"

namespace improv::mind {

// Buffers a mind reuses for the candidates of its choices, so that choosing allocates nothing
// once they have grown; one frame per nested choice.
struct Scratch {
  struct Frame {
    std::vector<ObjectRef> candidates;
    std::vector<double> weights;
  };
  std::deque<Frame> frames;  // a deque: growing it keeps outer frames where they are
  std::size_t depth = 0;
};

// Who `my`, `it` and `his/her` mean while something is evaluated.
struct Context {
  Environment& env;
  Id me = kNoId;     // the actor running the script or making the decision
  ObjectRef it;      // the script's target, or the candidate being judged
  Random& random;    // the actor's own generator, for choices made inside expressions
  Scratch& scratch;  // the actor's buffers for choices

  // The dense properties as `me` may read them (Environment::table).
  const PropertyTable& table() const { return env.table(me); }
};

// The object a subject names now (nothing when, say, there is no player). Inline for the two
// subjects decision rules read per candidate.
ObjectRef resolve_slow(const lang::Subject& subject, const Context& context);
inline ObjectRef resolve(const lang::Subject& subject, const Context& context) {
  if (subject.kind == lang::SubjectKind::it) return context.it;
  if (subject.kind == lang::SubjectKind::me) return {lang::ObjectKind::actor, context.me};
  return resolve_slow(subject, context);
}

// The value of a program compiled in value context.
Value evaluate(const lang::Program& program, Context& context);

// How true condition `id` of the scene is, in [0, 1]; a plain value used as a condition gives
// its number unclamped (so a property can be a decision factor).
double truth(Id condition, Context& context);

// A condition holds (for `until`, subsets) when it is at least half true.
inline constexpr double kHolds = 0.5;

// Within this distance, in metres, a location equals another without `to within`.
inline constexpr double kArrivalDistance = 0.1;

}  // namespace improv::mind
