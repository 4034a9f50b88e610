#pragma once
// Fuzzy comparisons, exactly as the paper's Appendix B: how close an input comes to a target
// value or range, as a truth value in [0, 1].

#include <limits>

namespace improv::mind {

inline constexpr double kInfiniteSpread = std::numeric_limits<double>::infinity();

// Appendix B's bell-shaped weighting kernel, a raised cosine: w(x) = (1 + cos(pi x)) / 2 for
// |x| < 1, and 0 beyond. w(0) = 1.
double raised_cosine(double x);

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
double fuzzy_closeness(double input, const FuzzyTarget& target);

// One row of Appendix B's table. `greater than` takes an infinite high spread and `less than`
// an infinite low spread, whatever `target` says on that side.
double fuzzy_compare(FuzzyComparison comparison, bool negated, double input, FuzzyTarget target);

}  // namespace improv::mind
