// Every action of the example scenes runs on every actor's body: finite DOFs, weights in
// [0, 1], bones that keep their lengths, whatever the order of selections.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "anim/body.h"
#include "lang/loader.h"

namespace improv::anim {
namespace {

constexpr const char* kExamples[] = {
    "curtain-call.improv",    "greeting.improv", "joke.improv",
    "eat-dinner.improv",      "courage.improv",  "rock-paper-scissors.improv",
    "whos-interesting.improv"};

void expect_sound(const lang::Scene& scene, const Body& body, const lang::Model& model) {
  for (std::size_t d = 0; d < body.dof_count(); ++d) {
    ASSERT_TRUE(std::isfinite(body.dof(d))) << body.dof_name(d);
  }
  for (lang::Id a = 0; a < scene.actions.size(); ++a) {
    ASSERT_GE(body.weight(a), 0.0f);
    ASSERT_LE(body.weight(a), 1.0f);
  }
  auto m = body.part_matrices();
  for (std::size_t p = 1; p < model.body.parts.size(); ++p) {
    std::size_t q = model.body.parts[p].parent;
    const lang::Vec3& at = model.body.parts[p].at;
    double bone = std::hypot(m[16 * p + 12] - m[16 * q + 12], m[16 * p + 13] - m[16 * q + 13],
                             m[16 * p + 14] - m[16 * q + 14]);
    ASSERT_NEAR(bone, std::hypot(at.x, at.y, at.z), 1e-4) << "part " << p;
  }
}

TEST(Examples, EveryActionRunsInAnyOrderOnEveryBody) {
  for (const char* name : kExamples) {
    SCOPED_TRACE(name);
    SourceSet sources;
    Diagnostics diagnostics;
    auto scene = lang::load_scene({std::string(IMPROV_SOURCE_DIR) + "/examples/" + name}, sources,
                                  diagnostics);
    ASSERT_TRUE(scene) << diagnostics.render(sources);
    int bodies = 0;
    for (lang::Id actor = 0; actor < scene->actors.size(); ++actor) {
      if (scene->actors[actor].model == lang::kNoId) continue;
      const lang::Model& model = scene->models[scene->actors[actor].model];
      Body body(*scene, actor, 1000 + actor);
      ++bodies;
      std::mt19937 random(actor);
      double t = 0;
      for (int event = 0; event < 120; ++event) {
        lang::Id action = static_cast<lang::Id>(random() % scene->actions.size());
        body.apply({action, t, random() % 2 == 0, {random() % 7 - 3.0, 0, random() % 7 - 3.0}});
        for (int frame = 0; frame < 12; ++frame) {
          t += 1 / 30.0;
          body.step(t, {});
          ASSERT_NO_FATAL_FAILURE(expect_sound(*scene, body, model));
        }
      }
    }
    EXPECT_GT(bodies, 0);
  }
}

}  // namespace
}  // namespace improv::anim
