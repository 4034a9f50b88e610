#include "signal/noise.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

// Java rounds a * b + c twice; keep the compiler from fusing them in the transcription below
// (GCC does by default where the target has FMA, e.g. -march=native).
#if defined(__clang__)
#pragma STDC FP_CONTRACT OFF
#elif defined(__GNUC__)
#pragma GCC optimize("fp-contract=off")
#endif

namespace improv::signal {
namespace {

// A second, deliberately plain transcription of ImprovedNoise.java (Ken Perlin, 2002), written
// apart from src/signal/noise.cpp: its own copy of the permutation, Java's 512-entry p[], and
// Java's `(int)Math.floor(x) & 255`, valid for |x| < 2^31. noise() must equal it bit for bit.
namespace java {

constexpr int kPermutation[256] = {
    151, 160, 137, 91,  90,  15,  131, 13,  201, 95,  96,  53,  194, 233, 7,   225, 140, 36,  103,
    30,  69,  142, 8,   99,  37,  240, 21,  10,  23,  190, 6,   148, 247, 120, 234, 75,  0,   26,
    197, 62,  94,  252, 219, 203, 117, 35,  11,  32,  57,  177, 33,  88,  237, 149, 56,  87,  174,
    20,  125, 136, 171, 168, 68,  175, 74,  165, 71,  134, 139, 48,  27,  166, 77,  146, 158, 231,
    83,  111, 229, 122, 60,  211, 133, 230, 220, 105, 92,  41,  55,  46,  245, 40,  244, 102, 143,
    54,  65,  25,  63,  161, 1,   216, 80,  73,  209, 76,  132, 187, 208, 89,  18,  169, 200, 196,
    135, 130, 116, 188, 159, 86,  164, 100, 109, 198, 173, 186, 3,   64,  52,  217, 226, 250, 124,
    123, 5,   202, 38,  147, 118, 126, 255, 82,  85,  212, 207, 206, 59,  227, 47,  16,  58,  17,
    182, 189, 28,  42,  223, 183, 170, 213, 119, 248, 152, 2,   44,  154, 163, 70,  221, 153, 101,
    155, 167, 43,  172, 9,   129, 22,  39,  253, 19,  98,  108, 110, 79,  113, 224, 232, 178, 185,
    112, 104, 218, 246, 97,  228, 251, 34,  242, 193, 238, 210, 144, 12,  191, 179, 162, 241, 81,
    51,  145, 235, 249, 14,  239, 107, 49,  192, 214, 31,  181, 199, 106, 157, 184, 84,  204, 176,
    115, 121, 50,  45,  127, 4,   150, 254, 138, 236, 205, 93,  222, 114, 67,  29,  24,  72,  243,
    141, 128, 195, 78,  66,  215, 61,  156, 180};

struct Table {
  int p[512];
  Table() {
    for (int i = 0; i < 256; i++) p[256 + i] = p[i] = kPermutation[i];
  }
};
const Table table;

double fade(double t) { return t * t * t * (t * (t * 6 - 15) + 10); }
double lerp(double t, double a, double b) { return a + t * (b - a); }
double grad(int hash, double x, double y, double z) {
  int h = hash & 15;
  double u = h < 8 ? x : y, v = h < 4 ? y : h == 12 || h == 14 ? x : z;
  return ((h & 1) == 0 ? u : -u) + ((h & 2) == 0 ? v : -v);
}

double noise(double x, double y, double z) {
  const int* p = table.p;
  int X = (int)std::floor(x) & 255, Y = (int)std::floor(y) & 255, Z = (int)std::floor(z) & 255;
  x -= std::floor(x);
  y -= std::floor(y);
  z -= std::floor(z);
  double u = fade(x), v = fade(y), w = fade(z);
  int A = p[X] + Y, AA = p[A] + Z, AB = p[A + 1] + Z, B = p[X + 1] + Y, BA = p[B] + Z,
      BB = p[B + 1] + Z;
  return lerp(
      w,
      lerp(v, lerp(u, grad(p[AA], x, y, z), grad(p[BA], x - 1, y, z)),
           lerp(u, grad(p[AB], x, y - 1, z), grad(p[BB], x - 1, y - 1, z))),
      lerp(v, lerp(u, grad(p[AA + 1], x, y, z - 1), grad(p[BA + 1], x - 1, y, z - 1)),
           lerp(u, grad(p[AB + 1], x, y - 1, z - 1), grad(p[BB + 1], x - 1, y - 1, z - 1))));
}

}  // namespace java

// Uniform doubles from mt19937_64, whose sequence the standard fixes (unlike the distributions).
class Uniform {
 public:
  explicit Uniform(std::uint64_t seed) : engine_(seed) {}
  double operator()(double low, double high) {
    return low + (high - low) * static_cast<double>(engine_() >> 11) * 0x1p-53;
  }

 private:
  std::mt19937_64 engine_;
};

struct Points {
  std::vector<float> x, y, z;
};

// n random float points with every coordinate in [-range, range].
Points random_points(std::size_t n, double range, std::uint64_t seed) {
  Uniform uniform(seed);
  Points points;
  for (std::size_t i = 0; i < n; ++i) {
    points.x.push_back(static_cast<float>(uniform(-range, range)));
    points.y.push_back(static_cast<float>(uniform(-range, range)));
    points.z.push_back(static_cast<float>(uniform(-range, range)));
  }
  return points;
}

constexpr NoiseIsa kAllIsas[] = {NoiseIsa::kScalar, NoiseIsa::kSse2, NoiseIsa::kAvx2,
                                 NoiseIsa::kAvx512Vbmi};

std::vector<NoiseIsa> supported_isas() {
  std::vector<NoiseIsa> isas;
  for (NoiseIsa isa : kAllIsas) {
    if (noise_isa_supported(isa)) isas.push_back(isa);
  }
  return isas;
}

bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// n samples of N<octave> for `seed` at t = start + i * step.
std::vector<double> sample(int octave, NoiseSeed seed, double start, double step, std::size_t n) {
  std::vector<double> values(n);
  for (std::size_t i = 0; i < n; ++i) values[i] = interpolant(octave, start + i * step, seed);
  return values;
}

double correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const double n = static_cast<double>(a.size());
  double mean_a = 0, mean_b = 0;
  for (std::size_t i = 0; i < a.size(); ++i) mean_a += a[i] / n, mean_b += b[i] / n;
  double ab = 0, aa = 0, bb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ab += (a[i] - mean_a) * (b[i] - mean_b);
    aa += (a[i] - mean_a) * (a[i] - mean_a);
    bb += (b[i] - mean_b) * (b[i] - mean_b);
  }
  return ab / std::sqrt(aa * bb);
}

// Crossings of 0.5 per second of N<octave>, sampled 1000 times per expected crossing interval.
double half_crossings_per_second(int octave, NoiseSeed seed, double seconds) {
  const double step = 0.0005 / std::ldexp(1.0, octave);
  const auto n = static_cast<std::size_t>(seconds / step);
  int crossings = 0;
  bool above = interpolant(octave, 0.0, seed) > 0.5f;
  for (std::size_t i = 1; i < n; ++i) {
    const bool now_above = interpolant(octave, i * step, seed) > 0.5f;
    crossings += now_above != above;
    above = now_above;
  }
  return crossings / seconds;
}

// ---------------------------------------------------------------------------------------------
// Raw noise
// ---------------------------------------------------------------------------------------------

// The value ImprovedNoise.java prints for noise(3.14, 42, 7); it depends on the permutation.
TEST(Noise, MatchesJavaReferenceValue) { EXPECT_EQ(noise(3.14, 42, 7), 0.13691995878400012); }

TEST(Noise, IsZeroOnEveryLatticePoint) {
  const double others[] = {-2147483647.0, -65536, -257, -256,        -1, 0, 1, 7,
                           255,           256,    1e6,  2147483647.0};
  for (int x = -300; x <= 300; ++x) {
    for (double y : others) {
      for (double z : others) {
        ASSERT_EQ(noise(x, y, z), 0.0) << x << " " << y << " " << z;
        ASSERT_EQ(noise(y, x, z), 0.0) << y << " " << x << " " << z;
        ASSERT_EQ(noisef(static_cast<float>(z), static_cast<float>(y), static_cast<float>(x)),
                  0.0f);
      }
    }
  }
}

TEST(Noise, MatchesIndependentTranscriptionBitForBit) {
  Uniform uniform(1);
  for (double range : {1.0, 10.0, 300.0, 1e5, 2e9}) {
    for (int i = 0; i < 20000; ++i) {
      const double x = uniform(-range, range), y = uniform(-range, range),
                   z = uniform(-range, range);
      ASSERT_EQ(noise(x, y, z), java::noise(x, y, z)) << x << " " << y << " " << z;
    }
  }
}

// The lattice hash only sees floor(c) mod 256; x + 256 is exact for these dyadic coordinates.
TEST(Noise, RepeatsEvery256LatticeUnitsOnEachAxis) {
  Uniform uniform(2);
  for (int i = 0; i < 10000; ++i) {
    const double x = std::round(uniform(-512, 512) * 1024) / 1024,
                 y = std::round(uniform(-512, 512) * 1024) / 1024,
                 z = std::round(uniform(-512, 512) * 1024) / 1024;
    const double n = noise(x, y, z);
    ASSERT_EQ(noise(x + 256, y, z), n);
    ASSERT_EQ(noise(x, y - 256, z), n);
    ASSERT_EQ(noise(x, y, z + 512), n);
  }
}

// Beyond Java's int range the cell is floor(c) mod 256: 2^40 and 2^62 are multiples of 256.
TEST(Noise, HugeCoordinatesAreStillPeriodicNoise) {
  EXPECT_EQ(noise(0x1p40 + 0.5, 3.25, 7.75), noise(0.5, 3.25, 7.75));
  EXPECT_EQ(noise(-0x1p40 + 0.5, 3.25, 7.75), noise(0.5, 3.25, 7.75));
  EXPECT_EQ(noise(0x1p62, 3.25, 7.75), noise(0, 3.25, 7.75));
  EXPECT_EQ(noise(1e300, 3.25, 7.75), noise(0, 3.25, 7.75));
  EXPECT_EQ(noisef(0x1p40f, 3.25f, 7.75f), noisef(0, 3.25f, 7.75f));
}

TEST(Noise, NonFiniteCoordinatesGiveNan) {
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(std::isnan(noise(nan, 0.5, 0.5)));
  EXPECT_TRUE(std::isnan(noise(0.5, inf, 0.5)));
  EXPECT_TRUE(std::isnan(noise(0.5, 0.5, -inf)));
  EXPECT_TRUE(std::isnan(noisef(0.5f, static_cast<float>(nan), 0.5f)));
  EXPECT_TRUE(std::isnan(noisef(static_cast<float>(-inf), 0.5f, 0.5f)));
  for (NoiseIsa isa : supported_isas()) {
    std::vector<float> x(19, 0.5f), y(19, 0.5f), z(19, 0.5f), out(19);
    x[3] = static_cast<float>(nan);
    y[17] = static_cast<float>(inf);
    noise_batch(isa, x, y, z, out);
    EXPECT_TRUE(std::isnan(out[3])) << static_cast<int>(isa);
    EXPECT_TRUE(std::isnan(out[17])) << static_cast<int>(isa);
    EXPECT_FALSE(std::isnan(out[4])) << static_cast<int>(isa);
  }
}

// A float's fractional part is exact, so the float path stays within 1e-6 at any magnitude.
TEST(Noise, FloatAgreesWithDoubleWithin1e6) {
  for (double range : {2.0, 300.0, 5000.0, 1e6}) {
    const Points p = random_points(50000, range, 3);
    for (std::size_t i = 0; i < p.x.size(); ++i) {
      ASSERT_NEAR(noisef(p.x[i], p.y[i], p.z[i]), noise(p.x[i], p.y[i], p.z[i]), 1e-6)
          << p.x[i] << " " << p.y[i] << " " << p.z[i];
    }
  }
}

TEST(Noise, BatchAgreesWithDoubleWithin1e6OnEveryIsa) {
  const std::size_t n = 100003;  // not a multiple of 4, 8 or 16
  for (double range : {2.0, 300.0, 5000.0}) {
    const Points p = random_points(n, range, 4);
    for (NoiseIsa isa : supported_isas()) {
      std::vector<float> out(n);
      noise_batch(isa, p.x, p.y, p.z, out);
      double worst = 0;
      for (std::size_t i = 0; i < n; ++i) {
        worst = std::max(worst, std::fabs(out[i] - noise(p.x[i], p.y[i], p.z[i])));
      }
      EXPECT_LE(worst, 1e-6) << "isa " << static_cast<int>(isa) << " range " << range;
    }
  }
}

// Replicated bodies on different machines must compute the same floats.
TEST(Noise, BatchIsBitIdenticalToNoisefOnEveryIsa) {
  Points p = random_points(4099, 3000, 5);
  const float specials[] = {0.0f,     -0.0f,   1.0f,           -1.0f,        0.5f,    -0.5f,
                            1e-30f,   -1e-30f, 255.999f,       256.0f,       -256.0f, 0x1p23f,
                            -0x1p23f, 0x1p24f, 0x1p31f,        -0x1p31f,     3e9f,    -3e9f,
                            1e38f,    -1e38f,  -0x1p31f + 128, 0x1p31f - 128};
  for (float a : specials) {
    for (float b : specials) {
      p.x.push_back(a), p.y.push_back(b), p.z.push_back(0.375f);
      p.x.push_back(0.625f), p.y.push_back(a), p.z.push_back(b);
    }
  }
  for (NoiseIsa isa : supported_isas()) {
    std::vector<float> out(p.x.size());
    noise_batch(isa, p.x, p.y, p.z, out);
    for (std::size_t i = 0; i < out.size(); ++i) {
      ASSERT_TRUE(same_bits(out[i], noisef(p.x[i], p.y[i], p.z[i])))
          << "isa " << static_cast<int>(isa) << " at " << p.x[i] << " " << p.y[i] << " " << p.z[i]
          << ": " << out[i] << " vs " << noisef(p.x[i], p.y[i], p.z[i]);
    }
  }
}

// Every length from 0 to 3 vectors of 16, including all tails, writes exactly n values.
TEST(Noise, BatchHandlesEveryLengthAndWritesNothingBeyond) {
  const Points p = random_points(48, 50, 6);
  for (NoiseIsa isa : supported_isas()) {
    for (std::size_t n = 0; n <= 48; ++n) {
      std::vector<float> out(n + 8, 42.0f);
      noise_batch(isa, std::span(p.x).first(n), std::span(p.y).first(n), std::span(p.z).first(n),
                  std::span(out).first(n));
      for (std::size_t i = 0; i < n; ++i) {
        ASSERT_TRUE(same_bits(out[i], noisef(p.x[i], p.y[i], p.z[i])))
            << "isa " << static_cast<int>(isa) << " n " << n << " i " << i;
      }
      for (std::size_t i = n; i < out.size(); ++i) ASSERT_EQ(out[i], 42.0f);
    }
  }
}

TEST(Noise, BatchWorksInPlace) {
  const Points p = random_points(37, 50, 7);
  for (NoiseIsa isa : supported_isas()) {
    std::vector<float> x = p.x;
    noise_batch(isa, x, p.y, p.z, x);
    for (std::size_t i = 0; i < x.size(); ++i) {
      ASSERT_TRUE(same_bits(x[i], noisef(p.x[i], p.y[i], p.z[i])));
    }
  }
}

TEST(Noise, ScalarAndBestIsaAreAlwaysSupported) {
  EXPECT_TRUE(noise_isa_supported(NoiseIsa::kScalar));
  EXPECT_TRUE(noise_isa_supported(noise_best_isa()));
}

// ---------------------------------------------------------------------------------------------
// Interpolants
// ---------------------------------------------------------------------------------------------

// 1000 s of N0 at 100 Hz: "The value of each signal varies between 0.0 and 1.0".
TEST(Noise, InterpolantUsesMostOfTheUnitInterval) {
  const std::vector<double> n0 = sample(0, seed_for(1, 1), 0.0, 0.01, 100000);
  double mean = 0;
  for (double value : n0) mean += value / n0.size();
  EXPECT_NEAR(mean, 0.5, 0.03);
  EXPECT_LT(*std::min_element(n0.begin(), n0.end()), 0.1);
  EXPECT_GT(*std::max_element(n0.begin(), n0.end()), 0.9);
}

TEST(Noise, InterpolantStaysWithinTheUnitIntervalAtEveryOctave) {
  Uniform uniform(8);
  for (int i = 0; i < 200000; ++i) {
    const int octave = i % kOctaveCount;
    const float value = interpolant(octave, uniform(-1e4, 1e4), seed_for(i % 7, i % 3));
    ASSERT_GE(value, 0.0f);
    ASSERT_LE(value, 1.0f);
  }
}

// "the upper arm will, on the average, swing back and forth about the shoulder once per second"
TEST(Noise, N0CrossesHalfOneToTwoTimesASecond) {
  const double rate = half_crossings_per_second(0, seed_for(2, 1), 1000.0);
  EXPECT_GE(rate, 1.0);
  EXPECT_LE(rate, 2.0);
}

// "N1 is one octave higher than N0, and N2 is one octave higher than N1".
TEST(Noise, EachOctaveDoublesTheCrossingRate) {
  const NoiseSeed seed = seed_for(3, 1);
  double previous = half_crossings_per_second(0, seed, 500.0);
  for (int octave = 1; octave < kOctaveCount; ++octave) {
    const double rate = half_crossings_per_second(octave, seed, 500.0 / std::ldexp(1.0, octave));
    EXPECT_NEAR(rate / previous, 2.0, 0.3) << "N" << octave;
    previous = rate;
  }
}

// The paper's elliptical motions use one N0 on two axes: it must be the same value.
TEST(Noise, SameSeedOctaveAndTimeGiveTheSameValue) {
  const NoiseSeed seed = seed_for(4, 9);
  for (double t : {0.0, 0.25, 1.0, 17.3, 1e5}) {
    for (int octave = 0; octave < kOctaveCount; ++octave) {
      EXPECT_EQ(interpolant(octave, t, seed), interpolant(octave, t, seed));
      const std::vector<NoiseSeed> seeds(21, seed);
      std::vector<float> out(21);
      interpolant_batch(octave, t, seeds, out);
      for (float value : out) EXPECT_EQ(value, out[0]);
    }
  }
}

TEST(Noise, InterpolantOctavesAreTheInterpolants) {
  const NoiseSeed seed = seed_for(12, 4);
  std::array<float, kOctaveCount> octaves;
  for (double t : {0.0, 0.5, 7.25, -2.0, 86400.1}) {
    interpolant_octaves(t, seed, octaves);
    for (int k = 0; k < kOctaveCount; ++k) {
      EXPECT_EQ(octaves[static_cast<std::size_t>(k)], interpolant(k, t, seed)) << "N" << k;
    }
  }
}

// 60 s of N0 at 60 Hz for pairs of seeds: two independent signals of about one swing a second
// have a sample correlation of spread about 0.1 over a minute.
void expect_decorrelated(NoiseSeed a, NoiseSeed b, double& sum_of_magnitudes) {
  const double r = correlation(sample(0, a, 0, 1 / 60.0, 3600), sample(0, b, 0, 1 / 60.0, 3600));
  EXPECT_LT(std::fabs(r), 0.35);
  sum_of_magnitudes += std::fabs(r);
}

TEST(Noise, DifferentActorsAreDecorrelated) {
  double sum = 0;
  for (std::uint64_t actor = 0; actor < 16; ++actor) {
    expect_decorrelated(seed_for(actor, 0), seed_for(actor + 1, 0), sum);
  }
  EXPECT_LT(sum / 16, 0.15);
}

TEST(Noise, DifferentInstancesOfOneActionAreDecorrelated) {
  double sum = 0;
  for (std::uint64_t instance = 0; instance < 16; ++instance) {
    expect_decorrelated(seed_for(5, instance), seed_for(5, instance + 1), sum);
  }
  EXPECT_LT(sum / 16, 0.15);
}

TEST(Noise, OctavesOfOneSeedAreDecorrelated) {
  const NoiseSeed seed = seed_for(6, 0);
  double sum = 0;
  for (int octave = 0; octave + 1 < kOctaveCount; ++octave) {
    const double step = 1 / (60.0 * std::ldexp(1.0, octave));
    const double r =
        correlation(sample(octave, seed, 0, step, 3600), sample(octave + 1, seed, 0, step, 3600));
    EXPECT_LT(std::fabs(r), 0.35) << "N" << octave << " vs N" << octave + 1;
    sum += std::fabs(r);
  }
  EXPECT_LT(sum / (kOctaveCount - 1), 0.15);
}

// Bodies replicated on other machines rely on seed_for staying the same function. These values
// were computed by this implementation; a change here breaks replay of recorded scenes.
TEST(Noise, SeedForIsDeterministicAndPinned) {
  const NoiseSeed a = seed_for(1, 2), b = seed_for(1, 2), swapped = seed_for(2, 1);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.z, b.z);
  EXPECT_NE(a.x, swapped.x);
  for (NoiseSeed s : {a, swapped, seed_for(0, 0), seed_for(~0ull, ~0ull)}) {
    for (double offset : {s.x, s.y, s.z}) {
      EXPECT_GE(offset, 0.0);
      EXPECT_LT(offset, 256.0);
    }
  }
  EXPECT_EQ(a.x, 13.008331298828125);
  EXPECT_EQ(a.y, 139.7666015625);
  EXPECT_EQ(a.z, 106.89485168457031);
}

// Noise is 0 on lattice points; the slanted time axis must not make N = 0.5 at whole seconds
// (nor at the half and quarter seconds where 2^(k+1) t is whole).
TEST(Noise, InterpolantIsNotPinnedToHalfAtWholeSeconds) {
  for (NoiseSeed seed : {NoiseSeed{}, seed_for(7, 0), seed_for(8, 3)}) {
    for (int octave = 0; octave < kOctaveCount; ++octave) {
      double mean_distance = 0;
      for (int second = 0; second < 200; ++second) {
        mean_distance += std::fabs(interpolant(octave, second * 0.25, seed) - 0.5) / 200;
      }
      EXPECT_GT(mean_distance, 0.08) << "N" << octave;
    }
  }
}

// Along x alone the noise would repeat every 256 lattice units, 128 s of N0.
TEST(Noise, InterpolantDoesNotRepeatWithTheLatticePeriod) {
  const NoiseSeed seed = seed_for(9, 0);
  const double r =
      correlation(sample(0, seed, 10, 1 / 60.0, 3600), sample(0, seed, 138, 1 / 60.0, 3600));
  EXPECT_LT(std::fabs(r), 0.35);
}

TEST(Noise, InterpolantBatchMatchesInterpolantWithin1e4) {
  std::vector<NoiseSeed> seeds;
  for (std::uint64_t i = 0; i < 1000; ++i) seeds.push_back(seed_for(i, i * 7));
  // Offsets outside [0, 256) are valid too (equivalent modulo 256).
  seeds.push_back({-3.5, 1000.25, 300.0});
  seeds.push_back({-1e6 - 0.125, 255.999, 256.0});
  std::vector<float> out(seeds.size());
  for (double t : {0.0, -3.7, 0.016666, 59.99, 3600.5, 1e5}) {
    for (int octave = 0; octave < kOctaveCount; ++octave) {
      interpolant_batch(octave, t, seeds, out);
      for (std::size_t i = 0; i < seeds.size(); ++i) {
        ASSERT_NEAR(out[i], interpolant(octave, t, seeds[i]), 1e-4)
            << "N" << octave << " t " << t << " seed " << i;
      }
    }
  }
}

TEST(Noise, OutOfRangeOctavesAreClamped) {
  const NoiseSeed seed = seed_for(10, 0);
  EXPECT_EQ(interpolant(-1, 3.3, seed), interpolant(0, 3.3, seed));
  EXPECT_EQ(interpolant(-1000, 3.3, seed), interpolant(0, 3.3, seed));
  EXPECT_EQ(interpolant(kOctaveCount, 3.3, seed), interpolant(kOctaveCount - 1, 3.3, seed));
  float low = 0, high = 0;
  interpolant_batch(-5, 3.3, std::span(&seed, 1), std::span(&low, 1));
  interpolant_batch(99, 3.3, std::span(&seed, 1), std::span(&high, 1));
  EXPECT_NEAR(low, interpolant(0, 3.3, seed), 1e-4);
  EXPECT_NEAR(high, interpolant(kOctaveCount - 1, 3.3, seed), 1e-4);
}

TEST(Noise, NonFiniteTimeGivesTheCentre) {
  const NoiseSeed seed = seed_for(11, 0);
  for (double t :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
        -std::numeric_limits<double>::infinity()}) {
    EXPECT_EQ(interpolant(0, t, seed), 0.5f);
    EXPECT_EQ(interpolant(9, t, seed), 0.5f);
    float out = 0;
    interpolant_batch(3, t, std::span(&seed, 1), std::span(&out, 1));
    EXPECT_EQ(out, 0.5f);
  }
}

}  // namespace
}  // namespace improv::signal
