#pragma once
// The inspector's view of one actor (docs/PROTOCOL.md, "inspect"): what runs in each of its
// script groups and at which clause, the weight of every action in each of its action groups,
// its properties and the DOFs its actions drive, so that an author sees why an actor does what
// it does.

#include <string>

#include "base/source.h"
#include "world/stage.h"

namespace improv::server {

// The `inspect` message for `actor` now, as JSON text. `sources` (may be null) gives each
// current clause its file, line and text.
std::string inspect_message(const world::Stage& stage, lang::Id actor, const SourceSet* sources);

}  // namespace improv::server
