#include "lang/resolver.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "base/read_file.h"
#include "lang/lexer.h"
#include "lang/loader.h"
#include "lang/parser.h"

namespace improv::lang {
namespace {

struct Loaded {
  SourceSet sources;
  Diagnostics diagnostics;
  std::optional<Scene> scene;
  std::string errors() const { return diagnostics.render(sources); }
  std::vector<std::string> messages() const {
    std::vector<std::string> out;
    for (const auto& d : diagnostics.all()) {
      if (d.severity == Severity::error) out.push_back(d.message);
    }
    return out;
  }
};

std::unique_ptr<Loaded> load(std::vector<std::pair<std::string, std::string>> texts) {
  auto out = std::make_unique<Loaded>();
  out->scene = load_scene_text(texts, out->sources, out->diagnostics);
  return out;
}

std::unique_ptr<Loaded> load(std::string text) { return load({{"t.improv", std::move(text)}}); }

const Scene& ok(const Loaded& l) {
  EXPECT_TRUE(l.scene.has_value()) << l.errors();
  return *l.scene;
}

Id find(const Scene& scene, const auto& list, std::string_view name) {
  Symbol s = scene.names.find(name);
  for (Id i = 0; i < list.size(); ++i) {
    if (list[i].name == s) return i;
  }
  return kNoId;
}

TEST(Resolver, SuggestsTheNameTheAuthorProbablyMeant) {
  auto l =
      load("define ACTION \"Talk Gesture1\" { }\ndefine SCRIPT \"s\" { { \"Talk Gesture 1\" } }");
  ASSERT_FALSE(l->scene);
  EXPECT_EQ(l->messages(),
            std::vector<std::string>{
                "unknown action \"Talk Gesture 1\"; did you mean \"Talk Gesture1\"?"});
  EXPECT_EQ(l->diagnostics.all()[0].pos.line, 2u);
  EXPECT_EQ(l->diagnostics.all()[0].pos.column, 23u);
}

TEST(Resolver, SuggestsNothingWhenNothingIsClose) {
  auto l = load("define ACTION \"Walk\" { }\ndefine SCRIPT \"s\" { { \"Dance the tango\" } }");
  EXPECT_EQ(l->messages(),
            std::vector<std::string>{"unknown action or script \"Dance the tango\""});
}

TEST(Resolver, APartTheActorsModelLacksIsAnError) {
  auto l = load(
      "define MODEL \"bat\" { part \"BODY\" size .2 .1 .3 part \"L_WING\" on \"BODY\" at -.1 0 0 "
      "size .4 .02 .2 }\n"
      "define ACTION \"Flap\" { L_WINGS 0:40 0 0 { N0 0 0 } }\n"
      "define ACTOR \"Batty\" { model \"bat\" }");
  EXPECT_EQ(l->messages(),
            std::vector<std::string>{
                "model \"bat\" (of actor \"Batty\") has no part L_WINGS; did you mean L_WING?"});
  EXPECT_EQ(l->diagnostics.all()[0].pos.line, 2u);
}

TEST(Resolver, TheHumanoidHasThePapersParts) {
  const char* parts[] = {"PELVIS", "CHEST",    "NECK",     "HEAD",   "R_UP_ARM", "R_LO_ARM",
                         "R_HAND", "R_UP_LEG", "R_LO_LEG", "R_FOOT", "L_UP_ARM", "L_LO_ARM",
                         "L_HAND", "L_UP_LEG", "L_LO_LEG", "L_FOOT"};
  std::string action = "define ACTION \"everything\" {";
  for (const char* p : parts) action += std::string(" ") + p + " 0 0 0 { 0 0 0 }";
  action += " SMILE -1:1 { N0 } BLINK 0:1 { N1 } R_HAND.x 0 { 0 } }\ndefine ACTOR \"Otto\" { }";
  auto l = load(action);
  const Scene& scene = ok(*l);
  const Model& humanoid = scene.models.at(scene.actors.at(0).model);
  EXPECT_EQ(scene.names.text(humanoid.name), "humanoid");
  EXPECT_EQ(humanoid.body.parts.size(), 16u);
  EXPECT_EQ(humanoid.body.parts[0].name, "PELVIS");
  EXPECT_EQ(humanoid.body.parts[0].parent, motion::kNoPart);
}

TEST(Resolver, ARuleThatIsNeverDefinedIsAnError) {
  auto l = load(
      "define ACTION \"Fight\" { } define ACTION \"Flee\" { }\n"
      "define SCRIPT \"s\" { { choose from (\"Fight\" \"Flee\") based on \"how courageus\" } }\n"
      "define DECISION_RULE \"how courageous\" { factor { my \"Courage\" } }");
  EXPECT_EQ(l->messages(),
            std::vector<std::string>{
                "unknown decision rule \"how courageus\"; did you mean \"how courageous\"?"});
}

TEST(Resolver, AScriptNamedInTwoGroupsIsAnError) {
  auto l = load(
      "define SCRIPT \"Eating\" { }\n"
      "define GROUP \"A\" of scripts { \"Eating\" }\n"
      "define GROUP \"B\" of scripts { \"Eating\" }");
  EXPECT_EQ(l->messages(),
            std::vector<std::string>{"script \"Eating\" is in two groups, \"A\" and \"B\""});
  EXPECT_EQ(l->diagnostics.all()[0].pos.line, 3u);
}

TEST(Resolver, AGroupHoldsOnlyItsKind) {
  auto l = load("define SCRIPT \"Eating\" { }\ndefine GROUP \"A\" of actions { \"Eating\" }");
  EXPECT_EQ(l->messages(),
            std::vector<std::string>{"\"Eating\" is a script, but group \"A\" holds actions"});
}

TEST(Resolver, DefiningANameTwiceIsAnErrorWithANoteAtTheFirst) {
  auto l = load("define ACTION \"Walk\" { }\ndefine ACTION \"Walk\" { }");
  EXPECT_EQ(l->messages(), std::vector<std::string>{"action \"Walk\" is defined twice"});
  ASSERT_EQ(l->diagnostics.all().size(), 2u);
  EXPECT_EQ(l->diagnostics.all()[1].severity, Severity::note);
  EXPECT_EQ(l->diagnostics.all()[1].pos.line, 1u);
}

TEST(Resolver, ReportsEveryErrorOfEveryFileInOnePass) {
  auto l = load({{"a.improv", "define SCRIPT \"s\" { { \"nope\" } }"},
                 {"b.improv",
                  "define SCRIPT \"t\" { { wait until { my \"x\" equals } } }\ndefine ACTOR \"A\" "
                  "{ model \"robot\" }"}});
  ASSERT_FALSE(l->scene);
  std::string errors = l->errors();
  EXPECT_NE(errors.find("a.improv:1:23: error: unknown action or script \"nope\""),
            std::string::npos)
      << errors;
  EXPECT_NE(errors.find("b.improv:1:50: error: expected a value"), std::string::npos) << errors;
  EXPECT_NE(errors.find("b.improv:2:26: error: unknown model \"robot\""), std::string::npos)
      << errors;
}

TEST(Resolver, GroupsStayInTheOrderOfDefinitionWithTheRestMemberFirst) {
  auto l = load(
      "GROUP Stances ACTION Stand ACTION Walk GROUP Gestures ACTION No_waving ACTION Wave_left\n"
      "define ACTION Stand { } define ACTION Walk { } define ACTION No_waving { }\n"
      "define ACTION Wave_left { L_UP_ARM -150:-120 0 0 { N0 0 0 } }");
  const Scene& scene = ok(*l);
  ASSERT_GE(scene.groups.size(), 2u);
  EXPECT_EQ(scene.names.text(scene.groups[0].name), "Stances");
  EXPECT_EQ(scene.names.text(scene.groups[1].name), "Gestures");
  EXPECT_EQ(scene.groups[1].members.at(0), find(scene, scene.actions, "No_waving"));
  EXPECT_EQ(scene.actions[find(scene, scene.actions, "Wave_left")].group, 1u);
}

TEST(Resolver, AnActionInNoGroupGetsAGroupOfItsOwn) {
  auto l = load("define ACTION \"bow\" { CHEST 0:40 0 0 { N0 0 0 } lasts 2 seconds }");
  const Scene& scene = ok(*l);
  const Action& bow = scene.actions.at(0);
  ASSERT_NE(bow.group, kNoId);
  EXPECT_TRUE(scene.groups[bow.group].implicit);
  EXPECT_EQ(bow.lasts, 2);
}

TEST(Resolver, CompilesAPartLineIntoThreeChannels) {
  auto l = load(
      "define ACTION \"Talk Gesture1\" { R_UP_ARM 25:55 0 -35:65 { N0 0 N0 } SMILE -1:1 { N1 } "
      "R_HAND.x -.1:.1 { N2 } }");
  const Scene& scene = ok(*l);
  const auto& channels = scene.actions.at(0).channels;
  ASSERT_EQ(channels.size(), 5u);
  EXPECT_EQ(channels[0].dof, DofKind::pitch);
  EXPECT_EQ(channels[0].low, 25);
  EXPECT_EQ(channels[0].high, 55);
  EXPECT_EQ(channels[1].dof, DofKind::roll);
  EXPECT_EQ(channels[1].low, 0);
  EXPECT_EQ(channels[1].high, 0);
  EXPECT_EQ(channels[2].dof, DofKind::yaw);
  EXPECT_EQ(channels[0].interpolant.code.at(0).op, Op::noise);
  EXPECT_EQ(channels[0].interpolant.code.at(0).index, 0u);
  EXPECT_EQ(channels[3].dof, DofKind::deform);
  EXPECT_EQ(scene.names.text(channels[3].part), "SMILE");
  EXPECT_EQ(channels[4].dof, DofKind::x);
  EXPECT_EQ(scene.names.text(channels[4].part), "R_HAND");
}

TEST(Resolver, ChecksTheShapeOfAnActionLine) {
  auto l =
      load("define ACTION \"a\" { R_UP_ARM 1 2 { N0 N0 } R_HAND 1 2 3 { N0 } R_HAND.w 1 { N0 } }");
  EXPECT_EQ(l->messages().size(), 3u) << l->errors();
}

TEST(Resolver, NoiseBelongsInActionsOnly) {
  auto l = load("define SCRIPT \"s\" { { wait until { N0 is greater than .5 } } }");
  EXPECT_EQ(l->messages(), std::vector<std::string>{
                               "N0 is a signal of an action; use it in an action's interpolants"});
}

TEST(Resolver, ResolvesActorsPlacesAndThePlayer) {
  auto l = load(
      "define PLACE \"center\" at 1 0 2\n"
      "define ACTOR \"Elli\" { at center }\n"
      "define ACTOR \"Otto\" { controlled by user \"Courage\" is .7 \"Gender\" is \"Male\" "
      "\"sympathy toward\" \"Elli\" is .2 \"brave\" is true }");
  const Scene& scene = ok(*l);
  EXPECT_EQ(scene.player, find(scene, scene.actors, "Otto"));
  const Actor& elli = scene.actors[find(scene, scene.actors, "Elli")];
  EXPECT_EQ(elli.position.x, 1);
  EXPECT_EQ(elli.position.z, 2);
  const Actor& otto = scene.actors[scene.player];
  ASSERT_EQ(otto.properties.size(), 4u);
  EXPECT_EQ(otto.properties[0].value.number, 0.7);
  EXPECT_EQ(otto.properties[1].value.kind, Value::Kind::text);
  EXPECT_EQ(scene.names.text(otto.properties[1].value.text), "Male");
  EXPECT_EQ(otto.properties[2].argument->kind, ObjectKind::actor);
  EXPECT_EQ(otto.properties[3].value.kind, Value::Kind::truth);
}

TEST(Resolver, OnlyOneActorIsControlledByTheUser) {
  auto l =
      load("define ACTOR \"A\" { controlled by user } define ACTOR \"B\" { controlled by user }");
  EXPECT_EQ(l->messages(),
            std::vector<std::string>{
                "only one actor can be controlled by the user, and \"A\" already is"});
}

TEST(Resolver, WeightsAreAllOrNothingAndNeverNegative) {
  auto l = load(
      "define ACTION \"R\" { } define ACTION \"P\" { }\n"
      "define SCRIPT \"s\" { { choose from { \"R\" .5 \"P\" } } { choose from { \"R\" -1 \"P\" 1 } "
      "} }");
  EXPECT_EQ(l->messages(), (std::vector<std::string>{"give every candidate a weight, or none",
                                                     "a weight cannot be negative"}));
}

TEST(Resolver, WeightsOfAChoiceAreKept) {
  auto l = load(
      "define ACTION \"Rock\" { } define ACTION \"Paper\" { } define ACTION \"Scissors\" { }\n"
      "define SCRIPT \"s\" { { choose from { \"Rock\" .5 \"Paper\" .3 \"Scissors\" .1 } } }");
  const Scene& scene = ok(*l);
  const Choice& choice = scene.choices.at(0);
  EXPECT_TRUE(choice.weighted);
  ASSERT_EQ(choice.candidates.size(), 3u);
  EXPECT_EQ(choice.candidates[0].weight, 0.5);
  EXPECT_EQ(choice.candidates[2].weight, 0.1);
}

TEST(Resolver, RulesKeepTheirSubsetsScalesAndInfluences) {
  auto l = load(
      "define DECISION-RULE: \"r\" { subset \"A\" scale 1 factor { his/her \"x\" } subset \"B\" "
      "scale .8 factor { his/her \"y\" } influence .2 }\n"
      "define SUBSET \"A\" { it is \"a\" } define SUBSET \"B\" { it is \"b\" }");
  const Scene& scene = ok(*l);
  const Rule& rule = scene.rules.at(0);
  EXPECT_TRUE(rule.has_subsets);
  ASSERT_EQ(rule.sections.size(), 2u);
  EXPECT_EQ(rule.sections[1].scale, 0.8);
  EXPECT_EQ(rule.sections[0].factors.at(0).second, 1.0);  // influence defaults to 1
  EXPECT_EQ(rule.sections[1].factors.at(0).second, 0.2);
}

TEST(Resolver, ToWithinSetsTheFiniteSideOfGreaterAndLessThan) {
  auto l = load(
      "define SCRIPT \"s\" { { wait until { my \"a\" is greater than 1 to within .3 } } { wait "
      "until { my \"a\" is less than 1 to within .3 } } { wait until { my \"a\" equals 1 to within "
      ".3 } } }");
  const Scene& scene = ok(*l);
  ASSERT_EQ(scene.conditions.size(), 3u);
  auto compare = [&](std::size_t i) -> const Condition::Compare& {
    return std::get<Condition::Compare>(scene.conditions[i].what);
  };
  EXPECT_EQ(compare(0).comparison, Comparison::greater_than);
  EXPECT_FALSE(compare(0).spread_below.empty());
  EXPECT_TRUE(compare(0).spread_above.empty());
  EXPECT_EQ(compare(1).comparison, Comparison::less_than);
  EXPECT_TRUE(compare(1).spread_below.empty());
  EXPECT_FALSE(compare(1).spread_above.empty());
  EXPECT_EQ(compare(2).comparison, Comparison::equals);
  EXPECT_FALSE(compare(2).spread_below.empty());
  EXPECT_FALSE(compare(2).spread_above.empty());
}

TEST(Resolver, ABufferMustShareTheGroupOfTheActionItBuffers) {
  auto l = load(
      "define GROUP \"Hands\" of actions { \"Hands_at_sides\" \"Hands_behind_back\" \"Clap\" }\n"
      "define ACTION \"Hands_at_sides\" { } define ACTION \"Hands_behind_back\" { } define ACTION "
      "\"Clap\" { } define ACTION \"Elsewhere\" { }\n"
      "define BUFFER \"Hands_at_sides\" for \"Hands_behind_back\"\n"
      "define BUFFER \"Elsewhere\" for \"Clap\"");
  ASSERT_EQ(l->messages().size(), 1u) << l->errors();
  EXPECT_NE(l->messages()[0].find("same group"), std::string::npos);
}

TEST(Resolver, AnAuthorsCameraReplacesTheBuiltInOne) {
  auto l = load(
      "define PLACE \"Camera\" at 0 2 9 define SCRIPT \"s\" { { \"bow\" toward \"Camera\" } } "
      "define ACTION \"bow\" { }");
  const Scene& scene = ok(*l);
  const Place& camera = scene.places.at(find(scene, scene.places, "Camera"));
  EXPECT_EQ(camera.at.z, 9);
  EXPECT_EQ(scene.summary().find("0 places"), std::string::npos) << scene.summary();
}

TEST(Resolver, ResolvesDirectiveCommandsAgainstTheScene) {
  auto l = load("define ACTION \"Wave_left\" { }");
  Scene scene = ok(*l);
  SourceSet sources;
  Diagnostics diagnostics;
  std::uint32_t id = sources.add("<directive>", "\"Wave_left\" set my \"mood\" to .3");
  auto tokens = lex(sources.file(id), id, diagnostics);
  auto commands = parse_commands(tokens, diagnostics);
  auto clause = resolve_commands(scene, commands, diagnostics);
  ASSERT_TRUE(clause) << diagnostics.render(sources);
  EXPECT_EQ(clause->count, 2u);
  const auto* run = std::get_if<Command::Run>(&scene.commands[clause->first].what);
  ASSERT_NE(run, nullptr);
  EXPECT_EQ(run->what.kind, ObjectKind::action);
  EXPECT_TRUE(std::holds_alternative<Command::Set>(scene.commands[clause->first + 1].what));

  std::uint32_t bad = sources.add("<directive>", "\"Wave_lft\"");
  auto bad_tokens = lex(sources.file(bad), bad, diagnostics);
  auto bad_commands = parse_commands(bad_tokens, diagnostics);
  EXPECT_FALSE(resolve_commands(scene, bad_commands, diagnostics));
}

TEST(Loader, FollowsIncludesRelativeToTheIncludingFile) {
  namespace fs = std::filesystem;
  fs::path dir = fs::temp_directory_path() / "improv-loader-include";
  fs::create_directories(dir / "lib");
  std::ofstream(dir / "scene.improv")
      << "include \"lib/gestures.improv\"\ndefine SCRIPT \"s\" { { \"Wave\" } }\n";
  std::ofstream(dir / "lib/gestures.improv")
      << "define ACTION \"Wave\" { }\ninclude \"more.improv\"\n";
  std::ofstream(dir / "lib/more.improv") << "define ACTION \"Nod\" { }\n";
  SourceSet sources;
  Diagnostics diagnostics;
  auto scene = load_scene({(dir / "scene.improv").string()}, sources, diagnostics);
  ASSERT_TRUE(scene) << diagnostics.render(sources);
  EXPECT_EQ(scene->actions.size(), 2u);
}

TEST(Loader, ACycleOfIncludesIsAnErrorAtTheIncludeThatClosesIt) {
  namespace fs = std::filesystem;
  fs::path dir = fs::temp_directory_path() / "improv-loader-cycle";
  fs::create_directories(dir);
  std::ofstream(dir / "a.improv") << "include \"b.improv\"\n";
  std::ofstream(dir / "b.improv") << "define ACTION \"x\" { }\ninclude \"a.improv\"\n";
  SourceSet sources;
  Diagnostics diagnostics;
  auto scene = load_scene({(dir / "a.improv").string()}, sources, diagnostics);
  ASSERT_FALSE(scene);
  ASSERT_EQ(diagnostics.error_count(), 1);
  EXPECT_EQ(diagnostics.all()[0].message, "cycle of includes: a.improv -> b.improv -> a.improv");
  EXPECT_EQ(sources.file(diagnostics.all()[0].pos.file).path(), (dir / "b.improv").string());
  EXPECT_EQ(diagnostics.all()[0].pos.line, 2u);
}

TEST(Loader, AMissingFileIsAnErrorThatNamesIt) {
  SourceSet sources;
  Diagnostics diagnostics;
  auto scene = load_scene({"/nonexistent/scene.improv"}, sources, diagnostics);
  ASSERT_FALSE(scene);
  EXPECT_EQ(diagnostics.all().at(0).message, "cannot read /nonexistent/scene.improv: no such file");
}

TEST(Loader, AnIncludeReadsOnlyRegularFilesUpToTheLimit) {
  namespace fs = std::filesystem;
  fs::path dir = fs::temp_directory_path() / "improv-loader-limits";
  fs::create_directories(dir / "folder");
  std::ofstream(dir / "big.improv").close();
  fs::resize_file(dir / "big.improv", kMaxFileBytes + 1);
  std::ofstream(dir / "scene.improv") << "include \"/dev/zero\"\ninclude \"folder\"\n"
                                         "include \"big.improv\"\n";
  SourceSet sources;
  Diagnostics diagnostics;
  auto scene = load_scene({(dir / "scene.improv").string()}, sources, diagnostics);
  fs::remove(dir / "big.improv");
  ASSERT_FALSE(scene);
  ASSERT_EQ(diagnostics.error_count(), 3);
  EXPECT_EQ(diagnostics.all()[0].message, "cannot read /dev/zero: it is not a regular file");
  EXPECT_EQ(diagnostics.all()[0].pos.line, 1u);
  EXPECT_EQ(diagnostics.all()[0].pos.column, 1u);
  EXPECT_EQ(diagnostics.all()[1].message,
            "cannot read " + (dir / "folder").string() + ": it is a folder");
  EXPECT_EQ(diagnostics.all()[2].message,
            "cannot read " + (dir / "big.improv").string() + ": it is larger than 16 MiB");
  EXPECT_EQ(diagnostics.all()[2].pos.line, 3u);
}

}  // namespace
}  // namespace improv::lang

namespace improv::lang {
namespace {

TEST(ClosestName, SuggestsUpToAThirdOfTheNameInEditsButAtLeastTwo) {
  // "Gesture" has 7 letters: 2 edits are close enough, 3 are not.
  EXPECT_EQ(closest_name("Gesture", {"Gastura"}), "Gastura");
  EXPECT_EQ(closest_name("Gesture", {"Gastora"}), "");
  // "Talk Gesture" has 12: 4 edits are close enough, 5 are not.
  EXPECT_EQ(closest_name("Talk Gesture", {"Walk Gastora"}), "Walk Gastora");
  EXPECT_EQ(closest_name("Talk Gesture", {"Wolk Gastora"}), "");
  // Of two equally close names, the first.
  EXPECT_EQ(closest_name("Gesture", {"Gestura", "Gesturo"}), "Gestura");
  EXPECT_EQ(closest_name("Gesture", {"Gesturo", "Gestura"}), "Gesturo");
}

TEST(ClosestName, OfTwoEquallyCloseNamesSuggestsTheFirst) {
  EXPECT_EQ(closest_name("Wave", {"Wive", "Wove"}), "Wive");
  EXPECT_EQ(closest_name("Wave", {"Wove", "Wive"}), "Wove");
  EXPECT_EQ(closest_name("Wave", {"Wove", "Wave"}), "Wave");  // a closer one still wins
}

TEST(ClosestName, IgnoresCase) { EXPECT_EQ(closest_name("WAVE", {"Wind", "wave"}), "wave"); }

}  // namespace
}  // namespace improv::lang

namespace improv::lang {
namespace {

TEST(Resolver, APropertyThatNothingGivesOrSetsIsAWarningWithTheClosestName) {
  // ../shared/reports/author-trial/property-typo-silent.improv
  auto l = load(
      "define ACTOR \"Sam\" { \"mood\" is .9 \"patience\" is 2 starts with { \"Cheer up\" } }\n"
      "define SCRIPT \"Cheer up\"\n"
      "{\n"
      "  { wait my \"patiense\" seconds }\n"
      "  { wait until { my \"Mood\" is greater than .5 } }\n"
      "  { say \"I feel great\" }\n"
      "}\n");
  ok(*l);
  std::vector<std::string> warnings;
  for (const auto& d : l->diagnostics.all()) {
    if (d.severity == Severity::warning) warnings.push_back(d.message);
  }
  ASSERT_EQ(warnings.size(), 2u) << l->errors();
  EXPECT_NE(warnings[0].find("\"patiense\""), std::string::npos);
  EXPECT_NE(warnings[0].find("did you mean \"patience\"?"), std::string::npos);
  EXPECT_NE(warnings[1].find("did you mean \"mood\"?"), std::string::npos);
}

TEST(Resolver, APropertyGivenSetTaggedOrBuiltInIsNoWarning) {
  auto l = load(
      "define ACTION \"Nod\" { is \"reactive\" }\n"
      "define SCRIPT \"s\" { { set my \"count\" to my \"count\" + 1 } { show slider \"Energy\" for "
      "my \"energy\" } { wait until { my \"energy\" is greater than my \"steering speed\" } }\n"
      "  { choose from { \"Nod\" } based on \"r\" } { wait until { \"completed\" of current \"G\" "
      "} } }\n"
      "define GROUP \"G\" of scripts { \"s\" }\n"
      "define DECISION_RULE \"r\" { factor { it is \"reactive\" } }\n"
      "define ACTOR \"Z\" { }\n");
  ok(*l);
  EXPECT_TRUE(l->diagnostics.all().empty()) << l->errors();
}

}  // namespace
}  // namespace improv::lang

namespace improv::lang {
namespace {

TEST(Resolver, RunningOrCueingWhatAnActorDoesNotPlayIsAWarningAtCheck) {
  // ../shared/reports/author-trial/uses-mismatch-passes-check.improv
  auto l = load(
      "define ACTOR \"Gregor\" { uses { \"Waiter\" } starts with { \"Serve\" } }\n"
      "define ACTOR \"Maria\" { uses { \"Arms\" } }\n"
      "define GROUP \"Waiter\" of scripts { \"Serve\" }\n"
      "define GROUP \"Customer\" of scripts { \"Eat\" }\n"
      "define GROUP \"Arms\" of actions { \"Arms down\" \"Wave\" }\n"
      "define ACTION \"Arms down\" { }\n"
      "define ACTION \"Wave\" { R_UP_ARM -160:-120 0 0 { N0 0 0 } }\n"
      "define SCRIPT \"Serve\" { { cue \"Maria\" to \"Eat\" } { \"Wave\" } }\n"
      "define SCRIPT \"Eat\" { { say \"Yum\" } }\n");
  ok(*l);
  std::vector<Diagnostic> warnings;
  for (const auto& d : l->diagnostics.all()) {
    if (d.severity == Severity::warning) warnings.push_back(d);
  }
  ASSERT_EQ(warnings.size(), 2u) << l->errors();
  EXPECT_NE(warnings[0].message.find("\"Maria\" does not play \"Eat\"'s group (\"Customer\")"),
            std::string::npos);
  EXPECT_EQ(warnings[0].pos.line, 8u);
  EXPECT_NE(warnings[1].message.find("\"Gregor\" does not play \"Wave\"'s group (\"Arms\")"),
            std::string::npos);
  // An actor without `uses` plays every group: nothing to say.
  auto all = load(
      "define ACTOR \"Gregor\" { starts with { \"Serve\" } }\n"
      "define ACTION \"Wave\" { }\n"
      "define SCRIPT \"Serve\" { { cue \"Gregor\" to \"Eat\" } { \"Wave\" } }\n"
      "define SCRIPT \"Eat\" { }\n");
  ok(*all);
  EXPECT_TRUE(all->diagnostics.all().empty()) << all->errors();
}

}  // namespace
}  // namespace improv::lang

namespace improv::lang {
namespace {

TEST(Resolver, AWrongPartNameListsTheModelsPartsWithoutAnUnrelatedNote) {
  // ../shared/reports/author-trial/part-error-note-noise.improv
  auto l = load(
      "define ACTOR \"Otto\" { }\n"
      "define ACTION \"Wave\" { RIGHT_ARM -160:-120 0 0 { N0 0 0 } LEFT_KNEE 0:30 0 0 { N0 0 0 } "
      "}\n");
  EXPECT_FALSE(l->scene);
  ASSERT_EQ(l->diagnostics.all().size(), 2u) << l->errors();  // no note: "Wave" is in no group
  EXPECT_NE(l->diagnostics.all()[0].message.find("its parts are PELVIS, CHEST"), std::string::npos);
  // In a named group, the note comes once for the actor.
  auto grouped = load(
      "define ACTOR \"Otto\" { }\n"
      "define GROUP \"G\" of actions { \"Wave\" \"Kick\" }\n"
      "define ACTION \"Wave\" { RIGHT_ARM 0 0 0 { 0 0 0 } } define ACTION \"Kick\" { LEFT_KNEE 0 0 "
      "0 "
      "{ 0 0 0 } }\n");
  int notes = 0;
  for (const auto& d : grouped->diagnostics.all()) notes += d.severity == Severity::note;
  EXPECT_EQ(notes, 1) << grouped->errors();
}

}  // namespace
}  // namespace improv::lang

namespace improv::lang {
namespace {

TEST(Resolver, ADeclarationDroppedForASyntaxErrorIsNotAlsoUnknownWhereItIsUsed) {
  // ../shared/reports/author-trial/cascade-unknown-after-syntax-error.improv
  auto l = load(
      "define ACTOR \"Sam\" { starts with { \"Play\" } }\n"
      "define ACTION \"Hands up\" { R_UP_ARM -170:-160 0 0 { N0 0 0 } }\n"
      "define SCRIPT \"Play\"\n"
      "{\n"
      "  { \"Hands up\" for 2 seconds\n"
      "  { wait 3 seconds }\n"
      "  { repeat }\n"
      "}\n");
  EXPECT_FALSE(l->scene);
  EXPECT_EQ(l->diagnostics.error_count(), 1) << l->errors();
  ASSERT_EQ(l->diagnostics.all().size(), 2u) << l->errors();
  const Diagnostic& note = l->diagnostics.all()[1];
  EXPECT_EQ(note.severity, Severity::note);
  EXPECT_EQ(note.pos.line, 1u);
  EXPECT_NE(note.message.find("its definition at line 3 was dropped"), std::string::npos);
}

}  // namespace
}  // namespace improv::lang

namespace improv::lang {
namespace {

TEST(Resolver, ActorsWithoutAtEachStandOnASpotOfTheirOwn) {
  // ../shared/reports/author-trial/actors-share-one-spot.improv
  auto l = load(
      "define ACTOR \"Q\" { } define ACTOR \"R\" { } define ACTOR \"S\" { at 5 0 0 }\n"
      "define ACTOR \"T\" { } define PROP \"Tray\" { } define ACTOR \"U\" { at 0 0 0 }\n");
  const Scene& scene = ok(*l);
  auto x = [&](int a) { return scene.actors[a].position.x; };
  EXPECT_EQ(x(0), 0);     // the first at the origin
  EXPECT_EQ(x(1), 1.2);   // then right
  EXPECT_EQ(x(2), 5);     // `at` as written
  EXPECT_EQ(x(3), -1.2);  // then left
  EXPECT_EQ(x(4), 2.4);   // props too
  EXPECT_EQ(x(5), 0);
  for (int a = 0; a < 6; ++a) {
    EXPECT_EQ(scene.actors[a].position.y, 0);
    EXPECT_EQ(scene.actors[a].position.z, 0);
  }
}

// Only a prop or an actor can be taken, dropped or held; who holds one is not for `set`.
TEST(Resolver, TakingWhatIsNoPropIsAnErrorAtTheName) {
  auto l = load(
      "define PLACE \"pass\" at 0 0 0\n"
      "define ACTION \"Wave\" { }\n"
      "define PROP \"Tray\" { }\n"
      "define SCRIPT \"s\" { { take pass } { drop \"Wave\" } { wait until { pass is held } } }\n"
      "define SCRIPT \"t\" { { take \"Tray\" otherwise { \"Wave\" } } { drop \"Tray\" } }\n"
      "define SCRIPT \"u\" { { wait until { \"Tray\" is held by me } } }\n");
  EXPECT_FALSE(l->scene.has_value());
  const std::string errors = l->errors();
  EXPECT_NE(errors.find("t.improv:4:28: error: only a prop or an actor can be taken, and "
                        "\"pass\" is a place"),
            std::string::npos)
      << errors;
  EXPECT_NE(errors.find("t.improv:4:42: error: only a prop or an actor can be dropped, and "
                        "\"Wave\" is an action"),
            std::string::npos)
      << errors;
  EXPECT_NE(errors.find("t.improv:4:66: error: only a prop or an actor can be held, and "
                        "\"pass\" is a place"),
            std::string::npos)
      << errors;
  EXPECT_EQ(l->diagnostics.error_count(), 3) << errors;
}

TEST(Resolver, TheHolderIsSetOnlyByTakeAndDrop) {
  auto l = load(
      "define PROP \"Tray\" { \"holder\" is \"Otto\" }\n"
      "define ACTOR \"Otto\" { }\n"
      "define SCRIPT \"s\" { { set \"holder\" of \"Tray\" to me } }\n");
  EXPECT_FALSE(l->scene.has_value());
  const std::string errors = l->errors();
  EXPECT_NE(errors.find("t.improv:1:22: error: who holds something changes only by 'take' and "
                        "'drop': \"holder\" cannot be set"),
            std::string::npos)
      << errors;
  EXPECT_NE(errors.find("t.improv:3:27: error: who holds something"), std::string::npos) << errors;
}

TEST(Resolver, TakeCompilesItsOtherwiseAndTheHolderGetsASlot) {
  auto l = load(
      "define PROP \"Tray\" { }\n"
      "define ACTION \"Shrug\" { }\n"
      "define SCRIPT \"s\" { { take \"Tray\" otherwise { \"Shrug\" wait 1 second } } "
      "{ wait until { \"holder\" of \"Tray\" equals me } } }\n");
  const Scene& scene = ok(*l);
  EXPECT_EQ(l->errors().find("warning"), std::string::npos) << l->errors();  // the system's
  ASSERT_TRUE(scene.holder.valid());
  EXPECT_NE(scene.slot_of(scene.holder), Scene::kNoSlot);
  const Script& s = scene.scripts[find(scene, scene.scripts, "s")];
  const auto& take = std::get<Command::Take>(scene.commands[s.clauses[0].first].what);
  EXPECT_EQ(take.otherwise_count, 2u);
  EXPECT_TRUE(std::holds_alternative<Command::Run>(scene.commands[take.otherwise_first].what));
  EXPECT_TRUE(
      std::holds_alternative<Command::HoldFor>(scene.commands[take.otherwise_first + 1].what));
}

// `weighted by { EXPR }` compiles as an interpolant does: it may read the actor's properties,
// and what cannot stand in an interpolant is an error at its place.
TEST(Resolver, AnActionsWeightIsAnInterpolantThatMayReadProperties) {
  auto l = load("define ACTION \"Strut\" { weighted by { clamp(my \"mood\", 0, 1) } }");
  const Scene& scene = ok(*l);
  const Action& strut = scene.actions.at(find(scene, scene.actions, "Strut"));
  ASSERT_TRUE(strut.weighted_by);
  ASSERT_EQ(strut.weighted_by->properties.size(), 1u);
  EXPECT_EQ(scene.names.text(strut.weighted_by->properties[0].name), "mood");
  auto bad = load("define ACTION \"a\" { weighted by { \"Otto\" } }");
  EXPECT_FALSE(bad->scene);
  EXPECT_EQ(bad->messages(), std::vector<std::string>{
                                 "an interpolant is a number; a quoted name cannot stand in one"});
}

}  // namespace
}  // namespace improv::lang
