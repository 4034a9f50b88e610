#pragma once
// One DOF's keyframed values as the body plays them: samples at a fixed rate, read with linear
// interpolation between the two frames around a time (the channel kind "curve", beside the
// expression channels of an action). Built once, when an action library is built (rig/retarget
// fills them from a Clip); sampling allocates nothing and looks nothing up.

#include <cmath>
#include <cstdint>
#include <vector>

namespace improv::motion {

// Where a time falls among a track's frames: between frame `first` and frame `second`, a
// fraction `t` (0 ≤ t < 1) of the way. At a key time t is exactly 0 and `second` is `first`'s
// neighbour, so a track reads its key there unchanged.
struct FramePosition {
  std::size_t first = 0, second = 0;
  float t = 0;
};

// The frame position of `seconds` of an action's clock in a track of `frames` frames (> 0),
// `frames_per_second` of them a second. Negative or non-finite times are the first frame. A
// looping track treats its last frame as its first again, so a clip that ends where it began
// loops without a hitch; its period is (frames - 1) / frames_per_second. One that does not
// loop holds its last frame.
inline FramePosition frame_position(std::size_t frames, double frames_per_second, bool loops,
                                    double seconds) {
  if (frames <= 1 || !(seconds > 0)) return {};
  double f = seconds * frames_per_second;
  if (!std::isfinite(f)) return {};
  const double last = static_cast<double>(frames - 1);
  if (f >= last) {
    if (!loops) return {frames - 1, frames - 1, 0};
    f = std::fmod(f, last);
  }
  const std::size_t i = static_cast<std::size_t>(f);
  return {i, i + 1 < frames ? i + 1 : i, static_cast<float>(f - static_cast<double>(i))};
}

struct Curve {
  std::vector<float> values;      // one a frame, in the DOF's unit (degrees, metres)
  double frames_per_second = 30;  // frames of `values` a second of the action's clock, > 0
  bool loops = true;              // past the last frame: start over (else hold the last)

  // The value at `seconds` of the action's clock (frame_position).
  float sample(double seconds) const {
    if (values.empty()) return 0;
    return sample_at(frame_position(values.size(), frames_per_second, loops, seconds));
  }
  // The value at a frame position of this curve (of its size, rate and looping): what the tracks
  // of one clip, which share all three, read from one position.
  float sample_at(const FramePosition& at) const {
    const float a = values[at.first], b = values[at.second];
    return a + (b - a) * at.t;
  }
};

}  // namespace improv::motion
