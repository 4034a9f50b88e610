#pragma once
// The third pass of a body's step (paper, "Action Compositing"): each group's weighted sum of
// its showing actions' samples, DOF by DOF, composited back to front over the groups behind it
// (compositor.h), into BodyState::value and ::coverage; a group that turns the joints of an IK
// chain first obscures the positional DOFs behind it on that chain. It samples each action's
// channels as it sums them (sample_action, sample_pass.h), so interpolants read the actor's
// properties through `properties`. An action `weighted by` a program shows with its selection
// weight times that program, clamped to [0, 1] (weight_factor), and keeps that as its weight for
// the step. Marks every DOF an action moves as driven. No allocation.

#include "anim/action_library.h"
#include "anim/body.h"
#include "anim/body_state.h"

namespace improv::anim {

void composite_pass(const ActionLibrary& library, BodyState& state, PropertyReader properties);

}  // namespace improv::anim
