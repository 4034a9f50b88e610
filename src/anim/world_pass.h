#pragma once
// For viewers, not for every step: each part's world matrix at the last step's time
// (BodyState::matrices, 16 floats a part, column-major, metres), the pose the kinematics pass
// left in the actor's frame placed where the root motion (root_motion.h) has the actor stand and
// face. No allocation.

#include "anim/action_library.h"
#include "anim/body_state.h"

namespace improv::anim {

void world_pass(const ActionLibrary& library, BodyState& state);

}  // namespace improv::anim
