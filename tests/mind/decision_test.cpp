// Decision rules compiled flat (lang::RuleCode) judge every candidate exactly as the rule's
// sections do, condition by condition through truth() (Appendix A and B): the same weights to
// the bit, whether the candidates are judged together (rule_weights, as a choice does) or one by
// one (rule_weight), and conditions with effects happen in the same order.

#include "mind/decision.h"

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <string>
#include <vector>

#include "lang/loader.h"
#include "world/stage.h"

namespace improv::mind {
namespace {

// Actions and actors with numbers, texts, truths, objects and nothing in the properties the
// rules read, so that the flat path and every way off it are taken.
std::string scene_text() {
  std::string text = R"(
define PLACE "center" at 0 0 0
define ACTOR "Otto" { controlled by user "x" is .4 "y" is .9 "name" is "Otto" is "generic" }
define ACTOR "Elli" { "x" is .6 "y" is .5 "name" is "Elli" "mood" is "Otto" is "shy" }
define ACTOR "Izzy" { "x" is "high" "y" is -.2 is "reactive" }
define PROP "Tray" { "x" is .3 }

define SUBSET "Listening?" { it is "reactive" and "conversational" or "generic" }
define SUBSET "Not shy" { it is not "shy" }
define SUBSET "Near" { its "x" equals my "x" to within .25 }
define SUBSET "Text" { its "name" equals "Elli" }
define SUBSET "Player's" { its "x" is less than "x" of player to within .2 }
define SUBSET "Mine" { my "x" is greater than .5 }
define SUBSET "Anyone" { true }

define DECISION_RULE "listening"
{
  subset "Listening?" scale 1
  factor { my "x" is greater than its "x" to within 0.3 } influence .5
  factor { my "y" is less than its "y" to within 0.3 } influence .5
}

define DECISION_RULE "shared and subsets"
{
  factor { its "y" } influence .3
  factor { not (its "x" equals 1 or its "y") and it is not "rude" } influence .2
  factor { it is "shy" or "generic" } influence .4
  subset "Not shy" scale .8
  factor { its "x" is between .2 and .6 to within .2 below and .3 above }
  subset "Near" scale 2
  factor { its "x" does not equal my "y" to within .4 } influence .7
  subset "Text" scale .5
  factor { its "mood" equals "Otto" }
}

define DECISION_RULE "no subsets"
{
  factor { its "x" is not greater than "x" of "Elli" to within .2 }
  factor { its "y" is not less than my "y" to within its "x" } influence 2
  factor { "Tray" is "generic" or its "missing" } influence .1
  factor { its "x" equals "x" of player to within .3 }
}

define DECISION_RULE "odd ones"
{
  subset "Player's" scale 1
  factor { its location equals center to within 1 }
  subset "Mine" scale 3
  factor { my "x" + its "y" is greater than 1 to within .5 }
  factor { its "x" is greater than its "y" to within my "y" }
  subset "Anyone"
  factor { 1 }
}

define DECISION_RULE "deep"
{
  factor {
    its "x" and (its "y" and (its "x" or (its "y" and (its "x" or (its "y" and (its "x" or
    (its "y" and (its "x" or (its "y" and not its "x")))))))))
  }
}

define DECISION_RULE "with a choice"
{
  factor { its "x" }
  factor { it equals (choose from { "Otto" "Elli" "Izzy" }) } influence .5
  factor { its "y" is greater than my "x" to within .5 }
}
)";
  for (int i = 0; i < 40; ++i) {
    const char* tags = i % 4 == 0   ? "is \"generic\""
                       : i % 4 == 1 ? "is \"reactive\" and \"conversational\""
                       : i % 4 == 2 ? "is \"reactive\" \"mood\" is \"Otto\""
                                    : "is \"shy\" \"name\" is \"Elli\"";
    std::string x = i % 7 == 6 ? "\"x\" is \"text\"" : "\"x\" is ." + std::to_string(i % 10);
    std::string y = i % 9 == 8 ? "" : "\"y\" is ." + std::to_string((i * 3) % 10);
    if (i % 5 == 0) y += " \"shy\" is ." + std::to_string(i % 10 + 1);  // a tag partly true
    text += "define ACTION \"A" + std::to_string(i) + "\" { " + tags + " " + x + " " + y + " }\n";
  }
  return text;
}

struct Fixture {
  SourceSet sources;
  Diagnostics diagnostics;
  std::optional<lang::Scene> scene;
  std::optional<world::Stage> stage;
  std::vector<ObjectRef> candidates;  // every action, then every actor and prop

  Fixture() {
    scene = lang::load_scene_text({{"rules.improv", scene_text()}}, sources, diagnostics);
    if (!scene) return;
    stage.emplace(*scene, world::StageOptions{60, 1, false});
    for (Id a = 0; a < scene->actions.size(); ++a) {
      candidates.push_back({lang::ObjectKind::action, a});
    }
    for (Id a = 0; a < scene->actors.size(); ++a) {
      candidates.push_back({lang::ObjectKind::actor, a});
    }
  }
};

std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }

TEST(CompiledRule, WeighsEveryCandidateAsItsSectionsDo) {
  Fixture f;
  ASSERT_TRUE(f.scene) << f.diagnostics.render(f.sources);
  for (const lang::Rule& rule : f.scene->rules) {
    ASSERT_TRUE(rule.code.compiled);
    if (rule.code.effects) continue;  // below
    lang::Rule by_sections = rule;
    by_sections.code = {};
    for (Id me = 0; me < f.scene->actors.size(); ++me) {
      Random random(7);
      Scratch scratch;
      Context context{*f.stage, me, {}, random, scratch};
      std::vector<double> together(f.candidates.size());
      rule_weights(rule, f.candidates, together, context);
      for (std::size_t i = 0; i < f.candidates.size(); ++i) {
        double expected = rule_weight(by_sections, f.candidates[i], context);
        SCOPED_TRACE(f.scene->names.text(rule.name) + ", judged by actor " + std::to_string(me) +
                     ", candidate " + std::to_string(i));
        EXPECT_EQ(bits(together[i]), bits(expected)) << together[i] << " vs " << expected;
        EXPECT_EQ(bits(rule_weight(rule, f.candidates[i], context)), bits(expected));
      }
    }
  }
}

TEST(CompiledRule, KeepsConditionsWithEffectsInOrder) {
  Fixture f;
  ASSERT_TRUE(f.scene) << f.diagnostics.render(f.sources);
  const lang::Rule* rule = nullptr;
  for (const lang::Rule& r : f.scene->rules) {
    if (f.scene->names.text(r.name) == "with a choice") rule = &r;
  }
  ASSERT_NE(rule, nullptr);
  EXPECT_TRUE(rule->code.effects);
  lang::Rule by_sections = *rule;
  by_sections.code = {};
  Random compiled_random(3), sections_random(3);
  Scratch compiled_scratch, sections_scratch;
  Context compiled{*f.stage, 1, {}, compiled_random, compiled_scratch};
  Context sections{*f.stage, 1, {}, sections_random, sections_scratch};
  std::vector<double> together(f.candidates.size());
  rule_weights(*rule, f.candidates, together, compiled);
  for (std::size_t i = 0; i < f.candidates.size(); ++i) {
    EXPECT_EQ(bits(together[i]), bits(rule_weight(by_sections, f.candidates[i], sections)));
  }
  // Both drew the same numbers, in the same order, and drew some.
  std::uint64_t next = compiled_random.next();
  EXPECT_EQ(next, sections_random.next());
  EXPECT_NE(next, Random(3).next());
}

TEST(CompiledRule, FlattensWhatItCanAndNoMore) {
  Fixture f;
  ASSERT_TRUE(f.scene) << f.diagnostics.render(f.sources);
  const lang::Rule& listening = f.scene->rules[0];
  // The subset's three tags and their `and` and `or`, then one comparison a factor.
  ASSERT_EQ(listening.code.nodes.size(), 7u);
  EXPECT_EQ(listening.code.nodes[0].kind, lang::RuleNode::Kind::is_tag);
  EXPECT_EQ(listening.code.nodes[2].kind, lang::RuleNode::Kind::both);
  EXPECT_EQ(listening.code.nodes[4].kind, lang::RuleNode::Kind::either);
  EXPECT_EQ(listening.code.nodes[5].kind, lang::RuleNode::Kind::compare);
  EXPECT_EQ(listening.code.nodes[5].left.kind, lang::RuleOperand::Kind::mine);
  EXPECT_EQ(listening.code.nodes[5].right.kind, lang::RuleOperand::Kind::its);
  EXPECT_FALSE(listening.code.effects);
  // Deeper than the stack of truths: one node, judged by truth().
  const lang::Rule& deep = f.scene->rules[4];
  ASSERT_EQ(deep.code.factors.size(), 1u);
  EXPECT_EQ(deep.code.factors[0].condition.count, 1u);
  EXPECT_EQ(deep.code.nodes[deep.code.factors[0].condition.first].kind,
            lang::RuleNode::Kind::condition);
}

}  // namespace
}  // namespace improv::mind
