// Actions imported from motion files (docs/LANGUAGE.md §4.5) play like any other action: a
// file's 90° elbow bend is a 90° elbow bend of the humanoid whatever the file's rest pose, the
// root's travel moves the actor, and imported actions blend, layer and composite with
// procedural ones. The tests write their own BVH files.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "../io/gltf_builder.h"
#include "io/motion_files.h"
#include "test_scene.h"

namespace improv::anim {
namespace {

using testing::dof;
using testing::select;
using testing::select_to;

// A T-pose humanoid in centimetres, y up, facing +z, its left arm out along +x. `prefix` goes
// before every joint name ("mixamorig:"). Its hips stand 90 cm above its ankles, as the
// humanoid's stand 0.9 m above its, so the file's centimetres become the humanoid's metres.
std::string t_pose_hierarchy(const std::string& prefix = "") {
  return "HIERARCHY\nROOT " + prefix + R"(Hips
{
  OFFSET 0 95 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  JOINT )" +
         prefix + R"(Spine
  {
    OFFSET 0 10 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    JOINT )" +
         prefix + R"(LeftArm
    {
      OFFSET 20 35 0
      CHANNELS 3 Zrotation Xrotation Yrotation
      JOINT )" +
         prefix + R"(LeftForeArm
      {
        OFFSET 30 0 0
        CHANNELS 3 Zrotation Xrotation Yrotation
        End Site
        {
          OFFSET 27 0 0
        }
      }
    }
  }
  JOINT )" +
         prefix + R"(LeftUpLeg
  {
    OFFSET 10 -5 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    JOINT )" +
         prefix + R"(LeftLeg
    {
      OFFSET 0 -42 0
      CHANNELS 3 Zrotation Xrotation Yrotation
      JOINT )" +
         prefix + R"(LeftFoot
      {
        OFFSET 0 -43 0
        CHANNELS 3 Zrotation Xrotation Yrotation
        End Site
        {
          OFFSET 0 -5 12
        }
      }
    }
  }
}
MOTION
)";
}

// One frame of the file above: the root's position, the forearm's turn about y (in the file's
// order Z X Y) and the knee's about x.
std::string frame(double x, double y, double z, double elbow_y, double knee_x = 0) {
  return fmt::format("{} {} {} 0 0 0  0 0 0  0 0 0  0 0 {}  0 0 0  0 {} 0  0 0 0\n", x, y, z,
                     elbow_y, knee_x);
}

// The elbow bend: at rest for the first frame, then the forearm turned -90° about y, which
// swings it from +x (out to the side) to +z (ahead): a 90° bend forward. 0.25 s a frame.
std::string bend_file(const std::string& prefix = "") {
  return t_pose_hierarchy(prefix) + "Frames: 5\nFrame Time: 0.25\n" + frame(0, 95, 0, 0) +
         frame(0, 95, 0, -45) + frame(0, 95, 0, -90) + frame(0, 95, 0, -90) + frame(0, 95, 0, -90);
}

// A scene in a folder of its own, beside the motion files it names.
struct Folder {
  std::filesystem::path path;
  explicit Folder(const std::string& name)
      : path(std::filesystem::temp_directory_path() / ("improv-import-" + name)) {
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~Folder() { std::filesystem::remove_all(path); }
  void write(const std::string& name, const std::string& text) const {
    std::ofstream(path / name) << text;
  }
};

std::unique_ptr<testing::LoadedScene> load(const Folder& folder, const std::string& scene_text,
                                           std::string* report = nullptr) {
  folder.write("scene.improv", scene_text);
  auto loaded = std::make_unique<testing::LoadedScene>();
  io::MotionFiles motion(loaded->sources);
  loaded->scene = lang::load_scene({(folder.path / "scene.improv").string()}, loaded->sources,
                                   loaded->diagnostics, nullptr, &motion);
  if (report) *report = loaded->diagnostics.render(loaded->sources);
  return loaded;
}

// Where the part's joint is, in the actor's frame.
lang::Vec3 at(const Body& body, std::size_t part) {
  std::span<const float> m = body.part_matrices();
  return {m[16 * part + 12], m[16 * part + 13], m[16 * part + 14]};
}
constexpr std::size_t kLeftUpperArm = 7, kLeftLowerArm = 8, kLeftHand = 9;

TEST(ImportedAction, AFilesNinetyDegreeElbowBendIsNinetyDegreesOnTheActorsElbow) {
  Folder folder("bend");
  folder.write("bend.bvh", bend_file());
  auto scene = load(folder, R"(
define ACTION "Bend" from "bend.bvh" { transition .1 seconds }
define ACTOR "Otto" { }
)");
  ASSERT_TRUE(scene->scene) << scene->diagnostics.render(scene->sources);
  Body body = scene->body();
  body.apply(select(scene->action("Bend"), 0));
  body.step(0.75, {});
  EXPECT_NEAR(dof(body, "L_LO_ARM.pitch"), 90, 0.01);
  EXPECT_NEAR(dof(body, "L_LO_ARM.roll"), 0, 0.01);
  EXPECT_NEAR(dof(body, "L_LO_ARM.yaw"), 0, 0.01);
  // The T-pose's arm at rest is the humanoid's hanging arm: the upper arm does not move.
  EXPECT_NEAR(dof(body, "L_UP_ARM.pitch"), 0, 0.01);
  EXPECT_NEAR(dof(body, "L_UP_ARM.roll"), 0, 0.01);
  // The forearm points ahead (+z) from the elbow, which hangs below the shoulder.
  const lang::Vec3 shoulder = at(body, kLeftUpperArm), elbow = at(body, kLeftLowerArm),
                   wrist = at(body, kLeftHand);
  EXPECT_NEAR(elbow.x, shoulder.x, 1e-3);
  EXPECT_LT(elbow.y, shoulder.y - 0.29);
  EXPECT_NEAR(wrist.z - elbow.z, 0.27, 1e-3);
  EXPECT_NEAR(wrist.y, elbow.y, 1e-3);
}

TEST(ImportedAction, KeysAreReproducedAtKeyTimesAndInterpolatedBetween) {
  Folder folder("keys");
  folder.write("bend.bvh", bend_file());
  auto scene = load(folder, R"(
define ACTION "Bend" from "bend.bvh" { once transition .01 seconds }
define ACTOR "Otto" { }
)");
  ASSERT_TRUE(scene->scene) << scene->diagnostics.render(scene->sources);
  Body body = scene->body();
  body.apply(select(scene->action("Bend"), 0));
  body.step(0.25, {});
  EXPECT_NEAR(dof(body, "L_LO_ARM.pitch"), 45, 0.01);
  body.step(0.375, {});
  EXPECT_NEAR(dof(body, "L_LO_ARM.pitch"), 67.5, 0.01);
  body.step(0.95, {});  // once: it lasts as long as the file, 1 s, and then is done
  EXPECT_NEAR(dof(body, "L_LO_ARM.pitch"), 90, 0.01);
  EXPECT_FALSE(body.done(scene->action("Bend")));
  body.step(1.5, {});
  EXPECT_TRUE(body.done(scene->action("Bend")));
}

// The part's rotation in the world (the top left 3x3 of its column-major matrix), row-major.
std::array<double, 9> world_rotation(const Body& body, std::size_t part) {
  std::span<const float> m = body.part_matrices();
  std::array<double, 9> r;
  for (int row = 0; row < 3; ++row) {
    for (int column = 0; column < 3; ++column)
      r[3 * row + column] = m[16 * part + 4 * column + row];
  }
  return r;
}

// The angle in degrees of the turn that takes rotation a to rotation b (of a⁻¹ · b).
double degrees_between(const std::array<double, 9>& a, const std::array<double, 9>& b) {
  double trace = 0;  // of aᵀ · b
  for (int i = 0; i < 9; ++i) trace += a[i] * b[i];
  return std::acos(std::clamp((trace - 1) / 2, -1.0, 1.0)) * 180 / std::numbers::pi;
}

TEST(ImportedAction, BetweenKeysAPartsRotationIsTheSlerpOfTheKeysRotations) {
  // The forearm held at one turn, then at another that differs from it by a large turn about
  // an oblique axis, half a second a frame (the values are the file's Z X Y order).
  auto forearm = [](double z, double x, double y) {
    return fmt::format("0 95 0 0 0 0  0 0 0  0 0 0  {} {} {}  0 0 0  0 0 0  0 0 0\n", z, x, y);
  };
  Folder folder("slerp");
  folder.write("turn.bvh", t_pose_hierarchy() + "Frames: 4\nFrame Time: 0.5\n" +
                               forearm(20, 10, -30) + forearm(20, 10, -30) + forearm(80, 70, -120) +
                               forearm(80, 70, -120));
  auto scene = load(folder, R"(
define ACTION "Turn" from "turn.bvh" { once transition .01 seconds }
define ACTOR "Otto" { }
)");
  ASSERT_TRUE(scene->scene) << scene->diagnostics.render(scene->sources);
  const char* const angles[] = {"L_LO_ARM.pitch", "L_LO_ARM.roll", "L_LO_ARM.yaw"};
  Body body = scene->body();
  body.apply(select(scene->action("Turn"), 0));
  // At the key times, the keys themselves.
  body.step(0.5, {});
  std::array<float, 3> first;
  for (int i = 0; i < 3; ++i) first[i] = dof(body, angles[i]);
  const std::array<double, 9> from = world_rotation(body, kLeftLowerArm);
  body.step(1.0, {});
  std::array<float, 3> second;
  for (int i = 0; i < 3; ++i) second[i] = dof(body, angles[i]);
  const std::array<double, 9> to = world_rotation(body, kLeftLowerArm);
  Body again = scene->body();  // the same keys, reached on another body at other steps
  again.apply(select(scene->action("Turn"), 0));
  again.step(0.2, {});
  again.step(0.5, {});
  for (int i = 0; i < 3; ++i) EXPECT_FLOAT_EQ(dof(again, angles[i]), first[i]) << angles[i];
  again.step(1.0, {});
  for (int i = 0; i < 3; ++i) EXPECT_FLOAT_EQ(dof(again, angles[i]), second[i]) << angles[i];
  const double turn = degrees_between(from, to);
  EXPECT_GT(turn, 60);  // 81°

  // Half-way, the slerp: on the great circle from one key to the other, half the turn from
  // each (the parent does not move, so the world rotations turn as the part's own).
  Body half = scene->body();
  half.apply(select(scene->action("Turn"), 0));
  half.step(0.75, {});
  const std::array<double, 9> middle = world_rotation(half, kLeftLowerArm);
  EXPECT_NEAR(degrees_between(from, middle), turn / 2, 0.01);
  EXPECT_NEAR(degrees_between(middle, to), turn / 2, 0.01);
  // The per-angle lerp, (first + second) / 2, would be off that circle by many degrees.
  float off = 0;
  for (int i = 0; i < 3; ++i) {
    off = std::max(off, std::fabs(dof(half, angles[i]) - (first[i] + second[i]) / 2));
  }
  EXPECT_GT(off, 5) << "the slerp is only " << off << " degrees from the per-angle lerp";
  // And the DOFs still pass from key to key continuously: a quarter of the way is between.
  Body quarter = scene->body();
  quarter.apply(select(scene->action("Turn"), 0));
  quarter.step(0.625, {});
  EXPECT_NEAR(degrees_between(from, world_rotation(quarter, kLeftLowerArm)), turn / 4, 0.01);
}

TEST(ImportedAction, ATimeRangeAndASpeedChooseWhatPlaysAndHowFast) {
  Folder folder("range");
  folder.write("bend.bvh", bend_file());
  auto scene = load(folder, R"(
define ACTION "Second half" from "bend.bvh" { from .25 to .75 seconds once transition .01 seconds }
define ACTION "Fast" from "bend.bvh" { at speed 2 once transition .01 seconds }
define ACTOR "Otto" { }
)");
  ASSERT_TRUE(scene->scene) << scene->diagnostics.render(scene->sources);
  Body half = scene->body();
  half.apply(select(scene->action("Second half"), 0));
  half.step(0.125, {});  // the file's 0.375 s
  EXPECT_NEAR(dof(half, "L_LO_ARM.pitch"), 67.5, 0.01);
  half.step(0.6, {});  // past its half second: done
  EXPECT_TRUE(half.done(scene->action("Second half")));
  Body fast = scene->body();
  fast.apply(select(scene->action("Fast"), 0));
  fast.step(0.125, {});  // the file's 0.25 s
  EXPECT_NEAR(dof(fast, "L_LO_ARM.pitch"), 45, 0.01);
  fast.step(0.45, {});
  EXPECT_FALSE(fast.done(scene->action("Fast")));
  fast.step(0.55, {});  // the file's second, at twice the speed
  EXPECT_TRUE(fast.done(scene->action("Fast")));
  // Times outside the file, and a speed of 0, are errors at the file's name.
  std::string report;
  auto wrong = load(folder, R"(
define ACTION "A" from "bend.bvh" { from .5 to 3 seconds }
define ACTION "B" from "bend.bvh" { at speed 0 }
define ACTION "C" from "bend.bvh" { only the hands }
)",
                    &report);
  EXPECT_FALSE(wrong->scene);
  EXPECT_NE(report.find("scene.improv:2:24: error: the times must be from 0 to 1 seconds"),
            std::string::npos)
      << report;
  EXPECT_NE(report.find("scene.improv:3:24: error: a speed must be greater than 0"),
            std::string::npos)
      << report;
  EXPECT_NE(report.find("scene.improv:4:46: error: unknown set of parts 'the hands'"),
            std::string::npos)
      << report;
  auto typo = load(folder, R"(
define ACTION "D" from "bend.bvh" { joint "LeftForeArm" is L_LOW_ARM only R_HANDS }
define ACTOR "Otto" { }
)",
                   &report);
  EXPECT_FALSE(typo->scene);
  EXPECT_NE(report.find("scene.improv:2:60: error: model \"humanoid\" (of actor \"Otto\") has no "
                        "part L_LOW_ARM; did you mean L_LO_ARM?"),
            std::string::npos)
      << report;
  EXPECT_NE(report.find("scene.improv:2:75: error: model \"humanoid\" (of actor \"Otto\") has no "
                        "part R_HANDS; did you mean R_HAND?"),
            std::string::npos)
      << report;
}

TEST(ImportedAction, MixamoNamesWithTheirPrefixMapByDefault) {
  Folder folder("mixamo");
  folder.write("bend.bvh", bend_file("mixamorig:"));
  auto scene = load(folder, R"(
define ACTION "Bend" from "bend.bvh" { transition .1 seconds }
define ACTOR "Otto" { }
)");
  ASSERT_TRUE(scene->scene) << scene->diagnostics.render(scene->sources);
  Body body = scene->body();
  body.apply(select(scene->action("Bend"), 0));
  body.step(0.75, {});
  EXPECT_NEAR(dof(body, "L_LO_ARM.pitch"), 90, 0.01);
}

TEST(ImportedAction, TheAuthorMapsJointsTheDefaultsDoNotKnow) {
  Folder folder("mapped");
  std::string text = bend_file();
  for (std::size_t at; (at = text.find("LeftForeArm")) != std::string::npos;) {
    text.replace(at, 11, "Elbow_L");
  }
  folder.write("bend.bvh", text);
  std::string report;
  auto unmapped = load(folder, R"(
define ACTION "Bend" from "bend.bvh"
define ACTOR "Otto" { }
)",
                       &report);
  ASSERT_TRUE(unmapped->scene) << report;
  EXPECT_NE(report.find("warning: 1 of the 7 joints of bend.bvh move no part: Elbow_L"),
            std::string::npos)
      << report;
  auto scene = load(folder, R"(
define ACTION "Bend" from "bend.bvh" { joint "Elbow_L" is L_LO_ARM transition .1 seconds }
define ACTOR "Otto" { }
)",
                    &report);
  ASSERT_TRUE(scene->scene) << report;
  EXPECT_EQ(report.find("warning"), std::string::npos) << report;
  Body body = scene->body();
  body.apply(select(scene->action("Bend"), 0));
  body.step(0.75, {});
  EXPECT_NEAR(dof(body, "L_LO_ARM.pitch"), 90, 0.01);
  // A joint the file lacks is an error with the closest name.
  auto wrong = load(folder, R"(
define ACTION "Bend" from "bend.bvh" { joint "Elbow_l" is L_LO_ARM }
define ACTOR "Otto" { }
)",
                    &report);
  EXPECT_FALSE(wrong->scene);
  EXPECT_NE(report.find("scene.improv:2:46: error: bend.bvh has no joint \"Elbow_l\"; did you "
                        "mean \"Elbow_L\"?"),
            std::string::npos)
      << report;
}

TEST(ImportedAction, TheRootsTravelMovesTheActorUnlessHeldInPlace) {
  Folder folder("travel");
  folder.write("walk.bvh", t_pose_hierarchy() + "Frames: 3\nFrame Time: 0.5\n" +
                               frame(0, 95, 0, 0) + frame(0, 95, 50, 0) + frame(0, 93, 100, 0));
  auto scene = load(folder, R"(
define GROUP "Moves" of actions { "Walk" "Walk in place" }
define ACTION "Walk" from "walk.bvh" { once transition .01 seconds }
define ACTION "Walk in place" from "walk.bvh" { once in place transition .01 seconds }
define ACTOR "Otto" { }
)");
  ASSERT_TRUE(scene->scene) << scene->diagnostics.render(scene->sources);
  Body body = scene->body();
  body.apply(select(scene->action("Walk"), 0));
  body.step(0.5, {});
  // 50 cm, as metres, less the 5 mm the 0.01 s fade-in lags
  EXPECT_NEAR(body.location().z, 0.5, 0.006);
  body.step(1, {});
  EXPECT_NEAR(body.location().z, 1, 0.006);
  EXPECT_NEAR(dof(body, "PELVIS.z"), 0, 1e-6);  // the actor moves, not its pelvis
  EXPECT_NEAR(dof(body, "PELVIS.y"), -0.02, 1e-4);
  EXPECT_NEAR(at(body, 0).z, 1, 0.006);  // the whole body is a metre ahead
  body.step(3, {});                      // once: done at 1 s, and it stays where it got to
  EXPECT_NEAR(body.location().z, 1, 0.006);

  Body held = scene->body();
  held.apply(select(scene->action("Walk in place"), 0));
  held.step(1, {});
  EXPECT_NEAR(dof(held, "PELVIS.z"), 0, 1e-6);
  EXPECT_NEAR(held.location().z, 0, 1e-9);          // home
  EXPECT_NEAR(dof(held, "PELVIS.y"), -0.02, 1e-4);  // the bob stays
}

// A walk cycle in the file: a second a lap, the root a metre ahead at its end (1 m/s), and a
// bob; the last frame is the first again, a metre on.
std::string walk_cycle_file() {
  std::string text = t_pose_hierarchy() + "Frames: 31\nFrame Time: 0.0333333333\n";
  for (int f = 0; f <= 30; ++f) {
    text += frame(0, 95 - 2 * std::sin(f * std::numbers::pi / 15), f * 100.0 / 30, 0);
  }
  return text;
}

TEST(ImportedAction, TheRootsTravelIsTheActorsLocomotionAlongItsHeadingLapAfterLap) {
  Folder folder("locomotion");
  folder.write("walk.bvh", walk_cycle_file());
  auto scene = load(folder, R"(
define GROUP "Stances" of actions { "Stand" "Walk" "Walk in place" }
define ACTION "Stand" { }
define ACTION "Walk" from "walk.bvh" { transition .01 seconds }
define ACTION "Walk in place" from "walk.bvh" { in place transition .01 seconds }
define ACTOR "Otto" { at 1 0 2 }
)");
  ASSERT_TRUE(scene->scene) << scene->diagnostics.render(scene->sources);
  Body body = scene->body();
  body.apply(select(scene->action("Walk"), 0));
  body.step(2.5, {});
  EXPECT_NEAR(body.location().z, 2 + 2.5, 0.01);  // laps add up
  body.step(3, {});
  EXPECT_NEAR(body.location().x, 1, 1e-6);
  EXPECT_NEAR(body.location().z, 2 + 3, 0.01);  // 3 m along its heading in 3 s
  // Deselected, it stops where it is.
  body.apply(select(scene->action("Stand"), 3));
  body.step(5, {});
  EXPECT_NEAR(body.location().z, 5, 0.01);

  // A body stepped twice a second is where one stepped sixty times a second is.
  Body coarse = scene->body();
  coarse.apply(select(scene->action("Walk"), 0));
  Body fine = scene->body();
  fine.apply(select(scene->action("Walk"), 0));
  for (int i = 1; i <= 8; ++i) coarse.step(i * 0.5, {});
  for (int i = 1; i <= 240; ++i) fine.step(i / 60.0, {});
  EXPECT_DOUBLE_EQ(coarse.location().z, fine.location().z);

  // Turned a quarter turn to its left (facing +x), it walks along +x.
  Body turned = scene->body();
  turned.apply(SteeringEvent{0, 0, std::numbers::pi / 2});
  turned.apply(SteeringEvent{1, 0, 0});
  turned.apply(select(scene->action("Walk"), 1));
  turned.step(4, {});
  EXPECT_NEAR(turned.heading(), std::numbers::pi / 2, 1e-9);
  EXPECT_NEAR(turned.location().x, 1 + 3, 0.01);
  EXPECT_NEAR(turned.location().z, 2, 1e-6);

  // In place, it stays home and bobs.
  Body held = scene->body();
  held.apply(select(scene->action("Walk in place"), 0));
  held.step(3.25, {});
  EXPECT_NEAR(held.location().x, 1, 1e-9);
  EXPECT_NEAR(held.location().z, 2, 1e-9);
  EXPECT_LT(dof(held, "PELVIS.y"), -0.01);
}

TEST(ImportedAction, SteeringAndMovesToTakeTheRootFromTheFilesTravel) {
  Folder folder("takeover");
  folder.write("walk.bvh", walk_cycle_file());
  auto scene = load(folder, R"(
define PLACE "door" at 4 0 0
define GROUP "Stances" of actions { "Stand" "Walk" "Walk to the door" }
define ACTION "Stand" { }
define ACTION "Walk" from "walk.bvh" { transition .01 seconds }
define ACTION "Walk to the door" from "walk.bvh" { moves to door speed 2 transition .01 seconds }
define ACTOR "Otto" { }
)");
  ASSERT_TRUE(scene->scene) << scene->diagnostics.render(scene->sources);
  // Steering from 1 s on walks it from where the file's travel has brought it.
  Body body = scene->body();
  body.apply(select(scene->action("Walk"), 0));
  body.apply(SteeringEvent{1, 1.2, 0});
  body.step(2, {});
  EXPECT_NEAR(body.location().z, 1 + 1.2, 0.01);
  // `moves to` goes where it says, at its own speed, and the file's travel is dropped.
  Body walker = scene->body();
  walker.apply(select_to(scene->action("Walk to the door"), 0, {4, 0, 0}));
  walker.step(1, {});
  EXPECT_GT(walker.location().x, 1);
  EXPECT_NEAR(walker.location().z, 0, 1e-6);
  walker.step(4, {});
  EXPECT_NEAR(walker.location().x, 4, 0.06);
}

TEST(ImportedAction, OnlyTheArmsLeavesTheLegsToOtherActions) {
  Folder folder("only");
  folder.write("kick.bvh", t_pose_hierarchy() + "Frames: 3\nFrame Time: 0.5\n" +
                               frame(0, 95, 0, 0, 0) + frame(0, 95, 0, -90, 60) +
                               frame(0, 95, 0, -90, 60));
  auto scene = load(folder, R"(
define GROUP "Legs" of actions { "Knee" }
define GROUP "Arms" of actions { "Arms of the kick" "Kick" }
define ACTION "Knee" { L_LO_LEG 20 0 0 { 0 0 0 } }
define ACTION "Arms of the kick" from "kick.bvh" { only the arms once transition .01 seconds }
define ACTION "Kick" from "kick.bvh" { once transition .01 seconds }
define ACTOR "Otto" { }
)");
  ASSERT_TRUE(scene->scene) << scene->diagnostics.render(scene->sources);
  Body body = scene->body();
  body.apply(select(scene->action("Knee"), 0));
  body.apply(select(scene->action("Arms of the kick"), 0));
  body.step(0.75, {});
  EXPECT_NEAR(dof(body, "L_LO_ARM.pitch"), 90, 0.01);
  EXPECT_NEAR(dof(body, "L_LO_LEG.pitch"), 20, 0.01);  // the group behind shows through
  Body whole = scene->body();
  whole.apply(select(scene->action("Knee"), 0));
  whole.apply(select(scene->action("Kick"), 0));
  whole.step(0.75, {});
  EXPECT_NEAR(dof(whole, "L_LO_LEG.pitch"), 60, 0.01);  // the file's knee obscures it
}

TEST(ImportedAction, CompositesBlendsAndLayersWithProceduralActions) {
  Folder folder("composite");
  folder.write("bend.bvh", bend_file());
  auto scene = load(folder, R"(
define GROUP "Arms" of actions { "Rest" "Bend" "Bend more" }
define GROUP "Face" of actions { "Nod" }
define ACTION "Rest" { L_LO_ARM 30 0 0 { 0 0 0 } }
define ACTION "Bend" from "bend.bvh" { transition 1 second }
define ACTION "Bend more" from "bend.bvh" { L_LO_ARM.pitch 10 { 0 } HEAD.yaw 0:20 { 1 } }
define ACTION "Nod" { HEAD 30 0 0 { 0 0 0 } }
define ACTOR "Otto" { }
)");
  ASSERT_TRUE(scene->scene) << scene->diagnostics.render(scene->sources);
  Body body = scene->body();
  body.apply(select(scene->action("Rest"), 0));
  body.apply(select(scene->action("Nod"), 0));
  body.step(2, {});
  EXPECT_NEAR(dof(body, "L_LO_ARM.pitch"), 30, 0.01);
  body.apply(select(scene->action("Bend"), 2));
  body.step(2.5, {});  // halfway through a symmetric ease: half of each
  EXPECT_NEAR(dof(body, "L_LO_ARM.pitch"), 60, 0.5);
  body.step(4.75, {});  // it loops each second; 0.75 s into its third second
  EXPECT_NEAR(dof(body, "L_LO_ARM.pitch"), 90, 0.01);
  EXPECT_NEAR(dof(body, "HEAD.pitch"), 30, 0.01);  // the face group composites in front
  // A line of the action on a DOF the file moves adds to it; on another it moves it alone.
  body.apply(select(scene->action("Bend more"), 4.75));
  body.step(7.5, {});
  EXPECT_NEAR(dof(body, "L_LO_ARM.pitch"), 100, 0.01);
  EXPECT_NEAR(dof(body, "HEAD.yaw"), 0, 0.01);  // the face group in front obscures the head
  EXPECT_NEAR(dof(body, "HEAD.pitch"), 30, 0.01);
}

// One cycle a second at 120 frames a second: the elbow bends 45 + 30 sin(2πt) degrees and the
// knee 45 + 30 cos(2πt), so a pose's phase is the angle of (elbow − 45, knee − 45) and a blend
// of the file at two different phases shows a radius under 30.
std::string cycle_file() {
  std::string text = t_pose_hierarchy() + "Frames: 121\nFrame Time: 0.00833333333333\n";
  for (int f = 0; f <= 120; ++f) {
    const double a = 2 * std::numbers::pi * f / 120;
    text += frame(0, 95, 0, -(45 + 30 * std::sin(a)), 45 + 30 * std::cos(a));
  }
  return text;
}

// The tempo test of procedural actions (tempo_test.cpp), on imported ones: a morph from a
// walk at one cycle a second to a run at two slides the clock's speed while both play the file
// at one phase.
TEST(ImportedAction, TempoMorphsTheFilesClockAsAProceduralActionsKeepingPhasesAligned) {
  Folder folder("tempo");
  folder.write("cycle.bvh", cycle_file());
  auto scene = load(folder, R"(
define GROUP "Stances" of actions transition 1 second { "Stand" "Walk" "Run" }
define ACTION "Stand" { }
define ACTION "Walk" from "cycle.bvh" { in place  tempo 1 }
define ACTION "Run" from "cycle.bvh" { in place  tempo 2 }
define ACTOR "Otto" { }
)");
  ASSERT_TRUE(scene->scene) << scene->diagnostics.render(scene->sources);
  Body body = scene->body();
  const lang::Id walk = scene->action("Walk"), run = scene->action("Run");
  body.apply(select(walk, 0));
  auto pose = [&](double& phase, double& radius) {
    const double e = dof(body, "L_LO_ARM.pitch") - 45, k = dof(body, "L_LO_LEG.pitch");
    const double knee = std::fabs(k) - 45;  // the knee's sign is the model's, not the file's
    phase = std::atan2(e, knee) / (2 * std::numbers::pi);
    radius = std::hypot(e, knee);
  };
  double phase = 0, radius = 0;
  body.step(1.25, {});  // settled, one cycle a second: a quarter past
  pose(phase, radius);
  EXPECT_NEAR(radius, 30, 0.05);
  EXPECT_NEAR(phase, 0.25, 1e-3);
  body.step(2, {});
  pose(phase, radius);
  body.apply(select(run, 2));
  double previous = phase, first_speed = 0, last_speed = 0;
  int blended = 0;
  for (double t = 2 + 1 / 120.0; t < 3; t += 1 / 120.0) {
    body.step(t, {});
    pose(phase, radius);
    if (body.weight(walk) > 0.05 && body.weight(run) > 0.05) ++blended;
    EXPECT_NEAR(radius, 30, 0.1) << "t = " << t;  // both at one phase
    double advance = phase - previous;
    if (advance < 0) advance += 1;
    const double speed = advance * 120;
    if (first_speed == 0) first_speed = speed;
    last_speed = speed;
    previous = phase;
  }
  EXPECT_GT(blended, 80);  // most of the second, both showing
  EXPECT_NEAR(first_speed, 1, 0.05);
  EXPECT_NEAR(last_speed, 2, 0.05);
}

// The buffering test of procedural actions (buffer_test.cpp), with the buffered action imported.
TEST(ImportedAction, TransitionsIntoAndOutOfAnImportedActionPassThroughItsBuffer) {
  Folder folder("buffer");
  folder.write("bent.bvh", t_pose_hierarchy() + "Frames: 2\nFrame Time: 0.5\n" +
                               frame(0, 95, 0, -90) + frame(0, 95, 0, -90));
  auto scene = load(folder, R"(
define GROUP "Hands" of actions { "Idle" "Hands_at_sides" "Bent" "Clap" }
define ACTION "Idle" { }
define ACTION "Hands_at_sides" { R_UP_ARM 0 -8 0 { 0 0 0 } L_UP_ARM 0 8 0 { 0 0 0 } }
define ACTION "Bent" from "bent.bvh" { in place }
define ACTION "Clap" { R_UP_ARM -60 0 -20 { 0 0 0 } L_UP_ARM -60 0 20 { 0 0 0 } }
define BUFFER "Hands_at_sides" for "Bent"
define ACTOR "Otto" { }
)");
  ASSERT_TRUE(scene->scene) << scene->diagnostics.render(scene->sources);
  Body body = scene->body();
  const lang::Id sides = scene->action("Hands_at_sides"), bent = scene->action("Bent"),
                 clap = scene->action("Clap");
  body.apply(select(bent, 1));  // Idle → sides (1 … 1.5) → bent (1.5 … 2)
  body.step(1.25, {});
  EXPECT_GT(body.weight(sides), 0);
  EXPECT_FLOAT_EQ(body.weight(bent), 0);
  body.step(1.5, {});
  EXPECT_FLOAT_EQ(body.weight(sides), 1);
  EXPECT_NEAR(dof(body, "L_LO_ARM.pitch"), 0, 1e-4);
  body.step(2.0, {});
  EXPECT_FLOAT_EQ(body.weight(bent), 1);
  EXPECT_NEAR(dof(body, "L_LO_ARM.pitch"), 90, 1e-3);
  body.apply(select(clap, 3));  // bent → sides (3 … 3.5) → clap (3.5 … 4)
  body.step(3.4, {});
  EXPECT_FLOAT_EQ(body.weight(clap), 0);
  body.step(3.5, {});
  EXPECT_FLOAT_EQ(body.weight(sides), 1);
  EXPECT_FLOAT_EQ(body.weight(bent), 0);
  body.step(4.0, {});
  EXPECT_FLOAT_EQ(body.weight(clap), 1);
  EXPECT_NEAR(dof(body, "R_UP_ARM.pitch"), -60, 1e-4);
}

TEST(ImportedAction, BrokenFilesAreErrorsAtTheirLines) {
  Folder folder("broken");
  std::string truncated = bend_file();
  truncated.resize(truncated.size() - 12);
  folder.write("truncated.bvh", truncated);
  folder.write("nan.bvh", t_pose_hierarchy() + "Frames: 1\nFrame Time: 0.5\n" +
                              "0 95 0 0 0 0 0 0 0 0 0 0 0 0 nan 0 0 0 0 0 0 0 0 0\n");
  folder.write("huge.bvh", t_pose_hierarchy() + "Frames: 99999999\nFrame Time: 0.5\n");
  std::string report;
  auto scene = load(folder, R"(
define ACTION "A" from "truncated.bvh"
define ACTION "B" from "nan.bvh"
define ACTION "C" from "huge.bvh"
define ACTION "D" from "missing.bvh"
define ACTION "E" from "scene.improv"
define ACTOR "Otto" { }
)",
                    &report);
  EXPECT_FALSE(scene->scene);
  EXPECT_EQ(scene->diagnostics.error_count(), 5) << report;
  EXPECT_NE(report.find(
                "truncated.bvh:52:46: error: the file ends in frame 5 of 5 (19 of its 24 values)"),
            std::string::npos)
      << report;
  EXPECT_NE(report.find("nan.bvh:48:30: error: expected a number, found 'nan'"), std::string::npos)
      << report;
  EXPECT_NE(report.find("huge.bvh:46:9: error: 99999999 is larger than"), std::string::npos)
      << report;
  EXPECT_NE(report.find("scene.improv:5:24: error: cannot read"), std::string::npos) << report;
  EXPECT_NE(report.find("scene.improv:6:24: error: cannot import scene.improv: motion is read "
                        "from BVH files (.bvh)"),
            std::string::npos)
      << report;
}

}  // namespace
}  // namespace improv::anim

namespace improv::anim {
namespace {

// A glTF arm (tests/io/gltf_builder.h): the forearm's node is turned at rest, and "Bend" turns
// it 90° about its own y over a second.
std::string gltf_arm() {
  constexpr double h = 0.70710678118654752;
  improv::testing::GltfBuilder b;
  const int hips = b.node("Hips", {0, 1, 0});
  const int spine = b.node("Spine", {0, 0.3, 0}, hips);
  const int arm = b.node("LeftArm", {0.2, 0.2, 0}, spine, {0, 0, h, h});
  const int fore = b.node("LeftForeArm", {0.3, 0, 0}, arm);
  b.node("LeftHand", {0.25, 0, 0}, fore);
  b.skin({hips, spine, arm, fore, fore + 1});
  b.mesh(hips);
  b.animation("Bend", {{fore, "rotation", {0, 1}, {0, 0, 0, 1, 0, float(h), 0, float(h)}}});
  return b.glb();
}

TEST(ImportedModel, AGltfModelsPartsAreItsJointsAndItsOwnAnimationPlaysOnThemAsInTheFile) {
  Folder folder("gltf-model");
  folder.write("arm.glb", gltf_arm());
  auto scene = load(folder, R"(
define MODEL "arm" from "arm.glb"
define ACTION "Bend" from "arm.glb" { clip "Bend" once transition .01 seconds }
define ACTOR "Robot" { model "arm" }
)");
  ASSERT_TRUE(scene->scene) << scene->diagnostics.render(scene->sources);
  const lang::Model& model = scene->scene->models[scene->scene->actors[0].model];
  ASSERT_EQ(model.body.parts.size(), 5u);
  EXPECT_EQ(model.body.parts[3].name, "LeftForeArm");
  ASSERT_TRUE(model.body.mesh);
  Body body = scene->body();
  body.apply(select(scene->action("Bend"), 0));
  body.step(1, {});
  // The forearm turned 90° about the model's -x (its own y): its y axis now points along -z,
  // and the hand, 0.25 m up from the elbow at rest, is 0.25 m behind it.
  std::span<const float> m = body.part_matrices();
  EXPECT_NEAR(m[16 * 3 + 4], 0, 1e-3);
  EXPECT_NEAR(m[16 * 3 + 5], 0, 1e-3);
  EXPECT_NEAR(m[16 * 3 + 6], -1, 1e-3);
  const lang::Vec3 elbow = at(body, 3), hand = at(body, 4);
  EXPECT_NEAR(hand.x - elbow.x, 0, 1e-3);
  EXPECT_NEAR(hand.y - elbow.y, 0, 1e-3);
  EXPECT_NEAR(hand.z - elbow.z, -0.25, 1e-3);
  body.step(0.5, {});
}

TEST(ImportedModel, AGltfAnimationWithTheUsualNamesPlaysOnTheHumanoidToo) {
  Folder folder("gltf-humanoid");
  folder.write("arm.glb", gltf_arm());
  auto scene = load(folder, R"(
define ACTION "Bend" from "arm.glb" { transition .01 seconds }
define ACTOR "Otto" { }
)");
  ASSERT_TRUE(scene->scene) << scene->diagnostics.render(scene->sources);
  Body body = scene->body();
  body.apply(select(scene->action("Bend"), 0));
  body.step(0.5, {});  // half way through the loop
  // The forearm's turn about the bone's side, half of 90°: the humanoid's elbow bends 45°.
  const float pitch = dof(body, "L_LO_ARM.pitch"), roll = dof(body, "L_LO_ARM.roll"),
              yaw = dof(body, "L_LO_ARM.yaw");
  EXPECT_NEAR(std::hypot(pitch, roll, yaw), 45, 0.5) << pitch << " " << roll << " " << yaw;
}

TEST(ImportedModel, BadModelDeclarationsAreErrorsAtTheirLines) {
  Folder folder("gltf-errors");
  folder.write("arm.glb", gltf_arm());
  folder.write("bend.bvh", bend_file());
  {
    std::string report;
    folder.write("outside.gltf", R"({"asset": {"version": "2.0"}, "nodes": [{"name": "A"}],
      "buffers": [{"byteLength": 4, "uri": "../secret.bin"}]})");
    folder.write("absolute.gltf", R"({"asset": {"version": "2.0"}, "nodes": [{"name": "A"}],
      "buffers": [{"byteLength": 4, "uri": "/etc/passwd"}]})");
    auto scene = load(folder, R"(define MODEL "a" from "outside.gltf"
define MODEL "b" from "absolute.gltf"
define MODEL "c" from "bend.bvh"
define MODEL "d" from "missing.glb"
define ACTION "X" from "arm.glb" { clip "Bent" }
define ACTOR "R" { model "a" }
)",
                      &report);
    EXPECT_FALSE(scene->scene);
    EXPECT_NE(report.find("scene.improv:1:23: error: cannot import outside.gltf: it names a file "
                          "that cannot be read: ../secret.bin: a model's files must lie in its "
                          "folder, named by a relative path"),
              std::string::npos)
        << report;
    EXPECT_NE(report.find("scene.improv:2:23: error: cannot import absolute.gltf: it names a file "
                          "that cannot be read: /etc/passwd: a model's files must lie"),
              std::string::npos)
        << report;
    EXPECT_NE(report.find("scene.improv:3:23: error: bend.bvh holds motion but no model"),
              std::string::npos)
        << report;
    EXPECT_NE(report.find("scene.improv:4:23: error: cannot import missing.glb: no such file"),
              std::string::npos)
        << report;
    EXPECT_NE(report.find("scene.improv:5:41: error: arm.glb has no animation \"Bent\"; did you "
                          "mean \"Bend\"?"),
              std::string::npos)
        << report;
  }
}

}  // namespace
}  // namespace improv::anim
