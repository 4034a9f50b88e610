// A stage that shows actors whose minds run on another stage (Stage::apply_remote, the ground
// of docs/NETWORK.md), without a network: the other stage's committed changes handed over by
// hand, step by step, as a body node receives them.

#include <gtest/gtest.h>

#include <set>

#include "lang/loader.h"
#include "world/stage.h"

namespace improv::world {
namespace {

struct Loaded {
  SourceSet sources;
  Diagnostics diagnostics;
  std::optional<lang::Scene> scene;
  explicit Loaded(const std::string& file) {
    scene = lang::load_scene({IMPROV_SOURCE_DIR "/examples/" + file}, sources, diagnostics);
  }
};

// Collects what each step commits, as a replicator does: the change, and for a group's latest
// selection of the step the instance the body gave it (Stage::instance_of is the latest's).
class Changes final : public Observer {
 public:
  std::vector<Change> changes;
  void on_event(const Stage&, const mind::Event&) override {}
  void on_step(const Stage& stage) override {
    const std::size_t first = changes.size();
    changes.insert(changes.end(), stage.committed().begin(), stage.committed().end());
    std::set<std::pair<Id, Id>> seen;
    for (std::size_t i = changes.size(); i-- > first;) {
      auto* selection = std::get_if<SelectionChange>(&changes[i]);
      if (selection && seen.emplace(selection->actor, selection->group).second) {
        selection->instance = stage.instance_of(selection->actor, selection->group);
      }
    }
  }
};

// A body is a pure function of its selections and the stage time: a stage that runs no minds
// and is given another's changes at the step they commit shows exactly the same poses, and its
// actors stand exactly where the other's do.
TEST(StageRemote, AStageWithoutMindsShowsThePosesOfTheStageWhoseChangesItIsGiven) {
  for (const char* file : {"joke.improv", "wander.improv"}) {
    Loaded a(file), b(file);
    ASSERT_TRUE(a.scene && b.scene) << file;
    Stage minds(*a.scene, {60, 5, true});
    StageOptions options{60, 5, true};
    options.minds_here.assign(b.scene->actors.size(), false);
    Stage bodies(*b.scene, options);
    Changes changes;
    minds.observe(&changes);
    minds.start();
    for (const Change& change : changes.changes) bodies.apply_remote(change);
    changes.changes.clear();
    bodies.start();
    std::size_t compared = 0;
    for (int step = 1; step <= 600; ++step) {
      minds.step();
      // Each step's changes reach the other stage before its own step of the same number.
      for (const Change& change : changes.changes) bodies.apply_remote(change);
      changes.changes.clear();
      bodies.step();
      for (lang::Id actor = 0; actor < a.scene->actors.size(); ++actor) {
        const anim::Body* x = minds.body(actor);
        const anim::Body* y = bodies.body(actor);
        if (!x) continue;
        ASSERT_TRUE(y);
        ASSERT_EQ(x->location(), y->location()) << file << " step " << step;
        for (std::size_t i = 0; i < x->dof_count(); ++i) {
          ++compared;
          ASSERT_EQ(x->dof(i), y->dof(i)) << file << " step " << step << " " << x->dof_name(i);
        }
      }
    }
    EXPECT_GT(compared, 0u);
  }
}

// A stage that joins late starts at the step due, at that step's time.
TEST(StageRemote, StartAtBeginsAtThatStepsTime) {
  Loaded a("joke.improv");
  ASSERT_TRUE(a.scene);
  StageOptions options{60, 5, true};
  options.minds_here.assign(a.scene->actors.size(), false);
  Stage stage(*a.scene, options);
  stage.start_at(180);
  EXPECT_EQ(stage.steps(), 180u);
  EXPECT_DOUBLE_EQ(stage.time(), 3.0);
  stage.step();
  EXPECT_EQ(stage.steps(), 181u);
  EXPECT_DOUBLE_EQ(stage.time(), 181.0 / 60);
}

}  // namespace
}  // namespace improv::world
