#pragma once
// The master clock of a group's rhythmic actions (paper, "Applying Actions To The Model":
// "During the time of the transition, speed of a master clock is continuously varied from the
// first tempo to the second tempo, so that the phases of the two actions are always aligned").
//
// The clock counts cycles (phase). An action of tempo f sees its interpolant time as
// t = phase / f, so in a steady state (clock speed f) its t runs at one second per second, and
// two actions of tempos f1 and f2 share the phase f1·t1 = f2·t2 = phase at every moment: their
// rhythms stay in step while the clock's speed slides from f1 to f2.
//
// The phase is a closed-form function of stage time (the speed follows the smoothstep ease, whose
// integral is exact), so a body stepped at any rate shows the same phase at the same time.

namespace improv::anim {

struct TempoClock {
  double start = 0;     // stage seconds at which the current speed change began
  double phase0 = 0;    // cycles at start
  double from = 1;      // cycles per second at start
  double to = 1;        // cycles per second after the change
  double duration = 0;  // seconds the change takes

  double phase(double t) const;
  double speed(double t) const;

  // Starts counting afresh: phase 0 at t, steady at `tempo`.
  void restart(double t, double tempo);
  // Slides the speed from its value at t to `tempo` over `seconds`, keeping the phase.
  void retarget(double t, double tempo, double seconds);
};

}  // namespace improv::anim
