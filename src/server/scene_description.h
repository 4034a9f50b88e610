#pragma once
// The scene as a page needs it to draw and direct the stage: every actor with its body's parts,
// its groups and its numeric properties, and the places (docs/PROTOCOL.md, `hello`).

#include <nlohmann/json.hpp>

#include "world/stage.h"

namespace improv::server {

// The `hello` message of `stage`'s scene, without the client's role.
nlohmann::json describe_scene(const world::Stage& stage);

// Where a page fetches a file of model `model`'s mesh (a glTF file, or a buffer or image it
// names by `uri`): /models/MODEL/URI. The files are the ones the importer read, kept in the
// scene (motion::Mesh): the server serves nothing else under /models/, and reads no disk.
std::string model_file_url(lang::Id model, std::string_view uri);
// The file a request's (percent-encoded) path names, or nullptr.
const motion::Mesh::File* model_file(const lang::Scene& scene, std::string_view path);

}  // namespace improv::server
