#pragma once
// The noise signals of every active action instance in one batch (the issue's "batch ... and use
// SIMD where it pays"). signal::interpolant_octaves evaluates all ten octaves of one instance in
// double precision, one point at a time; a body step needs only the octaves its actions read
// (typically two or three an action), each instance at its own clock. This gathers those
// (octave, time, seed) points and evaluates them with one signal::noise_batch call.
//
// The lattice path is the one signal/noise.h documents for interpolant():
//   p = seed + (0, 158.2 k, 106.0 k) + 2^(k+1) · t · (1, 0.382, 0.232),   N = clamp(.5 + .75 n)
// reduced modulo 256 in double before rounding to float, as signal::interpolant_batch does; the
// values agree with signal::interpolant() within 1e-4 (tests/anim/noise_gather_test.cpp guards
// the two against drifting apart). It is a pure function of its inputs on every machine, since
// every noise_batch variant returns the same floats.
//
// TODO(signal): this belongs in src/signal as `interpolant_gather`; move it there.

#include <cstddef>
#include <cstdint>

#include "signal/noise.h"

namespace improv::anim {

// Queries and results: `count` points, each an octave (0..9), a time in seconds and a seed.
// x, y, z are scratch of at least `count` floats; out receives N in [0, 1].
void interpolant_gather(std::size_t count, const std::uint8_t* octaves, const double* times,
                        const signal::NoiseSeed* seeds, float* x, float* y, float* z, float* out);

}  // namespace improv::anim
