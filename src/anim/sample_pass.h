#pragma once
// The second pass of a body's step: the noise every showing action reads, gathered in one batch
// (signal::interpolant_gather, each action's octaves at its clock with its instance's seed),
// then each showing action's channels evaluated — low + span · interpolant — into
// BodyState::samples, by channel. Interpolants read the actor's properties through
// `properties`. No allocation, no lookup by name.

#include "anim/action_library.h"
#include "anim/body.h"
#include "anim/body_state.h"

namespace improv::anim {

void sample_pass(const ActionLibrary& library, BodyState& state, PropertyReader properties);

}  // namespace improv::anim
