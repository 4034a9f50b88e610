#pragma once
// Where one body's root goes (locomotion.h's closed forms, and which actions drive them): at most
// one walk (`moves to`), one imported action's root travel (Carried), one turn (`turns toward`)
// and the user's steering. Of the walk, the travel and the steering, the one begun last moves
// the actor, from where the one before left it. Part of the body's
// state (body_state.h); the selection state machine (selection.h) starts and stops them, and
// this file is the one place that knows what stopping each one leaves behind.

#include <cstdint>

#include "anim/action_library.h"
#include "anim/locomotion.h"
#include "lang/scene.h"

namespace improv::anim {

struct RootMotion {
  lang::Vec3 location;  // where the actor stands when no travel moves it
  Travel travel;
  bool travelling = false;
  std::uint32_t traveller = kNone;  // the slot of the walking action
  Turn turn;
  std::uint32_t turner = kNone;  // the slot of the turning action
  Steered steered;               // the user's steering, while it moves
  Carried carried;
  std::uint32_t carrier = kNone;  // the slot of the imported action whose travel carries it

  lang::Vec3 location_at(double t) const {
    return travelling         ? travel.position(t)
           : carrier != kNone ? carried.position(t)
           : steered.moving() ? steered.position(t)
                              : location;
  }
  double heading_at(double t) const {
    return steered.moving() ? steered.heading_at(t) : turn.heading(t);
  }

  // Ends the walk at time t, leaving the actor where it is then.
  void stop_travelling(double t);
  // Ends the imported travel at time t, leaving the actor where it is then.
  void stop_carrying(double t);
  // Ends the turn at time t, facing where it faces then.
  void stop_turning(double t);
  // Action `slot` drives the root no more (it ended, or was let go): its walk or travel stops
  // where the actor is at t; its turn goes on to the heading it eases to, undriven.
  void let_go(std::uint32_t slot, double t);
  // Ends steering and any walk, travel or turn at time t, leaving the actor where it is then.
  void settle(double t);
  // From `t` on, the user steers (body.h's SteeringEvent), from wherever the actor is.
  void steer(double t, double speed, double turn_rate);
  // The walk of action `slot` from where the actor is at t to `target`, turning to face the way.
  void walk(std::uint32_t slot, double t, lang::Vec3 target, double speed, double ramp);
  // From t on, imported action `slot`'s root travel carries the actor from where it is, turned
  // by its heading; its clock read 0 at `clock_start` (or is `beats`, when not null), and it
  // eases in over `ramp` seconds. Steering and any walk stop.
  void carry(std::uint32_t slot, double t, const motion::RootTravel& travel, double clock_start,
             const TempoClock* beats, double ramp);
  // The turn of action `slot` to face `target`, taking `seconds` (negative: its natural time).
  void turn_to(std::uint32_t slot, double t, lang::Vec3 target, double seconds);
};

}  // namespace improv::anim
