#pragma once
// What a condition means once its operands are read, written once (Appendix B): how true a
// comparison, a tag and a yes-or-no condition are, and how `and`, `or` and `not` combine truths.
// Every path that judges a condition calls these — truth() (evaluator.cpp), and decision rules
// judged for a block of candidates at once or for one (decision.cpp) — so the three cannot come
// to disagree. Inline: rules call them per candidate.

#include <algorithm>

#include "lang/scene.h"
#include "mind/fuzzy.h"

namespace improv::mind {

// Appendix B's comparison for a comparing condition (equals and between compare to a target).
constexpr FuzzyComparison fuzzy_comparison(lang::Comparison comparison) {
  if (comparison == lang::Comparison::greater_than) return FuzzyComparison::greater_than;
  if (comparison == lang::Comparison::less_than) return FuzzyComparison::less_than;
  return FuzzyComparison::equals;
}

// How true it is that `input` compares by kComparison to the target `low`…`high` (one value:
// low == high), the truth reaching `below` under it and `above` over it (a negative spread
// counts as 0), or the complement when `negated`.
template <FuzzyComparison kComparison>
inline double comparison_truth(bool negated, double input, double low, double high, double below,
                               double above) {
  return fuzzy_compare(kComparison, negated, input,
                       {low, high, std::max(0.0, below), std::max(0.0, above)});
}

inline double comparison_truth(lang::Comparison comparison, bool negated, double input, double low,
                               double high, double below, double above) {
  switch (fuzzy_comparison(comparison)) {
    case FuzzyComparison::greater_than:
      return comparison_truth<FuzzyComparison::greater_than>(negated, input, low, high, below,
                                                             above);
    case FuzzyComparison::less_than:
      return comparison_truth<FuzzyComparison::less_than>(negated, input, low, high, below, above);
    case FuzzyComparison::equals:
      break;
  }
  return comparison_truth<FuzzyComparison::equals>(negated, input, low, high, below, above);
}

// A truth that is all or nothing (`is done`; texts and objects are the same or not).
inline double crisp_truth(bool holds, bool negated) {
  const double y = holds ? 1 : 0;
  return negated ? 1 - y : y;
}

// `is "tag"`: the tag's value as a number (1 for true, 0 when unset), clamped to [0, 1].
inline double tag_truth(double value, bool negated) {
  const double y = std::clamp(value, 0.0, 1.0);
  return negated ? 1 - y : y;
}

// `a and b`, `a or b`, `not a`.
inline double both_truth(double a, double b) { return std::min(a, b); }
inline double either_truth(double a, double b) { return std::max(a, b); }
inline double negation_truth(double a) { return 1 - std::clamp(a, 0.0, 1.0); }

}  // namespace improv::mind
