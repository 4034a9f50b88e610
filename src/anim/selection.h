#pragma once
// The selection state machine of a body's groups (paper, "Action Compositing" rule 1, "Action
// Buffering", and issue 3's actions that end): which action leads each group, how every
// member's weight eases towards it, action instances and their noise seeds, the tempo clock's
// restarts, `lasts`, arrivals and turns that end an action, buffered hops, and the walks and
// turns the leaders start (root_motion.h). It runs on a body's state (body_state.h) against
// its read-only library; the passes of a step only read what it decides.
//
// Where the paper and the issue are silent, this is what it does:
// - Selecting an action that still shows (the leader again, or one fading out) goes on with the
//   same instance, so no DOF jumps; only its `lasts` counts anew. An action that shows no more
//   starts a fresh instance (t from 0, a new noise seed).
// - An action with a tempo restarts its group's master clock at 0 when selected while no other
//   rhythmic action of the group shows; otherwise the clock slides to its tempo (tempo.h).
// - An action that ends (`lasts`, a walk that arrives, a turn that faces its target) is done at
//   that moment, and its group returns to its rest action (an implicit group, having none, fades
//   it out). One replaced before it ends is done too: it will not end any more.
// - A buffered transition goes on from the buffer once the buffer is fully in (after its own
//   transition time). Internal events like these happen at their own stage times, not at the
//   next step, so the pose never depends on the step rate.

#include "anim/action_library.h"
#include "anim/body.h"
#include "anim/body_state.h"

namespace improv::anim {

// Every group that has a rest action starts in it, fully weighted ("The first member is the
// rest action"). Once, when the body is made.
void start_at_rest(const ActionLibrary& library, BodyState& state);

// Runs every internal event (an action's end, a buffer's continuation) due by stage time t, each
// at its own time, in order.
void advance_to(const ActionLibrary& library, BodyState& state, double t);

// An outside selection or release at event.time (>= the last step's time); one of an action the
// library does not hold changes nothing.
void apply_selection(const ActionLibrary& library, BodyState& state, const SelectionEvent& event);
// The user's steering from event.time on: it ends any walk or turn.
void apply_steering(const ActionLibrary& library, BodyState& state, const SteeringEvent& event);

}  // namespace improv::anim
