// The trace is a contract (docs/TRACE.md): every line is one valid JSON object whatever the
// bytes, and a trace that cannot be written says so.

#include "world/trace.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "lang/loader.h"
#include "world/json.h"

namespace improv::world {
namespace {

TEST(Json, QuoteEscapesControlCharactersAndReplacesBytesThatAreNotUtf8) {
  using namespace std::string_literals;
  std::string out;
  json::quote(out, "a\"\\\n\0\x1b é \xff\xc0\x80 \xed\xa0\x80 😀"s);
  nlohmann::json parsed = nlohmann::json::parse(out);  // throws if not JSON
  EXPECT_EQ(parsed.get<std::string>(), "a\"\\\n\0\x1b é \uFFFD\uFFFD\uFFFD \uFFFD\uFFFD\uFFFD 😀"s);
}

struct Staged {
  SourceSet sources;
  Diagnostics diagnostics;
  std::optional<lang::Scene> scene;
};

std::unique_ptr<Staged> load(const std::string& text) {
  auto s = std::make_unique<Staged>();
  s->scene = lang::load_scene_text({{"t.improv", text}}, s->sources, s->diagnostics);
  return s;
}

const char* kScene =
    "define ACTOR \"Zoë\" { starts with { \"Greet\" } }\n"
    "define ACTION \"Wave 👋\" { R_UP_ARM -150:-120 0 0 { N0 0 0 } }\n"
    "define SCRIPT \"Greet\" { { say \"¡Hola, señor! ☺\" } { \"Wave 👋\" } }\n";

TEST(Trace, EveryLineIsJsonWithTextThatIsNotAscii) {
  auto s = load(kScene);
  ASSERT_TRUE(s->scene) << s->diagnostics.render(s->sources);
  std::FILE* out = std::tmpfile();
  ASSERT_TRUE(out);
  Stage stage(*s->scene, {60, 0, true});
  Trace trace(out, true);
  stage.observe(&trace);
  stage.start();
  for (int i = 0; i < 30; ++i) stage.step();
  EXPECT_EQ(trace.flush(), 0);
  std::rewind(out);
  std::string text;
  char buffer[4096];
  while (std::size_t n = std::fread(buffer, 1, sizeof buffer, out)) text.append(buffer, n);
  std::fclose(out);
  std::size_t lines = 0, said = 0;
  for (std::size_t at = 0, end; at < text.size(); at = end + 1) {
    end = text.find('\n', at);
    ASSERT_NE(end, std::string::npos);
    nlohmann::json line = nlohmann::json::parse(text.substr(at, end - at));
    EXPECT_EQ(line["actor"], "Zoë");
    if (line["event"] == "say") {
      EXPECT_EQ(line["text"], "¡Hola, señor! ☺");
      ++said;
    }
    ++lines;
  }
  EXPECT_GT(lines, 30u);
  EXPECT_EQ(said, 1u);
}

TEST(Trace, AWriteThatFailsIsReportedWithItsReason) {
  auto s = load(kScene);
  ASSERT_TRUE(s->scene);
  std::FILE* full = std::fopen("/dev/full", "wb");
  ASSERT_TRUE(full);
  Stage stage(*s->scene, {60, 0, true});
  Trace trace(full, true);
  stage.observe(&trace);
  stage.start();
  for (int i = 0; i < 600 && trace.write_error() == 0; ++i) stage.step();
  EXPECT_EQ(trace.flush(), ENOSPC);
  EXPECT_EQ(trace.write_error(), ENOSPC);
  std::fclose(full);
}

// Every event of docs/TRACE.md, with its fields, from one short scene on a stage at 10 Hz.
const char* kEveryEvent = R"(
define GROUP "Hands" of actions { "still" "wave" }
define ACTION "still" { } define ACTION "wave" { }
define ACTION "nod" { }
define ACTION "bow" { CHEST 0:40 0 0 { N0 0 0 } lasts 0.5 seconds }
define DECISION_RULE "keen" { factor { its "keen" } }
define SCRIPT "s"
{
  { "wave" for 1 second "nod" for 0.5 seconds "bow" }
  { set my "sympathy toward" "B" to .5 set my "where" to my location }
  { choose from { "wave" } based on "keen" }
  { cue { "B" } to "answer" }
  { say "Hi there" }
  { show button "Go" to "nod" show slider "Mood" for my "mood" from -1 to 1 hide "Go" }
  { steer forward }
  { choose from { "A" } }
}
define SCRIPT "answer" { }
define ACTOR "A" { at 1 0 2 "mood" is 0 starts with { "s" } }
define ACTOR "B" { }
)";

std::vector<std::string> lines_of(const std::string& scene, double seconds, double rate) {
  auto s = load(scene);
  EXPECT_TRUE(s->scene) << s->diagnostics.render(s->sources);
  if (!s->scene) return {};
  struct Lines final : Observer {
    std::vector<std::string> lines;
    void on_event(const Stage& stage, const mind::Event& event) override {
      lines.push_back(Trace::line(stage, event));
    }
  } lines;
  Stage stage(*s->scene, {rate, 0, true});
  stage.observe(&lines);
  stage.start();
  while (stage.time() + 1e-9 < seconds) stage.step();
  return lines.lines;
}

std::string joined(const std::vector<std::string>& lines) {
  std::string out;
  for (const std::string& line : lines) out += line + "\n";
  return out;
}

bool has(const std::vector<std::string>& lines, const std::string& line) {
  return std::find(lines.begin(), lines.end(), line) != lines.end();
}

// The lines kEveryEvent must give, among others. (At 1 the words have been said; the clause goes
// on a step later, once "completed" is committed.)
const char* const kEveryEventLines[] = {
    R"({"t":0,"actor":"A","event":"script.start","group":"s","script":"s"})",
    R"({"t":0,"actor":"A","event":"action.select","group":"Hands","action":"wave","for":1})",
    R"({"t":0,"actor":"A","event":"action.select","group":"bow","action":"bow"})",
    R"({"t":0,"actor":"A","event":"property.set","owner":"A","property":"sympathy toward","argument":"B","value":0.5})",
    R"({"t":0,"actor":"A","event":"property.set","owner":"A","property":"where","value":[1,0,2]})",
    R"({"t":0,"actor":"A","event":"warning","message":"every candidate weighs 0 under \"keen\"; choosing uniformly"})",
    R"({"t":0,"actor":"A","event":"choice","rule":"keen","candidates":["wave"],"weights":[0],"picked":"wave"})",
    R"({"t":0,"actor":"A","event":"cue","to":["B"],"script":"answer"})",
    R"({"t":0,"actor":"B","event":"script.start","group":"answer","script":"answer","by":"A"})",
    R"({"t":0,"actor":"B","event":"script.stop","group":"answer","script":"answer","reason":"finished"})",
    R"({"t":0,"actor":"A","event":"say","text":"Hi there","seconds":1})",
    R"({"t":0.5,"actor":"A","event":"action.release","group":"nod","action":"nod"})",
    R"({"t":0.5,"actor":"A","event":"action.done","action":"bow"})",
    R"({"t":1,"actor":"A","event":"action.select","group":"Hands","action":"still"})",
    R"({"t":1.1,"actor":"A","event":"widget.show","label":"Go","widget":"button","command":"\"nod\""})",
    R"({"t":1.1,"actor":"A","event":"widget.show","label":"Mood","widget":"slider","property":"my \"mood\"","low":-1,"high":1})",
    R"({"t":1.1,"actor":"A","event":"widget.hide","label":"Go"})",
    R"({"t":1.1,"actor":"A","event":"steer","speed":1.2,"turning":0})",
    R"({"t":1.1,"actor":"A","event":"choice","candidates":["A"],"weights":[1],"picked":"A"})",
    R"({"t":1.1,"actor":"A","event":"warning","message":"'choose from' picked an actor or place, which cannot be run; use it as a target"})",
    R"({"t":1.1,"actor":"A","event":"script.stop","group":"s","script":"s","reason":"finished"})",
};

TEST(Trace, EveryEventHasTheFieldsTraceMdGives) {
  auto lines = lines_of(kEveryEvent, 3, 10);
  ASSERT_FALSE(lines.empty());
  for (const char* line : kEveryEventLines) {
    EXPECT_TRUE(has(lines, line)) << "no line " << line << " in:\n" << joined(lines);
  }
}

TEST(Trace, TimesAreTheStepOverTheRateInTheirShortestExactForm) {
  auto lines = lines_of(
      "define SCRIPT \"s\" { { set my \"x\" to 1 / 3 } { wait 1 / 60 seconds } { repeat } }\n"
      "define ACTOR \"A\" { starts with { \"s\" } }",
      0.05, 60);
  ASSERT_GE(lines.size(), 3u);
  EXPECT_EQ(
      lines[1],
      R"({"t":0,"actor":"A","event":"property.set","owner":"A","property":"x","value":0.3333333333333333})");
  EXPECT_EQ(
      lines[2],
      R"({"t":0.016666666666666666,"actor":"A","event":"property.set","owner":"A","property":"x","value":0.3333333333333333})");
}

TEST(Trace, APoseGivesTheDrivenDofsAndEveryActionGroupsWeightsEveryStep) {
  auto s = load(
      "define GROUP \"Stances\" of actions { \"Stand\" \"Lean\" }\n"
      "define ACTION \"Stand\" { } define ACTION \"Lean\" { CHEST 0:30 0 0 { 1 0 0 } }\n"
      "define ACTOR \"A\" { starts with { \"Lean\" } } define ACTOR \"B\" { }");
  ASSERT_TRUE(s->scene) << s->diagnostics.render(s->sources);
  std::FILE* out = std::tmpfile();
  ASSERT_TRUE(out);
  Stage stage(*s->scene, {10, 0, true});
  Trace trace(out, true);
  stage.observe(&trace);
  stage.start();
  for (int i = 0; i < 30; ++i) stage.step();
  ASSERT_EQ(trace.flush(), 0);
  std::rewind(out);
  std::string text;
  char buffer[4096];
  while (std::size_t n = std::fread(buffer, 1, sizeof buffer, out)) text.append(buffer, n);
  std::fclose(out);
  std::size_t poses = 0;
  std::string last;
  for (std::size_t at = 0, end; at < text.size(); at = end + 1) {
    end = text.find('\n', at);
    std::string line = text.substr(at, end - at);
    if (line.find("\"event\":\"pose\"") == std::string::npos) continue;
    ++poses;
    last = line;
  }
  EXPECT_EQ(poses, 31u * 2u);  // at 0 and every step, for both bodies
  EXPECT_EQ(last.substr(0, last.find(",\"event\"")), R"({"t":3,"actor":"B")");
  bool leaning =
      text.find(
          R"({"t":3,"actor":"A","event":"pose","dofs":{"CHEST.pitch":30,"CHEST.roll":0,"CHEST.yaw":0},"weights":{"Stances":{"Stand":0,"Lean":1}}})") !=
      std::string::npos;
  EXPECT_TRUE(leaning) << text.substr(text.size() - std::min<std::size_t>(text.size(), 600));
}

}  // namespace
}  // namespace improv::world
