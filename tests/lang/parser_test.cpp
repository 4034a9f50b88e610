#include "lang/parser.h"

#include <gtest/gtest.h>

#include "lang/lexer.h"
#include "lang/printer.h"

namespace improv::lang {
namespace {

struct Parsed {
  SourceSet sources;
  Diagnostics diagnostics;
  ast::File file;
  std::string errors() const { return diagnostics.render(sources); }
};

std::unique_ptr<Parsed> parse(std::string text) {
  auto out = std::make_unique<Parsed>();
  std::uint32_t id = out->sources.add("t.improv", std::move(text));
  auto tokens = lex(out->sources.file(id), id, out->diagnostics);
  out->file = parse_file(tokens, id, out->diagnostics);
  return out;
}

// The first clause's commands of the only script, printed.
std::string clause(const std::string& commands) {
  auto p = parse("define SCRIPT \"s\" { { " + commands + " } }");
  if (p->diagnostics.has_errors()) return "ERROR " + p->errors();
  std::string out;
  for (const auto& c : p->file.scripts.at(0).clauses.at(0).commands) {
    if (!out.empty()) out += " | ";
    out += print(*c);
  }
  return out;
}

// The condition of `wait until { ... }`, printed with every operator made visible.
const ast::Condition& until(const Parsed& p) {
  return *p.file.scripts.at(0).clauses.at(0).commands.at(0)->until;
}

TEST(Parser, ReadsAnActionLineAsIntervalsAndInterpolants) {
  auto p = parse("define ACTION \"Talk Gesture1\" { R_UP_ARM 25:55 0 -35:65 { N0 0 N0 } }");
  ASSERT_FALSE(p->diagnostics.has_errors()) << p->errors();
  const ast::ActionLine& line = p->file.actions.at(0).lines.at(0);
  EXPECT_EQ(line.target.text, "R_UP_ARM");
  ASSERT_EQ(line.ranges.size(), 3u);
  EXPECT_TRUE(line.ranges[0].interval);
  EXPECT_EQ(line.ranges[0].low, 25);
  EXPECT_EQ(line.ranges[0].high, 55);
  EXPECT_FALSE(line.ranges[1].interval);
  EXPECT_EQ(line.ranges[2].low, -35);
  EXPECT_EQ(line.ranges[2].high, 65);
  ASSERT_EQ(line.interpolants.size(), 3u);
  EXPECT_EQ(line.interpolants[0]->kind, ast::ExprKind::noise);
}

TEST(Parser, ASignWithSpaceBeforeAndNoneAfterStartsTheNextInterpolant) {
  auto p = parse(
      "define ACTION \"a\" { A 0 0 0 { N0 -N1 0 } B 0 0 0 { N0 - N1 0 0 } C 0 0 0 { N0-N1 0 0 } }");
  ASSERT_FALSE(p->diagnostics.has_errors()) << p->errors();
  const auto& lines = p->file.actions.at(0).lines;
  EXPECT_EQ(lines[0].interpolants.size(), 3u);
  EXPECT_EQ(lines[0].interpolants[1]->kind, ast::ExprKind::negate);
  EXPECT_EQ(lines[1].interpolants.size(), 3u);
  EXPECT_EQ(lines[1].interpolants[0]->kind, ast::ExprKind::subtract);
  EXPECT_EQ(lines[2].interpolants[0]->kind, ast::ExprKind::subtract);
}

TEST(Parser, InterpolantsAreExpressions) {
  auto p = parse(
      "define ACTION \"a\" { R_HAND.x -.2:.2 { clamp(.5 + .5 * sin(2 * pi * t) * my \"energy\", 0, "
      "1) } }");
  ASSERT_FALSE(p->diagnostics.has_errors()) << p->errors();
  EXPECT_EQ(print(*p->file.actions.at(0).lines.at(0).interpolants.at(0)),
            "clamp(0.5 + 0.5 * sin(2 * pi * t) * my \"energy\", 0, 1)");
}

TEST(Parser, ANegatedNegativeNumberPrintsWithoutStartingAComment) {
  auto p = parse("define ACTION \"a\" { R_HAND.x 0:1 { - -3 } }");
  ASSERT_FALSE(p->diagnostics.has_errors()) << p->errors();
  std::string printed = print(p->file);
  EXPECT_NE(printed.find("{ -(-3) }"), std::string::npos) << printed;
  auto again = parse(printed);
  EXPECT_FALSE(again->diagnostics.has_errors()) << again->errors();
  EXPECT_EQ(print(again->file), printed);
}

TEST(Parser, AnActionMayBeEmptyAndCarryPropertiesAndTags) {
  auto p = parse(
      "define ACTION \"No_waving\" { }  define ACTION \"Nod\" { \"confidence\" is .6 is "
      "\"reactive\" and \"conversational\" tempo 2 lasts 1.5 seconds }");
  ASSERT_FALSE(p->diagnostics.has_errors()) << p->errors();
  EXPECT_TRUE(p->file.actions.at(0).lines.empty());
  const ast::ActionDecl& nod = p->file.actions.at(1);
  EXPECT_EQ(nod.properties.at(0).name.text, "confidence");
  EXPECT_EQ(nod.tags.at(0).tags.size(), 2u);
  EXPECT_EQ(*nod.tempo, 2);
}

TEST(Parser, AnImportedActionNamesItsFileAndHowItPlaysIt) {
  auto p = parse(
      "define ACTION \"Pirouette\" from \"moves/pirouette.bvh\"\n"
      "define ACTION \"Wave\" from \"wave.bvh\" { from .5 to 2 seconds at speed 1.5 once in "
      "place only the arms and R_HAND joint \"mixamorig:LeftArm\" is L_UP_ARM HEAD.yaw -5:5 { N0 } "
      "transition .2 seconds }\n"
      "define ACTION \"Only\" from \"a.bvh\" { only L_UP_ARM L_LO_ARM HEAD 0 0 0 { 0 0 0 } }");
  ASSERT_FALSE(p->diagnostics.has_errors()) << p->errors();
  const ast::ActionDecl& pirouette = p->file.actions.at(0);
  ASSERT_TRUE(pirouette.motion);
  EXPECT_EQ(pirouette.motion->path, "moves/pirouette.bvh");
  const ast::MotionImport& wave = *p->file.actions.at(1).motion;
  EXPECT_EQ(*wave.first, .5);
  EXPECT_EQ(*wave.last, 2);
  EXPECT_EQ(*wave.speed, 1.5);
  EXPECT_FALSE(*wave.loops);
  EXPECT_TRUE(wave.in_place);
  ASSERT_EQ(wave.only.size(), 2u);
  EXPECT_TRUE(wave.only[0].set);
  EXPECT_EQ(wave.only[0].name.text, "arms");
  EXPECT_FALSE(wave.only[1].set);
  ASSERT_EQ(wave.joints.size(), 1u);
  EXPECT_EQ(wave.joints[0].joint.text, "mixamorig:LeftArm");
  EXPECT_EQ(wave.joints[0].part.text, "L_UP_ARM");
  EXPECT_EQ(p->file.actions.at(1).lines.size(), 1u);
  // `only` takes part names up to the part line that follows.
  const ast::ActionDecl& only = p->file.actions.at(2);
  EXPECT_EQ(only.motion->only.size(), 2u);
  EXPECT_EQ(only.lines.size(), 1u);
  // The canonical text reads back to itself.
  std::string printed = print(p->file);
  EXPECT_NE(printed.find("define ACTION \"Pirouette\" from \"moves/pirouette.bvh\"\n"),
            std::string::npos)
      << printed;
  EXPECT_NE(printed.find("  only the arms and R_HAND\n"), std::string::npos) << printed;
  auto again = parse(printed);
  EXPECT_FALSE(again->diagnostics.has_errors()) << again->errors();
  EXPECT_EQ(print(again->file), printed);
}

// `weighted by { EXPR }` (docs/LANGUAGE.md §4.4): one interpolant in braces, on any action.
TEST(Parser, AnActionIsWeightedByOneInterpolantAndPrintsBackToItself) {
  auto p = parse(
      "define ACTION \"Strut\" from \"strut.bvh\" { in place weighted by { clamp(my \"mood\", 0, "
      "1) } }\n"
      "define ACTION \"Sway\" { weighted by { 1 - my \"mood\" * N0 } CHEST 0:5 0 0 { N1 0 0 } }");
  ASSERT_FALSE(p->diagnostics.has_errors()) << p->errors();
  ASSERT_TRUE(p->file.actions.at(0).weighted_by);
  EXPECT_EQ(p->file.actions.at(0).weighted_by->kind, ast::ExprKind::call);
  EXPECT_TRUE(p->file.actions.at(0).motion->in_place);
  EXPECT_TRUE(p->file.actions.at(1).weighted_by);
  EXPECT_EQ(p->file.actions.at(1).lines.size(), 1u);
  std::string printed = print(p->file);
  EXPECT_NE(printed.find("  weighted by { clamp(my \"mood\", 0, 1) }\n"), std::string::npos)
      << printed;
  auto again = parse(printed);
  EXPECT_FALSE(again->diagnostics.has_errors()) << again->errors() << printed;
  EXPECT_EQ(print(again->file), printed);
  // Two interpolants (a sign with space before it starts the next) are not one weight.
  auto two = parse("define ACTION \"a\" { weighted by { 1 -my \"mood\" } }");
  EXPECT_NE(two->errors().find("'}' after the weight"), std::string::npos) << two->errors();
  auto bare = parse("define ACTION \"a\" { weighted by my \"mood\" }");
  EXPECT_NE(bare->errors().find("'{' and the weight"), std::string::npos) << bare->errors();
}

TEST(Parser, AnImportOptionOutsideAnImportedActionIsAnError) {
  auto p = parse("define ACTION \"a\" { once }");
  EXPECT_TRUE(p->diagnostics.has_errors());
  auto q = parse("define ACTION \"a\" from wave.bvh");
  EXPECT_NE(q->errors().find("the motion file's name in quotes"), std::string::npos) << q->errors();
}

TEST(Parser, ScriptWithoutDefineAndCommandsStraightInsideItsBraces) {
  auto p =
      parse("SCRIPT \"Rock Paper Scissors\" { choose from { \"Rock\" \"Paper\" \"Scissors\" } }");
  ASSERT_FALSE(p->diagnostics.has_errors()) << p->errors();
  const ast::ScriptDecl& s = p->file.scripts.at(0);
  EXPECT_FALSE(s.defined);
  ASSERT_EQ(s.clauses.size(), 1u);
  EXPECT_EQ(s.clauses[0].commands.at(0)->kind, ast::CommandKind::choose);
}

TEST(Parser, ReadsEveryClauseCommandOfThePaper) {
  EXPECT_EQ(clause("\"X\""), "\"X\"");
  EXPECT_EQ(clause("do \"X\""), "do \"X\"");
  EXPECT_EQ(clause("do \"X\" to player"), "do \"X\" to player");
  EXPECT_EQ(clause("\"X\" for 2 seconds"), "\"X\" for 2 seconds");
  EXPECT_EQ(clause("\"bow\" toward \"Camera\""), "\"bow\" toward \"Camera\"");
  EXPECT_EQ(clause("\"wave\" for 2 seconds \"talk\" for 6 seconds"),
            "\"wave\" for 2 seconds | \"talk\" for 6 seconds");
  EXPECT_EQ(clause("wait 4 seconds"), "wait 4 seconds");
  EXPECT_EQ(clause("wait 1 second"), "wait 1 second");
  EXPECT_EQ(clause("continue for 3 seconds"), "continue for 3 seconds");
  EXPECT_EQ(clause("continue for between 3 and 12 seconds"),
            "continue for between 3 and 12 seconds");
  EXPECT_EQ(clause("continue until { my location equals center }"),
            "continue until { my location equals center }");
  EXPECT_EQ(clause("wait until { current \"Joke\" is \"completed\" }"),
            "wait until { current \"Joke\" is \"completed\" }");
  EXPECT_EQ(clause("repeat"), "repeat");
  EXPECT_EQ(clause("set my \"Appetite\" to 0"), "set my \"Appetite\" to 0");
  EXPECT_EQ(clause("set its \"mood\" to .2"), "set its \"mood\" to 0.2");
  EXPECT_EQ(clause("set \"mood\" of \"Otto\" to my \"mood\" - .1"),
            "set \"mood\" of \"Otto\" to my \"mood\" - 0.1");
  EXPECT_EQ(clause("cue { others except player } to \"Listen To Joke\" to me"),
            "cue { others except player } to \"Listen To Joke\" to me");
  EXPECT_EQ(clause("do \"Turn to Face\" to choose from { others except player }"),
            "do \"Turn to Face\" to choose from { others except player }");
  EXPECT_EQ(clause("say \"No soap, radio!\""), "say \"No soap, radio!\"");
  EXPECT_EQ(clause("Walk Stand"), "Walk | Stand");
}

TEST(Parser, ReadsChoices) {
  EXPECT_EQ(clause("choose from { \"Rock\" .5 \"Paper\" .3 \"Scissors\" .1 }"),
            "choose from { \"Rock\" 0.5 \"Paper\" 0.3 \"Scissors\" 0.1 }");
  EXPECT_EQ(clause("choose from (\"Fight\" \"Flee\") based on \"how courageous\""),
            "choose from ( \"Fight\" \"Flee\" ) based on \"how courageous\"");
  EXPECT_EQ(clause("choose from { entire set of \"Stances\" } based on \"r\""),
            "choose from { entire set of \"Stances\" } based on \"r\"");
  EXPECT_EQ(clause("choose from { everyone except me player }"),
            "choose from { everyone except me player }");
}

TEST(Parser, ReadsEveryFuzzyComparisonOfAppendixB) {
  EXPECT_EQ(clause("wait until { my \"a\" equals 1 }"), "wait until { my \"a\" equals 1 }");
  EXPECT_EQ(clause("wait until { my \"a\" does not equal 1 }"),
            "wait until { my \"a\" does not equal 1 }");
  EXPECT_EQ(clause("wait until { my \"a\" doesn't equal 1 }"),
            "wait until { my \"a\" doesn't equal 1 }");
  EXPECT_EQ(clause("wait until { my \"a\" is not equal to 1 }"),
            "wait until { my \"a\" is not equal to 1 }");
  EXPECT_EQ(clause("wait until { my \"a\" is greater than 1 }"),
            "wait until { my \"a\" is greater than 1 }");
  EXPECT_EQ(clause("wait until { my \"a\" is not greater than 1 }"),
            "wait until { my \"a\" is not greater than 1 }");
  EXPECT_EQ(clause("wait until { my \"a\" is less than 1 }"),
            "wait until { my \"a\" is less than 1 }");
  EXPECT_EQ(clause("wait until { my \"a\" is not less than 1 }"),
            "wait until { my \"a\" is not less than 1 }");
  EXPECT_EQ(clause("wait until { my \"a\" is between .2 and .4 to within .1 }"),
            "wait until { my \"a\" is between 0.2 and 0.4 to within 0.1 }");
  EXPECT_EQ(clause("wait until { my \"a\" equals its \"b\" to within .3 }"),
            "wait until { my \"a\" equals its \"b\" to within 0.3 }");
  EXPECT_EQ(clause("wait until { my \"a\" equals 1 to within .2 below and .5 above }"),
            "wait until { my \"a\" equals 1 to within 0.2 below and 0.5 above }");
  EXPECT_EQ(clause("wait until { my \"a\" equals 1 to within .2 below and my \"b\" equals 2 }"),
            "wait until { my \"a\" equals 1 to within 0.2 below and my \"b\" equals 2 }");
}

TEST(Parser, TheSpreadBelowAndAboveAreKeptApart) {
  auto p = parse(
      "define SCRIPT \"s\" { { wait until { my \"a\" equals 1 to within .2 below and .5 above } } "
      "}");
  ASSERT_FALSE(p->diagnostics.has_errors()) << p->errors();
  const ast::Condition& c = until(*p);
  ASSERT_EQ(c.kind, ast::ConditionKind::compare);
  EXPECT_EQ(c.spread.below->number, 0.2);
  EXPECT_EQ(c.spread.above->number, 0.5);
  EXPECT_FALSE(c.spread.both);
}

TEST(Parser, PropertiesMayTakeAnArgument) {
  auto p = parse(
      "define SCRIPT \"s\" { { wait until { my \"sympathy toward\" player does not equal its "
      "\"mood\" to within .4 } } }");
  ASSERT_FALSE(p->diagnostics.has_errors()) << p->errors();
  const ast::Condition& c = until(*p);
  ASSERT_EQ(c.left->kind, ast::ExprKind::property);
  ASSERT_EQ(c.left->operands.size(), 1u);
  EXPECT_EQ(c.left->operands[0]->subject, ast::Subject::player);
  EXPECT_TRUE(c.negated);
}

TEST(Parser, TagsJoinWithAndBeforeOr) {
  auto p = parse(
      "define SUBSET \"Listening?\" { it is \"reactive\" and \"conversational\" or \"generic\" }");
  ASSERT_FALSE(p->diagnostics.has_errors()) << p->errors();
  const ast::Condition& c = *p->file.subsets.at(0).condition;
  ASSERT_EQ(c.kind, ast::ConditionKind::either);
  EXPECT_EQ(c.operands[0]->kind, ast::ConditionKind::both);
  EXPECT_EQ(c.operands[1]->kind, ast::ConditionKind::is_tag);
  EXPECT_EQ(c.operands[1]->tag.text, "generic");
  EXPECT_EQ(print(c), "it is \"reactive\" and it is \"conversational\" or it is \"generic\"");
}

TEST(Parser, ConditionsNestWithParenthesesAndNot) {
  EXPECT_EQ(
      clause("wait until { not (my \"a\" equals 1 or my \"b\" equals 2) and \"bow\" is done }"),
      "wait until { not (my \"a\" equals 1 or my \"b\" equals 2) and \"bow\" is done }");
  EXPECT_EQ(clause("wait until { (my \"a\" + 1) * 2 is greater than 3 }"),
            "wait until { (my \"a\" + 1) * 2 is greater than 3 }");
}

TEST(Parser, ReadsDecisionRulesInEveryPaperSpelling) {
  auto p = parse(
      "define DECISION_RULE \"a\" { factor { his/her \"Charisma\" } influence .8 }\n"
      "define DECISION-RULE: \"b\" { subset \"S\" scale .8 factor { my \"x\" equals its \"y\" to "
      "within .5 } }\n"
      "define DECISION-RULE \"c\" factor { his/her \"Charisma\" } influence .8 factor { his/her "
      "\"Intelligence\" }\n"
      "define SUBSET: \"S\" { his/her \"Gender\" doesn't equal my \"Preferred Gender\" }");
  ASSERT_FALSE(p->diagnostics.has_errors()) << p->errors();
  ASSERT_EQ(p->file.rules.size(), 3u);
  EXPECT_EQ(p->file.rules[0].sections.at(0).factors.at(0).influence, 0.8);
  EXPECT_TRUE(p->file.rules[1].colon);
  EXPECT_EQ(p->file.rules[1].sections.at(0).subset->text, "S");
  EXPECT_EQ(p->file.rules[1].sections.at(0).scale, 0.8);
  EXPECT_FALSE(p->file.rules[2].braced);
  EXPECT_EQ(p->file.rules[2].sections.at(0).factors.size(), 2u);
  EXPECT_FALSE(p->file.rules[2].sections.at(0).factors[1].influence.has_value());
  EXPECT_EQ(p->file.subsets.size(), 1u);
}

TEST(Parser, ReadsTheDeclarationsThePaperImplies) {
  auto p = parse(R"(
define GROUP "Gestures" of actions { "No_waving" "Wave_left" "Wave_right" }
define GROUP "BEHAVIOR" of scripts { "Sleeping" "Eating" "Talking" }
define ACTOR "Otto" { model "humanoid"  controlled by user  "Courage" is .7  "Gender" is "Male"  "sympathy toward" "Elli" is .2  starts with { "greeting" } }
define PLACE "center" at 0 0 0
define BUFFER "Hands_at_sides" for "Hands_behind_back"
define MODEL "bat" { part "BODY" size .2 .1 .3   part "L_WING" on "BODY" at -.1 0 0 size .4 .02 .2 }
include "gestures.improv"
)");
  ASSERT_FALSE(p->diagnostics.has_errors()) << p->errors();
  EXPECT_EQ(p->file.groups.at(0).members.size(), 3u);
  EXPECT_EQ(p->file.groups.at(1).kind, ast::GroupKind::scripts);
  const ast::ActorDecl& otto = p->file.actors.at(0);
  EXPECT_TRUE(otto.controlled_by_user);
  EXPECT_EQ(otto.properties.size(), 3u);
  EXPECT_EQ(otto.properties[2].argument->text, "Elli");
  EXPECT_EQ(otto.starts_with.size(), 1u);
  EXPECT_EQ(p->file.places.at(0).name.text, "center");
  EXPECT_EQ(p->file.buffers.at(0).buffered.text, "Hands_behind_back");
  EXPECT_EQ(p->file.models.at(0).parts.at(1).parent->text, "BODY");
  EXPECT_EQ(p->file.models.at(0).parts.at(1).at.x, -0.1);
  EXPECT_EQ(p->file.includes.at(0).path.text, "gestures.improv");
}

TEST(Parser, ReadsThePapersGroupListing) {
  auto p = parse("GROUP Stances ACTION Stand ACTION Walk GROUP Gestures ACTION No_waving");
  ASSERT_FALSE(p->diagnostics.has_errors()) << p->errors();
  ASSERT_EQ(p->file.groups.size(), 2u);
  EXPECT_EQ(p->file.groups[0].members.size(), 2u);
  EXPECT_EQ(p->file.groups[1].members.at(0).text, "No_waving");
}

TEST(Parser, LineBreaksCarryNoMeaning) {
  auto one = parse("define SCRIPT \"greeting\" { { \"enter\" } { wait 4 seconds } }");
  auto many =
      parse("define\nSCRIPT\n\"greeting\"\n{\n{\n\"enter\"\n}\n{\nwait\n4\nseconds\n}\n}\n");
  ASSERT_FALSE(one->diagnostics.has_errors());
  ASSERT_FALSE(many->diagnostics.has_errors());
  EXPECT_EQ(print(one->file), print(many->file));
}

TEST(Parser, ReadsWidgetCommands) {
  EXPECT_EQ(clause("show button \"Tell a joke\" to do \"Tell Joke\""),
            "show button \"Tell a joke\" to do \"Tell Joke\"");
  EXPECT_EQ(clause("show button \"Both\" to { \"a\" \"b\" }"),
            "show button \"Both\" to { \"a\" \"b\" }");
  EXPECT_EQ(clause("show slider \"Mood\" for my \"mood\" from 0 to 1"),
            "show slider \"Mood\" for my \"mood\" from 0 to 1");
  EXPECT_EQ(clause("show choice \"Wave\" from { \"Wave_left\" \"Wave_right\" }"),
            "show choice \"Wave\" from { \"Wave_left\" \"Wave_right\" }");
  EXPECT_EQ(clause("hide \"Tell a joke\""), "hide \"Tell a joke\"");
}

TEST(Parser, ReadsSteering) {
  for (const char* word : {"forward", "back", "stop", "left", "right", "straight"}) {
    EXPECT_EQ(clause(std::string("steer ") + word), std::string("steer ") + word);
  }
  EXPECT_EQ(clause("steer forward steer left"), "steer forward | steer left");
}

TEST(Parser, ReportsEveryBrokenDeclarationInOnePass) {
  auto p = parse(
      "define ACTION \"a\" { R_UP_ARM 1 2 { N0 } }\n"
      "define SCRIPT \"s\" { { wait 3 } }\n"
      "define PLACE \"p\" at 1 2\n"
      "define SCRIPT \"ok\" { { \"a\" } }\n");
  EXPECT_EQ(p->diagnostics.error_count(), 2) << p->errors();
  EXPECT_EQ(p->file.scripts.size(), 1u);  // the good script after the errors is still read
  EXPECT_EQ(p->file.scripts.at(0).name.text, "ok");
}

TEST(Parser, ResumesAfterAnErrorAtDeclarationsWithoutDefine) {
  auto p = parse("define ACTION \"a\" { R_UP_ARM } SCRIPT \"s\" { { \"a\" } } GROUP G ACTION a");
  EXPECT_EQ(p->diagnostics.error_count(), 1) << p->errors();
  EXPECT_EQ(p->file.scripts.size(), 1u);
  EXPECT_EQ(p->file.groups.size(), 1u);
}

TEST(Parser, ParsesDirectiveCommands) {
  SourceSet sources;
  Diagnostics diagnostics;
  std::uint32_t id = sources.add("<directive>", "set my \"mood\" to .3 \"Wave_left\"");
  auto tokens = lex(sources.file(id), id, diagnostics);
  auto commands = parse_commands(tokens, diagnostics);
  ASSERT_EQ(commands.size(), 2u);
  EXPECT_EQ(commands[0]->kind, ast::CommandKind::set);
  EXPECT_EQ(commands[1]->name.text, "Wave_left");
}

// Holding a prop (docs/LANGUAGE.md §8.9): `take P [otherwise …]`, `drop P`, `P is held [by X]`.
TEST(Parser, ReadsTakeWithWhatToDoOtherwiseAndDrop) {
  EXPECT_EQ(clause("take \"Tray\""), "take \"Tray\"");
  EXPECT_EQ(clause("TAKE it DROP Tray"), "take it | drop Tray");
  // One command after `otherwise`, or several in braces; printed braced, so that the clause's
  // next command stays the clause's.
  EXPECT_EQ(clause("take \"Tray\" otherwise \"Shrug\" \"Wave\""),
            "take \"Tray\" otherwise { \"Shrug\" } | \"Wave\"");
  EXPECT_EQ(clause("take \"Tray\" otherwise { \"Shrug\" wait 2 seconds repeat }"),
            "take \"Tray\" otherwise { \"Shrug\" wait 2 seconds repeat }");
  EXPECT_EQ(clause("take choose from { \"Tray\" \"Cup\" }"),
            "take choose from { \"Tray\" \"Cup\" }");
  EXPECT_EQ(clause("show button \"Grab\" to take \"Tray\" otherwise \"Shrug\""),
            "show button \"Grab\" to take \"Tray\" otherwise { \"Shrug\" }");
}

TEST(Parser, ReadsIsHeldWithAndWithoutBy) {
  EXPECT_EQ(clause("wait until { \"Tray\" is held }"), "wait until { \"Tray\" is held }");
  EXPECT_EQ(clause("wait until { \"Tray\" is not held }"), "wait until { \"Tray\" is not held }");
  EXPECT_EQ(clause("wait until { \"Tray\" is held by me and it is not held by player }"),
            "wait until { \"Tray\" is held by me and it is not held by player }");
}

TEST(Parser, TakeAndDropRoundTripThroughThePrinter) {
  auto p = parse(
      "define SCRIPT \"Serve\" { { take \"Tray\" otherwise { \"Shrug\" do \"Wait\" } } "
      "{ wait until { not \"Tray\" is held by me } } { drop \"Tray\" } }");
  ASSERT_FALSE(p->diagnostics.has_errors()) << p->errors();
  std::string printed = print(p->file);
  auto again = parse(printed);
  ASSERT_FALSE(again->diagnostics.has_errors()) << again->errors() << printed;
  EXPECT_EQ(print(again->file), printed);
}

TEST(Parser, ATakeWithoutAPropIsAnErrorAtWhatFollows) {
  auto p = parse("define SCRIPT \"s\" { { take } }");
  EXPECT_NE(p->errors().find("t.improv:1:28: error: expected the prop to take, such as: take "
                             "\"Tray\", found '}'"),
            std::string::npos)
      << p->errors();
  auto q = parse("define SCRIPT \"s\" { { drop 3 } }");
  EXPECT_NE(q->errors().find("t.improv:1:28: error: expected the prop to drop"), std::string::npos)
      << q->errors();
  auto r = parse("define SCRIPT \"s\" { { take \"Tray\" otherwise { \"Shrug\" } }");
  EXPECT_NE(r->errors().find("error: expected '}' to close the script"), std::string::npos)
      << r->errors();
}

}  // namespace
}  // namespace improv::lang
