#pragma once
// The first pass of a body's step: every action's weight at t (its ease curve, ease.h) and the
// clock each showing action's interpolants read — seconds since its instance began, or, for an
// action with a tempo, the beats of its group's master clock (tempo.h). Lists the actions that
// show (weight > 0 and some channel) in BodyState::showing, back to front, and where each
// group's begin (BodyState::showing_first), for the passes after it: they visit only those. A
// group whose weights have all reached their ends visits only its leader. No allocation.

#include "anim/action_library.h"
#include "anim/body_state.h"

namespace improv::anim {

void clock_pass(const ActionLibrary& library, BodyState& state, double t);

}  // namespace improv::anim
