#pragma once
// The ground travel of a clip's root as the body plays it (issue 13: "Root motion becomes the
// actor's locomotion (it walks across the stage)"): where the root has gone across the floor
// since the first frame played, read at an action's clock, with the laps of a looping clip
// adding up, so that a walk cycle walks on. Built once, when an action library is built
// (rig/retarget fills it, in metres); the body's locomotion (anim/locomotion.h, Carried)
// turns it by the actor's heading and adds it to where the actor stood. Sampling allocates
// nothing and looks nothing up.

#include <cmath>

#include "motion/clip.h"
#include "motion/curve.h"

namespace improv::motion {

struct RootTravel {
  // Metres in the actor's frame at rest (x to its left, z ahead), from the first frame played:
  // both 0 there. Both have the same frames, rate and looping; empty: the action has no travel.
  Curve x, z;

  bool empty() const { return x.values.empty(); }

  // How far the root has gone (y 0) at `seconds` of the action's clock. A looping travel
  // starts each lap where the one before ended; one that does not loop stops at its last frame.
  Vec3 at(double seconds) const {
    const std::size_t n = x.values.size();
    if (n < 2 || !(seconds > 0) || !std::isfinite(seconds)) return {};
    const double period = static_cast<double>(n - 1) / x.frames_per_second;
    double laps = 0;
    if (x.loops && seconds >= period) {
      laps = std::floor(seconds / period);
      seconds -= laps * period;
    }
    return {laps * x.values[n - 1] + x.sample(seconds), 0,
            laps * z.values[n - 1] + z.sample(seconds)};
  }
};

}  // namespace improv::motion
