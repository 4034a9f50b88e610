#pragma once
// Locomotion (issue 3, "Actions that end ... Locomotion"; docs/LANGUAGE.md §4.4 `moves to`,
// `turns toward`): walking the actor's root to a place and turning it to face a target. Both
// are closed-form functions of stage time from the selection that started them, so replicated
// bodies agree wherever they are stepped.
//
// A walk goes straight to the target on the ground plane, its speed easing in over the walk's
// transition time, while the heading turns to face the way it goes; it is done on arrival (and
// the group returns to its rest action). A turn eases the heading to face the target, at half a
// turn a second unless the action `lasts`, and is done when it faces it.

#include <numbers>

#include "anim/tempo.h"
#include "lang/scene.h"
#include "motion/root_travel.h"

namespace improv::anim {

// The natural turning rate when a turn gives no `lasts`: half a turn a second, and never less
// than kMinTurnSeconds for a small turn.
inline constexpr double kTurnRadiansPerSecond = std::numbers::pi;
inline constexpr double kMinTurnSeconds = 0.4;
// Arrival: within this distance of the target a walk is done (metres).
inline constexpr double kArrivalDistance = 0.05;

// Heading from `from` to the nearer equivalent of `to`, eased (smoothstep) over `duration`.
// Headings are radians about +y, 0 facing +z.
struct Turn {
  double start = 0;
  double duration = 0;
  double from = 0;
  double to = 0;  // unwrapped: |to − from| <= π

  double heading(double t) const;
  double end() const { return start + duration; }
};

// A turn from heading `from` at time t to face `target` from `position` (ground plane), taking
// `seconds` when >= 0, else the natural time for its angle.
Turn turn_toward(double t, double from, lang::Vec3 position, lang::Vec3 target, double seconds);

// The heading that faces `target` from `position`; `fallback` when they coincide.
double bearing(lang::Vec3 position, lang::Vec3 target, double fallback);

// A straight walk on the ground plane from `from` to `to` at `speed` m/s, its speed easing up
// from 0 over `ramp` seconds (the walk's fade-in), then constant until it arrives.
struct Travel {
  double start = 0;
  double speed = 1.2;
  double ramp = 0;
  lang::Vec3 from, to;
  double distance = 0;
  double arrival = 0;  // stage seconds at which it reaches `to`

  lang::Vec3 position(double t) const;
};

Travel travel_to(double t, lang::Vec3 from, lang::Vec3 to, double speed, double ramp);

// An imported action's root travel (motion::RootTravel) carrying the actor across the stage
// (docs/LANGUAGE.md §4.6): from where it stood when the action was selected, turned by the
// heading it had then, the travel the file's root makes from that moment on, read at the
// action's clock as its pose is (its seconds, or its group's beats for an action with a tempo),
// laps of a loop adding up. Eased in over `ramp` seconds (the action's fade-in) as a walk's
// speed is: the travel is read at an eased clock, which after the ramp runs ramp/2 seconds
// behind the pose's (for a steady walk, a constant lag; the feet slide only while it fades in).
struct Carried {
  const motion::RootTravel* travel = nullptr;  // into the action library; never null once begun
  double start = 0;                            // stage seconds: when it began to carry
  double clock_start = 0;  // stage seconds at which the action's clock read 0 (without a tempo)
  bool rhythmic = false;   // the action has a tempo: its clock is `beats`
  TempoClock beats;        // its group's master clock when it was selected
  double ramp = 0;
  lang::Vec3 from;
  double sin_heading = 0, cos_heading = 1;

  lang::Vec3 position(double t) const;
};

// The user's steering (`steer`, docs/LANGUAGE.md): walking speeds and the turning rate.
inline constexpr double kSteerForwardSpeed = 1.2;               // m/s
inline constexpr double kSteerBackSpeed = 0.6;                  // m/s
inline constexpr double kSteerTurnRate = std::numbers::pi / 2;  // rad/s: a quarter turn

// A steered path from `start`: walking at `speed` m/s along the heading (negative: backwards)
// while the heading turns at `turn_rate` rad/s (positive: to the actor's left, toward +x when it
// faces +z). An arc of a circle, in closed form.
struct Steered {
  double start = 0;
  lang::Vec3 from;
  double heading = 0;  // at `start`
  double speed = 0;
  double turn_rate = 0;  // rad/s

  bool moving() const { return speed != 0 || turn_rate != 0; }
  double heading_at(double t) const { return heading + turn_rate * (t - start); }
  lang::Vec3 position(double t) const;
};

}  // namespace improv::anim
