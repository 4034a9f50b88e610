// One actor-frame of the built-in humanoid (issue 3, Speed): six action instances across three
// groups, two groups in transition, every DOF composited, then FK (and, in the second benchmark,
// a positional DOF solved by IK). Figures: bench/README.md, "Animation engine".

#include <benchmark/benchmark.h>

#include <optional>

#include "anim/body.h"
#include "lang/loader.h"

namespace improv::anim {
namespace {

// The transitions are made to last a million seconds, so they are still running on every
// iteration of the benchmark: Stances fades Stand and Lean back out while Walk fades in (three
// instances), Gestures fades Talk Gesture1 into Talk Gesture2 (or Reach), Face holds Laugh.
constexpr const char* kScene = R"(
define GROUP "Stances" of actions transition 1000000 seconds { "Stand" "Lean back" "Walk" }
define GROUP "Gestures" of actions transition 1000000 seconds
  { "No gesture" "Talk Gesture1" "Talk Gesture2" "Reach" }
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

void run(benchmark::State& state, const char* second_gesture) {
  Setup setup;
  setup.scene = lang::load_scene_text({{"body.improv", kScene}}, setup.sources, setup.diagnostics);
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

BENCHMARK(BM_BodyStep);
BENCHMARK(BM_BodyStepWithIk);

}  // namespace
}  // namespace improv::anim
