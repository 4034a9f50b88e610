// The compiled action library (action_library.h): channels resolved once, shared by the bodies of
// one model playing the same groups.

#include "anim/action_library.h"

#include <gtest/gtest.h>

#include "test_scene.h"

namespace improv::anim {
namespace {

using testing::load;

constexpr const char* kScene = R"(
define GROUP "Stances" of actions { "Stand" "Reach" }
define GROUP "Gestures" of actions { "None" "Wave" }
define ACTION "Stand" { CHEST -2:2 0 0 { N0 0 0 } }
define ACTION "Reach" { R_HAND.x -.14 { 0 } R_HAND.y .38:.48 { N3 } }
define ACTION "None" { }
define ACTION "Wave" { tempo 2 R_UP_ARM 0 0 0:30 { 0 0 sin(2 * pi * t) } }
define ACTOR "Otto" { uses "Stances" "Gestures" }
define ACTOR "Elli" { uses "Stances" "Gestures" }
define ACTOR "Izzy" { uses "Stances" }
)";

TEST(ActionLibrary, ResolvesEveryChannelToItsDofOnce) {
  auto scene = load(kScene);
  ASSERT_TRUE(scene->scene);
  ActionLibrary library(*scene->scene, scene->actor("Otto"));
  ASSERT_EQ(library.groups.size(), 2u);
  const std::uint32_t reach = library.slot(scene->action("Reach"));
  ASSERT_NE(reach, kNone);
  const LibraryAction& action = library.actions[reach];
  ASSERT_EQ(action.channel_count, 2u);
  const CompiledChannel& y = library.channels[action.channel_first + 1];
  EXPECT_EQ(library.skeleton->dof_name(y.dof), "R_HAND.y");
  EXPECT_EQ(y.source, CompiledChannel::Source::noise);
  EXPECT_EQ(y.octave, 3);
  EXPECT_EQ(action.octaves, 1u << 3);
  // R_HAND's position is set, so its chain is solved by IK.
  ASSERT_EQ(library.ik.size(), 1u);
  EXPECT_EQ(library.skeleton->dof_name(rig::position_dof(library.ik[0].part)), "R_HAND.x");
  EXPECT_TRUE(library.groups[1].rhythmic);
  EXPECT_EQ(library.groups[0].rest, library.slot(scene->action("Stand")));
}

TEST(ActionLibrary, FitsTheActorsOfOneModelPlayingTheSameGroups) {
  auto scene = load(kScene);
  ASSERT_TRUE(scene->scene);
  ActionLibrary otto(*scene->scene, scene->actor("Otto"));
  EXPECT_TRUE(otto.fits(*scene->scene, scene->actor("Elli")));
  EXPECT_FALSE(otto.fits(*scene->scene, scene->actor("Izzy")));
  // A library of other groups still shares the model's skeleton.
  ActionLibrary izzy(*scene->scene, scene->actor("Izzy"), &otto);
  EXPECT_EQ(izzy.skeleton, otto.skeleton);
  EXPECT_EQ(izzy.slot(scene->action("Wave")), kNone);
}

}  // namespace
}  // namespace improv::anim
