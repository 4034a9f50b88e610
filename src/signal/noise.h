#pragma once
// Coherent noise: Ken Perlin's improved noise (2002) and the interpolants N0…N9 that actions use
// (paper, "Continuous Signal Generation": "N1 is one octave higher than N0 ... The value of each
// signal varies between 0.0 and 1.0").
//
// Three evaluations of the same noise:
// - noise(double...) is the reference, bit-identical to Perlin's ImprovedNoise.java.
// - noisef(float...) and noise_batch(...) are the float hot path. Every instruction set variant of
//   noise_batch returns exactly the floats noisef returns (no fused multiply-add anywhere, the same
//   operation order), so bodies replicated on different machines compute the same poses.
// None of these functions allocates or keeps state (but for the choice of variant, made once on
// first use); all are safe to call from any thread.

#include <cstddef>
#include <cstdint>
#include <span>

namespace improv::signal {

// ---------------------------------------------------------------------------------------------
// Raw noise
// ---------------------------------------------------------------------------------------------

// Perlin's improved noise at (x, y, z), in lattice units. The result is 0 on every lattice point
// (all three coordinates integers), smooth (C2) everywhere, periodic with period 256 along each
// axis, and in practice within [-1, 1] (along a random line: standard deviation about 0.27,
// 99 % of values within ±0.63).
// Range: bit-identical to the Java reference for |x|, |y|, |z| < 2^31. Any larger finite
// coordinate is still exact noise (the lattice cell is taken modulo 256, where Java's int cast
// would saturate). A NaN or infinite coordinate returns NaN.
double noise(double x, double y, double z);

// The same noise in single precision: within 1e-6 of noise() at the same (float) point for every
// finite input, whatever its magnitude (the fractional part of a float is computed exactly).
// Callers that build coordinates from a large double (a time in seconds times a frequency)
// should reduce them modulo 256 in double first, as interpolant_batch does: a float near 2^20
// is only resolved to 1/8 of a lattice cell. A NaN or infinite coordinate returns NaN.
float noisef(float x, float y, float z);

// Instruction set variants of noise_batch, in order of preference.
enum class NoiseIsa : std::uint8_t {
  kScalar,      // a loop over noisef; every machine
  kSse2,        // 4 lanes; every x86-64 machine
  kAvx2,        // 8 lanes, table lookups by gather; GCC builds only (Clang stops at kSse2)
  kAvx512Vbmi,  // 16 lanes, table lookups by byte permutes held in registers; GCC builds only
};

// The best variant this machine runs; noise_batch without a NoiseIsa uses it. Decided once, on
// the first call, from the CPU (and the operating system's saving of its vector registers).
NoiseIsa noise_best_isa();

// Whether this machine can run `isa`.
bool noise_isa_supported(NoiseIsa isa);

// out[i] = noisef(x[i], y[i], z[i]) for i < out.size(), 16, 8 or 4 points at a time. x, y and z
// must each hold at least out.size() values (checked by assert in debug builds). out may be the
// same array as x, y or z (evaluation in place) but must not partly overlap one.
// out.size() need not be a multiple of the vector width; 0 does nothing.
void noise_batch(std::span<const float> x, std::span<const float> y, std::span<const float> z,
                 std::span<float> out);

// The same with a chosen variant, for tests and benchmarks. A variant this machine cannot run is
// replaced by noise_best_isa() (all variants give identical results).
void noise_batch(NoiseIsa isa, std::span<const float> x, std::span<const float> y,
                 std::span<const float> z, std::span<float> out);

// ---------------------------------------------------------------------------------------------
// The interpolants N0…N9
// ---------------------------------------------------------------------------------------------

// Number of interpolant octaves: N0 … N9.
inline constexpr int kOctaveCount = 10;

// Where an actor's (or one action instance's) noise signals are read in the noise lattice.
// Two different seeds give decorrelated signals; make them with seed_for(). Plain data: copy it
// freely, store it in the actor or the action instance.
struct NoiseSeed {
  // Lattice offsets in lattice units, each in [0, 256) (the noise repeats every 256; other
  // values work too and are equivalent modulo 256). The default, the centre of lattice cell
  // (0, 0, 0), is valid but shared: every default-seeded actor moves in lockstep.
  double x = 0.5;
  double y = 0.5;
  double z = 0.5;
};

// The seed of one actor's (actor_key) signals within one action instance (instance_key), e.g.
// an interned actor name and an instance counter. Deterministic (the same keys give the same
// seed on every machine and every run, which replicated bodies rely on) and well mixed: any
// change of either key, including swapping them, gives an unrelated seed. Every uint64 is valid.
NoiseSeed seed_for(std::uint64_t actor_key, std::uint64_t instance_key);

// N<octave> at stage time t_seconds for `seed`: a coherent noise signal in [0, 1].
//
// N0 swings back and forth about once a second (it crosses 0.5 about 1.8 times a second on
// average), and every octave doubles the frequency. The value is a pure function of
// (octave, t_seconds, seed): one N0 used on two axes of an elliptical motion is the same value.
//
// How: N_k(t) = clamp(0.5 + 0.75 * noise(p), 0, 1), with the lattice point
//   p = seed + (0, 158.2 k, 106.0 k) + 2^(k+1) * t * (1, 0.382, 0.232).
// - The gain 0.75 makes the signal use most of [0, 1]: along such a line raw noise has a standard
//   deviation near 0.27 and 99 % of it within ±0.63, so N spends about 98 % of its time within
//   [0.05, 0.95] and is clamped (held at 0 or 1) about 0.5 % of the time.
// - The time axis is slanted through the lattice (irrational direction), so the signal never
//   repeats with the lattice period of 256, and whole seconds are nothing special: the line meets
//   no lattice point (where noise is 0, i.e. N = 0.5) there.
// - Each octave starts from its own cells (the 158.2 k, 106.0 k shifts), so N0 and N1 of one seed
//   are as unrelated as the signals of two seeds.
//
// octave: 0 … 9; other values are clamped into that range. t_seconds: any finite time, in
// seconds; evaluated in double, precise to about 1e-7 for |t| up to 1e6 s at N9 (and further at
// lower octaves). A NaN or infinite time (or seed) returns 0.5, the signal's centre.
float interpolant(int octave, double t_seconds, NoiseSeed seed);

// N0 … N9 of one seed at once, what an action instance's interpolants read at each update
// (signal::InterpolantInputs::noise): out[k] == interpolant(k, t_seconds, seed), exactly.
void interpolant_octaves(double t_seconds, NoiseSeed seed, std::span<float, kOctaveCount> out);

// out[i] = N<octave> at t_seconds for seeds[i], for i < min(seeds.size(), out.size()), on the
// float hot path (noise_batch). Within 1e-4 of interpolant() (the lattice coordinates are
// reduced modulo 256 in double, then rounded to float). Same ranges and clamps as interpolant().
void interpolant_batch(int octave, double t_seconds, std::span<const NoiseSeed> seeds,
                       std::span<float> out);

// Many interpolants at once, each its own (octave, time, seed), in one noise_batch call: what a
// body step needs (only the octaves its active actions read, each instance at its own clock).
// x, y, z are scratch of at least `count` floats; out receives N in [0, 1]. Same path, reduction
// and clamps as interpolant_batch, so within 1e-4 of interpolant(). No allocation.
void interpolant_gather(std::size_t count, const std::uint8_t* octaves, const double* times,
                        const NoiseSeed* seeds, float* x, float* y, float* z, float* out);

}  // namespace improv::signal
