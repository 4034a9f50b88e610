#pragma once
// Signals faster than the stage can show. A body is sampled once a step, so a signal that swings
// more than half as often as the stage steps (the Nyquist rate) shows as random jitter, not as
// the motion its author wrote: N9 swings about 512 times a second, and a stage at 60 steps a
// second shows at most 30. The noise octaves are the signals whose speed a scene states (N<k>
// about 2^k swings a second; in an action with a tempo, 2^k a beat), so they are the ones
// checked.

#include "base/diagnostics.h"
#include "lang/scene.h"

namespace improv::lang {

// About how many times a second N<octave> swings in `action` (tempo.h: with a tempo, t counts
// beats, so the noise runs `tempo` times as fast).
double noise_swings_per_second(const Action& action, std::uint32_t octave);

// A warning at each action channel whose fastest noise octave swings more than half as often as
// `rate` steps a second, saying which octaves would show and what rate would show it.
void warn_signals_faster_than_steps(const Scene& scene, double rate, Diagnostics& diagnostics);

}  // namespace improv::lang
