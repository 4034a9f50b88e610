// The stage running the paper's scenes: each test checks the trace for what the paper says
// happens ("Layered Behavior", "Non-Deterministic Behavior", "Decision Rules", the Extended
// Example).

#include "world/stage.h"

#include <gtest/gtest.h>
#include <improv/extensions.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "lang/loader.h"
#include "world/directives.h"
#include "world/trace.h"

namespace improv::world {
namespace {

namespace fs = std::filesystem;

class Lines final : public Observer {
 public:
  std::vector<std::string> lines;
  void on_event(const Stage& stage, const mind::Event& event) override {
    lines.push_back(Trace::line(stage, event));
  }
};

struct Ran {
  SourceSet sources;
  Diagnostics diagnostics;
  std::optional<lang::Scene> scene;
  std::vector<std::string> lines;
  std::string errors() const { return diagnostics.render(sources); }
  // The lines that contain every one of `parts`.
  std::vector<std::string> find(std::initializer_list<std::string_view> parts) const {
    std::vector<std::string> out;
    for (const std::string& line : lines) {
      bool all = true;
      for (std::string_view p : parts) all = all && line.find(p) != std::string::npos;
      if (all) out.push_back(line);
    }
    return out;
  }
};

double time_of(const std::string& line) { return std::stod(line.substr(5)); }

std::unique_ptr<Ran> run_files(std::vector<std::string> files, double seconds,
                               std::uint64_t seed = 0, std::string directives = "",
                               double rate = 60) {
  auto r = std::make_unique<Ran>();
  r->scene = lang::load_scene(files, r->sources, r->diagnostics);
  if (!r->scene) return r;
  std::vector<Directive> parsed;
  if (!directives.empty()) {
    auto d = parse_directives("directives.txt", directives, *r->scene, r->sources, r->diagnostics);
    if (!d) return r;
    parsed = *d;
  }
  Stage stage(*r->scene, {rate, seed, true});
  Lines lines;
  stage.observe(&lines);
  for (auto& d : parsed) stage.direct(d);
  stage.start();
  for (int i = 0; i < static_cast<int>(std::llround(seconds * rate)); ++i) stage.step();
  r->lines = std::move(lines.lines);
  return r;
}

std::unique_ptr<Ran> run_text(const std::string& text, double seconds, std::uint64_t seed = 0,
                              std::string directives = "", double rate = 60) {
  fs::path dir = fs::temp_directory_path() / "improv-stage-test";
  fs::create_directories(dir);
  fs::path file = dir / ("scene-" + std::to_string(std::hash<std::string>{}(text)) + ".improv");
  std::ofstream(file) << text;
  return run_files({file.string()}, seconds, seed, directives, rate);
}

std::string example(const char* name) {
  return (fs::path(IMPROV_SOURCE_DIR) / "examples" / name).string();
}

TEST(Stage, GreetingRunsAtThePapersTimes) {
  auto r = run_files({example("greeting.improv")}, 20);
  ASSERT_TRUE(r->scene) << r->errors();
  auto at = [&](std::initializer_list<std::string_view> parts) {
    auto found = r->find(parts);
    EXPECT_FALSE(found.empty()) << *parts.begin();
    return found.empty() ? -1.0 : time_of(found.front());
  };
  EXPECT_DOUBLE_EQ(at({"script.start", "\"script\":\"enter\""}), 0);
  EXPECT_DOUBLE_EQ(at({"script.start", "\"script\":\"turn to camera\""}), 4);
  EXPECT_DOUBLE_EQ(at({"action.select", "\"action\":\"wave\"", "\"for\":2"}), 5);
  EXPECT_DOUBLE_EQ(at({"action.select", "\"action\":\"talk\"", "\"for\":6"}), 5);
  // The wave ends during the wait: its group goes back to its rest action.
  EXPECT_NEAR(at({"action.select", "\"action\":\"No Hand Gesture\""}), 7, 1e-9);
  EXPECT_DOUBLE_EQ(at({"action.select", "\"action\":\"sit\""}), 8);
  // The talk goes on for three seconds after the actor sits.
  EXPECT_NEAR(at({"action.select", "\"action\":\"quiet\""}), 11, 1e-9);
  EXPECT_DOUBLE_EQ(at({"action.select", "\"action\":\"bow\""}), 13);
  EXPECT_DOUBLE_EQ(at({"action.select", "\"action\":\"leave\""}), 15);
}

TEST(Stage, WeightedChoicesFollowTheNormalisedWeights) {
  auto r = run_text(
      "define GROUP \"Hand\" of actions { \"Fist\" \"Rock\" \"Paper\" \"Scissors\" }\n"
      "define ACTION \"Fist\" { } define ACTION \"Rock\" { } define ACTION \"Paper\" { } define "
      "ACTION \"Scissors\" { }\n"
      "define SCRIPT \"Rock Paper Scissors2\" { choose from { \"Rock\" .5 \"Paper\" .3 "
      "\"Scissors\" .1 } }\n"
      "define SCRIPT \"Play\" { { \"Rock Paper Scissors2\" } { wait 1 second } { repeat } }\n"
      "define PROP \"Rocky\" { starts with { \"Play\" } }",
      1800, 11, "", 10);
  ASSERT_TRUE(r->scene) << r->errors();
  std::map<std::string, int> counts;
  for (const std::string& line : r->find({"\"event\":\"choice\""})) {
    auto at = line.find("\"picked\":\"");
    counts[line.substr(at + 10, line.find('"', at + 10) - at - 10)]++;
  }
  int n = counts["Rock"] + counts["Paper"] + counts["Scissors"];
  ASSERT_GT(n, 1500);
  double expected[] = {5.0 / 9, 3.0 / 9, 1.0 / 9};
  int observed[] = {counts["Rock"], counts["Paper"], counts["Scissors"]};
  double chi2 = 0;
  for (int i = 0; i < 3; ++i)
    chi2 += std::pow(observed[i] - n * expected[i], 2) / (n * expected[i]);
  EXPECT_LT(chi2, 13.8) << "chi-square with 2 degrees of freedom, p = 0.001";
  // The trace gives the author's weights.
  EXPECT_FALSE(r->find({"\"weights\":[0.5,0.3,0.1]"}).empty());
}

TEST(Stage, WhosInteresting2JudgesEachSubsetByItsOwnFactors) {
  auto r = run_files({example("whos-interesting.improv")}, 5);
  ASSERT_TRUE(r->scene) << r->errors();
  auto choices = r->find({"\"rule\":\"who's interesting2\""});
  ASSERT_FALSE(choices.empty());
  // Steph: attracted, Intelligence .6 vs Confidence .7 within .4: w(.25); Bob: not attracted,
  // scale .8, Intelligence .8 vs .75: .8 w(.125); Sarah: attracted, .9 vs .7: w(.5) = .5.
  auto w = [](double x) { return (1 + std::cos(M_PI * x)) / 2; };
  const std::string& line = choices.front();
  auto at = line.find("\"weights\":[") + 11;
  std::istringstream in(line.substr(at));
  double steph, bob, sarah;
  char comma;
  in >> steph >> comma >> bob >> comma >> sarah;
  EXPECT_NEAR(steph, w(0.25), 1e-9);
  EXPECT_NEAR(bob, 0.8 * w(0.125), 1e-9);
  EXPECT_NEAR(sarah, 0.5, 1e-9);
  // "who's interesting": .8 Charisma + .2 Intelligence.
  auto first = r->find({"\"rule\":\"who's interesting\"", "\"weights\""});
  ASSERT_FALSE(first.empty());
  std::istringstream plain(first.front().substr(first.front().find("\"weights\":[") + 11));
  plain >> steph >> comma >> bob >> comma >> sarah;
  EXPECT_NEAR(steph, 0.8 * 0.9 + 0.2 * 0.6, 1e-12);
  EXPECT_NEAR(bob, 0.8 * 0.4 + 0.2 * 0.8, 1e-12);
  EXPECT_NEAR(sarah, 0.8 * 0.6 + 0.2 * 0.9, 1e-12);
  // Only Max looks around: the others run the group's first script, which does nothing.
  EXPECT_EQ(r->find({"\"event\":\"choice\"", "\"actor\":\"Steph\""}).size(), 0u);
}

TEST(Stage, AsCourageMovesTheChoiceTilts) {
  std::string scene = example("courage.improv");
  auto brave = run_files({scene}, 60, 3);
  auto timid = run_files({scene}, 60, 3, "0.5 Hero set my \"Courage\" to .2\n");
  ASSERT_TRUE(brave->scene) << brave->errors();
  ASSERT_TRUE(timid->scene) << timid->errors();
  auto count = [](const Ran& r, const char* what) {
    std::size_t n = 0;
    for (const std::string& line : r.find({"\"event\":\"script.start\"", what}))
      n += time_of(line) >= 1;
    return n;
  };
  EXPECT_GT(count(*brave, "\"Fight\""), 10u);
  EXPECT_EQ(count(*brave, "\"Flee\""), 0u);
  EXPECT_GT(count(*timid, "\"Flee\""), 10u);
  EXPECT_EQ(count(*timid, "\"Fight\""), 0u);
}

TEST(Stage, EatDinnerLowersTheAppetiteAfterEating) {
  auto r = run_files({example("eat-dinner.improv")}, 6);
  ASSERT_TRUE(r->scene) << r->errors();
  auto set = r->find({"property.set", "\"property\":\"Appetite\"", "\"value\":0"});
  ASSERT_EQ(set.size(), 1u);
  auto belch = r->find({"action.select", "\"action\":\"Belch\""});
  ASSERT_EQ(belch.size(), 1u);
  auto eaten = r->find({"action.done", "\"action\":\"Eat\""});
  ASSERT_EQ(eaten.size(), 1u);
  EXPECT_NEAR(time_of(eaten.front()), 3, 0.02);
  EXPECT_GE(time_of(set.front()), time_of(eaten.front()));
  EXPECT_GE(time_of(belch.front()), time_of(set.front()));
}

TEST(Stage, IzzyTellsOttoAndElliAJoke) {
  auto r = run_files({example("joke.improv")}, 20, 1);
  ASSERT_TRUE(r->scene) << r->errors();
  // Izzy turns to one of the actors the user does not control: Elli.
  auto turn = r->find({"\"actor\":\"Izzy\"", "choice", "\"candidates\":[\"Elli\"]"});
  EXPECT_FALSE(turn.empty());
  // The listeners (not the player) are cued to listen, by Izzy.
  EXPECT_FALSE(
      r->find({"\"actor\":\"Izzy\"", "\"event\":\"cue\"", "\"to\":[\"Elli\"]", "Listen To Joke"})
          .empty());
  EXPECT_FALSE(
      r->find({"\"actor\":\"Elli\"", "script.start", "Listen To Joke", "\"by\":\"Izzy\""}).empty());
  EXPECT_TRUE(r->find({"\"actor\":\"Otto\"", "Listen To Joke"}).empty());
  // Elli chooses her listening gestures by the rule.
  EXPECT_FALSE(
      r->find({"\"actor\":\"Elli\"", "\"rule\":\"appropriate listening gestures\""}).empty());
  // Izzy tells the joke, and laughs only once it is said.
  auto say = r->find({"\"actor\":\"Izzy\"", "\"event\":\"say\""});
  ASSERT_EQ(say.size(), 1u);
  auto laugh =
      r->find({"\"actor\":\"Izzy\"", "action.select", "\"action\":\"Laugh\"", "\"for\":3"});
  ASSERT_FALSE(laugh.empty());
  double seconds = std::stod(say.front().substr(say.front().find("\"seconds\":") + 10));
  EXPECT_NEAR(time_of(laugh.front()), time_of(say.front()) + seconds, 0.05);
  // Then the listeners react by their feelings toward the player.
  auto react = r->find({"\"actor\":\"Elli\"", "\"rule\":\"feelings toward player\""});
  ASSERT_EQ(react.size(), 1u);
  EXPECT_NEAR(time_of(react.front()), time_of(laugh.front()), 1e-9);
  // Elli's sympathy toward Otto is .2: she is amused (Laugh and Giggle weigh 1, Get Upset little).
  EXPECT_NE(react.front().find("\"candidates\":[\"Laugh\",\"Giggle\",\"Ignore\",\"Get Upset\"]"),
            std::string::npos);
  EXPECT_NE(react.front().find("\"weights\":[1,1,0.5,"), std::string::npos) << react.front();
}

TEST(Stage, TheSameSeedGivesTheSameTraceAndAnotherSeedAnother) {
  auto a = run_files({example("joke.improv")}, 30, 5);
  auto b = run_files({example("joke.improv")}, 30, 5);
  auto c = run_files({example("joke.improv")}, 30, 6);
  ASSERT_TRUE(a->scene && b->scene && c->scene);
  EXPECT_EQ(a->lines, b->lines);
  EXPECT_NE(a->lines, c->lines);
}

TEST(Stage, DirectivesDirectAnActorAtAnyLevel) {
  auto r = run_files({example("joke.improv")}, 5, 0,
                     "-- the user's directions\n2.5 Otto \"Shrug\"\n3 Otto set my \"mood\" to "
                     ".3\n4 Elli do \"Idle\"\n");
  ASSERT_TRUE(r->scene) << r->errors();
  auto shrug = r->find({"\"actor\":\"Otto\"", "action.select", "\"action\":\"Shrug\""});
  ASSERT_EQ(shrug.size(), 1u);
  EXPECT_DOUBLE_EQ(time_of(shrug.front()), 2.5);
  auto mood = r->find({"\"actor\":\"Otto\"", "property.set", "\"mood\"", "\"value\":0.3"});
  ASSERT_EQ(mood.size(), 1u);
  EXPECT_DOUBLE_EQ(time_of(mood.front()), 3);
}

TEST(Stage, ABadDirectiveIsAnErrorThatPointsAtItsLine) {
  auto r = run_files({example("joke.improv")}, 1, 0,
                     "1 Otto \"Shrug\"\n2 Oto \"Shrug\"\n3 Otto \"Shrugg\"\nOtto \"Shrug\"\n5 Otto "
                     "wait 2 seconds\n");
  std::string errors = r->errors();
  EXPECT_NE(errors.find("directives.txt:2:3: error: unknown actor \"Oto\"; did you mean \"Otto\"?"),
            std::string::npos)
      << errors;
  EXPECT_NE(
      errors.find("directives.txt:3:8: error: unknown action \"Shrugg\"; did you mean \"Shrug\"?"),
      std::string::npos)
      << errors;
  EXPECT_NE(errors.find("directives.txt:4:1: error: a directive starts with its time"),
            std::string::npos)
      << errors;
  EXPECT_NE(
      errors.find("directives.txt:5:8: error: wait, continue and repeat belong inside a script"),
      std::string::npos)
      << errors;
}

TEST(Stage, WhenEveryWeightIsZeroTheChoiceIsUniformWithAWarning) {
  auto r = run_text(
      "define ACTION \"A\" { \"x\" is 0 } define ACTION \"B\" { \"x\" is 0 }\n"
      "define GROUP \"G\" of actions { \"A\" \"B\" }\n"
      "define DECISION_RULE \"nothing\" { factor { its \"x\" } }\n"
      "define SCRIPT \"s\" { { choose from { \"A\" \"B\" } based on \"nothing\" } }\n"
      "define ACTOR \"Z\" { starts with { \"s\" } }",
      1);
  ASSERT_TRUE(r->scene) << r->errors();
  EXPECT_EQ(r->find({"warning", "choosing uniformly"}).size(), 1u);
  EXPECT_EQ(r->find({"\"event\":\"choice\"", "\"weights\":[0,0]"}).size(), 1u);
}

TEST(Stage, AScriptThatRepeatsWithoutWaitingCannotHangTheStage) {
  auto r = run_text(
      "define SCRIPT \"spin\" { { repeat } } define ACTOR \"Z\" { starts with { \"spin\" } }", 1);
  ASSERT_TRUE(r->scene) << r->errors();
  EXPECT_FALSE(r->find({"warning", "repeats without waiting"}).empty());
}

TEST(Stage, SelectingAScriptStopsTheOneRunningInItsGroupAtOnce) {
  auto r = run_text(
      "define GROUP \"B\" of scripts { \"rest\" \"a\" \"b\" }\n"
      "define SCRIPT \"rest\" { } define SCRIPT \"a\" { { wait 10 seconds } } define SCRIPT \"b\" "
      "{ { wait 1 second } }\n"
      "define ACTOR \"Z\" { starts with { \"a\" } }",
      3, 0, "1 Z \"b\"\n");
  ASSERT_TRUE(r->scene) << r->errors();
  auto stop = r->find({"script.stop", "\"script\":\"a\"", "replaced"});
  ASSERT_EQ(stop.size(), 1u);
  EXPECT_DOUBLE_EQ(time_of(stop.front()), 1);
  auto finished = r->find({"script.stop", "\"script\":\"b\"", "finished"});
  ASSERT_EQ(finished.size(), 1u);
  EXPECT_DOUBLE_EQ(time_of(finished.front()), 2);
  // After it finishes, the group's first member runs again.
  auto rest = r->find({"script.start", "\"script\":\"rest\""});
  ASSERT_GE(rest.size(), 2u);
  EXPECT_DOUBLE_EQ(time_of(rest.back()), 2);
}

}  // namespace
}  // namespace improv::world

namespace improv::world {
namespace {

TEST(Stage, CurtainCallWalksOnTurnsBowsAndWalksOff) {
  auto r = run_files({example("curtain-call.improv")}, 20);
  ASSERT_TRUE(r->scene) << r->errors();
  auto turn = r->find({"action.select", "\"action\":\"turn to camera\""});
  auto bow = r->find({"action.select", "\"action\":\"bow\""});
  auto turned = r->find({"action.done", "\"action\":\"turn to camera\""});
  auto off = r->find({"action.select", "\"action\":\"walk offstage\""});
  ASSERT_EQ(turn.size(), 1u);
  ASSERT_EQ(turned.size(), 1u);
  ASSERT_EQ(bow.size(), 1u);
  ASSERT_EQ(off.size(), 1u);
  // Six metres at 1.2 m/s: the body carries the actor to center in about five seconds, and only
  // then does `continue until { my location equals center }` let the script go on.
  EXPECT_GT(time_of(turn.front()), 4.5);
  EXPECT_LT(time_of(turn.front()), 7);
  EXPECT_GE(time_of(bow.front()), time_of(turned.front()));
  EXPECT_NEAR(time_of(off.front()), time_of(bow.front()) + 3, 0.05);
}

}  // namespace
}  // namespace improv::world

namespace improv::world {
namespace {

TEST(Stage, ScriptsThatStartEachOtherAtOnceCannotOverflowTheStack) {
  // "Play" is its group's first script and runs another of its group, which finishes at once,
  // which brings "Play" back, which runs it again... all in one step.
  auto r = run_text(
      "define GROUP \"Game\" of scripts { \"Play\" \"Throw\" }\n"
      "define SCRIPT \"Play\" { { \"Throw\" } } define SCRIPT \"Throw\" { { set my \"n\" to my "
      "\"n\" + 1 } }\n"
      "define ACTOR \"Rocky\" { }",
      1);
  ASSERT_TRUE(r->scene) << r->errors();
  EXPECT_FALSE(r->find({"warning", "start each other without waiting"}).empty());
}

TEST(Stage, RockPaperScissorsPlaysEveryTwoSeconds) {
  auto r = run_files({example("rock-paper-scissors.improv")}, 9);
  ASSERT_TRUE(r->scene) << r->errors();
  EXPECT_TRUE(r->find({"warning"}).empty());
  EXPECT_EQ(r->find({"\"event\":\"choice\""}).size(), 5u);  // at 0, 2, 4, 6 and 8 s
}

}  // namespace
}  // namespace improv::world

namespace improv::world {
namespace {

TEST(Stage, AnUngroupedActionForSomeSecondsFadesOutAfterThem) {
  SourceSet sources;
  Diagnostics diagnostics;
  auto scene = lang::load_scene_text({{"t.improv",
                                       "define ACTION \"wave\" { R_UP_ARM 60:90 0 0 { N0 0 0 } }\n"
                                       "define SCRIPT \"s\" { { \"wave\" for 1 second } }\n"
                                       "define ACTOR \"Sam\" { starts with { \"s\" } }"}},
                                     sources, diagnostics);
  ASSERT_TRUE(scene) << diagnostics.render(sources);
  Stage stage(*scene, {60, 0, true});
  Lines lines;
  stage.observe(&lines);
  stage.start();
  for (int i = 0; i < 60; ++i) stage.step();  // t = 1: the wave is fully in
  EXPECT_NEAR(stage.body(0)->weight(0), 1, 1e-6);
  for (int i = 0; i < 60; ++i) stage.step();  // t = 2: it faded out over its half-second
  EXPECT_NEAR(stage.body(0)->weight(0), 0, 1e-6);
  bool released = false;
  for (const std::string& line : lines.lines) {
    if (line.find("\"event\":\"action.release\"") != std::string::npos) {
      released = true;
      EXPECT_DOUBLE_EQ(time_of(line), 1);
    }
  }
  EXPECT_TRUE(released);
}

// The user's steering (`steer`): walking along the heading, turning about +y, and an arc when
// both; closed-form, so two step rates put the actor in the same place at the same time.
struct Steered {
  lang::Vec3 at;
  double heading;
  std::vector<std::string> lines;
};

Steered steer(const std::string& directives, double seconds, double rate) {
  SourceSet sources;
  Diagnostics diagnostics;
  auto scene = lang::load_scene_text({{"t.improv",
                                       "define ACTION \"go\" { moves to \"door\" }\n"
                                       "define PLACE \"door\" at 0 0 -3\n"
                                       "define ACTOR \"Otto\" { controlled by user at 1 0 2 }"}},
                                     sources, diagnostics);
  EXPECT_TRUE(scene) << diagnostics.render(sources);
  auto parsed = parse_directives("d.txt", directives, *scene, sources, diagnostics);
  EXPECT_TRUE(parsed) << diagnostics.render(sources);
  Stage stage(*scene, {rate, 0, true});
  Lines lines;
  stage.observe(&lines);
  for (auto& d : *parsed) stage.direct(d);
  stage.start();
  for (int i = 0; i < static_cast<int>(std::llround(seconds * rate)); ++i) stage.step();
  return {stage.body(0)->location(), stage.body(0)->heading(), std::move(lines.lines)};
}

TEST(Stage, SteeringForwardWalksAlongTheHeadingAndStops) {
  Steered s = steer("1 Otto steer forward\n3 Otto steer stop\n", 4, 60);
  EXPECT_NEAR(s.at.x, 1, 1e-9);
  EXPECT_NEAR(s.at.z, 2 + 2 * 1.2, 1e-9);  // two seconds at 1.2 m/s toward +z (heading 0)
  EXPECT_NEAR(s.heading, 0, 1e-12);
  ASSERT_EQ(s.lines.size(), 2u);
  EXPECT_EQ(s.lines[0], R"({"t":1,"actor":"Otto","event":"steer","speed":1.2,"turning":0})");
  EXPECT_EQ(s.lines[1], R"({"t":3,"actor":"Otto","event":"steer","speed":0,"turning":0})");
}

TEST(Stage, SteeringLeftTurnsAQuarterTurnASecondAndBackWalksBackwards) {
  Steered turned = steer("0 Otto steer left\n1 Otto steer straight\n", 2, 60);
  EXPECT_NEAR(turned.heading, 3.14159265358979 / 2, 1e-9);  // facing +x, the actor's left
  EXPECT_NEAR(turned.at.x, 1, 1e-9);
  Steered back = steer("0 Otto steer right steer straight steer back\n", 2, 60);
  EXPECT_NEAR(back.heading, 0, 1e-12);  // the last word of each axis wins
  EXPECT_NEAR(back.at.z, 2 - 2 * 0.6, 1e-9);
}

TEST(Stage, SteeringAndTurningAtOnceWalksAnArcTheSameAtAnyStepRate) {
  // A quarter turn while walking: an arc of radius 1.2 / (π/2) m, ending a radius to the left
  // (+x) and a radius ahead (+z).
  const std::string d = "0 Otto steer forward steer left\n1 Otto steer straight steer stop\n";
  Steered a = steer(d, 2, 60), b = steer(d, 2, 48);
  const double r = 1.2 / (3.14159265358979323846 / 2);
  EXPECT_NEAR(a.at.x, 1 + r, 1e-9);
  EXPECT_NEAR(a.at.z, 2 + r, 1e-9);
  EXPECT_DOUBLE_EQ(a.at.x, b.at.x);
  EXPECT_DOUBLE_EQ(a.at.z, b.at.z);
}

TEST(Stage, ScriptsSeeTheSteeringAndTheJokesOttoWalksWhileSteered) {
  auto r = run_files({example("joke.improv")}, 9, 0, "5 Otto steer forward\n7 Otto steer stop\n");
  ASSERT_TRUE(r->scene) << r->errors();
  auto walks = r->find({"\"actor\":\"Otto\"", "\"action\":\"Walk\""});
  ASSERT_EQ(walks.size(), 1u);
  // The same step: the steering is Otto's own write, which his scripts read at once.
  EXPECT_NEAR(time_of(walks[0]), 5, 1e-9);
  auto stands = r->find({"\"actor\":\"Otto\"", "\"action\":\"Stand\""});
  bool stood = false;
  for (const std::string& line : stands) stood = stood || std::abs(time_of(line) - 7) < 1e-9;
  EXPECT_TRUE(stood);
  for (const std::string& line : stands) {  // Idle lets him walk
    EXPECT_FALSE(time_of(line) > 5 && time_of(line) < 7) << line;
  }
}

TEST(Stage, RosaWandersBySteeringFromHerOwnScripts) {
  auto r = run_files({example("wander.improv")}, 20);
  ASSERT_TRUE(r->scene) << r->errors();
  EXPECT_GE(r->find({"\"event\":\"steer\"", "\"speed\":1.2"}).size(), 2u);
  EXPECT_GE(r->find({"\"event\":\"choice\""}).size(), 3u);
  EXPECT_FALSE(r->find({"\"action\":\"Walk\""}).empty());  // her legs follow
}

TEST(Stage, AWalkTakesOverFromSteering) {
  Steered s = steer("0 Otto steer forward steer left\n0.5 Otto do \"go\"\n", 12, 60);
  EXPECT_NEAR(s.at.x, 0, 0.06);  // arrived at the door, not still circling
  EXPECT_NEAR(s.at.z, -3, 0.06);
  ASSERT_EQ(s.lines.size(), 5u) << "steer ×2, steering's end, the selection, its arrival";
  EXPECT_EQ(s.lines[2], R"({"t":0.5,"actor":"Otto","event":"steer","speed":0,"turning":0})");
}

}  // namespace
}  // namespace improv::world

namespace improv::world {
namespace {

TEST(Stage, AScriptThatCuesItselfAndRepeatsEndsItsStepWithAWarning) {
  // Each cue restarts the script, which cues again at once: without a bound on the work of a
  // step this never returned.
  auto r = run_text(
      "define SCRIPT \"s\" { { cue me to \"s\" } { repeat } }\n"
      "define ACTOR \"Z\" { starts with { \"s\" } }",
      1);
  ASSERT_TRUE(r->scene) << r->errors();
  // One warning, naming the loop, for a loop that goes on.
  EXPECT_EQ(r->find({"warning", "script \\\"s\\\" repeats without waiting"}).size(), 1u);
  EXPECT_LT(r->lines.size(), 60u * 200u);  // bounded work, so a bounded trace, every step
}

TEST(Stage, TwoScriptsThatStartEachOtherCannotFreezeTheStage) {
  auto r = run_text(
      "define GROUP \"One\" of scripts { \"ping\" } define GROUP \"Two\" of scripts { \"pong\" }\n"
      "define SCRIPT \"ping\" { { cue me to \"pong\" cue me to \"pong\" } { repeat } }\n"
      "define SCRIPT \"pong\" { { cue me to \"ping\" cue me to \"ping\" } { repeat } }\n"
      "define ACTOR \"A\" { starts with { \"ping\" } } define ACTOR \"B\" { starts with { \"pong\" "
      "} }",
      1);
  ASSERT_TRUE(r->scene) << r->errors();
  EXPECT_FALSE(r->find({"warning", "without waiting"}).empty());
  EXPECT_LT(r->lines.size(), 60u * 2u * 2000u);
}

TEST(Stage, ACueToEveryoneReachesACrowdAndARingOfThemStaysBounded) {
  // A ring of actors each cueing every other, every step: each actor's work stays bounded.
  std::string scene = "define SCRIPT \"all\" { { cue everyone to \"all\" } { repeat } }\n";
  for (int i = 0; i < 20; ++i) {
    scene += "define ACTOR \"A" + std::to_string(i) + "\" { starts with { \"all\" } }\n";
  }
  auto r = run_text(scene, 0.5);
  ASSERT_TRUE(r->scene) << r->errors();
  EXPECT_FALSE(r->find({"warning", "without waiting"}).empty());
  EXPECT_LT(r->lines.size(), 30u * 20u * 4000u);
}

TEST(Stage, ACueReachesEveryActorOfALargeCrowd) {
  std::string scene =
      "define SCRIPT \"rest\" { { wait 100 seconds } }\n"
      "define SCRIPT \"march\" { { set my \"marching\" to 1 } }\n"
      "define SCRIPT \"order\" { { cue everyone to \"march\" } }\n"
      "define GROUP \"B\" of scripts { \"rest\" \"march\" \"order\" }\n"
      "define ACTOR \"General\" { starts with { \"order\" } }\n";
  for (int i = 0; i < 3000; ++i) scene += "define ACTOR \"S" + std::to_string(i) + "\" { }\n";
  auto r = run_text(scene, 0.1);
  ASSERT_TRUE(r->scene) << r->errors();
  EXPECT_EQ(r->find({"property.set", "marching"}).size(), 3001u);
  EXPECT_TRUE(r->find({"warning"}).empty());
}

TEST(Stage, ADirectiveAppliedIsForgotten) {
  auto r = run_text(
      "define ACTION \"Nod\" { HEAD 0:10 0 0 { N0 0 0 } }\n"
      "define ACTOR \"Z\" { }",
      2, 0, "0.5 Z \"Nod\"\n1 Z set my \"x\" to 1\n");
  ASSERT_TRUE(r->scene) << r->errors();
  EXPECT_EQ(r->find({"action.select", "\"Nod\""}).size(), 1u);
  EXPECT_EQ(r->find({"property.set", "\"x\""}).size(), 1u);
}

TEST(Stage, AnActorShowsAtMostSixtyFourWidgetsAtOnce) {
  std::string directives;
  for (int i = 0; i < 100; ++i) {
    directives += "0.5 Z show button \"b" + std::to_string(i) + "\" to \"Nod\"\n";
  }
  directives += "1 Z hide \"b0\"\n1.5 Z show button \"late\" to \"Nod\"\n";
  auto r = run_text(
      "define ACTION \"Nod\" { HEAD 0:10 0 0 { N0 0 0 } }\n"
      "define ACTOR \"Z\" { }",
      2, 0, directives);
  ASSERT_TRUE(r->scene) << r->errors();
  EXPECT_EQ(r->find({"widget.show"}).size(), 65u);  // 64, then one more once one is hidden
  EXPECT_EQ(r->find({"warning", "at most 64 widgets"}).size(), 36u);
  EXPECT_EQ(r->find({"widget.show", "late"}).size(), 1u);
}

}  // namespace
}  // namespace improv::world

namespace improv::world {
namespace {

TEST(Stage, APropRunsNothingUnlessItIsGivenScripts) {
  // ../shared/reports/author-trial/prop-runs-scripts.improv
  const std::string groups =
      "define GROUP \"Waiter\" of scripts { \"Greet\" }\n"
      "define ACTION \"Bow\" { CHEST 0:30 0 0 { N0 0 0 } }\n"
      "define SCRIPT \"Greet\" { { \"Bow\" } { say \"Good evening.\" } }\n";
  auto r = run_text(groups +
                        "define PROP \"Tray\" { \"held\" is false }\n"
                        "define ACTOR \"Gregor\" { at 0 0 0 }\n",
                    2);
  ASSERT_TRUE(r->scene) << r->errors();
  EXPECT_TRUE(r->find({"\"actor\":\"Tray\""}).empty());
  EXPECT_EQ(r->find({"say", "\"actor\":\"Gregor\""}).size(), 1u);
  // Given them — with `uses`, or told to — a prop runs them.
  for (std::string tray : {"define PROP \"Tray\" { uses { \"Waiter\" } }\n",
                           "define PROP \"Tray\" { starts with { \"Greet\" } }\n"}) {
    auto given = run_text(groups + tray, 2);
    ASSERT_TRUE(given->scene) << given->errors();
    EXPECT_EQ(given->find({"say", "\"actor\":\"Tray\""}).size(), 1u) << tray;
  }
  auto cued = run_text(groups + "define PROP \"Tray\" { }\n", 2, 0, "1 Tray do \"Greet\"\n");
  ASSERT_TRUE(cued->scene) << cued->errors();
  EXPECT_EQ(cued->find({"say", "\"actor\":\"Tray\""}).size(), 1u);
}

}  // namespace
}  // namespace improv::world

namespace improv::world {
namespace {

TEST(Stage, IsDoneIsAboutTheLatestInstance) {
  // ../shared/reports/author-trial/done-stale-on-reselect.improv: bowing twice, the second
  // `wait until { "Bow" is done }` waits for the second bow.
  auto r = run_text(
      "define ACTOR \"Otto\" { starts with { \"Bow twice\" } }\n"
      "define ACTION \"Bow\" { CHEST 0:40 0 0 { sin(pi * t / 2) 0 0 } lasts 2 seconds }\n"
      "define SCRIPT \"Bow twice\"\n"
      "{\n"
      "  { \"Bow\" } { wait until { \"Bow\" is done } } { say \"One.\" }\n"
      "  { \"Bow\" } { wait until { \"Bow\" is done } } { say \"Two.\" }\n"
      "}",
      10);
  ASSERT_TRUE(r->scene) << r->errors();
  auto one = r->find({"\"event\":\"say\"", "One."});
  auto two = r->find({"\"event\":\"say\"", "Two."});
  ASSERT_EQ(one.size(), 1u);
  ASSERT_EQ(two.size(), 1u);
  EXPECT_NEAR(time_of(one.front()), 2, 0.05);
  // "One." holds its clause a second (two words a second, at least one), then the second bow.
  EXPECT_NEAR(time_of(two.front()), time_of(one.front()) + 1 + 2, 0.05);
}

TEST(Stage, IsDoneIsAboutTheLatestRunOfAScript) {
  auto r = run_text(
      "define SCRIPT \"Pause\" { { wait 2 seconds } }\n"
      "define SCRIPT \"Twice\"\n"
      "{\n"
      "  { do \"Pause\" } { wait until { \"Pause\" is done } } { set my \"n\" to 1 }\n"
      "  { do \"Pause\" } { wait until { \"Pause\" is done } } { set my \"n\" to 2 }\n"
      "}\n"
      "define GROUP \"Main\" of scripts { \"Twice\" } define GROUP \"Side\" of scripts { \"Pause\" "
      "}\n"
      "define ACTOR \"Z\" { uses { \"Main\" \"Side\" } }",
      10);
  ASSERT_TRUE(r->scene) << r->errors();
  auto first = r->find({"property.set", "\"value\":1"});
  auto second = r->find({"property.set", "\"value\":2"});
  ASSERT_EQ(first.size(), 1u) << r->lines.size();
  ASSERT_EQ(second.size(), 1u);
  EXPECT_NEAR(time_of(second.front()) - time_of(first.front()), 2, 0.05);
}

}  // namespace
}  // namespace improv::world

namespace improv::world {
namespace {

TEST(Stage, AScriptReadsItsOwnWritesAtOnce) {
  // ../shared/reports/author-trial/set-invisible-same-step.improv, and its siblings: two sets in
  // one step count twice; a choice right after a set sees it; so does a directive after another
  // at the same time, and a cue the actor runs.
  auto r = run_text(
      "define ACTOR \"Sam\" { \"count\" is 0 \"simon said\" is false starts with { \"Count\" } }\n"
      "define ACTION \"Obey\" { \"needs simon\" is 1 }\n"
      "define ACTION \"Refuse\" { \"needs simon\" is 0 }\n"
      "define DECISION_RULE \"simon rule\" { factor { my \"simon said\" equals its \"needs simon\" "
      "} }\n"
      "define SCRIPT \"Count\"\n"
      "{ { set my \"count\" to my \"count\" + 1 } { set my \"count\" to my \"count\" + 1 }\n"
      "  { set my \"simon said\" to true } { choose from { \"Obey\" \"Refuse\" } based on \"simon "
      "rule\" } }\n"
      "define ACTOR \"Ann\" { \"seen\" is 0 }\n",
      1, 0,
      "0.5 Sam set my \"n\" to 41\n0.5 Sam set my \"n\" to my \"n\" + 1\n"
      "0.5 Ann set my \"seen\" to \"n\" of \"Sam\"\n");
  ASSERT_TRUE(r->scene) << r->errors();
  auto counts = r->find({"property.set", "\"count\""});
  ASSERT_EQ(counts.size(), 2u);
  EXPECT_NE(counts[1].find("\"value\":2"), std::string::npos) << counts[1];
  EXPECT_EQ(r->find({"choice", "\"picked\":\"Obey\""}).size(), 1u);
  EXPECT_FALSE(r->find({"property.set", "\"n\"", "\"value\":42"}).empty());
  // Another mind sees none of it before the commit.
  EXPECT_FALSE(r->find({"property.set", "\"seen\"", "\"value\":null"}).empty());
}

}  // namespace
}  // namespace improv::world

namespace improv::world {
namespace {

TEST(Stage, AWaitUntilWithinSHoldsWithinHalfOfS) {
  // ../shared/reports/author-trial/within-means-half.improv: a wait needs the condition at least
  // half true, which `to within 1`'s raised cosine is within half a metre (LANGUAGE.md §14.2).
  auto r = run_text(
      "define PLACE \"spot\" at 0 0 0\n"
      "define SCRIPT \"Wait for spot\"\n"
      "{ { wait until { my location equals spot to within 1 } } { say \"Close enough.\" } }\n"
      "define ACTOR \"Far\" { at 0.8 0 0 starts with { \"Wait for spot\" } }\n"
      "define ACTOR \"Near\" { at 0 0 0.45 starts with { \"Wait for spot\" } }\n",
      3);
  ASSERT_TRUE(r->scene) << r->errors();
  EXPECT_TRUE(r->find({"say", "\"actor\":\"Far\""}).empty());
  EXPECT_EQ(r->find({"say", "\"actor\":\"Near\""}).size(), 1u);
}

}  // namespace
}  // namespace improv::world

namespace improv::world {
namespace {

// `do X to choose from { … }` draws its target once: one choice in the trace, and the selection
// aims at the place it picked, whether X is an action or a command a C++ program added (which
// runs the action with the same target).
TEST(Stage, ACommandsTargetIsChosenOnce) {
  Extensions extensions;
  extensions.add_command("point", [](Actor& actor) { actor.run("Point"); });
  const std::string places =
      "define PLACE \"left\" at -2 0 0\n"
      "define PLACE \"right\" at 2 0 0\n"
      "define GROUP \"Arms\" of actions { \"Rest\" \"Point\" }\n"
      "define ACTION \"Rest\" { }\n"
      "define ACTION \"Point\" { R_UP_ARM -90:-80 0 0 { N0 0 0 } }\n";
  for (std::string_view command : {"Point", "point"}) {
    for (std::uint64_t seed = 0; seed < 8; ++seed) {
      SCOPED_TRACE(std::string(command) + ", seed " + std::to_string(seed));
      SourceSet sources;
      Diagnostics diagnostics;
      auto scene = lang::load_scene_text(
          {{"target.improv", places + "define ACTOR \"Otto\" { starts with { do \"" +
                                 std::string(command) +
                                 "\" to choose from { \"left\" \"right\" } } }\n"}},
          sources, diagnostics, &extensions.natives());
      ASSERT_TRUE(scene) << diagnostics.render(sources);
      Stage stage(*scene, {60, seed, true, &extensions});
      Lines lines;
      stage.observe(&lines);
      stage.start();
      std::vector<std::string> choices;
      for (const std::string& line : lines.lines) {
        if (line.find("\"event\":\"choice\"") != std::string::npos) choices.push_back(line);
      }
      ASSERT_EQ(choices.size(), 1u);
      const bool left = choices[0].find("\"picked\":\"left\"") != std::string::npos;
      const lang::Id point = 1;  // "Point", after "Rest"
      const anim::SelectionEvent& selection =
          stage.blackboard().selection(0, scene->actions[point].group);
      ASSERT_EQ(selection.action, point);
      ASSERT_TRUE(selection.has_target);
      EXPECT_EQ(selection.target.x, left ? -2 : 2) << choices[0];
    }
  }
}

}  // namespace
}  // namespace improv::world
