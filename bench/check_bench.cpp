// `improv check` on a generated 100,000-line scene: lexing, parsing and resolving all of it.

#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include "lang/loader.h"

namespace {

// A scene of `actions` actions in groups of eight, one script per group that chooses among them,
// actors and a decision rule: about 10 lines per action.
std::string generate_scene(int actions) {
  std::string text;
  text.reserve(static_cast<std::size_t>(actions) * 400);
  text +=
      "define DECISION_RULE \"fit\"\n{\n  subset \"Calm\" scale 1\n"
      "  factor {\n    my \"confidence\" is greater than\n      its \"confidence\" to within 0.3\n "
      " } influence .5\n}\n"
      "define SUBSET \"Calm\"\n{ it is \"reactive\" and \"conversational\" or \"generic\" }\n";
  for (int i = 0; i < actions; ++i) {
    text += fmt::format(
        "define ACTION \"Gesture {}\"\n{{\n  is \"reactive\" and \"conversational\"\n  "
        "\"confidence\" is .{}\n"
        "  R_UP_ARM    25:55 0 -35:65    {{ N0 0 N0 }}\n  R_LO_ARM    55:95 0  0        {{ N1 0 0 "
        "}}\n"
        "  R_HAND     -40:25 75:-25 120  {{ N1 N2 0 }}\n}}\n",
        i, i % 10);
    if (i % 8 == 7) {
      int g = i / 8;
      text += fmt::format("define GROUP \"Group {}\" of actions {{", g);
      for (int j = i - 7; j <= i; ++j) text += fmt::format(" \"Gesture {}\"", j);
      text += " }\n";
      text += fmt::format(
          "define SCRIPT \"Choose {}\"\n{{\n  {{ choose from {{ entire set of \"Group {}\" }} "
          "based on \"fit\" }}\n"
          "  {{ continue for between 3 and 12 seconds }}\n  {{ repeat }}\n}}\n",
          g, g);
    }
  }
  for (int a = 0; a < 100; ++a) {
    text += fmt::format("define ACTOR \"Actor {}\" {{ \"confidence\" is .5 \"mood\" is .{} }}\n", a,
                        a % 10);
  }
  return text;
}

void BM_CheckGeneratedScene(benchmark::State& state) {
  std::string text = generate_scene(static_cast<int>(state.range(0)));
  std::size_t lines = static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
  for (auto _ : state) {
    improv::SourceSet sources;
    improv::Diagnostics diagnostics;
    auto scene = improv::lang::load_scene_text({{"generated.improv", text}}, sources, diagnostics);
    if (!scene) state.SkipWithError(diagnostics.render(sources).substr(0, 500).c_str());
    benchmark::DoNotOptimize(scene);
  }
  state.counters["lines"] = static_cast<double>(lines);
  state.counters["lines/s"] = benchmark::Counter(static_cast<double>(lines) * state.iterations(),
                                                 benchmark::Counter::kIsRate);
  state.SetBytesProcessed(static_cast<std::int64_t>(text.size()) * state.iterations());
}
// 11,264 actions make a scene of just over 100,000 lines.
BENCHMARK(BM_CheckGeneratedScene)->Arg(11264)->Unit(benchmark::kMillisecond);

}  // namespace
