#pragma once
// The third pass of a body's step (paper, "Action Compositing"): each group's weighted sum of
// its actions' samples, DOF by DOF, composited back to front over the groups behind it
// (compositor.h), into BodyState::value and ::coverage; a group that turns the joints of an IK
// chain first obscures the positional DOFs behind it on that chain. Marks every DOF an action
// moves as driven. No allocation.

#include "anim/action_library.h"
#include "anim/body_state.h"

namespace improv::anim {

void composite_pass(const ActionLibrary& library, BodyState& state);

}  // namespace improv::anim
