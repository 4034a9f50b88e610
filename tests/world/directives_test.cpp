// Directives compiled one at a time for a long-running stage (world::DirectiveCompiler): a
// server sent directives for months keeps none of them once they have run.

#include "world/directives.h"

#include <gtest/gtest.h>

#include "lang/loader.h"

namespace improv::world {
namespace {

struct Loaded {
  SourceSet sources;
  Diagnostics diagnostics;
  std::optional<lang::Scene> scene;
  explicit Loaded(const std::string& text) {
    scene = lang::load_scene_text({{"scene.improv", text}}, sources, diagnostics);
  }
};

constexpr const char* kScene =
    "define ACTION \"Nod\" { HEAD 0:10 0 0 { N0 0 0 } }\n"
    "define ACTOR \"Z\" { \"mood\" is .5 }";

bool same(const lang::Scene::Extent& a, const lang::Scene::Extent& b) {
  return a.commands == b.commands && a.conditions == b.conditions && a.choices == b.choices &&
         a.names == b.names && a.property_slots == b.property_slots;
}

TEST(DirectiveCompiler, ADirectiveThatFailsLeavesNothingInTheScene) {
  Loaded loaded(kScene);
  ASSERT_TRUE(loaded.scene) << loaded.diagnostics.render(loaded.sources);
  const lang::Scene::Extent before = loaded.scene->extent();
  DirectiveCompiler compiler(*loaded.scene);
  for (std::string bad : {R"(Z "Nodd")", R"(Z set my "brand new" to "never" +)", R"(Nobody "Nod")",
                          R"(Z choose from { "Nod" "Nope" })"}) {
    SourceSet sources;
    Diagnostics diagnostics;
    EXPECT_FALSE(compiler.compile(bad, 0, sources, diagnostics)) << bad;
    EXPECT_TRUE(same(loaded.scene->extent(), before)) << bad;
  }
  EXPECT_FALSE(loaded.scene->names.find("brand new").valid());
}

TEST(DirectiveCompiler, AppliedDirectivesAreForgottenAndWithdrawnOnesLeaveNoNames) {
  Loaded loaded(kScene);
  ASSERT_TRUE(loaded.scene);
  const lang::Scene::Extent before = loaded.scene->extent();
  DirectiveCompiler compiler(*loaded.scene);
  Stage stage(*loaded.scene, {60, 0, true});
  stage.start();
  for (int i = 0; i < 1000; ++i) {
    SourceSet sources;
    Diagnostics diagnostics;
    auto d = compiler.compile(R"(Z choose from { "Nod" } set my "mood" to my "mood" / 2)",
                              stage.time(), sources, diagnostics);
    ASSERT_TRUE(d) << diagnostics.render(sources);
    stage.direct(*d);
    stage.step();
    ASSERT_FALSE(stage.directing());
    compiler.forget();
    EXPECT_EQ(loaded.scene->extent().commands, before.commands);
    EXPECT_EQ(loaded.scene->extent().choices, before.choices);
  }
  // A new name that a directive the stage ran brings stays: the blackboard may hold it.
  SourceSet sources;
  Diagnostics diagnostics;
  auto said = compiler.compile(R"(Z set my "new" to "words")", stage.time(), sources, diagnostics);
  ASSERT_TRUE(said);
  stage.direct(*said);
  stage.step();
  compiler.forget();
  EXPECT_TRUE(loaded.scene->names.find("words").valid());
  EXPECT_EQ(
      stage.property({{lang::ObjectKind::actor, 0}, loaded.scene->names.find("new"), {}}, kNoId)
          .kind,
      Value::Kind::text);
  // One withdrawn before it runs leaves no name behind.
  auto refused = compiler.compile(R"(Z say "never said")", stage.time(), sources, diagnostics);
  ASSERT_TRUE(refused);
  compiler.withdraw();
  EXPECT_FALSE(loaded.scene->names.find("never said").valid());
}

TEST(DirectiveCompiler, NewNamesAreBoundedSoMemoryIs) {
  Loaded loaded(kScene);
  ASSERT_TRUE(loaded.scene);
  DirectiveCompiler compiler(*loaded.scene);
  // Distinct 15,000-byte texts, every one a new name: past 16 MiB of them, refused.
  int accepted = 0, refused = 0;
  std::string text(15000, 'a');
  for (int i = 0; i < 1200; ++i) {
    std::string number = std::to_string(i);
    text.replace(0, number.size(), number);
    SourceSet sources;
    Diagnostics diagnostics;
    auto d = compiler.compile("Z say \"" + text + "\"", 0, sources, diagnostics);
    if (d) {
      ++accepted;
    } else {
      ++refused;
      EXPECT_NE(diagnostics.render(sources).find("16 MiB"), std::string::npos);
    }
    compiler.forget();
  }
  EXPECT_GT(accepted, 1000);
  EXPECT_GT(refused, 50);
  // What the scene names still goes.
  SourceSet sources;
  Diagnostics diagnostics;
  EXPECT_TRUE(compiler.compile(R"(Z "Nod")", 0, sources, diagnostics));
}

}  // namespace
}  // namespace improv::world
