#pragma once
// `improv import FILE`: what a motion or model file holds — its joints (and the humanoid part
// each moves by default), frames and duration; for a glTF file its model and each animation —
// and the `define` lines to paste into a scene.

#include <string>

namespace improv::apps {

int import_file(const std::string& path, int max_errors);

}  // namespace improv::apps
