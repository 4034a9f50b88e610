// One actor's mind, the script runner of the paper's "Individual Scripts": clauses run in
// sequence, each held while a wait or continue in it holds; `repeat`, cues, speech, scripts
// and actions run for a while; what a script reads of its own writes; and the bound on a step's
// work (docs/LANGUAGE.md §8–§9). Each scene runs on a stage without bodies, and the test judges
// the trace and what the mind says it runs (Mind::running).

#include "mind/mind.h"

#include <gtest/gtest.h>

#include "../world/test_stage.h"

namespace improv::mind {
namespace {

using test_stage::stage_text;
using test_stage::time_of;

// The values of the `property.set` events of `property`, in order, with their times.
std::vector<std::pair<double, std::string>> sets_of(const test_stage::StagedScene& s,
                                                    const std::string& property) {
  std::vector<std::pair<double, std::string>> out;
  for (const std::string& line : s.find({"\"event\":\"property.set\""})) {
    if (line.find("\"property\":\"" + property + "\"") == std::string::npos) continue;
    auto at = line.find("\"value\":") + 8;
    out.emplace_back(time_of(line), line.substr(at, line.size() - 1 - at));
  }
  return out;
}

using Sets = std::vector<std::pair<double, std::string>>;

TEST(Mind, RunsTheClausesOfAScriptInOrderAndPassesClausesThatDoNotHoldInOneStep) {
  auto s = stage_text(
      "define SCRIPT \"s\" { { set my \"n\" to 1 } { set my \"n\" to 2 } { set my \"n\" to 3 } }\n"
      "define ACTOR \"Z\" { starts with { \"s\" } }");
  ASSERT_TRUE(s->scene) << s->errors();
  EXPECT_EQ(sets_of(*s, "n"), (Sets{{0, "1"}, {0, "2"}, {0, "3"}}));
  auto finished = s->find({"script.stop", "\"script\":\"s\"", "finished"});
  ASSERT_EQ(finished.size(), 1u);
  EXPECT_EQ(time_of(finished.front()), 0);
  s->run_until(0.1);
  EXPECT_EQ(s->property("Z", "n").as_number(), 3);
}

TEST(Mind, AClauseHoldsWhileItsWaitHoldsAndTheNextStartsInThatStep) {
  auto s = stage_text(
      "define SCRIPT \"s\" { { wait 1 second } { set my \"n\" to 1 } { continue for 0.5 seconds }"
      " { set my \"n\" to 2 } }\n"
      "define ACTOR \"Z\" { starts with { \"s\" } }");
  ASSERT_TRUE(s->scene) << s->errors();
  const Mind& mind = s->stage->mind(s->actor("Z"));
  ASSERT_EQ(mind.running_count(), 1u);
  s->run_until(0.5);
  EXPECT_EQ(mind.running(0).script, s->script("s"));
  EXPECT_EQ(mind.running(0).clause, 0u);
  s->run_until(1.25);
  EXPECT_EQ(mind.running(0).clause, 2u);
  s->run_until(2);
  EXPECT_EQ(sets_of(*s, "n"), (Sets{{1, "1"}, {1.5, "2"}}));
  EXPECT_EQ(mind.running(0).script, kNoId);  // finished; its group of its own idles
}

TEST(Mind, AClauseWithSeveralWaitsHoldsUntilTheLastOfThemEnds) {
  auto s = stage_text(
      "define SCRIPT \"s\" { { wait 2 seconds continue for 1 second } { set my \"n\" to 1 } }\n"
      "define ACTOR \"Z\" { starts with { \"s\" } }");
  ASSERT_TRUE(s->scene) << s->errors();
  s->run_until(3);
  EXPECT_EQ(sets_of(*s, "n"), (Sets{{2, "1"}}));
}

TEST(Mind, WaitUntilGoesOnOnceTheConditionIsAtLeastHalfTrue) {
  // `is greater than 1 to within 1`: .4 is w(.6) = .35 true, which holds the clause; .6 is
  // w(.4) = .65 true, which lets it go (LANGUAGE.md §8.2, §14.2).
  auto s = stage_text(
      "define SCRIPT \"s\" { { wait until { my \"x\" is greater than 1 to within 1 } }"
      " { set my \"passed\" to 1 } }\n"
      "define ACTOR \"Z\" { \"x\" is 0 starts with { \"s\" } }",
      "1 Z set my \"x\" to .4\n2 Z set my \"x\" to .6\n");
  ASSERT_TRUE(s->scene) << s->errors();
  s->run_until(3);
  EXPECT_EQ(sets_of(*s, "passed"), (Sets{{2, "1"}}));
}

TEST(Mind, RepeatGoesBackToTheFirstClause) {
  auto s = stage_text(
      "define SCRIPT \"s\" { { set my \"n\" to my \"n\" + 1 } { wait 1 second } { repeat } }\n"
      "define ACTOR \"Z\" { \"n\" is 0 starts with { \"s\" } }");
  ASSERT_TRUE(s->scene) << s->errors();
  s->run_until(2.5);
  EXPECT_EQ(sets_of(*s, "n"), (Sets{{0, "1"}, {1, "2"}, {2, "3"}}));
  EXPECT_TRUE(s->find({"script.stop"}).empty());
}

TEST(Mind, WhenAGroupsFirstScriptFinishesTheGroupIdles) {
  // A finished script brings back its group's first member; the first member itself finishing
  // leaves the group idle, rather than starting it again.
  auto s = stage_text(
      "define GROUP \"G\" of scripts { \"brief\" \"errand\" }\n"
      "define SCRIPT \"brief\" { { set my \"briefed\" to my \"briefed\" + 1 } }\n"
      "define SCRIPT \"errand\" { { wait 1 second } }\n"
      "define ACTOR \"Z\" { \"briefed\" is 0 starts with { \"errand\" } }");
  ASSERT_TRUE(s->scene) << s->errors();
  s->run_until(2);
  // At 0 the group starts "brief", which finishes; "errand" finishes at 1 and brings it back.
  EXPECT_EQ(sets_of(*s, "briefed"), (Sets{{0, "1"}, {1, "2"}}));
  EXPECT_EQ(s->stage->mind(s->actor("Z")).running(0).script, kNoId);
}

TEST(Mind, StartingAScriptInItsOwnGroupEndsTheClauseThatStartedIt) {
  auto s = stage_text(
      "define GROUP \"G\" of scripts { \"first\" \"second\" }\n"
      "define SCRIPT \"first\" { { \"second\" set my \"after\" to 1 } }\n"
      "define SCRIPT \"second\" { { wait 10 seconds } }\n"
      "define ACTOR \"Z\" { }");
  ASSERT_TRUE(s->scene) << s->errors();
  s->run_until(1);
  EXPECT_TRUE(sets_of(*s, "after").empty());
  EXPECT_EQ(s->find({"script.stop", "\"script\":\"first\"", "replaced"}).size(), 1u);
  EXPECT_EQ(s->stage->mind(s->actor("Z")).running(0).script, s->script("second"));
}

TEST(Mind, TheCommandsOfAClauseStartTogether) {
  auto s = stage_text(
      "define ACTION \"wave\" { } define ACTION \"talk\" { }\n"
      "define SCRIPT \"s\" { { \"wave\" for 2 seconds \"talk\" for 6 seconds } { wait 1 second } "
      "}\n"
      "define ACTOR \"Z\" { starts with { \"s\" } }");
  ASSERT_TRUE(s->scene) << s->errors();
  auto wave = s->find({"action.select", "\"action\":\"wave\"", "\"for\":2"});
  auto talk = s->find({"action.select", "\"action\":\"talk\"", "\"for\":6"});
  ASSERT_EQ(wave.size(), 1u);
  ASSERT_EQ(talk.size(), 1u);
  EXPECT_EQ(time_of(wave.front()), 0);
  EXPECT_EQ(time_of(talk.front()), 0);
}

TEST(Mind, AnActionRunForSecondsGoesBackToItsRestActionUnlessAnotherWasSelected) {
  const std::string actions =
      "define GROUP \"Hands\" of actions { \"still\" \"wave\" \"point\" }\n"
      "define ACTION \"still\" { } define ACTION \"wave\" { } define ACTION \"point\" { }\n"
      "define ACTOR \"Z\" { starts with { \"s\" } }\n";
  auto rests = stage_text(actions + "define SCRIPT \"s\" { { \"wave\" for 2 seconds } }");
  ASSERT_TRUE(rests->scene) << rests->errors();
  rests->run_until(3);
  auto still = rests->find({"action.select", "\"action\":\"still\""});
  ASSERT_EQ(still.size(), 1u);
  EXPECT_EQ(time_of(still.front()), 2);

  auto points = stage_text(actions +
                           "define SCRIPT \"s\" { { \"wave\" for 2 seconds } { wait 1 second }"
                           " { \"point\" } }");
  ASSERT_TRUE(points->scene) << points->errors();
  points->run_until(3);
  EXPECT_EQ(points->find({"action.select", "\"action\":\"point\""}).size(), 1u);
  EXPECT_TRUE(points->find({"action.select", "\"action\":\"still\""}).empty());
}

TEST(Mind, AScriptRunForSecondsStopsThenAndItsGroupsFirstMemberRuns) {
  auto s = stage_text(
      "define GROUP \"G\" of scripts { \"rest\" \"long\" }\n"
      "define SCRIPT \"rest\" { { wait 100 seconds } } define SCRIPT \"long\" { { wait 10 seconds "
      "} }"
      "\ndefine ACTOR \"Z\" { starts with { \"long\" for 1.5 seconds } }");
  ASSERT_TRUE(s->scene) << s->errors();
  s->run_until(3);
  auto stop = s->find({"script.stop", "\"script\":\"long\"", "finished"});
  ASSERT_EQ(stop.size(), 1u);
  EXPECT_EQ(time_of(stop.front()), 1.5);
  auto rest = s->find({"script.start", "\"script\":\"rest\""});
  ASSERT_EQ(rest.size(), 2u);  // at 0, and again once "long" has stopped
  EXPECT_EQ(time_of(rest.back()), 1.5);
}

TEST(Mind, AScriptReadsItsOwnWritesInTheSameStep) {
  // The second clause reads the first one's write, and the wait's comparison (a flat one, which
  // minds read from the committed table when they can) sees it too: all at 0.
  auto s = stage_text(
      "define SCRIPT \"s\" { { set my \"n\" to 1 } { set my \"m\" to my \"n\" + 1 }"
      " { wait until { my \"n\" equals 1 } } { set my \"went\" to 1 } }\n"
      "define ACTOR \"Z\" { \"n\" is 0 \"m\" is 0 starts with { \"s\" } }");
  ASSERT_TRUE(s->scene) << s->errors();
  EXPECT_EQ(sets_of(*s, "m"), (Sets{{0, "2"}}));
  EXPECT_EQ(sets_of(*s, "went"), (Sets{{0, "1"}}));
}

TEST(Mind, ACueStartsTheScriptInEveryRecipientAtOnceWithTheCuerAsIt) {
  auto s = stage_text(
      "define SCRIPT \"call\" { { cue { \"B\" \"C\" } to \"answer\" to me } }\n"
      "define SCRIPT \"answer\" { { set my \"caller\" to it } }\n"
      "define ACTOR \"A\" { starts with { \"call\" } } define ACTOR \"B\" { }"
      " define ACTOR \"C\" { }");
  ASSERT_TRUE(s->scene) << s->errors();
  auto cue = s->find(
      {"\"actor\":\"A\"", "\"event\":\"cue\"", "\"to\":[\"B\",\"C\"]", "\"script\":\"answer\""});
  ASSERT_EQ(cue.size(), 1u);
  for (const char* who : {"\"actor\":\"B\"", "\"actor\":\"C\""}) {
    auto started = s->find({who, "script.start", "\"script\":\"answer\"", "\"by\":\"A\""});
    ASSERT_EQ(started.size(), 1u) << who;
    EXPECT_EQ(time_of(started.front()), 0);
    EXPECT_EQ(s->find({who, "property.set", "\"caller\"", "\"value\":\"A\""}).size(), 1u) << who;
  }
  EXPECT_TRUE(s->find({"\"actor\":\"A\"", "script.start", "\"answer\""}).empty());
}

TEST(Mind, AnOpeningCueReachesAMindThatHasAlreadyStartedItsGroups) {
  // "A" comes first in the cast: had B started its groups after A's `starts with`, "rest" would
  // replace the cued "x" (LANGUAGE.md §9: every group starts, then the `starts with`s run).
  auto s = stage_text(
      "define GROUP \"G\" of scripts { \"rest\" \"x\" }\n"
      "define SCRIPT \"rest\" { { wait 100 seconds } } define SCRIPT \"x\" { { wait 100 seconds } "
      "}\n"
      "define ACTOR \"A\" { starts with { cue \"B\" to \"x\" } }\n"
      "define ACTOR \"B\" { }");
  ASSERT_TRUE(s->scene) << s->errors();
  s->run_until(0.5);
  EXPECT_EQ(s->stage->mind(s->actor("B")).running(0).script, s->script("x"));
}

TEST(Mind, SpeakingHoldsTheClauseForTheWordsAndThenTheScriptIsCompleted) {
  // Five words at 2.5 words a second: two seconds. "completed" is committed true at 2, and the
  // clause goes on one step later, so scripts waiting for it see it while this one runs.
  auto s = stage_text(
      "define SCRIPT \"s\" { \"completed\" is false { say \"one two three four five\" }"
      " { set my \"after\" to 1 } { wait 10 seconds } }\n"
      "define ACTOR \"Z\" { starts with { \"s\" } }");
  ASSERT_TRUE(s->scene) << s->errors();
  auto say = s->find({"\"event\":\"say\"", "\"seconds\":2"});
  ASSERT_EQ(say.size(), 1u);
  const PropertyKey completed{
      {lang::ObjectKind::script, s->script("s")}, s->scene->names.find("completed"), {}};
  s->run_until(1);
  EXPECT_EQ(s->stage->property(completed, kNoId).as_number(), 0);
  s->run_until(2);
  EXPECT_EQ(s->stage->property(completed, kNoId).as_number(), 1);
  EXPECT_TRUE(sets_of(*s, "after").empty());
  s->run_until(3);
  auto after = sets_of(*s, "after");
  ASSERT_EQ(after.size(), 1u);
  EXPECT_NEAR(after.front().first, 2 + 1.0 / 60, 1e-9);
}

TEST(Mind, RunningWhatTheActorDoesNotPlayIsAWarningAndNothingElse) {
  auto s = stage_text(
      "define GROUP \"Hers\" of scripts { \"hers\" } define SCRIPT \"hers\" { }\n"
      "define GROUP \"Calls\" of scripts { \"call\" }\n"
      "define SCRIPT \"call\" { { wait 1 second } { cue \"B\" to \"hers\" } }\n"
      "define GROUP \"Idle\" of scripts { \"idle\" } define SCRIPT \"idle\" { }\n"
      "define ACTOR \"A\" { uses { \"Calls\" } } define ACTOR \"B\" { uses { \"Idle\" } }");
  ASSERT_TRUE(s->scene) << s->errors();
  s->run_until(2);
  auto warned = s->find({"\"actor\":\"B\"", "warning", "a group this actor does not play"});
  ASSERT_EQ(warned.size(), 1u);
  EXPECT_EQ(time_of(warned.front()), 1);
  EXPECT_TRUE(s->find({"\"actor\":\"B\"", "script.start", "\"hers\""}).empty());
}

TEST(Mind, AStepsWorkIsBoundedForTheWholeActorAcrossItsGroups) {
  // Five groups whose scripts loop without waiting. Each group enters at most 256 clauses a step
  // (half of them sets), and the actor does at most 1,024 units of work a step in all: four
  // groups' worth. One warning says so, once for as long as the loop goes on.
  std::string scene;
  for (int g = 1; g <= 5; ++g) {
    std::string n = std::to_string(g);
    scene += "define GROUP \"G" + n + "\" of scripts { \"loop" + n + "\" }\n";
    scene += "define SCRIPT \"loop" + n + "\" { { set my \"n\" to " + n + " } { repeat } }\n";
  }
  scene += "define ACTOR \"Z\" { }";
  auto s = stage_text(scene);
  ASSERT_TRUE(s->scene) << s->errors();
  s->run_until(10.0 / 60);
  std::size_t in_step = 0;
  for (const auto& [t, value] : sets_of(*s, "n")) in_step += t == 10.0 / 60;
  EXPECT_EQ(in_step, 4u * 128u);
  EXPECT_EQ(s->find({"warning"}).size(), 1u);
}

}  // namespace
}  // namespace improv::mind
