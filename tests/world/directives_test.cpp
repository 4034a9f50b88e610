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

TEST(Directives, EachLineIsATimeAnActorAndTheCommandsItRunsAsThatActor) {
  Loaded loaded(kScene);
  ASSERT_TRUE(loaded.scene) << loaded.diagnostics.render(loaded.sources);
  auto directives = parse_directives("d.txt",
                                     "-- a comment, and a blank line\n\n"
                                     "2.5 Z \"Nod\"\n"
                                     ".5 \"Z\" set my \"mood\" to .3 \"Nod\"\n",
                                     *loaded.scene, loaded.sources, loaded.diagnostics);
  ASSERT_TRUE(directives) << loaded.diagnostics.render(loaded.sources);
  ASSERT_EQ(directives->size(), 2u);  // in the file's order; the stage sorts them by time
  EXPECT_EQ((*directives)[0].time, 2.5);
  EXPECT_EQ((*directives)[0].actor, 0u);
  EXPECT_EQ((*directives)[0].clause.count, 1u);
  EXPECT_EQ((*directives)[1].time, .5);
  EXPECT_EQ((*directives)[1].clause.count, 2u);
  EXPECT_EQ(loaded.diagnostics.error_count(), 0);
}

TEST(Directives, EveryBrokenLineIsReportedAtItsLineAndColumnAndNoneIsReturned) {
  Loaded loaded(kScene);
  ASSERT_TRUE(loaded.scene);
  auto directives = parse_directives("d.txt",
                                     "1 Z \"Nod\"\n"
                                     "2 Z\n"
                                     "3 4 \"Nod\"\n"
                                     "4 Zed \"Nod\"\n"
                                     "5\n",
                                     *loaded.scene, loaded.sources, loaded.diagnostics);
  EXPECT_FALSE(directives);
  const std::string errors = loaded.diagnostics.render(loaded.sources);
  for (const char* error : {"d.txt:2:3: error: expected a command after the actor's name",
                            "d.txt:3:3: error: expected the name of the actor to direct",
                            "d.txt:4:3: error: unknown actor \"Zed\"; did you mean \"Z\"?",
                            "d.txt:5:1: error: expected the actor's name and a command"}) {
    EXPECT_NE(errors.find(error), std::string::npos) << error << " in:\n" << errors;
  }
  EXPECT_EQ(loaded.diagnostics.error_count(), 4);
}

TEST(Directives, ALineWithoutATimeAppliesWhenItIsGiven) {
  Loaded loaded(kScene);
  ASSERT_TRUE(loaded.scene);
  SourceSet sources;
  Diagnostics diagnostics;
  auto directive =
      parse_directive_line(R"("Z" set my "mood" to .9)", 7.25, *loaded.scene, sources, diagnostics);
  ASSERT_TRUE(directive) << diagnostics.render(sources);
  EXPECT_EQ(directive->time, 7.25);
  EXPECT_EQ(directive->actor, 0u);
  // A line with a time is not one: its number is no actor's name.
  EXPECT_FALSE(parse_directive_line(R"(2 Z "Nod")", 0, *loaded.scene, sources, diagnostics));
  EXPECT_NE(diagnostics.render(sources).find("<directive>:1:1: error: expected the name of the "
                                             "actor to direct"),
            std::string::npos)
      << diagnostics.render(sources);
}

TEST(Directives, WaitContinueAndRepeatAreRefusedSinceADirectiveRunsAtOnce) {
  Loaded loaded(kScene);
  ASSERT_TRUE(loaded.scene);
  for (const char* line :
       {R"(Z wait 2 seconds)", R"(Z "Nod" continue until { my "mood" })", R"(Z repeat)"}) {
    SourceSet sources;
    Diagnostics diagnostics;
    EXPECT_FALSE(parse_directive_line(line, 0, *loaded.scene, sources, diagnostics)) << line;
    EXPECT_NE(diagnostics.render(sources).find("belong inside a script"), std::string::npos)
        << line;
  }
}

}  // namespace
}  // namespace improv::world
