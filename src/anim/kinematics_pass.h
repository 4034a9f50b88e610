#pragma once
// The last pass of a body's step (paper, "Applying Actions To The Model"): the composite's
// rotations turn the parts, forward kinematics places them (the root's composite position is
// an offset from its rest position), and IK moves the chains whose positional DOFs some group
// covers towards their targets. Positional DOFs composite over rotational ones: what is behind
// a positional DOF is where the rotations put the part, so at coverage 0 IK has nothing to do
// and at coverage 1 it reaches the target; in between the target slides continuously
// (compositor.h). Writes what the body shows, BodyState::dofs: angles (IK's where it turned a
// joint, which are then driven), positions (from the rest position, driven or not),
// deformations. No allocation.

#include "anim/action_library.h"
#include "anim/body_state.h"

namespace improv::anim {

void kinematics_pass(const ActionLibrary& library, BodyState& state);

}  // namespace improv::anim
