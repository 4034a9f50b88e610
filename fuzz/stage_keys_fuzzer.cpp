// A body node's reading of the stage's bucket (src/net/stage_keys.cpp) under libFuzzer: any key
// and value a bucket may hold — the input's first line the key, the rest its value — is a
// change of docs/NETWORK.md or nothing, and a change, applied to a running stage of the paper's
// joke whose minds run elsewhere, keeps every pose finite. The value is also read as the `scene`
// key (src/net/published_scene.h) and, when it is one, loaded as a node loads it.

#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "io/motion_files.h"
#include "lang/loader.h"
#include "net/published_scene.h"
#include "net/stage_keys.h"
#include "world/stage.h"

namespace {

struct BodyNode {
  improv::SourceSet sources;
  improv::Diagnostics diagnostics;
  std::optional<improv::lang::Scene> scene;
  std::unique_ptr<improv::net::StageKeys> keys;
  std::unique_ptr<improv::world::Stage> stage;

  BodyNode() {
    scene =
        improv::lang::load_scene({IMPROV_SOURCE_DIR "/examples/joke.improv"}, sources, diagnostics);
    if (!scene) __builtin_trap();
    keys = std::make_unique<improv::net::StageKeys>(*scene);
    improv::world::StageOptions options{60, 5, true};
    options.minds_here.assign(scene->actors.size(), false);
    stage = std::make_unique<improv::world::Stage>(*scene, options);
    stage->start();
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static BodyNode node;
  const std::string input(reinterpret_cast<const char*>(data), size);
  const std::size_t line = input.find('\n');
  const std::string key = input.substr(0, line);
  const std::string value = line == std::string::npos ? std::string() : input.substr(line + 1);
  (void)improv::net::decode_name(key);
  if (auto change = node.keys->decode(key, value)) node.stage->apply_remote(*change);
  // The same bytes as a cue from another node's mind (the cue subject's payload).
  if (!node.scene->actors.empty()) {
    if (auto cue = node.keys->decode_cue(0, value)) node.stage->cue_from_remote(*cue);
  }
  // The same bytes as the `scene` key: a scene another node published, loaded from its text
  // alone (never from disk) as a node reloads it.
  if (auto published = improv::net::PublishedScene::parse(value)) {
    const improv::lang::FileOverlay files = published->overlay("/nonexistent-improv-fuzz");
    improv::SourceSet sources;
    improv::Diagnostics diagnostics;
    improv::io::MotionFiles motion(sources, files);
    (void)improv::lang::load_scene_from(published->paths("/nonexistent-improv-fuzz"), files,
                                        sources, diagnostics, nullptr, &motion);
    (void)improv::net::PublishedScene::parse(published->to_json());
  }
  node.stage->step();
  const improv::lang::Scene& scene = *node.scene;
  for (improv::lang::Id a = 0; a < scene.actors.size(); ++a) {
    const improv::anim::Body* body = node.stage->body(a);
    if (!body) continue;
    for (std::size_t i = 0; i < body->dof_count(); ++i) {
      if (!std::isfinite(body->dof(i))) __builtin_trap();  // a pose must stay finite
    }
  }
  return 0;
}
