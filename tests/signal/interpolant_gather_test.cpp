// A body step's batched noise (interpolant_gather) is interpolant()'s signal, on the float path.

#include <gtest/gtest.h>

#include <cmath>

#include "signal/noise.h"

namespace improv::signal {
namespace {

TEST(InterpolantGather, AgreesWithTheSignalLayersInterpolants) {
  constexpr std::size_t kCount = 200;
  std::uint8_t octaves[kCount];
  double times[kCount];
  NoiseSeed seeds[kCount];
  float x[kCount], y[kCount], z[kCount], out[kCount];
  for (std::size_t i = 0; i < kCount; ++i) {
    octaves[i] = static_cast<std::uint8_t>(i % kOctaveCount);
    times[i] = 0.37 * static_cast<double>(i) + (i % 7 == 0 ? 5000.25 : 0);
    seeds[i] = seed_for(99, i / 3);
  }
  interpolant_gather(kCount, octaves, times, seeds, x, y, z, out);
  for (std::size_t i = 0; i < kCount; ++i) {
    EXPECT_NEAR(out[i], interpolant(octaves[i], times[i], seeds[i]), 1e-4) << i;
  }
}

}  // namespace
}  // namespace improv::signal
