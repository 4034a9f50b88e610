// Samples per second of each evaluation of coherent noise (src/signal/noise.h), beside stb_perlin
// (Debian's libstb-dev, a float scalar Perlin noise), all on the same random points.
// Figures: bench/README.md, "Noise".

#include <benchmark/benchmark.h>

#include <array>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "signal/noise.h"

// stb is header-only: its implementation is compiled here, with this file's flags.
#define STB_PERLIN_IMPLEMENTATION
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpedantic"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#endif
#include <stb/stb_perlin.h>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

namespace improv::signal {
namespace {

// 4096 points (48 KiB of floats): the batch stays in L1/L2, as a body step's does.
constexpr std::size_t kPoints = 4096;

struct Points {
  std::vector<float> x, y, z;
  std::vector<double> dx, dy, dz;
};

const Points& points() {
  static const Points p = [] {
    Points made;
    std::mt19937_64 engine(2026);
    std::uniform_real_distribution<float> coordinate(-100.0f, 100.0f);
    for (std::size_t i = 0; i < kPoints; ++i) {
      made.x.push_back(coordinate(engine));
      made.y.push_back(coordinate(engine));
      made.z.push_back(coordinate(engine));
      made.dx.push_back(made.x.back());
      made.dy.push_back(made.y.back());
      made.dz.push_back(made.z.back());
    }
    return made;
  }();
  return p;
}

void BM_NoiseDoubleReference(benchmark::State& state) {
  const Points& p = points();
  for (auto _ : state) {
    double sum = 0;
    for (std::size_t i = 0; i < kPoints; ++i) sum += noise(p.dx[i], p.dy[i], p.dz[i]);
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * kPoints));
}
BENCHMARK(BM_NoiseDoubleReference);

void BM_NoiseFloatScalar(benchmark::State& state) {
  const Points& p = points();
  for (auto _ : state) {
    float sum = 0;
    for (std::size_t i = 0; i < kPoints; ++i) sum += noisef(p.x[i], p.y[i], p.z[i]);
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * kPoints));
}
BENCHMARK(BM_NoiseFloatScalar);

void BM_NoiseBatch(benchmark::State& state, NoiseIsa isa) {
  const Points& p = points();
  std::vector<float> out(kPoints);
  for (auto _ : state) {
    noise_batch(isa, p.x, p.y, p.z, out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * kPoints));
}

// One benchmark per variant this machine runs; "best" is what noise_batch picks.
const bool kBatchRegistered = [] {
  const std::pair<NoiseIsa, const char*> variants[] = {{NoiseIsa::kScalar, "scalar"},
                                                       {NoiseIsa::kSse2, "sse2"},
                                                       {NoiseIsa::kAvx2, "avx2"},
                                                       {NoiseIsa::kAvx512Vbmi, "avx512vbmi"}};
  for (const auto& [isa, name] : variants) {
    if (!noise_isa_supported(isa)) continue;
    benchmark::RegisterBenchmark((std::string("BM_NoiseBatch/") + name).c_str(), BM_NoiseBatch,
                                 isa);
  }
  return true;
}();

void BM_StbPerlinNoise3(benchmark::State& state) {
  const Points& p = points();
  for (auto _ : state) {
    float sum = 0;
    for (std::size_t i = 0; i < kPoints; ++i)
      sum += stb_perlin_noise3(p.x[i], p.y[i], p.z[i], 0, 0, 0);
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * kPoints));
}
BENCHMARK(BM_StbPerlinNoise3);

// N1 for 4096 actors at one stage time, one by one and batched.
std::vector<NoiseSeed> actor_seeds() {
  std::vector<NoiseSeed> seeds;
  for (std::uint64_t actor = 0; actor < kPoints; ++actor) seeds.push_back(seed_for(actor, 0));
  return seeds;
}

void BM_Interpolant(benchmark::State& state) {
  const std::vector<NoiseSeed> seeds = actor_seeds();
  double t = 12.5;
  for (auto _ : state) {
    float sum = 0;
    for (const NoiseSeed& seed : seeds) sum += interpolant(1, t, seed);
    benchmark::DoNotOptimize(sum);
    t += 1.0 / 60;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * kPoints));
}
BENCHMARK(BM_Interpolant);

// N0 … N9 of one action instance, as its interpolants read them (one call per instance).
void BM_InterpolantOctaves(benchmark::State& state) {
  const NoiseSeed seed = seed_for(1, 1);
  std::array<float, kOctaveCount> octaves;
  double t = 12.5;
  for (auto _ : state) {
    interpolant_octaves(t, seed, octaves);
    benchmark::DoNotOptimize(octaves.data());
    benchmark::ClobberMemory();
    t += 1.0 / 60;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * kOctaveCount));
}
BENCHMARK(BM_InterpolantOctaves);

void BM_InterpolantBatch(benchmark::State& state) {
  const std::vector<NoiseSeed> seeds = actor_seeds();
  std::vector<float> out(seeds.size());
  double t = 12.5;
  for (auto _ : state) {
    interpolant_batch(1, t, seeds, out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
    t += 1.0 / 60;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * kPoints));
}
BENCHMARK(BM_InterpolantBatch);

}  // namespace
}  // namespace improv::signal
