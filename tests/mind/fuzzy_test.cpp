// Appendix B, row by row.

#include "mind/fuzzy.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace improv::mind {
namespace {

constexpr double kTolerance = 1e-12;

TEST(RaisedCosine, IsOneAtZeroHalfAtHalfAndZeroFromOneOn) {
  EXPECT_NEAR(raised_cosine(0), 1, kTolerance);
  EXPECT_NEAR(raised_cosine(0.5), 0.5, kTolerance);
  EXPECT_NEAR(raised_cosine(-0.5), 0.5, kTolerance);
  EXPECT_NEAR(raised_cosine(0.25), (1 + std::cos(std::numbers::pi / 4)) / 2, kTolerance);
  EXPECT_EQ(raised_cosine(1), 0);
  EXPECT_EQ(raised_cosine(-1.5), 0);
  EXPECT_EQ(raised_cosine(std::nan("")), 0);
}

TEST(Fuzzy, EqualsIsOneAtTheTargetAndDropsToZeroAtTheSpread) {
  FuzzyTarget t{0.5, 0.5, 0.4, 0.4};
  EXPECT_NEAR(fuzzy_compare(FuzzyComparison::equals, false, 0.5, t), 1, kTolerance);
  EXPECT_NEAR(fuzzy_compare(FuzzyComparison::equals, false, 0.7, t), 0.5, kTolerance);
  EXPECT_NEAR(fuzzy_compare(FuzzyComparison::equals, false, 0.3, t), 0.5, kTolerance);
  EXPECT_EQ(fuzzy_compare(FuzzyComparison::equals, false, 0.9, t), 0);
  EXPECT_EQ(fuzzy_compare(FuzzyComparison::equals, false, 0.0, t), 0);
}

TEST(Fuzzy, NotEqualsIsTheComplement) {
  FuzzyTarget t{0.5, 0.5, 0.4, 0.4};
  for (double input : {0.0, 0.3, 0.5, 0.62, 1.0}) {
    EXPECT_NEAR(fuzzy_compare(FuzzyComparison::equals, true, input, t),
                1 - fuzzy_compare(FuzzyComparison::equals, false, input, t), kTolerance);
  }
}

TEST(Fuzzy, InsideATargetRangeIsOne) {
  FuzzyTarget t{0.2, 0.4, 0.1, 0.1};
  EXPECT_EQ(fuzzy_closeness(0.2, t), 1);
  EXPECT_EQ(fuzzy_closeness(0.3, t), 1);
  EXPECT_EQ(fuzzy_closeness(0.4, t), 1);
  EXPECT_NEAR(fuzzy_closeness(0.45, t), 0.5, kTolerance);
  EXPECT_NEAR(fuzzy_closeness(0.15, t), 0.5, kTolerance);
}

TEST(Fuzzy, HighAndLowSpreadsApplyToTheirSides) {
  FuzzyTarget t{1, 1, 0.2, 0.8};
  EXPECT_NEAR(fuzzy_closeness(1.4, t), 0.5, kTolerance);  // above: spread .8
  EXPECT_NEAR(fuzzy_closeness(0.9, t), 0.5, kTolerance);  // below: spread .2
  EXPECT_EQ(fuzzy_closeness(0.7, t), 0);
}

TEST(Fuzzy, GreaterThanHasAnInfiniteHighSpread) {
  FuzzyTarget t{0.5, 0.5, 0.3, 0};
  EXPECT_EQ(fuzzy_compare(FuzzyComparison::greater_than, false, 0.9, t), 1);
  EXPECT_EQ(fuzzy_compare(FuzzyComparison::greater_than, false, 100, t), 1);
  EXPECT_NEAR(fuzzy_compare(FuzzyComparison::greater_than, false, 0.35, t), 0.5, kTolerance);
  EXPECT_EQ(fuzzy_compare(FuzzyComparison::greater_than, false, 0.1, t), 0);
}

TEST(Fuzzy, NotGreaterThanIsItsComplement) {
  FuzzyTarget t{0.5, 0.5, 0.3, 0};
  EXPECT_EQ(fuzzy_compare(FuzzyComparison::greater_than, true, 0.9, t), 0);
  EXPECT_NEAR(fuzzy_compare(FuzzyComparison::greater_than, true, 0.35, t), 0.5, kTolerance);
  EXPECT_EQ(fuzzy_compare(FuzzyComparison::greater_than, true, 0.1, t), 1);
}

TEST(Fuzzy, LessThanHasAnInfiniteLowSpread) {
  FuzzyTarget t{0.5, 0.5, 0, 0.3};
  EXPECT_EQ(fuzzy_compare(FuzzyComparison::less_than, false, 0.1, t), 1);
  EXPECT_EQ(fuzzy_compare(FuzzyComparison::less_than, false, -100, t), 1);
  EXPECT_NEAR(fuzzy_compare(FuzzyComparison::less_than, false, 0.65, t), 0.5, kTolerance);
  EXPECT_EQ(fuzzy_compare(FuzzyComparison::less_than, false, 0.9, t), 0);
}

TEST(Fuzzy, NotLessThanIsItsComplement) {
  FuzzyTarget t{0.5, 0.5, 0, 0.3};
  EXPECT_EQ(fuzzy_compare(FuzzyComparison::less_than, true, 0.1, t), 0);
  EXPECT_NEAR(fuzzy_compare(FuzzyComparison::less_than, true, 0.65, t), 0.5, kTolerance);
  EXPECT_EQ(fuzzy_compare(FuzzyComparison::less_than, true, 0.9, t), 1);
}

TEST(Fuzzy, WithoutASpreadAComparisonIsCrisp) {
  FuzzyTarget t{0.5, 0.5, 0, 0};
  EXPECT_EQ(fuzzy_compare(FuzzyComparison::equals, false, 0.5, t), 1);
  EXPECT_EQ(fuzzy_compare(FuzzyComparison::equals, false, 0.5000001, t), 0);
  EXPECT_EQ(fuzzy_compare(FuzzyComparison::greater_than, false, 0.4999, t), 0);
  EXPECT_EQ(fuzzy_compare(FuzzyComparison::greater_than, false, 0.5001, t), 1);
}

TEST(Fuzzy, NoValueMakesItMisbehave) {
  const double nan = std::nan("");
  const double inf = kInfiniteSpread;
  for (double input : {nan, inf, -inf, 0.0}) {
    for (double spread : {nan, inf, -1.0, 0.0, 0.3}) {
      double y = fuzzy_compare(FuzzyComparison::equals, false, input, {0.5, 0.5, spread, spread});
      EXPECT_GE(y, 0);
      EXPECT_LE(y, 1);
    }
  }
}

}  // namespace
}  // namespace improv::mind
