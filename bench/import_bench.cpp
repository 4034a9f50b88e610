// Loading motion capture (issue 13: "a 100 MB BVH loads in under a second"): a take of 24
// joints, ~100 MB of text written once to a temporary file, read and parsed into a clip by
// io::read_bvh_file; beside it, the peer that bounds any reader of the text from below: every
// number of the same text parsed with std::from_chars and summed, nothing else.

#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "io/bvh_reader.h"

namespace {

constexpr int kJoints = 24;  // the root and 23 joints in a chain of limbs, as a CMU take

// The hierarchy, then `frames` frames of 6 + 3 · 23 values with four decimals.
std::string take(int frames) {
  std::string text =
      "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 95 0\n"
      "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n";
  for (int j = 1; j < kJoints; ++j) {
    text += fmt::format(
        "{:{}}JOINT J{}\n{:{}}{{\n{:{}}OFFSET 0 {} 0\n{:{}}CHANNELS 3 Zrotation "
        "Xrotation Yrotation\n",
        "", 2 * j, j, "", 2 * j, "", 2 * j + 2, 5 + j % 7, "", 2 * j + 2);
  }
  text += fmt::format("{:{}}End Site\n{:{}}{{\n{:{}}OFFSET 0 5 0\n{:{}}}}\n", "", 2 * kJoints, "",
                      2 * kJoints, "", 2 * kJoints + 2, "", 2 * kJoints);
  for (int j = kJoints - 1; j >= 0; --j) text += fmt::format("{:{}}}}\n", "", 2 * j);
  text += fmt::format("MOTION\nFrames: {}\nFrame Time: 0.008333\n", frames);
  for (int f = 0; f < frames; ++f) {
    for (int v = 0; v < 6 + 3 * (kJoints - 1); ++v) {
      text += fmt::format("{:.4f} ", 40 * std::sin(0.01 * f + v));
    }
    text += '\n';
  }
  return text;
}

// The take on disk, written once: 100 MB.
const std::filesystem::path& take_file() {
  static const std::filesystem::path path = [] {
    std::filesystem::path p = std::filesystem::temp_directory_path() / "improv-bench-take.bvh";
    std::ofstream(p) << take(160000);
    return p;
  }();
  return path;
}

void BM_BvhLoad100MB(benchmark::State& state) {
  const std::string path = take_file().string();
  for (auto _ : state) {
    improv::SourceSet sources;
    improv::Diagnostics diagnostics;
    auto clip = improv::io::read_bvh_file(path, {}, sources, diagnostics);
    if (!clip) state.SkipWithError(diagnostics.render(sources).c_str());
    benchmark::DoNotOptimize(clip);
  }
  state.counters["MB"] = static_cast<double>(std::filesystem::file_size(take_file())) / 1e6;
}
BENCHMARK(BM_BvhLoad100MB)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_BvhNumbersOnly100MB(benchmark::State& state) {
  std::string text;
  {
    std::ifstream in(take_file());
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  const char* const motion = text.data() + text.find("Frame Time:") + 20;
  for (auto _ : state) {
    double sum = 0;
    for (const char* at = motion; at < text.data() + text.size();) {
      double v = 0;
      auto [end, error] = std::from_chars(at, text.data() + text.size(), v);
      if (error == std::errc{}) sum += v, at = end;
      ++at;  // the space or newline after it
    }
    benchmark::DoNotOptimize(sum);
  }
}
BENCHMARK(BM_BvhNumbersOnly100MB)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
