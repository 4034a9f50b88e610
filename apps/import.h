#pragma once
// `improv import FILE`: what a motion file holds — its joints (and the humanoid part each moves
// by default), frames and duration — and the `define ACTION` line to paste into a scene.

#include <string>

namespace improv::apps {

int import_file(const std::string& path, int max_errors);

}  // namespace improv::apps
