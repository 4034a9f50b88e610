// Dozens of malformed scenes: each is reported as an error that points into the file, with a
// message an author can act on, and none crashes, hangs or yields a scene.

#include <gtest/gtest.h>

#include "lang/loader.h"

namespace improv::lang {
namespace {

struct Case {
  const char* text;
  const char* message;  // a part of the first error's message
  std::uint32_t line;   // where the first error points (0: do not check)
  std::uint32_t column;
};

const Case kCases[] = {
    // Lexical
    {"define ACTION \"a\" { R_UP_ARM 1.2.3 0 0 { N0 0 0 } }", "malformed number '1.2.3'", 1, 30},
    {"define PLACE \"p\" at 5abc 0 0", "malformed number '5abc'", 1, 21},
    {"define SCRIPT \"s\" { { steer sideways } }", "forward, back, stop, left, right or straight",
     1, 29},
    {"define SCRIPT \"s\" { { steer } }", "forward, back, stop, left, right or straight", 1, 29},
    {"define SCRIPT \"s\" { { take } }", "expected the prop to take", 1, 28},
    {"define SCRIPT \"s\" { { drop { } } }", "expected the prop to drop", 1, 28},
    {"define SCRIPT \"s\" { { take \"T\" otherwise { \"a\" } }", "'}' to close the script", 0, 0},
    {"define PROP \"T\" { } define SCRIPT \"s\" { { take \"Camera\" } }",
     "only a prop or an actor can be taken", 1, 48},
    {"define PROP \"T\" { } define SCRIPT \"s\" { { wait until { \"T\" is held by } } }",
     "expected", 0, 0},
    {"define ACTION \"never closed { }", "unterminated name", 1, 15},
    {"define ACTION \"a\" { } @", "unexpected character '@'", 1, 23},
    {"define ACTION \"a\" { R_UP_ARM . 0 0 { 0 0 0 } }", "decimal point", 1, 30},
    {"define ACTION \"a\" { }\x01", "control character", 1, 22},
    {"define ACTION \"a\" { }\x7f", "control character", 1, 22},
    {"define ACTION \"a\" { } @@@@@@@@@@ define ACTOR \"b\" { }", "'@@@@@@@@…' (10 of them)", 1,
     23},
    {"define ACTION \"a\" { } \xff", "byte 0xff", 1, 23},
    {"define ACTION \"a\xc3\" { }", "must be UTF-8, and byte 0xc3 here is not", 1, 17},
    {"define SCRIPT \"s\" { { say \"caf\xe9\" } }", "must be UTF-8", 1, 31},
    {"define ACTION \"a\" { \"mood\" is \"\xed\xa0\x80\" }", "byte 0xed", 1, 32},
    // Declarations
    {"definе ACTION \"a\" { }", "unexpected character 'е'", 1, 6},
    {"define WIDGET \"a\" { }", "cannot define 'WIDGET'", 1, 8},
    {"define", "expected what to define", 1, 7},
    {"define ACTION { }", "expected the action's name", 1, 15},
    {"define ACTION \"a\"", "expected '{' to open the action", 1, 18},
    {"define ACTION \"a\" {", "expected '}' to close the action", 1, 20},
    {"define ACTION \"a\" { R_UP_ARM { N0 0 0 } }", "angle intervals of R_UP_ARM", 1, 30},
    {"define ACTION \"a\" { R_UP_ARM 1 2 3 N0 }", "expected '{' and the interpolants", 1, 36},
    {"define ACTION \"a\" { R_UP_ARM 1 2 3 { N0 0 0 }", "expected '}' to close the action", 1, 46},
    {"define ACTION \"a\" { R_UP_ARM 1 2 3 { N0 0 0 } } }", "expected a declaration", 1, 49},
    {"define ACTION \"a\" { R_UP_ARM 1: { N0 0 0 } }", "the end of the interval", 1, 33},
    {"define ACTION \"a\" { R_UP_ARM 1 2 3 { N0 0 ) } }", "expected a value", 1, 43},
    {"define ACTION \"a\" { R_UP_ARM 1 2 3 { sin(N0 0 0 } }", "')' to close the call", 1, 45},
    {"define ACTION \"a\" { tempo }", "the tempo", 1, 27},
    {"define ACTION \"a\" { lasts 2 }", "'seconds'", 1, 29},
    {"define SCRIPT \"s\" { { wait } }", "expected a value", 1, 28},
    {"define SCRIPT \"s\" { { wait 3 } }", "'seconds'", 1, 30},
    {"define SCRIPT \"s\" { { continue for between 3 12 seconds } }", "expected 'and'", 1, 46},
    {"define SCRIPT \"s\" { { wait until { my \"x\" equals 1 } }", "'}' to close the script", 1,
     55},
    {"define SCRIPT \"s\" { { set \"x\" to 1 } }", "'set' needs a property", 1, 27},
    {"define SCRIPT \"s\" { { set my \"x\" 1 } }", "expected 'to'", 1, 34},
    {"define SCRIPT \"s\" { { set my to 1 } }", "quoted property name after 'my'", 1, 30},
    {"define SCRIPT \"s\" { { cue { others } \"Listen\" } }", "expected 'to'", 1, 38},
    {"define SCRIPT \"s\" { { choose { \"a\" } } }", "expected 'from'", 1, 30},
    {"define SCRIPT \"s\" { { choose from \"a\" } }", "'{' and the list of candidates", 1, 35},
    {"define SCRIPT \"s\" { { choose from { \"a\" } based \"r\" } }", "expected 'on'", 1, 49},
    {"define SCRIPT \"s\" { { choose from { entire \"G\" } } }", "expected 'set'", 1, 44},
    {"define SCRIPT \"s\" { { wait until { my \"x\" is 3 } } }", "after 'is'", 1, 46},
    {"define SCRIPT \"s\" { { wait until { my \"x\" does equal 3 } } }", "expected 'not'", 1, 48},
    {"define SCRIPT \"s\" { { wait until { my \"x\" is greater 3 } } }", "expected 'than'", 1, 54},
    {"define SCRIPT \"s\" { { wait until { 3 is done } } }",
     "'is done' needs the name of an action", 1, 36},
    {"define SCRIPT \"s\" { { wait until { it is done } } }",
     "'is done' needs the name of an action", 1, 36},
    {"define SCRIPT \"s\" { { say hello } }", "the quoted text to say", 1, 27},
    {"define SCRIPT \"s\" { { show widget \"x\" } }", "'button', 'slider' or 'choice'", 1, 28},
    {"define SCRIPT \"s\" { { show slider \"Mood\" for 3 } }", "a slider sets a property", 1, 46},
    {"define SCRIPT \"s\" { { define } }", "expected a command", 1, 23},
    {"define SCRIPT \"s\" { { \"x\" for } }", "expected a value", 1, 31},
    {"define SCRIPT \"s\" { { wait 3 seconds ", "'}' to close the clause", 1, 38},
    {"define GROUP \"G\" { \"a\" }", "expected 'of'", 1, 18},
    {"define GROUP \"G\" of things { \"a\" }", "'actions' or 'scripts'", 1, 21},
    {"define GROUP \"G\" of actions \"a\"", "'{' and the group's members", 1, 29},
    {"GROUP Stances", "the group's members", 1, 14},
    {"GROUP G ACTION a SCRIPT b", "either actions or scripts", 1, 18},
    {"define DECISION_RULE \"r\" { factor my \"x\" }", "'{' and the factor's condition", 1, 35},
    {"define DECISION_RULE \"r\" { factor { my \"x\" } influence }", "the factor's influence", 1,
     56},
    {"define DECISION_RULE \"r\" { scale 1 }", "'subset', 'factor' or '}'", 1, 28},
    {"define DECISION-RUL \"r\" { }", "expected 'rule'", 1, 17},
    {"define SUBSET \"s\" it is \"a\"", "'{' and the subset's condition", 1, 19},
    {"define ACTOR \"A\" { model }", "the model's name", 1, 26},
    {"define ACTOR \"A\" { controlled by me }", "expected 'user'", 1, 34},
    {"define ACTOR \"A\" { \"Courage\" .7 }", "expected a property", 1, 20},
    {"define ACTOR \"A\" { starts with \"greeting\" }", "'{' and the commands", 1, 32},
    {"define PLACE \"p\" at 1 2", "expected a coordinate", 1, 24},
    {"define PLACE \"p\" 1 2 3", "expected 'at'", 1, 18},
    {"define BUFFER \"a\" \"b\"", "expected 'for'", 1, 19},
    {"define MODEL \"m\" { limb \"x\" }", "'part', 'deform' or '}'", 1, 20},
    {"define MODEL \"m\" { part \"x\" size 1 2 }", "a size", 1, 38},
    {"include gestures.improv", "the quoted name of the file to include", 1, 9},
    {"define ACTION \"a\" { R_UP_ARM 1 2 3 { "
     "((((((((((((((((((((((((((((((((((((((((((((((((((((((((((((((((((((((((((((((((((((((((((((("
     "((((((((((((((((((((((((((((((((((((((((((((((((((((((((((((((((((((((((((((((((((((((((((((("
     "((((((((((((((((((((((((N0 0 0 } }",
     "nested too deeply", 1, 0},
    {"define SCRIPT \"s\" { { define ACTION \"x\" { } } }", "expected a command", 1, 23},
    {"define SCRIPT \"s\" { { if my \"x\" is 1 } }", "'if' is reserved for a later version", 1, 23},
    // Resolution
    {"define SCRIPT \"s\" { { \"nope\" } }", "unknown action or script \"nope\"", 1, 23},
    {"define ACTION \"R\" { R_HAND.X -.1:.2 { N1 } }", "lower case: R_HAND.x, not R_HAND.X", 1, 21},
    {"define ACTION \"R\" { R_HAND.Pitch 0:30 { N0 } }", "R_HAND.pitch, not R_HAND.Pitch", 1, 21},
    {"define ACTION \"A\" { R_UP_ARM 0:30 0 0 { N10 0 0 } }", "the octaves of noise are N0 to N9",
     1, 41},
    {"define ACTION \"B\" { L_UP_ARM 0:30 0 0 { sin (t) 0 0 } }", "write `sin(t)`, with no space",
     1, 21},
    {"define ACTION \"a\" { R_UP_ARM 1 2 { N0 N0 } }", "a part takes three", 1, 21},
    {"define ACTION \"a\" { R_UP_ARM 1 2 3 { N0 } }", "3 intervals but 1 interpolant", 1, 21},
    {"define ACTION \"a\" { R_HAND.twist 1 { N0 } }", "unknown DOF 'twist'", 1, 21},
    {"define ACTION \"a\" { R_HAND.x 1 { \"x\" } }", "a quoted name cannot stand in one", 1, 34},
    {"define ACTION \"a\" { R_HAND.x 1 { my location } }", "a location cannot stand in one", 1, 34},
    {"define ACTION \"a\" { R_HAND.x 1 { sin(1, 2) } }", "sin takes 1 argument, not 2", 1, 34},
    {"define ACTION \"a\" { R_HAND.x 1 { wobble(1) } }", "", 1, 0},
    {"define ACTION \"a\" { tempo -1 }", "tempo must be greater than 0", 1, 1},
    {"define ACTION \"a\" { tempo 0 }", "tempo must be greater than 0", 1, 1},
    {"define ACTION \"a\" { moves to \"Camera\" speed 0 }", "a speed must be greater than 0", 1, 1},
    {"define ACTION \"a\" { transition -1 seconds }", "", 1, 0},
    {"define SCRIPT \"s\" { { wait -2 seconds } }", "a duration cannot be negative", 1, 28},
    {"define SCRIPT \"s\" { { continue for between 5 and 2 seconds } }", "B cannot be less than A",
     1, 50},
    {"define SCRIPT \"s\" { { wait until { current \"G\" is \"done\" } } }", "unknown group \"G\"",
     1, 44},
    {"define SCRIPT \"s\" { { wait until { my location equals nowhere } } }",
     "unknown actor or place \"nowhere\"", 1, 55},
    {"define SCRIPT \"s\" { { choose from { } } }", "needs at least one candidate", 1, 23},
    {"define SCRIPT \"s\" { { choose from { entire set of \"G\" } } }", "unknown group \"G\"", 1,
     51},
    {"define SCRIPT \"s\" { { cue { \"Nobody\" } to \"s\" } }",
     "unknown action, script or actor \"Nobody\"", 1, 29},
    {"define ACTION \"a\" { } define SCRIPT \"a\" { }", "names both an action and a script", 1, 37},
    {"define GROUP \"G\" of actions { \"a\" } define GROUP \"G\" of actions { }",
     "group \"G\" is defined twice", 1, 50},
    {"define ACTOR \"A\" { uses { \"Nothing\" } }", "unknown group \"Nothing\"", 1, 27},
    {"define ACTOR \"A\" { at nowhere }", "unknown place \"nowhere\"", 1, 23},
    {"define ACTOR \"A\" { \"x\" is my \"y\" }", "a property's value here", 1, 27},
    {"define ACTOR \"A\" { \"sympathy toward\" \"Nobody\" is .2 }",
     "unknown actor or place \"Nobody\"", 1, 38},
    {"define MODEL \"m\" { part \"a\" part \"b\" }", "needs 'on' and its parent part", 1, 29},
    {"define MODEL \"m\" { part \"a\" part \"b\" on \"c\" }", "not a part defined before it", 1,
     41},
    {"define MODEL \"m\" { part \"a\" part \"a\" on \"a\" }", "part \"a\" is defined twice", 1, 34},
    {"define MODEL \"m\" { part \"a\" shape blob }", "unknown shape \"blob\"", 1, 35},
    {"define MODEL \"m\" { part \"a\" size -1 1 1 }", "cannot be negative", 1, 20},
    {"define MODEL \"m\" { part \"a\" deform \"SMILE\" on \"face\" }", "has no part \"face\"", 1,
     47},
    {"define BUFFER \"a\" for \"b\"", "unknown action \"a\"", 1, 15},
    {"define ACTION \"a\" { } define BUFFER \"a\" for \"a\"", "cannot buffer itself", 1, 37},
    {"define ACTION \"a\" { } define ACTION \"b\" { } define ACTION \"c\" { } "
     "define GROUP \"G\" of actions { \"a\" \"b\" \"c\" } "
     "define BUFFER \"b\" for \"a\" define BUFFER \"c\" for \"a\"",
     "action \"a\" already has a buffering action, \"b\"", 1, 137},
    {"define ACTION \"a\" { } define ACTION \"b\" { } define GROUP \"G\" of actions { \"a\" } "
     "define GROUP \"H\" of actions { \"b\" } define BUFFER \"b\" for \"a\"",
     "must be in the same group as the action it buffers: \"b\" is in \"H\", \"a\" in \"G\"", 1, 0},
    {"define DECISION_RULE \"r\" { subset \"nobody\" factor { my \"x\" } }",
     "unknown subset \"nobody\"", 1, 35},
    {"define ACTION \"A\" { } define SCRIPT \"s\" { { choose from { \"A\" 1 } based on \"r\" } } "
     "define DECISION_RULE \"r\" { }",
     "weights or a decision rule, not both", 1, 76},
};

class Malformed : public testing::TestWithParam<Case> {};

TEST_P(Malformed, IsAnErrorThatPointsIntoTheFile) {
  const Case& c = GetParam();
  SourceSet sources;
  Diagnostics diagnostics;
  auto scene = load_scene_text({{"bad.improv", c.text}}, sources, diagnostics);
  EXPECT_FALSE(scene.has_value());
  ASSERT_TRUE(diagnostics.has_errors());
  const Diagnostic& first =
      *std::find_if(diagnostics.all().begin(), diagnostics.all().end(),
                    [](const Diagnostic& d) { return d.severity == Severity::error; });
  EXPECT_NE(first.message.find(c.message), std::string::npos)
      << "expected \"" << c.message << "\" in: " << diagnostics.render(sources);
  ASSERT_EQ(sources.file(first.pos.file).path(), "bad.improv") << diagnostics.render(sources);
  if (c.line != 0) {
    EXPECT_EQ(first.pos.line, c.line) << diagnostics.render(sources);
  }
  if (c.column != 0) {
    EXPECT_EQ(first.pos.column, c.column) << diagnostics.render(sources);
  }
  std::string rendered = diagnostics.render(sources);
  EXPECT_NE(rendered.find("bad.improv:"), std::string::npos);
  EXPECT_NE(rendered.find("^"), std::string::npos);
}

INSTANTIATE_TEST_SUITE_P(Scenes, Malformed, testing::ValuesIn(kCases));

TEST(Malformed, EveryPrefixOfAPaperScriptIsHandled) {
  std::string text =
      "define SCRIPT \"Tell Joke\" { { do \"Turn to Face\" to choose from { others except player } "
      "} "
      "{ cue { others except player } to \"Listen To Joke\" to me } { wait until { current "
      "\"Joke\" is "
      "\"completed\" } } { do \"Laugh\" for 3 seconds } }";
  for (std::size_t n = 0; n <= text.size(); ++n) {
    SourceSet sources;
    Diagnostics diagnostics;
    auto scene = load_scene_text({{"prefix.improv", text.substr(0, n)}}, sources, diagnostics);
    for (const Diagnostic& d : diagnostics.all()) {
      if (d.pos.file == SourcePos::kNoFile) continue;
      EXPECT_LE(d.pos.line, sources.file(d.pos.file).line_count() + 1);
    }
  }
}

}  // namespace
}  // namespace improv::lang
