// The inspector's view of one actor (server/inspector.h, docs/PROTOCOL.md "inspect"): what runs
// in each of its script groups and at which clause, where that clause is written, the weight of
// every action of its action groups, its properties and the DOFs its actions drive.

#include "server/inspector.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "../world/test_stage.h"

namespace improv::server {
namespace {

using nlohmann::json;
using test_stage::stage_text;

const char* kScene = R"(define PLACE "door" at 3 0 4
define GROUP "Plans" of scripts { "Rest" "Work" }
define GROUP "Errands" of scripts { "Nothing" "Shop" }
define SCRIPT "Rest" { { wait 100 seconds } }
define SCRIPT "Work"
{
  { set my "mood" to "busy" }
  {  wait   5 seconds
     set my "done" to 1 }
  { repeat }
}
define SCRIPT "Nothing" { }
define SCRIPT "Shop" { { wait 1 second } }
define GROUP "Stances" of actions { "Stand" "Lean" }
define ACTION "Stand" { }
define ACTION "Lean" { CHEST 0:30 0 0 { 1 0 0 } }
define ACTOR "Otto" { at 1 0 2 "energy" is .25 "home" is door "sympathy toward" "Elli" is .5
                     starts with { "Work" "Lean" } }
define ACTOR "Elli" { }
)";

json inspect(const test_stage::StagedScene& s, const char* actor, bool with_sources = true) {
  return json::parse(
      inspect_message(*s.stage, s.actor(actor), with_sources ? &s.sources : nullptr));
}

TEST(Inspector, GivesEveryScriptGroupWithItsScriptAndCurrentClause) {
  auto s = stage_text(kScene);
  ASSERT_TRUE(s->scene) << s->errors();
  s->run_until(1);
  json m = inspect(*s, "Otto");
  EXPECT_EQ(m["type"], "inspect");
  EXPECT_EQ(m["t"], 1);
  EXPECT_EQ(m["actor"], "Otto");
  ASSERT_EQ(m["scripts"].size(), 2u);  // in scene order
  const json& plans = m["scripts"][0];
  EXPECT_EQ(plans["group"], "Plans");
  EXPECT_EQ(plans["script"], "Work");
  EXPECT_EQ(plans["clause"], 1);  // from 0: the wait
  EXPECT_EQ(plans["clauses"], 3);
  // "Errands" ran "Nothing", which finished at once: the group idles.
  EXPECT_EQ(m["scripts"][1], json::parse(R"({"group":"Errands","script":null})"));
}

TEST(Inspector, SaysWhereTheCurrentClauseIsWrittenOnOneLine) {
  auto s = stage_text(kScene);
  ASSERT_TRUE(s->scene) << s->errors();
  s->run_until(1);
  const json m = inspect(*s, "Otto");
  const json& plans = m["scripts"][0];
  EXPECT_EQ(plans["file"], "scene.improv");
  EXPECT_EQ(plans["line"], 8);
  EXPECT_EQ(plans["text"], "{ wait 5 seconds set my \"done\" to 1 }");
  // Without the scene's files, only what runs.
  const json without = inspect(*s, "Otto", false);
  const json& bare = without["scripts"][0];
  EXPECT_EQ(bare["clause"], 1);
  EXPECT_FALSE(bare.contains("file"));
  EXPECT_FALSE(bare.contains("text"));
}

TEST(Inspector, CutsALongClauseOnACharacterWithAnEllipsis) {
  // The clause's first 153 bytes are ASCII, then two-byte characters run across the 160-byte cut.
  std::string said = std::string(130, 'a') + "éééééééééééééééééééé";
  auto s = stage_text("define SCRIPT \"s\" { { wait 10 seconds say \"" + said +
                      "\" } }\ndefine ACTOR \"Z\" { starts with { \"s\" } }");
  ASSERT_TRUE(s->scene) << s->errors();
  s->run_until(0.5);
  std::string text = inspect(*s, "Z")["scripts"][0]["text"];  // parsing checks its UTF-8
  ASSERT_GE(text.size(), 3u);
  EXPECT_EQ(text.substr(text.size() - 3), "…");
  EXPECT_EQ(text.size(), 159u + 3u);
  EXPECT_EQ(text.rfind("{ wait 10 seconds say \"aaa", 0), 0u);
  EXPECT_EQ(text.find("\uFFFD"), std::string::npos);  // no byte of a character cut in two
  EXPECT_EQ(text.substr(text.size() - 9), "ééé…");    // 159 bytes, then the ellipsis
}

TEST(Inspector, GivesEveryPropertyOfTheActorThatHasAValue) {
  auto s = stage_text(kScene);
  ASSERT_TRUE(s->scene) << s->errors();
  s->run_until(0.5);
  json properties = inspect(*s, "Otto")["properties"];
  EXPECT_EQ(properties["energy"], .25);
  EXPECT_EQ(properties["mood"], "busy");  // set by "Work" at 0
  EXPECT_EQ(properties["home"], "door");
  EXPECT_EQ(properties["done"], 1);
  EXPECT_FALSE(properties.contains("sympathy toward"));  // only those without an argument
  // Elli has none of the properties the scene names: none is listed.
  EXPECT_EQ(inspect(*s, "Elli")["properties"], json::object());
}

TEST(Inspector, GivesTheBodysPlaceActionWeightsAndDrivenDofs) {
  auto s = stage_text(kScene, "", true);
  ASSERT_TRUE(s->scene) << s->errors();
  s->run_until(3);  // "Lean" has long come fully in
  json m = inspect(*s, "Otto");
  EXPECT_EQ(m["location"], json::parse("[1, 0, 2]"));
  EXPECT_EQ(m["heading"], 0);
  ASSERT_EQ(m["actions"].size(), 1u);
  EXPECT_EQ(m["actions"][0]["group"], "Stances");
  EXPECT_EQ(m["actions"][0]["weights"], json::parse(R"({"Stand": 0, "Lean": 1})"));
  EXPECT_EQ(m["dofs"], json::parse(R"({"CHEST.pitch": 30, "CHEST.roll": 0, "CHEST.yaw": 0})"));
  // Elli drives nothing and leans nowhere.
  json elli = inspect(*s, "Elli");
  EXPECT_EQ(elli["actions"][0]["weights"], json::parse(R"({"Stand": 1, "Lean": 0})"));
  EXPECT_EQ(elli["dofs"], json::object());
}

TEST(Inspector, AnActorWithoutABodyHasNoPlaceWeightsOrDofs) {
  auto s = stage_text(kScene);  // bodies off
  ASSERT_TRUE(s->scene) << s->errors();
  s->run_until(0.5);
  json m = inspect(*s, "Otto");
  EXPECT_FALSE(m.contains("location"));
  EXPECT_FALSE(m.contains("heading"));
  EXPECT_EQ(m["actions"], json::array());
  EXPECT_EQ(m["dofs"], json::object());
  EXPECT_EQ(m["scripts"].size(), 2u);
}

}  // namespace
}  // namespace improv::server
