#pragma once
// Fuzzy comparisons, exactly as the paper's Appendix B: how close an input comes to a target
// value or range, as a truth value in [0, 1]. Inline: decision rules call them per candidate.

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace improv::mind {

inline constexpr double kInfiniteSpread = std::numeric_limits<double>::infinity();

// Appendix B's bell-shaped weighting kernel, a raised cosine: w(x) = (1 + cos(pi x)) / 2 for
// |x| < 1, and 0 beyond. w(0) = 1.
inline double raised_cosine(double x) {
  if (!(std::abs(x) < 1)) return 0;  // also NaN
  return (1 + std::cos(std::numbers::pi * x)) / 2;
}

// The comparisons of Appendix B's table; `negated` gives the `not` rows (1 - y).
enum class FuzzyComparison { equals, greater_than, less_than };

// A target value (low == high) or range [low, high], and how far the truth reaches past it on
// each side. A spread of 0 makes that side crisp (0 at any distance); kInfiniteSpread makes it 1
// at any distance. Negative spreads are taken as 0; NaN inputs give 0.
struct FuzzyTarget {
  double low = 0;
  double high = 0;
  double spread_below = 0;  // applies to inputs below `low`
  double spread_above = 0;  // applies to inputs above `high`
};

// y = w((input - target) / spread): 1 inside the target (range), falling to 0 at a distance of
// the spread on the input's side.
inline double fuzzy_closeness(double input, const FuzzyTarget& target) {
  if (std::isnan(input)) return 0;
  double low = std::min(target.low, target.high);
  double high = std::max(target.low, target.high);
  if (input >= low && input <= high) return 1;
  double distance = input < low ? low - input : input - high;
  double spread = input < low ? target.spread_below : target.spread_above;
  if (std::isnan(spread) || spread <= 0) return 0;
  if (std::isinf(spread)) return 1;
  return raised_cosine(distance / spread);
}

// One row of Appendix B's table. `greater than` takes an infinite high spread and `less than`
// an infinite low spread, whatever `target` says on that side.
inline double fuzzy_compare(FuzzyComparison comparison, bool negated, double input,
                            FuzzyTarget target) {
  if (comparison == FuzzyComparison::greater_than) target.spread_above = kInfiniteSpread;
  if (comparison == FuzzyComparison::less_than) target.spread_below = kInfiniteSpread;
  double y = fuzzy_closeness(input, target);
  return negated ? 1 - y : y;
}

}  // namespace improv::mind
