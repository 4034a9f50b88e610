// One actor-frame of the built-in humanoid (issue 3, Speed): six action instances across three
// groups, two groups in transition, every DOF composited, then FK (and, in the second benchmark,
// a positional DOF solved by IK). Figures: bench/README.md, "Animation engine".

#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>

#include "anim/body.h"
#include "io/motion_files.h"
#include "lang/loader.h"

namespace improv::anim {
namespace {

// The transitions are made to last a million seconds, so they are still running on every
// iteration of the benchmark: Stances fades Stand and Lean back out while Walk fades in (three
// instances), Gestures fades Talk Gesture1 into Talk Gesture2 (or Reach, or Imported, the right
// arm of a motion-capture clip), Face holds Laugh.
constexpr const char* kScene = R"(
define GROUP "Stances" of actions transition 1000000 seconds { "Stand" "Lean back" "Walk" }
define GROUP "Gestures" of actions transition 1000000 seconds
  { "No gesture" "Talk Gesture1" "Talk Gesture2" "Reach" "Imported" }
define GROUP "Face" of actions { "Neutral face" "Laugh" }
define ACTION "Stand"
{
  CHEST    -2:2 -2:2 -3:3     { N0 N1 N0 }
  HEAD     -4:4 -3:3 -10:10   { N1 N0 N0 }
  BLINK    0:1                { max(0, N2 * 4 - 3) }
}
define ACTION "Lean back"
{
  CHEST    -10:-6 -2:2 -4:4   { N0 N1 N0 }
  HEAD     -8:-2 -3:3 -12:12  { N1 N0 N0 }
}
define ACTION "Walk"
{
  tempo 1
  R_UP_LEG  -25:25 0 0  { .5 + .5 * sin(2 * pi * t) 0 0 }
  L_UP_LEG  -25:25 0 0  { .5 - .5 * sin(2 * pi * t) 0 0 }
  R_LO_LEG  0:40 0 0    { max(0, cos(2 * pi * t)) 0 0 }
  L_LO_LEG  0:40 0 0    { max(0, -cos(2 * pi * t)) 0 0 }
  R_UP_ARM  -15:15 0 0  { .5 - .5 * sin(2 * pi * t) 0 0 }
  L_UP_ARM  -15:15 0 0  { .5 + .5 * sin(2 * pi * t) 0 0 }
}
define ACTION "No gesture" { }
define ACTION "Talk Gesture1"
{
  R_UP_ARM    25:55 0 -35:65    { N0 0 N0 }
  R_LO_ARM    55:95 0  0        { N1 0 0 }
  R_HAND     -40:25 75:-25 120  { N1 N2 0 }
}
define ACTION "Talk Gesture2"
{
  R_UP_ARM    10:47 0 -10:45    { N0 0 N0 }
  R_LO_ARM    35:77 0  0        { N1 0 0 }
  R_HAND     -53:55 -40:15 120  { N1 N2 0 }
}
define ACTION "Reach" { R_HAND.x -.35:-.3 { N0 } R_HAND.y 1.2 { 0 } R_HAND.z .35 { 0 } }
define ACTION "Neutral face" { SMILE -.1:.2 { N0 } }
define ACTION "Laugh" { SMILE .8:1 { N1 } HEAD -15:-5 0 0 { N2 0 0 } CHEST -6:-2 0 0 { N2 0 0 } }
define ACTOR "Otto" { }
)";

struct Setup {
  SourceSet sources;
  Diagnostics diagnostics;
  std::optional<lang::Scene> scene;
  lang::Id find(const char* name) const {
    for (lang::Id a = 0; a < scene->actions.size(); ++a) {
      if (scene->names.text(scene->actions[a].name) == name) return a;
    }
    return lang::kNoId;
  }
};

// A motion-capture clip of the whole humanoid (every part, three rotations each, and the
// root's position: 51 channels), 120 frames at 30 a second, for BM_BodyStepImported.
std::string whole_body_bvh() {
  struct J {
    const char* name;
    int parent;
    float x, y, z;
  };
  const J joints[] = {
      {"Hips", -1, 0, 95, 0},       {"Spine", 0, 0, 7, 0},         {"Neck", 1, 0, 42, 0},
      {"Head", 2, 0, 8, 0},         {"RightArm", 1, -21, 37, 0},   {"RightForeArm", 4, -30, 0, 0},
      {"RightHand", 5, -27, 0, 0},  {"LeftArm", 1, 21, 37, 0},     {"LeftForeArm", 7, 30, 0, 0},
      {"LeftHand", 8, 27, 0, 0},    {"RightUpLeg", 0, -10, -5, 0}, {"RightLeg", 10, 0, -42, 0},
      {"RightFoot", 11, 0, -43, 0}, {"LeftUpLeg", 0, 10, -5, 0},   {"LeftLeg", 13, 0, -42, 0},
      {"LeftFoot", 14, 0, -43, 0}};
  const int n = 16;
  std::string text = "HIERARCHY\n";
  std::vector<int> open;
  for (int j = 0; j < n; ++j) {
    while (!open.empty() && open.back() != joints[j].parent) {
      text += "}\n";
      open.pop_back();
    }
    text += fmt::format("{} {}\n{{\nOFFSET {} {} {}\n", j == 0 ? "ROOT" : "JOINT", joints[j].name,
                        joints[j].x, joints[j].y, joints[j].z);
    text += j == 0 ? "CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
                   : "CHANNELS 3 Zrotation Xrotation Yrotation\n";
    open.push_back(j);
  }
  for (std::size_t i = 0; i < open.size(); ++i) text += "}\n";
  text += "MOTION\nFrames: 120\nFrame Time: 0.0333333\n";
  for (int f = 0; f < 120; ++f) {
    text += fmt::format("0 95 {}", f);
    for (int j = 0; j < n; ++j) {
      for (int a = 0; a < 3; ++a) text += fmt::format(" {:.3f}", 20 * std::sin(0.1 * f + j + a));
    }
    text += '\n';
  }
  return text;
}

void run(benchmark::State& state, const char* second_gesture) {
  Setup setup;
  const std::filesystem::path folder = std::filesystem::temp_directory_path() / "improv-bench";
  std::filesystem::create_directories(folder);
  std::ofstream(folder / "whole.bvh") << whole_body_bvh();
  std::ofstream(folder / "body.improv")
      << kScene
      << "define ACTION \"Imported\" from \"whole.bvh\" { only R_UP_ARM R_LO_ARM R_HAND }\n";
  io::MotionFiles motion(setup.sources);
  setup.scene = lang::load_scene({(folder / "body.improv").string()}, setup.sources,
                                 setup.diagnostics, nullptr, &motion);
  if (!setup.scene) {
    state.SkipWithError("scene did not load");
    return;
  }
  Body body(*setup.scene, 0, 42);
  body.apply({setup.find("Lean back"), 0.0, false, {}});
  body.apply({setup.find("Walk"), 1.0, false, {}});
  body.apply({setup.find("Talk Gesture1"), 0.0, false, {}});
  body.apply({setup.find(second_gesture), 1.0, false, {}});
  body.apply({setup.find("Laugh"), 0.0, false, {}});
  double t = 2;
  body.step(t, {});
  for (auto _ : state) {
    t += 1 / 60.0;
    body.step(t, {});
    benchmark::DoNotOptimize(body.part_matrices().data());
  }
  state.counters["actors_per_core_at_60Hz"] = benchmark::Counter(
      static_cast<double>(state.iterations()) / 60.0, benchmark::Counter::kIsRate);
}

void BM_BodyStep(benchmark::State& state) { run(state, "Talk Gesture2"); }
void BM_BodyStepWithIk(benchmark::State& state) { run(state, "Reach"); }
// Talk Gesture2 replaced by an imported action of the same parts (the right arm of a whole-body
// motion-capture clip: 9 curve channels where Talk Gesture2 has 9 interpolants, 6 of noise).
void BM_BodyStepImported(benchmark::State& state) { run(state, "Imported"); }

BENCHMARK(BM_BodyStep);
BENCHMARK(BM_BodyStepWithIk);
BENCHMARK(BM_BodyStepImported);

}  // namespace
}  // namespace improv::anim
