#include "mind/fuzzy.h"

#include <cmath>
#include <numbers>

namespace improv::mind {

double raised_cosine(double x) {
  if (!(std::abs(x) < 1)) return 0;  // also NaN
  return (1 + std::cos(std::numbers::pi * x)) / 2;
}

double fuzzy_closeness(double input, const FuzzyTarget& target) {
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

double fuzzy_compare(FuzzyComparison comparison, bool negated, double input, FuzzyTarget target) {
  if (comparison == FuzzyComparison::greater_than) target.spread_above = kInfiniteSpread;
  if (comparison == FuzzyComparison::less_than) target.spread_below = kInfiniteSpread;
  double y = fuzzy_closeness(input, target);
  return negated ? 1 - y : y;
}

}  // namespace improv::mind
