#pragma once
// The binary pose frame (docs/PROTOCOL.md, "Pose frames"): every body's world matrices and
// deformation weights at one stage time, as the page draws them. Built once a tick and shared by
// every client (and any adapter that ships poses).

#include <string>

#include "world/stage.h"

namespace improv::server {

// Writes the frame of `stage`'s bodies now into `frame` (cleared first; its capacity is reused).
void write_pose_frame(const world::Stage& stage, std::string& frame);

}  // namespace improv::server
