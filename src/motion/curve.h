#pragma once
// One DOF's keyframed values as the body plays them: samples at a fixed rate, read with linear
// interpolation between the two frames around a time (the channel kind "curve", beside the
// expression channels of an action). Built once, when an action library is built (rig/retarget
// fills them from a Clip); sampling allocates nothing and looks nothing up.

#include <cmath>
#include <cstdint>
#include <vector>

namespace improv::motion {

struct Curve {
  std::vector<float> values;      // one a frame, in the DOF's unit (degrees, metres)
  double frames_per_second = 30;  // frames of `values` a second of the action's clock, > 0
  bool loops = true;              // past the last frame: start over (else hold the last)

  // The value at `seconds` of the action's clock (negative: the first frame). A looping curve
  // treats its last frame as its first again, so a clip that ends where it began loops without
  // a hitch; its period is (frames - 1) / frames_per_second.
  float sample(double seconds) const {
    const std::size_t n = values.size();
    if (n == 0) return 0;
    if (n == 1 || !(seconds > 0)) return values[0];
    double f = seconds * frames_per_second;
    if (!std::isfinite(f)) return values[0];
    const double last = static_cast<double>(n - 1);
    if (f >= last) {
      if (!loops) return values[n - 1];
      f = std::fmod(f, last);
    }
    const std::size_t i = static_cast<std::size_t>(f);
    const float t = static_cast<float>(f - static_cast<double>(i));
    const float a = values[i], b = values[i + 1 < n ? i + 1 : i];
    return a + (b - a) * t;
  }
};

}  // namespace improv::motion
