// Locomotion (locomotion.h): walking the root to a place, turning toward a target, and
// reporting done and the location.

#include "anim/locomotion.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "test_scene.h"

namespace improv::anim {
namespace {

using testing::load;
using testing::select_to;

constexpr const char* kScene = R"(
define PLACE "door" at 4 0 -2
define GROUP "Stances" of actions { "Stand" "Walk to the door" }
define GROUP "Momentary" of actions { "Nothing" "Turn to Face" "Turn slowly" }
define ACTION "Stand" { }
define ACTION "Walk to the door"
{
  R_UP_LEG  -25:25 0 0  { .5 + .5 * sin(2 * pi * t) 0 0 }
  moves to door speed 1.4
}
define ACTION "Nothing" { }
define ACTION "Turn to Face" { turns toward it }
define ACTION "Turn slowly" { turns toward it lasts 1 second }
define ACTOR "Otto" { at 0 0 0 }
)";

double distance(lang::Vec3 a, lang::Vec3 b) { return std::hypot(a.x - b.x, a.y - b.y, a.z - b.z); }

TEST(Locomotion, WalkingReachesThePlaceAndReportsTheLocation) {
  auto scene = load(kScene);
  ASSERT_TRUE(scene->scene);
  Body body = scene->body();
  const lang::Id walk = scene->action("Walk to the door"), stand = scene->action("Stand");
  const lang::Vec3 door{4, 0, -2};
  body.apply(select_to(walk, 1, door));
  lang::Vec3 previous = body.location();
  double arrived = -1;
  for (int frame = 61; frame < 60 * 8; ++frame) {
    double t = frame / 60.0;
    body.step(t, {});
    lang::Vec3 here = body.location();
    // Never faster than the walk's speed, always closer.
    EXPECT_LE(distance(here, previous), 1.4 / 60 + 1e-9);
    EXPECT_LE(distance(here, door), distance(previous, door) + 1e-9);
    previous = here;
    if (arrived < 0 && body.done(walk)) arrived = t;
    // The root carries the body: the pelvis stands above the location.
    auto m = body.part_matrices();
    EXPECT_NEAR(m[12], here.x, 1e-4);
    EXPECT_NEAR(m[14], here.z, 1e-4);
  }
  ASSERT_GT(arrived, 0);
  EXPECT_LT(distance(body.location(), door), 0.05);
  // sqrt(20) m at 1.4 m/s after half a second's ease-in (which costs a quarter second).
  EXPECT_NEAR(arrived, 1 + std::sqrt(20.0) / 1.4 + 0.25, 1 / 60.0 + 1e-9);
  EXPECT_NEAR(body.heading(), std::atan2(4.0, -2.0), 1e-6);  // facing where it went
  EXPECT_FLOAT_EQ(body.weight(stand), 1);                    // and resting again
}

TEST(Locomotion, TurningTowardATargetIsDoneWhenFacingIt) {
  auto scene = load(kScene);
  ASSERT_TRUE(scene->scene);
  Body body = scene->body();
  const lang::Id turn = scene->action("Turn to Face");
  const lang::Vec3 left_of_otto{-3, 0, 0};  // a quarter turn: a natural half second
  body.apply(select_to(turn, 1, left_of_otto));
  body.step(1.3, {});
  EXPECT_FALSE(body.done(turn));
  body.step(1.5, {});
  EXPECT_TRUE(body.done(turn));
  EXPECT_NEAR(body.heading(), -std::numbers::pi / 2, 2 * std::numbers::pi / 180);
}

TEST(Locomotion, ATurnThatLastsTakesThatLong) {
  auto scene = load(kScene);
  ASSERT_TRUE(scene->scene);
  Body body = scene->body();
  const lang::Id turn = scene->action("Turn slowly");
  body.apply(select_to(turn, 1, {-3, 0, 0}));
  body.step(1.5, {});
  EXPECT_FALSE(body.done(turn));
  EXPECT_NEAR(body.heading(), -std::numbers::pi / 4, 1e-6);  // half way at half time
  body.step(2.0, {});
  EXPECT_TRUE(body.done(turn));
  EXPECT_NEAR(body.heading(), -std::numbers::pi / 2, 1e-6);
}

}  // namespace
}  // namespace improv::anim
