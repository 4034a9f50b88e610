#pragma once
// Scenes from text and bodies on them, for the animation engine's tests.

#include <gtest/gtest.h>

#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "anim/body.h"
#include "lang/loader.h"

namespace improv::anim::testing {

struct LoadedScene {
  SourceSet sources;
  Diagnostics diagnostics;
  std::optional<lang::Scene> scene;

  lang::Id action(std::string_view name) const {
    for (lang::Id a = 0; a < scene->actions.size(); ++a) {
      if (scene->names.text(scene->actions[a].name) == name) return a;
    }
    ADD_FAILURE() << "no action " << name;
    return lang::kNoId;
  }
  lang::Id actor(std::string_view name) const {
    for (lang::Id a = 0; a < scene->actors.size(); ++a) {
      if (scene->names.text(scene->actors[a].name) == name) return a;
    }
    ADD_FAILURE() << "no actor " << name;
    return lang::kNoId;
  }
  lang::Id place(std::string_view name) const {
    for (lang::Id p = 0; p < scene->places.size(); ++p) {
      if (scene->names.text(scene->places[p].name) == name) return p;
    }
    ADD_FAILURE() << "no place " << name;
    return lang::kNoId;
  }
  // A body for actor `name` (the first actor when empty).
  Body body(std::string_view name = {}, std::uint64_t seed = 7) const {
    return Body(*scene, name.empty() ? 0 : actor(name), seed);
  }
};

// Loads `text`; fails the test (and returns a scene-less result) when it does not load.
inline std::unique_ptr<LoadedScene> load(const std::string& text) {
  auto loaded = std::make_unique<LoadedScene>();
  loaded->scene = lang::load_scene_text({{"t.improv", text}}, loaded->sources, loaded->diagnostics);
  EXPECT_TRUE(loaded->scene) << loaded->diagnostics.render(loaded->sources);
  return loaded;
}

inline std::size_t dof_index(const Body& body, std::string_view name) {
  for (std::size_t i = 0; i < body.dof_count(); ++i) {
    if (body.dof_name(i) == name) return i;
  }
  ADD_FAILURE() << "no DOF " << name;
  return 0;
}

inline float dof(const Body& body, std::string_view name) {
  return body.dof(dof_index(body, name));
}

inline SelectionEvent select(lang::Id action, double time) { return {action, time, false, {}}; }
inline SelectionEvent select_to(lang::Id action, double time, lang::Vec3 target) {
  return {action, time, true, target};
}

}  // namespace improv::anim::testing
