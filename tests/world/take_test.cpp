// Holding props (docs/LANGUAGE.md §8.9, "The object agrees to be picked up"): `take` is a
// compare-and-set on the prop's holder, settled at the step's commit, first come first served;
// the refused actor's script branches; `drop` frees the prop; the seam for a network arbiter.

#include <gtest/gtest.h>

#include <algorithm>

#include "test_stage.h"
#include "world/arbiter.h"

namespace improv::world {
namespace {

using test_stage::stage_text;

// Two waiters who reach for the tray at the same moment; the refused one sulks (a script of the
// same group: the branch).
const char* const kTwoWaiters = R"(
define GROUP "Work" of scripts { "Idle" "Grab" "Sulk" }
define SCRIPT "Idle" { }
define SCRIPT "Grab"
{
  { take "Tray" otherwise { do "Sulk" } }
  { set my "got it" to true }
}
define SCRIPT "Sulk" { { set my "sulked" to true } }
define ACTOR "Otto" { starts with { "Grab" } }
define ACTOR "Izzy" { starts with { "Grab" } }
define PROP "Tray" { }
)";

TEST(Take, TwoActorsTakingOneTrayInOneStepExactlyOneHoldsIt) {
  auto s = stage_text(kTwoWaiters);
  ASSERT_TRUE(s->scene) << s->errors();
  s->run_until(0.1);
  // Asked in the same step, settled at its commit in cast order: Otto first.
  EXPECT_EQ(s->find({"\"event\":\"take\""}),
            (std::vector<std::string>{
                R"({"t":0,"actor":"Otto","event":"take","prop":"Tray","granted":true})",
                R"({"t":0,"actor":"Izzy","event":"take","prop":"Tray","granted":false})"}));
  const lang::Id tray = s->actor("Tray"), otto = s->actor("Otto");
  EXPECT_EQ(s->stage->blackboard().holder(tray), otto);
  EXPECT_EQ(s->property("Tray", "holder"),
            mind::Value::of(lang::ObjectRef{lang::ObjectKind::actor, otto}));
  // Otto's clause went on once granted; Izzy's script branched to "Sulk".
  EXPECT_EQ(s->property("Otto", "got it").as_number(), 1);
  EXPECT_EQ(s->property("Otto", "sulked").as_number(), 0);
  EXPECT_EQ(s->property("Izzy", "got it").as_number(), 0);
  EXPECT_EQ(s->property("Izzy", "sulked").as_number(), 1);
  EXPECT_EQ(s->find({"Izzy", "script.start", "Sulk"}).size(), 1u);
}

TEST(Take, TheClauseHoldsUntilTheTrayAnswers) {
  auto s = stage_text(kTwoWaiters);
  ASSERT_TRUE(s->scene) << s->errors();
  // Answered at time 0's commit; the clause goes on at the next step, not before.
  EXPECT_EQ(s->property("Otto", "got it").as_number(), 0);
  s->stage->step();
  EXPECT_EQ(s->property("Otto", "got it").as_number(), 1);
  EXPECT_EQ(s->find({"Otto", "property.set", "got it"}).size(), 1u);
  EXPECT_EQ(test_stage::time_of(s->find({"Otto", "property.set", "got it"})[0]), 1.0 / 60);
}

TEST(Take, AfterADropAnotherTakesAndOtherwiseMayWaitAndRepeat) {
  auto s = stage_text(R"(
define SCRIPT "Carry"
{
  { take "Tray" }
  { wait 1 second }
  { drop "Tray" }
}
define SCRIPT "Try"
{
  { wait .5 seconds }
  { take "Tray" otherwise { wait until { "Tray" is not held } repeat } }
  { set my "got it" to true }
}
define ACTOR "Otto" { starts with { "Carry" } }
define ACTOR "Izzy" { starts with { "Try" } }
define PROP "Tray" { }
)");
  ASSERT_TRUE(s->scene) << s->errors();
  s->run_until(3);
  std::vector<std::string> events;
  for (const std::string& line : s->trace.lines) {
    if (line.find("\"event\":\"take\"") != std::string::npos ||
        line.find("\"event\":\"drop\"") != std::string::npos) {
      events.push_back(line);
    }
  }
  ASSERT_EQ(events.size(), 4u) << ::testing::PrintToString(events);
  EXPECT_EQ(events[0], R"({"t":0,"actor":"Otto","event":"take","prop":"Tray","granted":true})");
  EXPECT_EQ(events[1], R"({"t":0.5,"actor":"Izzy","event":"take","prop":"Tray","granted":false})");
  EXPECT_NE(events[2].find(R"("actor":"Otto","event":"drop","prop":"Tray"})"), std::string::npos);
  EXPECT_NE(events[3].find(R"("actor":"Izzy","event":"take","prop":"Tray","granted":true})"),
            std::string::npos);
  // Otto dropped it after his second; Izzy saw it free the step after, waited her .5 s again.
  const double dropped = test_stage::time_of(events[2]);
  EXPECT_NEAR(dropped, 1 + 1.0 / 60, 1e-9);
  EXPECT_NEAR(test_stage::time_of(events[3]), dropped + 1.0 / 60 + 0.5, 1e-9);
  EXPECT_EQ(s->stage->blackboard().holder(s->actor("Tray")), s->actor("Izzy"));
  EXPECT_EQ(s->property("Izzy", "got it").as_number(), 1);
}

TEST(Take, ADropAndATakeInOneStepFreeTheTrayFirst) {
  auto s = stage_text(R"(
define SCRIPT "Hand over" { { take "Tray" } { wait 1 second } { drop "Tray" } }
define SCRIPT "Reach" { { wait until { "Tray" is held } } { wait 1 second } { take "Tray" } }
define ACTOR "Izzy" { starts with { "Reach" } }
define ACTOR "Otto" { starts with { "Hand over" } }
define PROP "Tray" { }
)");
  ASSERT_TRUE(s->scene) << s->errors();
  s->run_until(3);
  // Izzy (first in the cast) asks in the step Otto drops: the drop is in before the answer.
  const auto granted = s->find({"Izzy", "\"event\":\"take\"", "\"granted\":true"});
  ASSERT_EQ(granted.size(), 1u) << ::testing::PrintToString(s->trace.lines);
  EXPECT_EQ(test_stage::time_of(granted[0]),
            test_stage::time_of(s->find({"Otto", "\"event\":\"drop\""}).at(0)));
}

TEST(Take, TakingWhatOneHoldsIsGrantedAtOnce) {
  auto s = stage_text(R"(
define SCRIPT "Twice" { { take "Tray" } { take "Tray" set my "n" to 1 } }
define ACTOR "Otto" { starts with { "Twice" } }
define PROP "Tray" { }
)");
  ASSERT_TRUE(s->scene) << s->errors();
  s->stage->step();
  const auto takes = s->find({"\"event\":\"take\"", "\"granted\":true"});
  ASSERT_EQ(takes.size(), 2u);
  EXPECT_EQ(test_stage::time_of(takes[1]), 1.0 / 60);  // no wait for a commit
  EXPECT_EQ(s->property("Otto", "n").as_number(), 1);
}

TEST(Take, DroppingWhatOneDoesNotHoldIsAWarningAndNothingElse) {
  auto s = stage_text(R"(
define ACTOR "Otto" { starts with { drop "Tray" } }
define PROP "Tray" { }
)");
  ASSERT_TRUE(s->scene) << s->errors();
  EXPECT_EQ(
      s->find({"drop"}),
      (std::vector<std::string>{
          R"({"t":0,"actor":"Otto","event":"warning","message":"\"Tray\" is not held by this actor, so it cannot drop it"})"}));
}

TEST(Take, ConditionsAndRulesSeeTheHolder) {
  auto s = stage_text(R"(
define GROUP "Work" of scripts { "Idle" "Grab" }
define SCRIPT "Idle" { }
define SCRIPT "Grab" { { take "Tray" } }
define SCRIPT "Watch"
{
  { wait until { "Tray" is held by "Otto" and not ("Tray" is held by me) } }
  { set my "saw" to "holder" of "Tray" }
  { choose from { "Otto" "Elli" } based on "holds the tray" }
}
define DECISION_RULE "holds the tray" { factor { "holder" of "Tray" equals it } }
define ACTOR "Otto" { starts with { "Grab" } }
define ACTOR "Elli" { uses { "Watch" } starts with { "Watch" } }
define PROP "Tray" { }
)");
  ASSERT_TRUE(s->scene) << s->errors();
  s->run_until(0.1);
  EXPECT_EQ(s->property("Elli", "saw"),
            mind::Value::of(lang::ObjectRef{lang::ObjectKind::actor, s->actor("Otto")}));
  const auto choice = s->find({"Elli", "\"event\":\"choice\""});
  ASSERT_EQ(choice.size(), 1u);
  EXPECT_NE(choice[0].find(R"("weights":[1,0],"picked":"Otto")"), std::string::npos) << choice[0];
}

TEST(Take, TheSameSeedGivesTheSameTrace) {
  std::vector<std::string> traces[2];
  for (auto& trace : traces) {
    SourceSet sources;
    Diagnostics diagnostics;
    auto scene =
        lang::load_scene({IMPROV_SOURCE_DIR "/examples/tray.improv"}, sources, diagnostics);
    ASSERT_TRUE(scene) << diagnostics.render(sources);
    Stage stage(*scene, {60, 7, true});
    test_stage::Lines lines;
    stage.observe(&lines);
    stage.start();
    for (int i = 0; i < 60 * 20; ++i) stage.step();
    trace = lines.lines;
  }
  EXPECT_EQ(traces[0], traces[1]);
  // The example: both reach at once, one is refused, and takes the tray once it is put down.
  std::vector<std::string> takes;
  for (const std::string& line : traces[0]) {
    if (line.find("\"event\":\"take\"") != std::string::npos) takes.push_back(line);
  }
  ASSERT_EQ(takes.size(), 3u) << ::testing::PrintToString(traces[0]);
  EXPECT_NE(takes[0].find(R"("actor":"Otto","event":"take","prop":"Tray","granted":true)"),
            std::string::npos);
  EXPECT_NE(takes[1].find(R"("actor":"Izzy","event":"take","prop":"Tray","granted":false)"),
            std::string::npos);
  EXPECT_EQ(test_stage::time_of(takes[0]), test_stage::time_of(takes[1]));
  EXPECT_NE(takes[2].find(R"("actor":"Izzy","event":"take","prop":"Tray","granted":true)"),
            std::string::npos);
}

// A stand-in for a network arbiter: it is given each step's takes and answers when told.
class LaterArbiter final : public Arbiter {
 public:
  std::vector<TakeRequest> asked;
  void requested(Stage&, std::span<const TakeRequest> requests) override {
    asked.insert(asked.end(), requests.begin(), requests.end());
  }
};

TEST(Take, AnArbiterAnswersLaterAndTheStageAppliesItAtTheNextCommit) {
  auto s = stage_text(R"(
define SCRIPT "Grab" { { wait 1 second } { take "Tray" otherwise { set my "refused" to true } } { set my "done" to true } }
define ACTOR "Otto" { starts with { "Grab" } }
define ACTOR "Izzy" { starts with { "Grab" } }
define PROP "Tray" { }
)");
  ASSERT_TRUE(s->scene) << s->errors();
  LaterArbiter arbiter;
  s->stage->arbitrate_with(&arbiter);
  s->run_until(1);
  const lang::Id otto = s->actor("Otto"), izzy = s->actor("Izzy"), tray = s->actor("Tray");
  ASSERT_EQ(arbiter.asked.size(), 2u);
  EXPECT_EQ(arbiter.asked[0].actor, otto);
  EXPECT_EQ(arbiter.asked[0].prop, tray);
  EXPECT_EQ(arbiter.asked[1].actor, izzy);
  EXPECT_TRUE(s->find({"\"event\":\"take\""}).empty());  // nobody has answered
  for (int i = 0; i < 5; ++i) s->stage->step();
  EXPECT_EQ(s->property("Otto", "done").as_number(), 0);  // still holding for the answer
  // The other node's arbiter gave it to Izzy.
  s->stage->answer_take(tray, izzy, true);
  s->stage->answer_take(tray, otto, false);
  s->stage->step();
  EXPECT_EQ(s->stage->blackboard().holder(tray), izzy);
  const auto& committed = s->stage->committed();
  const auto held = std::find_if(committed.begin(), committed.end(), [](const Change& c) {
    return std::holds_alternative<HolderChange>(c);
  });
  ASSERT_NE(held, committed.end());
  EXPECT_EQ(std::get<HolderChange>(*held).holder, izzy);
  EXPECT_EQ(std::get<HolderChange>(*held).by, lang::kNoId);  // the arbiter's, not to send on
  EXPECT_EQ(s->find({"\"event\":\"take\""}).size(), 2u);
  s->stage->step();
  EXPECT_EQ(s->property("Izzy", "done").as_number(), 1);
  EXPECT_EQ(s->property("Otto", "refused").as_number(), 1);
  EXPECT_EQ(s->property("Otto", "done").as_number(), 1);
}

TEST(Take, AHolderChangeFromElsewhereAppliesAtTheNextStep) {
  auto s = stage_text(R"(
define SCRIPT "Grab" { { wait until { "Tray" is held } } { take "Tray" otherwise { set my "refused" to true } } }
define ACTOR "Otto" { starts with { "Grab" } }
define ACTOR "Izzy" { }
define PROP "Tray" { }
)");
  ASSERT_TRUE(s->scene) << s->errors();
  const lang::Id izzy = s->actor("Izzy"), tray = s->actor("Tray");
  s->stage->apply_remote(HolderChange{tray, izzy, 0, lang::kNoId});
  s->stage->step();
  EXPECT_EQ(s->stage->blackboard().holder(tray), izzy);
  s->run_until(0.2);
  EXPECT_EQ(s->find({"Otto", "\"event\":\"take\"", "\"granted\":false"}).size(), 1u);
  EXPECT_EQ(s->property("Otto", "refused").as_number(), 1);
  s->stage->apply_remote(HolderChange{tray, lang::kNoId, 0.2, lang::kNoId});
  s->stage->step();
  EXPECT_EQ(s->stage->blackboard().holder(tray), lang::kNoId);
  EXPECT_EQ(s->property("Tray", "holder").kind, mind::Value::Kind::nothing);
}

}  // namespace
}  // namespace improv::world
