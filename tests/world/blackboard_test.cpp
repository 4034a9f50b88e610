// The blackboard ("Coordination Of Multiple Actors", figure 4): the behaviour state of the whole
// cast. What minds write in a step is held pending, and becomes everyone's at once when the step
// commits, in the order it was written, so the later write wins; until then a mind reads its own
// pending writes and nobody else's (docs/ARCHITECTURE.md, "The update cycle"). Writes come in as
// minds make them, through the stage's mind::Environment.

#include "world/blackboard.h"

#include <gtest/gtest.h>

#include "test_stage.h"

namespace improv::world {
namespace {

using test_stage::stage_text;

const char* kCast = R"(
define PLACE "center" at 0 0 0
define GROUP "Hands" of actions { "still" "wave" }
define ACTION "still" { } define ACTION "wave" { "effort" is .7 is "friendly" }
define GROUP "Plans" of scripts { "rest" "work" }
define SCRIPT "rest" { { wait 100 seconds } } define SCRIPT "work" { "completed" is false }
define ACTOR "A" { "n" is 0 "mood" is "calm" "room" is center "sympathy toward" "B" is .2 }
define ACTOR "B" { "n" is 0 is "tall" }
define ACTOR "C" { "n" is 0 }
)";

mind::Value number(double n) { return mind::Value::of(n); }

TEST(Blackboard, HoldsWhatTheDeclarationsGiveFromTheStart) {
  auto s = stage_text(kCast);
  ASSERT_TRUE(s->scene) << s->errors();
  const lang::Scene& scene = *s->scene;
  Blackboard board(scene);
  auto of = [&](lang::ObjectRef owner, std::string_view name, lang::ObjectRef argument = {}) {
    return board.property({owner, scene.names.find(name), argument});
  };
  const lang::ObjectRef a{lang::ObjectKind::actor, s->actor("A")};
  const lang::ObjectRef b{lang::ObjectKind::actor, s->actor("B")};
  EXPECT_EQ(of(a, "n"), number(0));
  EXPECT_EQ(of(a, "mood"), mind::Value::of(scene.names.find("calm")));
  EXPECT_EQ(of(a, "room"),
            mind::Value::of(lang::ObjectRef{lang::ObjectKind::place, s->place("center")}));
  EXPECT_EQ(of(a, "sympathy toward", b), number(.2));
  EXPECT_EQ(of(a, "sympathy toward").kind, mind::Value::Kind::nothing);  // another property
  EXPECT_EQ(of(b, "tall"), number(1));
  EXPECT_EQ(of({lang::ObjectKind::action, s->action("wave")}, "effort"), number(.7));
  EXPECT_EQ(of({lang::ObjectKind::action, s->action("wave")}, "friendly"), number(1));
  EXPECT_EQ(of({lang::ObjectKind::script, s->script("work")}, "completed"), number(0));
  // Every action group starts at its rest action; no script runs before the minds start.
  lang::Id hands = scene.actions[s->action("wave")].group;
  EXPECT_EQ(board.selection(a.id, hands).action, s->action("still"));
  EXPECT_EQ(board.running_script(a.id, scene.scripts[s->script("rest")].group), lang::kNoId);
}

TEST(Blackboard, AWriteIsStagedAndCommittedAtTheEndOfTheStep) {
  auto s = stage_text(kCast);
  ASSERT_TRUE(s->scene) << s->errors();
  Stage& stage = *s->stage;
  const lang::Id a = s->actor("A");
  const mind::PropertyKey n = s->key("A", "n");
  stage.set_property(n, number(1), a);
  EXPECT_EQ(stage.blackboard().property(n), number(0));
  ASSERT_NE(stage.blackboard().pending(n, a), nullptr);
  EXPECT_EQ(*stage.blackboard().pending(n, a), number(1));
  EXPECT_TRUE(stage.blackboard().wrote(a));
  stage.step();
  EXPECT_EQ(stage.blackboard().property(n), number(1));
  EXPECT_EQ(stage.blackboard().pending(n, a), nullptr);
  EXPECT_FALSE(stage.blackboard().wrote(a));
}

TEST(Blackboard, TheLaterWriteInAStepWins) {
  for (bool b_last : {true, false}) {
    auto s = stage_text(kCast);
    ASSERT_TRUE(s->scene) << s->errors();
    Stage& stage = *s->stage;
    const mind::PropertyKey n = s->key("C", "n");
    const lang::Id first = b_last ? s->actor("A") : s->actor("B");
    const lang::Id last = b_last ? s->actor("B") : s->actor("A");
    stage.set_property(n, number(first + 10), first);
    stage.set_property(n, number(last + 10), last);
    stage.step();
    EXPECT_EQ(stage.blackboard().property(n), number(last + 10)) << "B last: " << b_last;
  }
}

TEST(Blackboard, AnActorsLaterWriteReplacesItsEarlierOneAtOnce) {
  auto s = stage_text(kCast);
  ASSERT_TRUE(s->scene) << s->errors();
  Stage& stage = *s->stage;
  const lang::Id a = s->actor("A");
  const mind::PropertyKey n = s->key("A", "n");
  stage.set_property(n, number(1), a);
  stage.set_property(n, number(2), a);
  EXPECT_EQ(stage.property(n, a), number(2));
  stage.step();
  EXPECT_EQ(stage.blackboard().property(n), number(2));
}

TEST(Blackboard, AMindSeesItsOwnStagedWritesAndNobodyElsesBeforeTheCommit) {
  auto s = stage_text(kCast);
  ASSERT_TRUE(s->scene) << s->errors();
  Stage& stage = *s->stage;
  const lang::Id a = s->actor("A"), b = s->actor("B"), c = s->actor("C");
  const mind::PropertyKey n = s->key("C", "n");
  stage.set_property(n, number(1), a);
  stage.set_property(n, number(2), b);
  EXPECT_EQ(stage.property(n, a), number(1));
  EXPECT_EQ(stage.property(n, b), number(2));
  EXPECT_EQ(stage.property(n, c), number(0));  // C's own property, written by others
  EXPECT_EQ(stage.property(n, lang::kNoId), number(0));
  EXPECT_EQ(stage.blackboard().pending(n, c), nullptr);
  // While a mind has writes pending, its reads go through them rather than the committed table.
  EXPECT_EQ(stage.table(a).slots, 0u);
  EXPECT_GT(stage.table(c).slots, 0u);
  stage.step();
  EXPECT_EQ(stage.property(n, a), number(2));
  EXPECT_EQ(stage.property(n, c), number(2));
  EXPECT_GT(stage.table(a).slots, 0u);
}

TEST(Blackboard, PropertiesWithAnArgumentAndNewNamesAreKeptBesideTheTable) {
  auto s = stage_text(kCast);
  ASSERT_TRUE(s->scene) << s->errors();
  Stage& stage = *s->stage;
  const lang::Id a = s->actor("A");
  const lang::ObjectRef owner{lang::ObjectKind::actor, a};
  const Symbol sympathy = s->scene->names.find("sympathy toward");
  const mind::PropertyKey toward_b{owner, sympathy, {lang::ObjectKind::actor, s->actor("B")}};
  const mind::PropertyKey toward_c{owner, sympathy, {lang::ObjectKind::actor, s->actor("C")}};
  stage.set_property(toward_c, number(.9), a);
  // A name the scene did not have when the stage was built, as a directive brings one.
  const mind::PropertyKey fresh{owner, s->scene->names.intern("brand new"), {}};
  stage.set_property(fresh, number(5), a);
  stage.step();
  EXPECT_EQ(stage.blackboard().property(toward_b), number(.2));
  EXPECT_EQ(stage.blackboard().property(toward_c), number(.9));
  EXPECT_EQ(stage.blackboard().property(fresh), number(5));
  EXPECT_EQ(stage.blackboard().table().find(owner, s->scene->slot_of(fresh.name)), nullptr);
}

TEST(Blackboard, TheRunningScriptAndTheSelectedActionChangeAtTheCommit) {
  auto s = stage_text(kCast);
  ASSERT_TRUE(s->scene) << s->errors();
  Stage& stage = *s->stage;
  const lang::Scene& scene = *s->scene;
  const lang::Id c = s->actor("C");
  const lang::Id plans = scene.scripts[s->script("work")].group;
  const lang::Id hands = scene.actions[s->action("wave")].group;
  s->run_until(0.5);
  ASSERT_EQ(stage.running_script(c, plans), s->script("rest"));  // the group's first, since 0
  stage.publish_script(c, plans, s->script("work"));
  stage.select_action(c, s->action("wave"), std::nullopt);
  EXPECT_EQ(stage.running_script(c, plans), s->script("rest"));
  EXPECT_EQ(stage.blackboard().selection(c, hands).action, s->action("still"));
  stage.step();
  EXPECT_EQ(stage.running_script(c, plans), s->script("work"));
  EXPECT_EQ(stage.blackboard().selection(c, hands).action, s->action("wave"));
  EXPECT_DOUBLE_EQ(stage.blackboard().selection(c, hands).time, 0.5);
}

}  // namespace
}  // namespace improv::world
