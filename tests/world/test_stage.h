#pragma once
// A scene from text on a stage, with the trace of what happens on it as lines (docs/TRACE.md),
// for the tests of the mind, the blackboard and the inspector: they drive a stage as a scene and
// its directives do, and judge what it reports.

#include <gtest/gtest.h>

#include <cmath>
#include <initializer_list>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "lang/loader.h"
#include "world/directives.h"
#include "world/stage.h"
#include "world/trace.h"

namespace improv::test_stage {

// Every event the stage emits, as its trace line.
class Lines final : public world::Observer {
 public:
  std::vector<std::string> lines;
  void on_event(const world::Stage& stage, const mind::Event& event) override {
    lines.push_back(world::Trace::line(stage, event));
  }
};

// The stage seconds of a trace line (`{"t":…`).
inline double time_of(const std::string& line) { return std::stod(line.substr(5)); }

struct StagedScene {
  SourceSet sources;
  Diagnostics diagnostics;
  std::optional<lang::Scene> scene;
  std::optional<world::Stage> stage;
  Lines trace;

  std::string errors() const { return diagnostics.render(sources); }

  // Steps the stage until its time is `seconds` (to the step).
  void run_until(double seconds) {
    while (stage->time() + 1e-9 < seconds) stage->step();
  }

  // The trace lines that contain every one of `parts`.
  std::vector<std::string> find(std::initializer_list<std::string_view> parts) const {
    std::vector<std::string> out;
    for (const std::string& line : trace.lines) {
      bool all = true;
      for (std::string_view p : parts) all = all && line.find(p) != std::string::npos;
      if (all) out.push_back(line);
    }
    return out;
  }

  template <typename T>
  static lang::Id named(const lang::Scene& scene, const std::vector<T>& all,
                        std::string_view name) {
    for (lang::Id i = 0; i < all.size(); ++i) {
      if (scene.names.text(all[i].name) == name) return i;
    }
    ADD_FAILURE() << "the scene has no \"" << name << "\"";
    return lang::kNoId;
  }
  lang::Id actor(std::string_view name) const { return named(*scene, scene->actors, name); }
  lang::Id script(std::string_view name) const { return named(*scene, scene->scripts, name); }
  lang::Id action(std::string_view name) const { return named(*scene, scene->actions, name); }
  lang::Id subset(std::string_view name) const { return named(*scene, scene->subsets, name); }
  lang::Id place(std::string_view name) const { return named(*scene, scene->places, name); }

  // A property of actor `owner` (without an argument) as `reader` sees it: kNoId reads the
  // committed value.
  mind::Value property(std::string_view owner, std::string_view name,
                       lang::Id reader = lang::kNoId) const {
    return stage->property(key(owner, name), reader);
  }
  mind::PropertyKey key(std::string_view owner, std::string_view name) const {
    return {{lang::ObjectKind::actor, actor(owner)}, scene->names.find(name), {}};
  }
};

// Loads `text` as the scene "scene.improv" and puts it on a stage (bodies off unless asked for:
// most of what minds do needs none), directed by `directives` (docs: `TIME ACTOR COMMAND` lines),
// and starts it. The scene is missing when it does not load; see errors().
inline std::unique_ptr<StagedScene> stage_text(const std::string& text,
                                               const std::string& directives = "",
                                               bool bodies = false, double rate = 60) {
  auto s = std::make_unique<StagedScene>();
  s->scene = lang::load_scene_text({{"scene.improv", text}}, s->sources, s->diagnostics);
  if (!s->scene) return s;
  std::vector<world::Directive> parsed;
  if (!directives.empty()) {
    auto d = world::parse_directives("directives.txt", directives, *s->scene, s->sources,
                                     s->diagnostics);
    if (!d) {
      s->scene.reset();
      return s;
    }
    parsed = std::move(*d);
  }
  s->stage.emplace(*s->scene, world::StageOptions{rate, 0, bodies});
  s->stage->observe(&s->trace);
  for (world::Directive& d : parsed) s->stage->direct(d);
  s->stage->start();
  return s;
}

}  // namespace improv::test_stage
