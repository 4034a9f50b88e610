#include "anim/noise_gather.h"

#include <algorithm>
#include <cmath>
#include <span>

namespace improv::anim {

namespace {

// The constants of signal/noise.cpp's interpolant path (documented in signal/noise.h).
constexpr double kN0LatticeRate = 2.0;
constexpr double kSlopeY = 0.3819660112501051;        // 2 - golden ratio
constexpr double kSlopeZ = 0.2320508075688772;        // sqrt(3) - 1.5
constexpr double kOctaveShiftY = 158.2167011199731;   // 256 (golden ratio - 1)
constexpr double kOctaveShiftZ = 106.03867196751236;  // 256 (sqrt(2) - 1)
constexpr float kGain = 0.75f;

// c modulo 256, exactly, without a call to floor (the lattice coordinates of any finite time
// up to 2^60 s fit an int64 after the division).
float reduce(double c) {
  double q = c * (1.0 / 256.0);
  double whole = static_cast<double>(static_cast<std::int64_t>(q));
  if (whole > q) whole -= 1;  // truncation went up for a negative c
  return static_cast<float>(c - 256.0 * whole);
}

}  // namespace

void interpolant_gather(std::size_t count, const std::uint8_t* octaves, const double* times,
                        const signal::NoiseSeed* seeds, float* x, float* y, float* z, float* out) {
  for (std::size_t i = 0; i < count; ++i) {
    const int octave = std::min<int>(octaves[i], signal::kOctaveCount - 1);
    const double s = kN0LatticeRate * static_cast<double>(1 << octave) * times[i];
    x[i] = reduce(seeds[i].x + s);
    y[i] = reduce(seeds[i].y + (octave * kOctaveShiftY + kSlopeY * s));
    z[i] = reduce(seeds[i].z + (octave * kOctaveShiftZ + kSlopeZ * s));
  }
  signal::noise_batch(std::span<const float>(x, count), std::span<const float>(y, count),
                      std::span<const float>(z, count), std::span<float>(out, count));
  for (std::size_t i = 0; i < count; ++i) {
    float n = out[i];
    out[i] = std::isnan(n) ? 0.5f : std::clamp(0.5f + kGain * n, 0.0f, 1.0f);
  }
}

}  // namespace improv::anim
