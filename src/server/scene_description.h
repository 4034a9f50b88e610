#pragma once
// The scene as a page needs it to draw and direct the stage: every actor with its body's parts,
// its groups and its numeric properties, and the places (docs/PROTOCOL.md, `hello`).

#include <nlohmann/json.hpp>

#include "world/stage.h"

namespace improv::server {

// The `hello` message of `stage`'s scene, without the client's role.
nlohmann::json describe_scene(const world::Stage& stage);

}  // namespace improv::server
