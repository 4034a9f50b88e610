// Every action of the example scenes runs on every actor's body: finite DOFs, weights in
// [0, 1], bones that keep their lengths, whatever the order of selections. The examples' motion
// files are read as the improv program reads them (io::MotionFiles). And the walk-styles example
// blends its two imported walks by the actor's mood.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <random>
#include <string>

#include "anim/body.h"
#include "io/motion_files.h"
#include "lang/loader.h"
#include "test_scene.h"

namespace improv::anim {
namespace {

constexpr const char* kExamples[] = {
    "curtain-call.improv",     "greeting.improv",   "joke.improv",
    "eat-dinner.improv",       "courage.improv",    "rock-paper-scissors.improv",
    "whos-interesting.improv", "walk-styles.improv"};

std::optional<lang::Scene> load_example(const char* name, SourceSet& sources,
                                        Diagnostics& diagnostics) {
  io::MotionFiles motion(sources);
  return lang::load_scene({std::string(IMPROV_SOURCE_DIR) + "/examples/" + name}, sources,
                          diagnostics, nullptr, &motion);
}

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
    auto scene = load_example(name, sources, diagnostics);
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

// Every property an interpolant or a weight reads is `mood` (the context).
double read_mood(void* mood, const lang::PropertyRef&) { return *static_cast<double*>(mood); }

// The paper's Future Work: walk styles "blended with various procedural walks, to create
// continuously variable walk styles". Pat's strut and shuffle are each weighted by her mood
// over the walk behind them: at mood m the strut shows with weight max(m, 0) and the shuffle
// with max(-m, 0), so the chest's pitch is that blend of the style's and the walk's, exactly.
TEST(Examples, AsTheMoodRisesTheStrutShowsMoreAndTheShuffleLess) {
  SourceSet sources;
  Diagnostics diagnostics;
  auto scene = load_example("walk-styles.improv", sources, diagnostics);
  ASSERT_TRUE(scene) << diagnostics.render(sources);
  EXPECT_TRUE(diagnostics.all().empty()) << diagnostics.render(sources);
  auto action = [&](std::string_view name) {
    for (lang::Id a = 0; a < scene->actions.size(); ++a) {
      if (scene->names.text(scene->actions[a].name) == name) return a;
    }
    return lang::kNoId;
  };
  const lang::Id pat = 0, strut = action("Strut"), shuffle = action("Shuffle");
  ASSERT_NE(strut, lang::kNoId);
  ASSERT_NE(shuffle, lang::kNoId);
  constexpr double kMoods[] = {-1, -.5, 0, .5, 1};
  constexpr double kTimes[] = {.25, .6, 1.3};
  for (double t : kTimes) {
    SCOPED_TRACE(t);
    double pitch[5], strut_weight[5], shuffle_weight[5];
    for (int i = 0; i < 5; ++i) {
      double mood = kMoods[i];
      Body body(*scene, pat, 7);
      const std::size_t chest = testing::dof_index(body, "CHEST.pitch");
      for (double at = 0; at < t; at += 1 / 30.0) body.step(at, {&mood, &read_mood});
      body.step(t, {&mood, &read_mood});
      pitch[i] = body.dof(chest);
      strut_weight[i] = body.weight(strut);
      shuffle_weight[i] = body.weight(shuffle);
    }
    // Weights: the mood clamped, the strut's rising, the shuffle's falling.
    for (int i = 0; i < 5; ++i) {
      EXPECT_NEAR(strut_weight[i], std::max(kMoods[i], 0.0), 1e-6);
      EXPECT_NEAR(shuffle_weight[i], std::max(-kMoods[i], 0.0), 1e-6);
    }
    // The strut holds the chest up, the shuffle slumps it (examples/mocap/make_walks.py).
    EXPECT_LT(pitch[4], pitch[2] - 1);
    EXPECT_GT(pitch[0], pitch[2] + 1);
    // Half a mood is half of the style over half of the walk: continuously variable.
    EXPECT_NEAR(pitch[3], (pitch[2] + pitch[4]) / 2, 1e-3);
    EXPECT_NEAR(pitch[1], (pitch[2] + pitch[0]) / 2, 1e-3);
  }
}

}  // namespace
}  // namespace improv::anim
