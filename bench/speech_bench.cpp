// Speech out (src/speech): how fast eSpeak NG makes speech, in seconds of speech a second of
// synthesis, for the paper's joke in the default voice and in a slow, low one. The stage waits
// for an utterance at the step after its say (docs/ARCHITECTURE.md, "Speech"): the time per
// utterance here is how long a live stage could stall there if nothing else hid it.

#include <benchmark/benchmark.h>

#include <memory>
#include <string>

#include "speech/synthesizer.h"

namespace {

using improv::speech::Synthesizer;
using improv::speech::Voice;

const char* kJoke =
    "Two elephants are sitting in a bathtub. The first one says: please pass the soap. The "
    "second one says: no soap, radio!";

Synthesizer& synthesizer() {
  static std::unique_ptr<Synthesizer> one = [] {
    std::string error;
    return Synthesizer::open(&error);
  }();
  return *one;
}

void say(benchmark::State& state, const Voice& voice, const char* text) {
  double spoken = 0;
  std::string error;
  for (auto _ : state) {
    auto u = synthesizer().say(text, voice, &error);
    if (!u) {
      state.SkipWithError(error.c_str());
      return;
    }
    spoken += u->seconds();
    benchmark::DoNotOptimize(u->samples.data());
  }
  state.counters["speech_s_per_s"] = benchmark::Counter(spoken, benchmark::Counter::kIsRate);
  state.counters["speech_s"] = spoken / static_cast<double>(state.iterations());
}

void BM_SayJoke(benchmark::State& state) { say(state, Voice{}, kJoke); }
BENCHMARK(BM_SayJoke)->Unit(benchmark::kMillisecond);

void BM_SayJokeSlowly(benchmark::State& state) { say(state, Voice{"en-us+f3", 100, 20}, kJoke); }
BENCHMARK(BM_SayJokeSlowly)->Unit(benchmark::kMillisecond);

void BM_SayShortSentence(benchmark::State& state) {
  say(state, Voice{}, "Hello Bob, how are you today?");
}
BENCHMARK(BM_SayShortSentence)->Unit(benchmark::kMillisecond);

}  // namespace
