// Live reload in a running `improv serve` (docs/ARCHITECTURE.md, "Live reload"): a saved file
// changes the stage as it runs, a broken one shows its errors on every page while the stage goes
// on, and a fixed one clears them.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "clients.h"
#include "save_as_editors_do.h"
#include "serve_process.h"

namespace improv::server {
namespace {

namespace fs = std::filesystem;

using improv::testing::save_as_editors_do;

constexpr const char* kScene = R"(define GROUP "Arms" of actions { "Rest" "Raise" }
define ACTION "Rest" { }
define ACTION "Raise" { R_UP_ARM 30 0 0 { 0 0 0 } }
define GROUP "Life" of scripts { "Go" }
define SCRIPT "Go"
{
  { set my "count" to my "count" + 1 }
  { "Raise" }
  { wait 1000 seconds }
}
define ACTOR "Otto" { "count" is 0 }
)";

std::string with(std::string text, const std::string& from, const std::string& to) {
  text.replace(text.find(from), from.size(), to);
  return text;
}

TEST(LiveReload, ASavedSceneChangesTheRunningStageAndABrokenOneShowsItsErrors) {
  const fs::path folder = fs::temp_directory_path() / ("improv-reload-" + std::to_string(getpid()));
  fs::create_directories(folder);
  const fs::path scene = folder / "scene.improv", trace = folder / "trace.jsonl";
  save_as_editors_do(scene, kScene);
  ServeProcess server(scene.string(), {}, {"--trace", trace.string(), "--dofs"});
  ASSERT_NE(server.port(), 0) << "improv serve printed no URL";
  PageClient page(server.port(), server.token());
  ASSERT_FALSE(page.until({"\"type\":\"hello\""}).empty());
  EXPECT_GT(frames_for(page, 0.5), 5);  // Otto raises his arm (at time 0)

  // A number in an action changes, and an actor comes: the page gets the new scene's hello.
  save_as_editors_do(scene,
                     with(kScene, "R_UP_ARM 30", "R_UP_ARM -40") + "define ACTOR \"Izzy\" { }\n");
  const std::string reload = page.until({"\"event\":\"scene.reload\""});
  EXPECT_NE(reload.find(R"("added":[{"kind":"actor","name":"Izzy"}])"), std::string::npos)
      << reload;
  EXPECT_FALSE(page.until({"\"type\":\"hello\"", "\"Izzy\""}).empty());

  // Broken: every page shows where, and the stage goes on.
  save_as_editors_do(scene, with(kScene, "define ACTOR \"Otto\"", "define ACTR \"Otto\""));
  const std::string errors = page.until({"\"type\":\"scene.errors\""});
  const auto shown = nlohmann::json::parse(errors);
  EXPECT_NE(shown["text"].get<std::string>().find("scene.improv:11:"), std::string::npos) << errors;
  EXPECT_GT(frames_for(page, 0.3), 5);              // poses go on coming
  PageClient later(server.port(), server.token());  // a page that opens now sees them too
  EXPECT_FALSE(later.until({"\"type\":\"scene.errors\"", "scene.improv:11:"}).empty());

  // Fixed: the errors go.
  save_as_editors_do(scene, kScene);
  EXPECT_FALSE(page.until({"\"type\":\"scene.errors\"", "\"text\":\"\""}).empty());
  EXPECT_TRUE(server.stops_within(2.0));

  // The trace: two reloads; Otto counted once (his script went on, it did not start again);
  // his arm moved from 30° to -40° with no jump, and back.
  std::ifstream in(trace);
  std::string line;
  int reloads = 0, counts = 0;
  double last = 0, fastest = 0, lowest = 0;
  bool posed = false;
  while (std::getline(in, line)) {
    const auto event = nlohmann::json::parse(line);
    if (event["event"] == "scene.reload") ++reloads;
    if (event["event"] == "property.set" && event["property"] == "count") ++counts;
    if (event["event"] == "pose" && event["actor"] == "Otto" &&
        event["dofs"].contains("R_UP_ARM.pitch")) {
      const double pitch = event["dofs"]["R_UP_ARM.pitch"];
      if (posed && last > 29) fastest = std::max(fastest, std::abs(pitch - last));
      if (posed && last < 29) fastest = std::max(fastest, std::abs(pitch - last));
      lowest = std::min(lowest, pitch);
      last = pitch, posed = true;
    }
  }
  EXPECT_EQ(reloads, 2);
  EXPECT_EQ(counts, 2);  // Otto's at time 0, Izzy's when she came; none again at the reloads
  EXPECT_NEAR(lowest, -40, 0.5);
  // 70° over a 0.5 s smooth ease peaks at 3.5 deg a step at 60 Hz; a jump would be 70.
  EXPECT_LT(fastest, 5) << "the arm jumped";
  fs::remove_all(folder);
}

}  // namespace
}  // namespace improv::server
