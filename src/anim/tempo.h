#pragma once
// The master clock of a group's rhythmic actions (paper, "Applying Actions To The Model":
// "During the time of the transition, speed of a master clock is continuously varied from the
// first tempo to the second tempo, so that the phases of the two actions are always aligned").
//
// The clock counts beats (phase, in cycles). An action with a tempo sees its interpolant time
// as t = phase: written with one cycle per unit of t (`sin(2 * pi * t)`), it makes `tempo`
// cycles a second in a steady state (clock speed = its tempo). Two actions of tempos f1 and f2
// read the same t at every moment, so their rhythms stay in step while the clock's speed slides
// from f1 to f2 across a transition.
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
