// Live reload on a stage on NATS (docs/NETWORK.md, the `scene` key) end to end: `improv serve
// --nats` processes against a real nats-server. The mind node's file is saved; every node —
// a body node whose own copy never changes, and a node that joins afterwards with that old copy
// — runs the saved text, the running nodes from the same step.

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "improv_process.h"
#include "nats_server.h"
#include "traces.h"

namespace improv::net {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;
using testing::NatsServer;
using testing::read_trace;
namespace fs = std::filesystem;

using Improv = testing::ImprovProcess;

constexpr const char* kScene = R"(define GROUP "Arms" of actions { "Rest" "Raise" }
define ACTION "Rest" { }
define ACTION "Raise" { R_UP_ARM 30 0 0 { 0 0 0 } }
define GROUP "Life" of scripts { "Go" }
define SCRIPT "Go"
{
  { "Raise" }
  { wait 1000 seconds }
}
define ACTOR "Otto" { }
)";

// The scene as saved: a new action, which the script's changed clause (where the mind waited,
// now a clause of another shape: entered afresh at the reload) selects.
constexpr const char* kSaved = R"(define GROUP "Arms" of actions { "Rest" "Raise" "Lower" }
define ACTION "Rest" { }
define ACTION "Raise" { R_UP_ARM 30 0 0 { 0 0 0 } }
define ACTION "Lower" { R_UP_ARM -40 0 0 { 0 0 0 } }
define GROUP "Life" of scripts { "Go" }
define SCRIPT "Go"
{
  { "Raise" }
  { "Lower" }
  { wait 1000 seconds }
}
define ACTOR "Otto" { }
)";

// Writes `text` to `path` as editors save: a new file renamed over the old one.
void save(const fs::path& path, const std::string& text) {
  const fs::path temporary = path.string() + ".new";
  std::ofstream(temporary) << text;
  fs::rename(temporary, path);
}

std::string read(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The stage times of the trace's scene.reload events, and Otto's R_UP_ARM.pitch by step.
struct Seen {
  std::vector<double> reloads;
  std::map<long, double> pitch;
  std::vector<std::string> selected;  // the actions selected, in order
};

Seen seen(const std::vector<json>& events) {
  Seen out;
  for (const json& e : events) {
    if (e["event"] == "scene.reload") out.reloads.push_back(e["t"].get<double>());
    if (e["event"] == "action.select") out.selected.push_back(e["action"]);
    if (e["event"] == "pose" && e["actor"] == "Otto") {
      out.pitch[std::lround(e["t"].get<double>() * 60)] = e["dofs"].value("R_UP_ARM.pitch", 0.0);
    }
  }
  return out;
}

TEST(NetReload, EveryNodeRunsTheSavedFilesFromTheSameStep) {
  NatsServer server;
  const fs::path folder =
      fs::temp_directory_path() / ("improv-net-reload-" + std::to_string(getpid()));
  fs::remove_all(folder);
  fs::create_directories(folder / "minds");
  fs::create_directories(folder / "bodies");
  const fs::path mine = folder / "minds" / "scene.improv",
                 theirs = folder / "bodies" / "scene.improv";
  save(mine, kScene);
  save(theirs, kScene);
  const std::string minds_trace = (folder / "minds.jsonl").string(),
                    bodies_trace = (folder / "bodies.jsonl").string(),
                    late_trace = (folder / "late.jsonl").string(),
                    minds_err = (folder / "minds.err").string();
  Improv minds({"serve", mine.string(), "--no-page", "--seconds", "9", "--dofs", "--trace",
                minds_trace, "--nats", server.url(), "--stage", "reload"},
               minds_err);
  std::this_thread::sleep_for(1s);
  Improv bodies({"serve", theirs.string(), "--no-page", "--seconds", "9", "--dofs", "--trace",
                 bodies_trace, "--nats", server.url(), "--stage", "reload", "--bodies"});
  std::this_thread::sleep_for(2s);
  save(mine, kSaved);
  std::this_thread::sleep_for(2s);
  // Adding an actor changes the cast, which a stage on NATS keeps: refused, the stage goes on.
  save(mine, std::string(kSaved) + "define ACTOR \"Izzy\" { }\n");
  std::this_thread::sleep_for(1s);
  // A node that joins now with the old copy runs what the stage runs.
  Improv late({"serve", theirs.string(), "--no-page", "--seconds", "9", "--dofs", "--trace",
               late_trace, "--nats", server.url(), "--stage", "reload", "--bodies"});
  ASSERT_EQ(minds.wait(15s), 0);
  ASSERT_EQ(bodies.wait(15s), 0);
  ASSERT_EQ(late.wait(15s), 0);
  EXPECT_EQ(read(theirs), kScene);  // the body nodes' own copy was never written

  const Seen m = seen(read_trace(minds_trace)), b = seen(read_trace(bodies_trace)),
             l = seen(read_trace(late_trace));
  ASSERT_EQ(m.reloads.size(), 1u) << "the second save changed the cast and must be refused";
  ASSERT_EQ(b.reloads.size(), 1u);
  EXPECT_EQ(m.reloads[0], b.reloads[0]);  // the same step
  EXPECT_GT(m.reloads[0], 2.5);
  EXPECT_LT(m.reloads[0], 5);
  EXPECT_TRUE(l.reloads.empty());  // it began with the reloaded scene

  // Otto's arm, raised to 30° before, is lowered to -40° after, on every node.
  const long step = std::lround(m.reloads[0] * 60);
  const long settled = step + 90;  // 1.5 s after: the transition is over
  ASSERT_TRUE(m.pitch.count(step - 1) && m.pitch.count(settled));
  EXPECT_NEAR(m.pitch.at(step - 1), 30, 0.5);
  EXPECT_NEAR(m.pitch.at(settled), -40, 0.5);
  ASSERT_TRUE(b.pitch.count(step - 1) && b.pitch.count(settled));
  EXPECT_NEAR(b.pitch.at(step - 1), 30, 0.5);
  EXPECT_NEAR(b.pitch.at(settled), -40, 0.5);
  for (long s = settled; s < settled + 60; ++s) {
    if (m.pitch.count(s) && b.pitch.count(s)) EXPECT_NEAR(b.pitch.at(s), m.pitch.at(s), 1e-3) << s;
  }
  ASSERT_FALSE(l.pitch.empty());
  EXPECT_NEAR(l.pitch.rbegin()->second, -40, 0.5);
  // The body node heard of "Lower", which only the saved scene has.
  EXPECT_NE(std::find(b.selected.begin(), b.selected.end(), "Lower"), b.selected.end());
  const std::string said = read(minds_err);
  EXPECT_NE(said.find("keeps the cast"), std::string::npos) << said;
  fs::remove_all(folder);
}

}  // namespace
}  // namespace improv::net
