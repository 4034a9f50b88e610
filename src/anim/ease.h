#pragma once
// The ease of group weights (paper, "Action Compositing", rule 1: "When an action is selected,
// its weight transitions smoothly from zero to one. Meanwhile, the weights of all other actions
// in the same group transition smoothly down to zero").
//
// "Smoothly" is C¹ here: a weight is continuous with a continuous derivative, also when a
// selection interrupts a transition half way (the new curve starts with the old one's slope).

namespace improv::anim {

// The smoothstep ease 3u² − 2u³ for u in [0, 1] (0 below, 1 above): e(0) = 0, e(1) = 1, and
// e'(0) = e'(1) = 0.
double ease(double u);
// ∫₀ᵘ e = u³ − u⁴/2 for u in [0, 1] (and continued linearly with slope 1 above 1, 0 below 0):
// distance covered by something whose speed eases from 0 to 1.
double ease_integral(double u);

// One action's weight over time since the last selection in its group: a cubic Hermite from
// (start, from, slope) to (start + duration, to, slope 0), then constant. With slope 0 it is
// from + (to − from) · ease(u). Values are clamped into [0, 1] (a curve that starts rising
// steeply towards 1 and is turned back can overshoot; clamping it there is the only place the
// derivative may jump).
struct WeightCurve {
  double start = 0;     // stage seconds at which this curve began
  double duration = 0;  // seconds; 0 jumps at once
  double from = 0;      // weight at start, 0..1
  double slope = 0;     // d(weight)/dt at start, per second
  double to = 0;        // weight at start + duration, 0..1

  double at(double t) const;
  double rate(double t) const;  // d(weight)/dt at t (before clamping)
};

// The curve that continues `current` at time t (same value and slope) and reaches `to` after
// `duration` seconds.
WeightCurve retarget(const WeightCurve& current, double t, double to, double duration);

// A constant weight.
inline WeightCurve constant_weight(double weight) { return {0, 0, weight, 0, weight}; }

}  // namespace improv::anim
