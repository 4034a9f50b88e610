// Live reload (docs/ARCHITECTURE.md, "Live reload"): a stage of a scene loaded again takes over a
// running one, keeping the state of everything that keeps its name.

#include <gtest/gtest.h>

#include <filesystem>

#include "io/motion_files.h"
#include "lang/loader.h"
#include "lang/renaming.h"
#include "lang/resolver.h"
#include "test_stage.h"
#include "world/stage.h"
#include "world/trace.h"

namespace improv::world {
namespace {

namespace fs = std::filesystem;

using test_stage::Lines;

// A scene as loaded, with its stage (not started), which another can take over.
struct Loaded {
  SourceSet sources;
  Diagnostics diagnostics;
  std::optional<lang::Scene> scene;
  std::unique_ptr<Stage> stage;
};

std::unique_ptr<Loaded> finish(std::unique_ptr<Loaded> l) {
  EXPECT_TRUE(l->scene) << l->diagnostics.render(l->sources);
  if (l->scene) l->stage = std::make_unique<Stage>(*l->scene, StageOptions{60, 7, true});
  return l;
}
std::unique_ptr<Loaded> load_text(const std::string& text) {
  auto l = std::make_unique<Loaded>();
  l->scene = lang::load_scene_text({{"scene.improv", text}}, l->sources, l->diagnostics);
  return finish(std::move(l));
}
std::unique_ptr<Loaded> load_file(const fs::path& path) {
  auto l = std::make_unique<Loaded>();
  io::MotionFiles motion(l->sources);  // as the improv program reads them (walk-styles' walks)
  l->scene = lang::load_scene({path.string()}, l->sources, l->diagnostics, nullptr, &motion);
  return finish(std::move(l));
}

// `next` (not started) takes over `now`'s stage; the lines of its scene.reload event.
void take_over(Loaded& now, Loaded& next) {
  const lang::Renaming names(*now.scene, *next.scene);
  next.stage->take_over(*now.stage, names);
}

void run_until(Stage& stage, double seconds) {
  while (stage.time() + 1e-9 < seconds) stage.step();
}

std::vector<std::string> with(const std::vector<std::string>& lines, std::string_view part) {
  std::vector<std::string> found;
  for (const std::string& l : lines) {
    if (l.find(part) != std::string::npos) found.push_back(l);
  }
  return found;
}

std::vector<std::string> without(std::vector<std::string> lines, std::string_view part) {
  std::erase_if(lines, [&](const std::string& l) { return l.find(part) != std::string::npos; });
  return lines;
}

float dof(const Stage& stage, lang::Id actor, std::string_view name) {
  const anim::Body* body = stage.body(actor);
  for (std::size_t d = 0; d < body->dof_count(); ++d) {
    if (body->dof_name(d) == name) return body->dof(d);
  }
  ADD_FAILURE() << "no DOF " << name;
  return 0;
}

// A scene reloaded as it was changes nothing: on every bundled example, the trace of 12 s with a
// reload at 5 s is the trace of 12 s without it, but for the reload's own line — every choice,
// wait, walk and action done at the same step.
TEST(Reload, TheSameSceneReloadedGoesOnAsIfNothingHappened) {
  int examples = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(IMPROV_SOURCE_DIR) / "examples")) {
    if (entry.path().extension() != ".improv") continue;
    SCOPED_TRACE(entry.path().filename().string());
    ++examples;
    auto straight = load_file(entry.path());
    Lines all;
    straight->stage->observe(&all);
    straight->stage->start();
    run_until(*straight->stage, 12);

    auto first = load_file(entry.path());
    Lines reloaded;
    first->stage->observe(&reloaded);
    first->stage->start();
    run_until(*first->stage, 5);
    auto second = load_file(entry.path());
    take_over(*first, *second);
    first.reset();  // nothing of the old stage is needed once the new one took over
    run_until(*second->stage, 12);
    EXPECT_EQ(with(reloaded.lines, "\"event\":\"scene.reload\"").size(), 1u);
    EXPECT_EQ(without(reloaded.lines, "\"event\":\"scene.reload\""), all.lines);
  }
  EXPECT_GE(examples, 8);
}

constexpr const char* kScene = R"(
define GROUP "Arms" of actions { "Rest" "Wave" }
define ACTION "Rest" { }
define ACTION "Wave" { R_UP_ARM 0 0 -20:20 { 0 0 sin(t) } }
define GROUP "Life" of scripts { "Count" }
define SCRIPT "Count"
{
  { set my "count" to my "count" + 1 }
  { "Wave" }
  { wait 4 seconds }
  { set my "waved" to 1 }
  { wait 100 seconds }
}
define ACTOR "Otto" { "count" is 0 "mood" is "calm" }
define ACTOR "Izzy" { }
)";

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// Properties, the running clause and its wait, and the selection carry over; what was added
// starts, what was removed is said to be gone.
TEST(Reload, PropertiesClausesAndSelectionsCarryOver) {
  auto first = load_text(kScene);
  Lines lines;
  first->stage->observe(&lines);
  first->stage->start();
  run_until(*first->stage, 2);  // Otto counted once, waves, and waits until t = 4
  // Izzy leaves; Gregor comes; the declared count changes (the running value stays).
  std::string text = replaced(kScene, "define ACTOR \"Izzy\" { }", "define ACTOR \"Gregor\" { }");
  text = replaced(text, "\"count\" is 0", "\"count\" is 10");
  auto second = load_text(text);
  take_over(*first, *second);
  const lang::Scene& scene = *second->scene;
  const lang::Id otto = scene.actor_named("Otto");
  const Stage& stage = *second->stage;
  auto property = [&](std::string_view name) {
    return stage.property({{lang::ObjectKind::actor, otto}, scene.names.find(name), {}}, kNoId);
  };
  EXPECT_EQ(property("count").as_number(), 1);  // not counted again, not the new 10
  EXPECT_EQ(scene.names.text(Symbol{property("mood").text_id}), "calm");
  const std::vector<std::string> reload = with(lines.lines, "scene.reload");
  ASSERT_EQ(reload.size(), 1u);
  EXPECT_NE(reload[0].find(R"("added":[{"kind":"actor","name":"Gregor"}])"), std::string::npos)
      << reload[0];
  EXPECT_NE(reload[0].find(R"("removed":[{"kind":"actor","name":"Izzy"}])"), std::string::npos)
      << reload[0];
  // The wait of the clause Otto is in ends when it would have: "waved" is set at t = 4, not
  // at 2 + 4.
  run_until(*second->stage, 3.9);
  EXPECT_EQ(property("waved").kind, mind::Value::Kind::nothing);
  run_until(*second->stage, 4.1);
  EXPECT_EQ(property("waved").as_number(), 1);
  EXPECT_EQ(property("count").as_number(), 1);
  // Gregor, new, started the scene's scripts as at time 0: counted once.
  const lang::Id gregor = scene.actor_named("Gregor");
  EXPECT_EQ(
      stage.property({{lang::ObjectKind::actor, gregor}, scene.names.find("count"), {}}, kNoId)
          .as_number(),
      1);
  // Otto still waves (his group's selection), wholly.
  lang::Id wave = kNoId;
  for (lang::Id a = 0; a < scene.actions.size(); ++a) {
    if (scene.names.text(scene.actions[a].name) == "Wave") wave = a;
  }
  EXPECT_FLOAT_EQ(stage.body(otto)->weight(wave), 1.0f);
}

// A changed action eases from the old pose to the new over Body::kReloadEase: no jump.
TEST(Reload, AChangedActionEasesFromTheOldPose) {
  const std::string before =
      replaced(kScene, "R_UP_ARM 0 0 -20:20 { 0 0 sin(t) }", "R_UP_ARM 30 0 0 { 0 0 0 }");
  const std::string after =
      replaced(kScene, "R_UP_ARM 0 0 -20:20 { 0 0 sin(t) }", "R_UP_ARM -40 0 0 { 0 0 0 }");
  auto first = load_text(before);
  first->stage->start();
  run_until(*first->stage, 2);
  const lang::Id otto = first->scene->actor_named("Otto");
  const float old_pose = dof(*first->stage, otto, "R_UP_ARM.pitch");
  EXPECT_NEAR(old_pose, 30, 1e-3);
  auto second = load_text(after);
  take_over(*first, *second);
  Stage& stage = *second->stage;
  float last = old_pose;
  const double start = stage.time();
  while (stage.time() < start + anim::Body::kReloadEase + 0.05) {
    stage.step();
    const float now = dof(stage, otto, "R_UP_ARM.pitch");
    EXPECT_LE(now, last + 1e-4);                     // always towards the new pose
    EXPECT_LE(last - now, 70 * 4 / 60.0 / 0.5 + 1);  // never faster than a smooth ease's peak
    last = now;
  }
  EXPECT_NEAR(last, -40, 1e-3);
}

// A script whose clause changed enters the changed clause afresh; one cut shorter than the clause
// it was in starts again; a removed script's group starts its first script.
TEST(Reload, ChangedAndRemovedScriptsStartWhereTheyCan) {
  auto first = load_text(kScene);
  Lines lines;
  first->stage->observe(&lines);
  first->stage->start();
  run_until(*first->stage, 5);  // Otto is in the last clause, waiting 100 s
  const std::string cut = replaced(kScene, "  { wait 100 seconds }\n", "");
  auto second = load_text(cut);
  take_over(*first, *second);
  const lang::Scene& scene = *second->scene;
  const lang::Id otto = scene.actor_named("Otto");
  auto count = [&] {
    return second->stage
        ->property({{lang::ObjectKind::actor, otto}, scene.names.find("count"), {}}, kNoId)
        .as_number();
  };
  // Past the script's new end: "Count" starts again, and counts.
  second->stage->step();
  EXPECT_EQ(count(), 2);
}

// The scene.reload event says which declarations changed, as the printer writes them: a number
// in an action and a script's new clause count; a comment, the layout and an unchanged
// declaration do not.
TEST(Reload, TheReloadSaysWhichDeclarationsChanged) {
  const std::string before = R"(define ACTION "Raise" { R_UP_ARM 30 0 0 { 0 0 0 } }
define ACTION "Nod" { HEAD 10 0 0 { 0 0 0 } }
define SCRIPT "Go" { { "Raise" } }
define ACTOR "Otto" { }
)";
  const std::string after = R"(-- Otto raises his arm higher now
define ACTION "Raise" { R_UP_ARM 45 0 0 { 0 0 0 } }
define ACTION "Nod"   {   HEAD 10 0 0 { 0 0 0 } }
define SCRIPT "Go" { { "Raise" } { "Nod" } }
define ACTOR "Otto" { }
define ACTOR "Izzy" { }
)";
  SourceSet old_sources, new_sources;
  Diagnostics diagnostics;
  lang::LoadedFiles was = lang::parse_texts({{"scene.improv", before}}, old_sources, diagnostics);
  lang::LoadedFiles now = lang::parse_texts({{"scene.improv", after}}, new_sources, diagnostics);
  lang::Scene from = lang::resolve(was.files, diagnostics);
  lang::Scene to = lang::resolve(now.files, diagnostics);
  ASSERT_FALSE(diagnostics.has_errors()) << diagnostics.render(new_sources);
  lang::Renaming names(from, to);
  EXPECT_TRUE(names.changed().empty());  // until asked
  names.note_changes(was, now);
  std::vector<std::string> changed;
  for (const auto& d : names.changed()) changed.push_back(std::string(d.kind) + " " + d.name);
  EXPECT_EQ(changed, (std::vector<std::string>{"action Raise", "script Go"}));
  ASSERT_EQ(names.added().size(), 1u);  // Izzy is added, not changed
  EXPECT_EQ(names.added()[0].name, "Izzy");

  // The trace's event lists them.
  Stage old_stage(from, StageOptions{60, 7, true});
  old_stage.start();
  Stage new_stage(to, StageOptions{60, 7, true});
  test_stage::Lines lines;
  old_stage.observe(&lines);
  new_stage.take_over(old_stage, names);
  const std::vector<std::string> reload = with(lines.lines, "scene.reload");
  ASSERT_EQ(reload.size(), 1u);
  EXPECT_NE(reload[0].find(R"("changed":[{"kind":"action","name":"Raise"},)"
                           R"({"kind":"script","name":"Go"}])"),
            std::string::npos)
      << reload[0];
}

}  // namespace
}  // namespace improv::world
