// An imported action's root travel is the actor's locomotion (docs/LANGUAGE.md §4.6): the
// location that scripts read follows it, so a script that waits to be near a place sees the
// file's walk bring the actor there, and one held `in place` never gets there.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include "io/motion_files.h"
#include "leg_walk.h"
#include "test_stage.h"

namespace improv::world {
namespace {

namespace fs = std::filesystem;

// A BVH walk cycle of one leg, a second a lap, the hips a metre ahead at its end (1 m/s).
std::string walk_file() {
  std::string text = test_stage::leg_walk_hierarchy();
  for (int f = 0; f <= 30; ++f) {
    text += "0 95 " + std::to_string(f * 100.0 / 30) + " 0 0 0 " +
            std::to_string(20 * std::sin(f * std::numbers::pi / 15)) + " 0 0  0 0 0  0 0 0\n";
  }
  return text;
}

struct Staged {
  test_stage::StagedScene s;
  fs::path folder;
  ~Staged() { fs::remove_all(folder); }
};

std::unique_ptr<Staged> stage(const std::string& name, const std::string& text) {
  auto staged = std::make_unique<Staged>();
  staged->folder = fs::temp_directory_path() / ("improv-travel-" + name);
  fs::remove_all(staged->folder);
  fs::create_directories(staged->folder);
  std::ofstream(staged->folder / "walk.bvh") << walk_file();
  std::ofstream(staged->folder / "scene.improv") << text;
  test_stage::StagedScene& s = staged->s;
  io::MotionFiles motion(s.sources);
  s.scene = lang::load_scene({(staged->folder / "scene.improv").string()}, s.sources, s.diagnostics,
                             nullptr, &motion);
  if (!s.scene) return staged;
  s.stage.emplace(*s.scene, StageOptions{60, 0, true});
  s.stage->observe(&s.trace);
  s.stage->start();
  return staged;
}

constexpr const char* kScene = R"(
define PLACE "door" at 0 0 3
define GROUP "Stances" of actions { "Stand" "Walk" "Walk in place" }
define ACTION "Stand" { }
define ACTION "Walk" from "walk.bvh" { transition .2 seconds }
define ACTION "Walk in place" from "walk.bvh" { in place transition .2 seconds }
define SCRIPT "Go to the door"
{
  { WALK }
  { wait until { my location equals door to within 1 } }
  { "Stand" }
  { set my "arrived" to 1 }
}
define ACTOR "Otto" { starts with { "Go to the door" } }
)";

std::string scene_walking(const std::string& walk) {
  std::string text = kScene;
  text.replace(text.find("WALK"), 4, "\"" + walk + "\"");
  return text;
}

TEST(ImportedTravel, AScriptWaitingToBeNearAPlaceSeesTheFilesWalkBringTheActorThere) {
  auto staged = stage("near", scene_walking("Walk"));
  test_stage::StagedScene& s = staged->s;
  ASSERT_TRUE(s.scene) << s.errors();
  s.run_until(2);
  EXPECT_TRUE(s.find({"\"arrived\""}).empty()) << "not there yet at 2 s";
  s.run_until(4);
  const auto arrived = s.find({"\"arrived\""});
  ASSERT_EQ(arrived.size(), 1u);
  // Within half a metre of the door (2.5 m ahead), at 1 m/s after a 0.2 s fade-in: at 2.6 s.
  EXPECT_NEAR(test_stage::time_of(arrived[0]), 2.6, 0.05);
  // Where it stopped: "Stand" took over, and the actor stays there.
  s.run_until(6);
  const lang::Vec3 at = *s.stage->location({lang::ObjectKind::actor, s.actor("Otto")});
  EXPECT_NEAR(at.z, 2.5, 0.05);
  EXPECT_NEAR(at.x, 0, 1e-9);
}

TEST(ImportedTravel, AWalkInPlaceKeepsTheActorHome) {
  auto staged = stage("home", scene_walking("Walk in place"));
  test_stage::StagedScene& s = staged->s;
  ASSERT_TRUE(s.scene) << s.errors();
  s.run_until(6);
  EXPECT_TRUE(s.find({"\"arrived\""}).empty());
  const lang::Vec3 at = *s.stage->location({lang::ObjectKind::actor, s.actor("Otto")});
  EXPECT_NEAR(at.z, 0, 1e-9);
}

}  // namespace
}  // namespace improv::world
