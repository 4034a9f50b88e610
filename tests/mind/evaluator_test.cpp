// What conditions and the values in them come to (mind::truth, mind::evaluate): arithmetic,
// properties and their subjects, and the fuzzy truth of comparisons row by row of the paper's
// Appendix B, as docs/LANGUAGE.md §11.2 and §14 give them. Each condition is compiled from text
// as a subset's and judged by actor "Otto" (the player) about "Elli" as `it`.

#include "mind/evaluator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "lang/loader.h"
#include "world/stage.h"

namespace improv::mind {
namespace {

constexpr double kTolerance = 1e-12;

// Appendix B's raised cosine, written out again here.
double w(double x) { return std::abs(x) < 1 ? (1 + std::cos(std::numbers::pi * x)) / 2 : 0; }

const char* kCast = R"(
define PLACE "center" at 0 0 0
define ACTION "bow" { CHEST 0:40 0 0 { N0 0 0 } lasts 2 seconds }
define ACTOR "Otto" {
  controlled by user at 0 0 0
  "x" is .4 "spread" is .4 "negative" is -1 "mood" is "happy" "room" is center
  "sympathy toward" "Elli" is .2
  is "shy"
}
define ACTOR "Elli" { at 0 0 .55 "x" is .6 "shy" is .3 "room" is center }
define ACTOR "Near" { at .08 0 0 }
)";

struct Judged {
  double truth = std::nan("");
  std::string errors;
};

// How true `condition` is for Otto about Elli, on a stage of kCast that has not started.
Judged judge(const std::string& condition) {
  SourceSet sources;
  Diagnostics diagnostics;
  auto scene = lang::load_scene_text(
      {{"scene.improv", std::string(kCast) + "define SUBSET \"c\" { " + condition + " }\n"}},
      sources, diagnostics);
  Judged judged;
  if (!scene) {
    judged.errors = diagnostics.render(sources);
    return judged;
  }
  world::Stage stage(*scene, {60, 0, false});
  Random random(1);
  Scratch scratch;
  const lang::Id elli = scene->actor_named("Elli");
  Context context{
      stage, scene->actor_named("Otto"), {lang::ObjectKind::actor, elli}, random, scratch};
  judged.truth = truth(scene->subsets.back().condition, context);
  return judged;
}

// The truth of `condition`, failing the test when it does not compile.
double truth_of(const std::string& condition) {
  Judged judged = judge(condition);
  EXPECT_TRUE(judged.errors.empty()) << condition << ":\n" << judged.errors;
  return judged.truth;
}

TEST(Evaluator, APlainValueIsItsOwnTruthUnclamped) {
  EXPECT_NEAR(truth_of("my \"x\""), .4, kTolerance);
  EXPECT_NEAR(truth_of("3"), 3, kTolerance);
  EXPECT_NEAR(truth_of("-2"), -2, kTolerance);
  EXPECT_EQ(truth_of("true"), 1);
  EXPECT_EQ(truth_of("no"), 0);
  // A text or an object counts as 1, nothing as 0.
  EXPECT_EQ(truth_of("my \"mood\""), 1);
  EXPECT_EQ(truth_of("my \"room\""), 1);
  EXPECT_EQ(truth_of("my \"never given\""), 0);
}

TEST(Evaluator, ArithmeticBindsTimesBeforePlusAndGroupsFromTheLeft) {
  EXPECT_NEAR(truth_of("1 + 2 * 3"), 7, kTolerance);
  EXPECT_NEAR(truth_of("(1 + 2) * 3"), 9, kTolerance);
  EXPECT_NEAR(truth_of("2 - 3 - 4"), -5, kTolerance);
  EXPECT_NEAR(truth_of("12 / 4 / 3"), 1, kTolerance);
  EXPECT_NEAR(truth_of("-2 * 3 + 1"), -5, kTolerance);
  EXPECT_NEAR(truth_of("my \"x\" * 10 - its \"x\" * 10"), -2, 1e-9);
}

TEST(Evaluator, FunctionsGiveWhatTheirNamesSay) {
  EXPECT_NEAR(truth_of("abs(-2)"), 2, kTolerance);
  EXPECT_NEAR(truth_of("min(1, 2) + max(1, 2) * 10"), 21, kTolerance);
  EXPECT_NEAR(truth_of("clamp(5, 0, 1)"), 1, kTolerance);
  EXPECT_NEAR(truth_of("clamp(-5, 1, 0)"), 0, kTolerance);  // bounds in either order
  EXPECT_NEAR(truth_of("clamp(.3, 0, 1)"), .3, kTolerance);
  EXPECT_NEAR(truth_of("sin(0) + cos(0)"), 1, kTolerance);
}

TEST(Evaluator, PropertiesAreReadOfTheSubjectTheyName) {
  EXPECT_NEAR(truth_of("my \"x\""), .4, kTolerance);
  EXPECT_NEAR(truth_of("its \"x\""), .6, kTolerance);
  EXPECT_NEAR(truth_of("his/her \"x\""), .6, kTolerance);
  EXPECT_NEAR(truth_of("\"x\" of \"Elli\""), .6, kTolerance);
  EXPECT_NEAR(truth_of("\"x\" of player"), .4, kTolerance);  // Otto is the player
  EXPECT_NEAR(truth_of("\"x\" of it + \"x\" of me * 10"), 4.6, 1e-9);
}

TEST(Evaluator, APropertyWithAnArgumentIsOneOfItsOwn) {
  EXPECT_NEAR(truth_of("my \"sympathy toward\" \"Elli\""), .2, kTolerance);
  EXPECT_NEAR(truth_of("my \"sympathy toward\" it"), .2, kTolerance);
  EXPECT_EQ(truth_of("my \"sympathy toward\" me"), 0);
  EXPECT_EQ(truth_of("its \"sympathy toward\" \"Elli\""), 0);
}

TEST(Evaluator, AComparisonWithoutToWithinIsSharp) {
  EXPECT_EQ(truth_of("my \"x\" equals .4"), 1);
  EXPECT_EQ(truth_of("my \"x\" equals .41"), 0);
  EXPECT_EQ(truth_of("my \"x\" is greater than .3"), 1);
  EXPECT_EQ(truth_of("my \"x\" is greater than .5"), 0);
  EXPECT_EQ(truth_of("my \"x\" is less than .5"), 1);
  EXPECT_EQ(truth_of("my \"x\" is less than .3"), 0);
  EXPECT_EQ(truth_of("my \"x\" is between .4 and .5"), 1);
  EXPECT_EQ(truth_of("my \"x\" is between .45 and .5"), 0);
}

TEST(Evaluator, EqualsToWithinIsTheRaisedCosineOfTheDistanceOverTheSpread) {
  // Appendix B: y = w((input - target) / spread).
  EXPECT_NEAR(truth_of("my \"x\" equals .6 to within .4"), .5, kTolerance);
  EXPECT_NEAR(truth_of("my \"x\" equals .2 to within .4"), .5, kTolerance);
  EXPECT_NEAR(truth_of("its \"x\" equals my \"x\" to within .8"), w(.25), kTolerance);
  EXPECT_EQ(truth_of("my \"x\" equals .8 to within .4"), 0);
}

TEST(Evaluator, NotEqualsIsTheComplement) {
  EXPECT_NEAR(truth_of("my \"x\" does not equal .5 to within .4"), 1 - w(.25), kTolerance);
  EXPECT_NEAR(truth_of("my \"x\" doesn't equal .5 to within .4"), 1 - w(.25), kTolerance);
  EXPECT_NEAR(truth_of("my \"x\" is not equal to .5 to within .4"), 1 - w(.25), kTolerance);
  EXPECT_EQ(truth_of("my \"x\" does not equal .4"), 0);
}

TEST(Evaluator, GreaterThanIsTrueAboveAndFadesBelowOverTheSpread) {
  EXPECT_NEAR(truth_of("my \"x\" is greater than .6 to within .4"), .5, kTolerance);
  EXPECT_EQ(truth_of("my \"x\" is greater than .1 to within .1"), 1);  // far above: still 1
  EXPECT_EQ(truth_of("my \"x\" is greater than .9 to within .4"), 0);
  EXPECT_NEAR(truth_of("my \"x\" is not greater than .6 to within .4"), .5, kTolerance);
  EXPECT_NEAR(truth_of("my \"x\" is not greater than .5 to within .4"), 1 - w(.25), kTolerance);
}

TEST(Evaluator, LessThanIsTrueBelowAndFadesAboveOverTheSpread) {
  EXPECT_NEAR(truth_of("my \"x\" is less than .3 to within .4"), w(.25), kTolerance);
  EXPECT_EQ(truth_of("my \"x\" is less than .9 to within .1"), 1);  // far below: still 1
  EXPECT_EQ(truth_of("my \"x\" is less than 0 to within .4"), 0);
  EXPECT_NEAR(truth_of("my \"x\" is not less than .3 to within .4"), 1 - w(.25), kTolerance);
}

TEST(Evaluator, BetweenIsTrueInsideTheRangeAndFadesByTheSpreadOnEachSide) {
  const char* range = " is between .5 and .7 to within .2 below and .4 above";
  EXPECT_EQ(truth_of(std::string("its \"x\"") + range), 1);
  EXPECT_NEAR(truth_of(std::string("my \"x\"") + range), .5, kTolerance);           // .1 below
  EXPECT_NEAR(truth_of(std::string("my \"x\" + .4") + range), w(.25), kTolerance);  // .1 above
  EXPECT_NEAR(truth_of(std::string("my \"x\" is not") + (range + 3)), .5, kTolerance);
  // One side only: the other is sharp.
  EXPECT_EQ(truth_of("my \"x\" is between .5 and .7 to within .4 above"), 0);
  EXPECT_NEAR(truth_of("my \"x\" is between .5 and .7 to within .4 below"), w(.25), kTolerance);
}

TEST(Evaluator, ASpreadMayBeWorkedOutAndANegativeOneIsSharp) {
  EXPECT_NEAR(truth_of("my \"x\" equals .6 to within my \"spread\""), .5, kTolerance);
  EXPECT_NEAR(truth_of("my \"x\" equals .6 to within my \"spread\" * 2"), w(.25), kTolerance);
  EXPECT_EQ(truth_of("my \"x\" equals .45 to within my \"negative\""), 0);
}

TEST(Evaluator, AComparisonOfWorkedOutValuesJudgesAsOneOfPlainOnes) {
  // The flat operands (numbers, properties) take a path of their own; values with arithmetic
  // the general one. Both give the same truth.
  EXPECT_NEAR(truth_of("my \"x\" + 0 equals .6 to within .4 + 0"), .5, kTolerance);
  EXPECT_NEAR(truth_of("my \"x\" * 1 is greater than .6 to within .4"), .5, kTolerance);
  EXPECT_NEAR(truth_of("my \"x\" is less than .3 * 1 to within .4"), w(.25), kTolerance);
  EXPECT_NEAR(truth_of("my \"x\" + 0 does not equal .5 to within .4"), 1 - w(.25), kTolerance);
}

TEST(Evaluator, AndIsTheSmallerOrTheLargerAndNotTheComplement) {
  EXPECT_NEAR(truth_of("my \"x\" and its \"x\""), .4, kTolerance);
  EXPECT_NEAR(truth_of("my \"x\" or its \"x\""), .6, kTolerance);
  EXPECT_NEAR(truth_of("not my \"x\""), .6, kTolerance);
  EXPECT_EQ(truth_of("not 2"), 0);  // the truth is taken in [0, 1] first
}

TEST(Evaluator, NotBindsTightestThenAndThenOr) {
  EXPECT_NEAR(truth_of("my \"x\" or its \"x\" and 0"), .4, kTolerance);     // x or (x and 0)
  EXPECT_NEAR(truth_of("not its \"x\" and my \"x\""), .4, kTolerance);      // (not x) and x
  EXPECT_NEAR(truth_of("not (its \"x\" and my \"x\")"), .6, kTolerance);    // parentheses
  EXPECT_NEAR(truth_of("(my \"x\" or its \"x\") and .5"), .5, kTolerance);  // parentheses
}

TEST(Evaluator, ATagIsAsTrueAsItsValue) {
  EXPECT_EQ(truth_of("me is \"shy\""), 1);
  EXPECT_NEAR(truth_of("it is \"shy\""), .3, kTolerance);
  EXPECT_NEAR(truth_of("\"Elli\" is \"shy\""), .3, kTolerance);
  EXPECT_NEAR(truth_of("it is not \"shy\""), .7, kTolerance);
  EXPECT_EQ(truth_of("it is \"rude\""), 0);
  // Several tags of one subject: `and` before `or`.
  EXPECT_EQ(truth_of("me is \"rude\" and \"shy\""), 0);
  EXPECT_EQ(truth_of("me is \"rude\" or \"shy\""), 1);
  EXPECT_NEAR(truth_of("it is \"rude\" and \"shy\" or \"shy\""), .3, kTolerance);
}

TEST(Evaluator, TextsAndObjectsAreTheSameOrNot) {
  EXPECT_EQ(truth_of("my \"mood\" equals \"happy\""), 1);
  EXPECT_EQ(truth_of("my \"mood\" equals \"sad\" to within 10"), 0);  // no spread between texts
  EXPECT_EQ(truth_of("my \"mood\" does not equal \"sad\""), 1);
  EXPECT_EQ(truth_of("my \"mood\" equals 1"), 0);  // a text is not a number
  EXPECT_EQ(truth_of("my \"room\" equals center"), 1);
  EXPECT_EQ(truth_of("its \"room\" equals my \"room\""), 1);
  EXPECT_EQ(truth_of("it equals Elli"), 1);
  EXPECT_EQ(truth_of("it equals me"), 0);
  EXPECT_EQ(truth_of("it equals (choose from { Elli })"), 1);
}

TEST(Evaluator, ALocationEqualsAPlaceWithinATenthOfAMetreWithoutToWithin) {
  EXPECT_EQ(truth_of("my location equals center"), 1);
  EXPECT_EQ(truth_of("location of \"Near\" equals center"), 1);  // .08 m away
  EXPECT_EQ(truth_of("its location equals center"), 0);          // .55 m away
  EXPECT_EQ(truth_of("its location does not equal center"), 1);
}

TEST(Evaluator, ALocationToWithinSFadesOverTheDistanceAsAppendixBSays) {
  // LANGUAGE.md §14.4: `to within 1` is fully true at the place and fades to false at a metre,
  // so a wait for it, which needs it half true, ends within half a metre. Elli is .55 m away.
  EXPECT_NEAR(truth_of("its location equals center to within 1"), w(.55), 1e-6);
  EXPECT_LT(truth_of("its location equals center to within 1"), kHolds);
  EXPECT_NEAR(truth_of("location of it equals my location to within 2"), w(.275), 1e-6);
  EXPECT_NEAR(truth_of("its location does not equal center to within 1"), 1 - w(.55), 1e-6);
  EXPECT_EQ(truth_of("my location equals center to within 1"), 1);
}

TEST(Evaluator, DoneIsAboutTheActorsOwnActions) {
  EXPECT_EQ(truth_of("\"bow\" is done"), 0);  // never selected
  EXPECT_EQ(truth_of("\"bow\" is not done"), 1);
}

}  // namespace
}  // namespace improv::mind
