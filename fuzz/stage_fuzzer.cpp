// The engines under libFuzzer: any bytes that load as a scene are run for a second of stage
// time, minds and bodies, with every actor directed by the same bytes read as directive lines.
// Nothing a scene or a directive says may crash, hang or corrupt the stage.

#include <cmath>
#include <cstdint>
#include <string>

#include "lang/loader.h"
#include "world/directives.h"
#include "world/stage.h"
#include "world/trace.h"

namespace {

class Sink final : public improv::world::Observer {
 public:
  void on_event(const improv::world::Stage& stage, const improv::mind::Event& event) override {
    bytes += improv::world::Trace::line(stage, event).size();
  }
  void on_step(const improv::world::Stage& stage) override {
    const improv::lang::Scene& scene = stage.scene();
    for (improv::lang::Id a = 0; a < scene.actors.size(); ++a) {
      const improv::anim::Body* body = stage.body(a);
      if (!body) continue;
      for (std::size_t i = 0; i < body->dof_count(); ++i) {
        if (!std::isfinite(body->dof(i))) __builtin_trap();  // a pose must stay finite
      }
    }
  }
  std::size_t bytes = 0;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  improv::SourceSet sources;
  improv::Diagnostics diagnostics;
  auto scene = improv::lang::load_scene_text({{"fuzz.improv", text}}, sources, diagnostics);
  if (!scene || scene->actors.size() > 64) return 0;
  // The same bytes as directives: most lines fail to parse, which must be harmless too.
  auto directives =
      improv::world::parse_directives("fuzz.directives", text, *scene, sources, diagnostics);
  improv::world::Stage stage(*scene, {30, 1, true});
  Sink sink;
  stage.observe(&sink);
  if (directives) {
    for (auto& d : *directives) {
      if (d.time >= 0 && d.time < 2) stage.direct(d);
    }
  }
  stage.start();
  for (int i = 0; i < 30; ++i) stage.step();
  return 0;
}
