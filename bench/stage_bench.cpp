// The whole stage: 10,000 and 100,000 actors, each with three script groups and a humanoid body
// playing the example gesture library (crowd_scene.h), stepped at 60 Hz on one thread and on
// two; its step times' percentiles at 30 Hz; what such a stage costs in memory; and what a live
// reload of it costs.

#include <benchmark/benchmark.h>
#include <fmt/format.h>
#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <optional>
#include <sstream>
#include <vector>

#include "crowd_scene.h"
#include "lang/loader.h"
#include "lang/renaming.h"
#include "world/stage.h"

namespace {

std::string crowd_scene(int actors) {
  return improv::bench::crowd_scene(actors, IMPROV_SOURCE_DIR);
}

// The crowd of `actors`, or nothing after skipping the benchmark with the reason.
std::optional<improv::lang::Scene> load_crowd(benchmark::State& state, int actors,
                                              improv::SourceSet& sources) {
  improv::Diagnostics diagnostics;
  auto scene =
      improv::lang::load_scene_text({{"crowd.improv", crowd_scene(actors)}}, sources, diagnostics);
  if (!scene) state.SkipWithError(diagnostics.render(sources).substr(0, 300).c_str());
  return scene;
}

void BM_StageStep(benchmark::State& state) {
  int actors = static_cast<int>(state.range(0));
  improv::SourceSet sources;
  auto scene = load_crowd(state, actors, sources);
  if (!scene) return;
  improv::world::StageOptions options{60, 1, true};
  options.threads = static_cast<int>(state.range(1));
  improv::world::Stage stage(*scene, options);
  stage.start();
  for (int i = 0; i < 120; ++i) stage.step();  // past the start, into the steady state
  for (auto _ : state) stage.step();
  state.counters["actors"] = actors;
  state.counters["threads"] = stage.threads();
  state.counters["realtime_x"] = benchmark::Counter(static_cast<double>(state.iterations()) / 60.0,
                                                    benchmark::Counter::kIsRate);
}
// BM_StageStep/ACTORS/THREADS: the same stage on one thread and on two, in the same run.
BENCHMARK(BM_StageStep)
    ->Args({1000, 1})
    ->Args({10000, 1})
    ->Args({10000, 2})
    ->Args({100000, 1})
    ->Args({100000, 2})
    ->UseRealTime()  // the pool's threads work too: the wall clock, not this thread's CPU time
    ->Unit(benchmark::kMillisecond);

// Real time is the slowest steps, not the mean (issue 16): the same crowd at 30 Hz for 60 s of
// stage time, each step timed on the wall clock, reported as percentiles beside the period.
void BM_StageStepPercentiles(benchmark::State& state) {
  const int actors = static_cast<int>(state.range(0));
  improv::SourceSet sources;
  auto scene = load_crowd(state, actors, sources);
  if (!scene) return;
  constexpr double kRate = 30;
  improv::world::StageOptions options{kRate, 1, true};
  options.threads = static_cast<int>(state.range(1));
  improv::world::Stage stage(*scene, options);
  stage.start();
  std::vector<double> ms(static_cast<std::size_t>(60 * kRate));
  for (auto _ : state) {
    for (double& step : ms) {
      const auto begin = std::chrono::steady_clock::now();
      stage.step();
      step = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - begin)
                 .count();
    }
  }
  std::sort(ms.begin(), ms.end());
  auto at = [&](double q) { return ms[static_cast<std::size_t>(q * (ms.size() - 1))]; };
  state.counters["p50_ms"] = at(0.5);
  state.counters["p99_ms"] = at(0.99);
  state.counters["max_ms"] = ms.back();
  state.counters["period_ms"] = 1000 / kRate;
  state.counters["threads"] = stage.threads();
}
// BM_StageStepPercentiles/ACTORS/THREADS: one iteration is 60 s of the stage (1,800 steps).
BENCHMARK(BM_StageStepPercentiles)
    ->Args({10000, 2})
    ->Args({100000, 2})
    ->Iterations(1)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// A live reload of the same crowd (docs/ARCHITECTURE.md, "Live reload"): what a new stage's
// taking over the running one costs, beside loading the scene again and building its stage
// (each iteration does both, the clock runs for the take-over only), and a step of that stage
// (BM_StageStep, same run).
void BM_StageReload(benchmark::State& state) {
  const int actors = static_cast<int>(state.range(0));
  const std::string text = crowd_scene(actors);
  auto load = [&]() -> std::unique_ptr<improv::lang::Scene> {
    improv::SourceSet sources;  // each load its own, as live reload has it
    improv::Diagnostics diagnostics;
    auto loaded = improv::lang::load_scene_text({{"crowd.improv", text}}, sources, diagnostics);
    return loaded ? std::make_unique<improv::lang::Scene>(std::move(*loaded)) : nullptr;
  };
  std::unique_ptr<improv::lang::Scene> scene = load();
  if (!scene) {
    state.SkipWithError("the crowd scene does not load");
    return;
  }
  auto stage =
      std::make_unique<improv::world::Stage>(*scene, improv::world::StageOptions{60, 1, true});
  stage->start();
  for (int i = 0; i < 120; ++i) stage->step();
  double load_seconds = 0;
  for (auto _ : state) {
    state.PauseTiming();
    const auto loading = std::chrono::steady_clock::now();
    std::unique_ptr<improv::lang::Scene> next = load();
    auto next_stage =
        std::make_unique<improv::world::Stage>(*next, improv::world::StageOptions{60, 1, true});
    load_seconds +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - loading).count();
    state.ResumeTiming();
    next_stage->take_over(*stage, improv::lang::Renaming(*scene, *next));
    state.PauseTiming();
    stage = std::move(next_stage);  // the old stage goes before its scene
    scene = std::move(next);
    stage->step();
    state.ResumeTiming();
  }
  state.counters["actors"] = actors;
  state.counters["load_and_build_ms"] =
      load_seconds * 1000 / static_cast<double>(state.iterations());
}
BENCHMARK(BM_StageReload)->Arg(10000)->Iterations(3)->Unit(benchmark::kMillisecond);

// The heap's bytes in use (malloc's arenas and its own mappings).
double heap_bytes() {
  const struct mallinfo2 info = mallinfo2();
  return static_cast<double>(info.uordblks + info.hblkhd);
}

// What a stage of N actors (the crowd above) holds: the compiled scene, then the stage with
// minds only (bodies off), then with bodies too — bytes a actor for each, measured as the heap
// grew — and how long the stage took to build and start.
void BM_StageMemory(benchmark::State& state) {
  const int actors = static_cast<int>(state.range(0));
  for (auto _ : state) {
    const std::string text = crowd_scene(actors);
    improv::SourceSet sources;
    improv::Diagnostics diagnostics;
    const double before_scene = heap_bytes();
    auto scene = improv::lang::load_scene_text({{"crowd.improv", text}}, sources, diagnostics);
    if (!scene) {
      state.SkipWithError(diagnostics.render(sources).substr(0, 300).c_str());
      return;
    }
    const double scene_bytes = heap_bytes() - before_scene;
    double mind_bytes = 0;
    {
      const double before = heap_bytes();
      improv::world::Stage minds(*scene, {60, 1, false});
      minds.start();
      minds.step();
      mind_bytes = heap_bytes() - before;
    }
    const double before = heap_bytes();
    const auto started = std::chrono::steady_clock::now();
    improv::world::Stage stage(*scene, {60, 1, true});
    stage.start();
    stage.step();
    const double start_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    const double stage_bytes = heap_bytes() - before;
    state.counters["scene_B_actor"] = scene_bytes / actors;
    state.counters["mind_B_actor"] = mind_bytes / actors;
    state.counters["body_B_actor"] = (stage_bytes - mind_bytes) / actors;
    state.counters["stage_B_actor"] = stage_bytes / actors;
    state.counters["start_s"] = start_seconds;
  }
}
BENCHMARK(BM_StageMemory)->Arg(10000)->Arg(100000)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace
