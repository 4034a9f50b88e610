// The whole stage: 10,000 actors, each with three script groups and a humanoid body playing the
// example gesture library, stepped at 60 Hz on one core.

#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <fstream>
#include <sstream>

#include "lang/loader.h"
#include "world/stage.h"

namespace {

std::string crowd_scene(int actors) {
  std::ifstream in(std::string(IMPROV_SOURCE_DIR) + "/examples/gestures.improv");
  std::ostringstream text;
  text << in.rdbuf();
  text << R"(
define DECISION_RULE "fits me" { factor { my "confidence" is greater than its "confidence" to within .3 } }
define GROUP "Plans" of scripts { "Wander" }
define GROUP "Moods" of scripts { "Drift" }
define GROUP "Hands" of scripts { "Fidget" }
define SCRIPT "Wander" { { choose from { entire set of "Stances" } based on "fits me" } { wait between 2 and 6 seconds } { repeat } }
define SCRIPT "Drift" { { set my "confidence" to my "confidence" * .9 + .05 } { wait 1 second } { repeat } }
define SCRIPT "Fidget" { { choose from { entire set of "Gestures" } } { continue for between 1 and 4 seconds } { repeat } }
)";
  for (int i = 0; i < actors; ++i) {
    text << fmt::format("define ACTOR \"A{}\" {{ at {} 0 {} \"confidence\" is .{} }}\n", i, i % 100,
                        i / 100, i % 10);
  }
  return text.str();
}

void BM_StageStep(benchmark::State& state) {
  int actors = static_cast<int>(state.range(0));
  improv::SourceSet sources;
  improv::Diagnostics diagnostics;
  auto scene =
      improv::lang::load_scene_text({{"crowd.improv", crowd_scene(actors)}}, sources, diagnostics);
  if (!scene) {
    state.SkipWithError(diagnostics.render(sources).substr(0, 300).c_str());
    return;
  }
  improv::world::Stage stage(*scene, {60, 1, true});
  stage.start();
  for (int i = 0; i < 120; ++i) stage.step();  // past the start, into the steady state
  for (auto _ : state) stage.step();
  state.counters["actors"] = actors;
  state.counters["realtime_x"] = benchmark::Counter(static_cast<double>(state.iterations()) / 60.0,
                                                    benchmark::Counter::kIsRate);
}
BENCHMARK(BM_StageStep)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);

}  // namespace
