// Live reload on a stage on NATS (docs/NETWORK.md, the `scene` key) end to end: `improv serve
// --nats` processes against a real nats-server. The mind node's file is saved; every node —
// a body node whose own copy never changes, and a node that joins afterwards with that old copy
// — runs the saved text, the running nodes from the same step.

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "improv_process.h"
#include "nats_server.h"
#include "save_as_editors_do.h"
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

using improv::testing::save_as_editors_do;

std::string read(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// What a node's trace shows: its scene.reload events, and each actor's R_UP_ARM.pitch by step.
struct Seen {
  std::vector<json> reloads;
  std::map<std::string, std::map<long, double>> pitch;  // [actor][step]
  std::vector<std::string> selected;                    // the actions selected, in order
  std::vector<double> times() const {
    std::vector<double> t;
    for (const json& e : reloads) t.push_back(e["t"].get<double>());
    return t;
  }
};

Seen seen(const std::vector<json>& events) {
  Seen out;
  for (const json& e : events) {
    if (e["event"] == "scene.reload") out.reloads.push_back(e);
    if (e["event"] == "action.select") out.selected.push_back(e["action"]);
    if (e["event"] == "pose") {
      out.pitch[e["actor"]][std::lround(e["t"].get<double>() * 60)] =
          e["dofs"].value("R_UP_ARM.pitch", 0.0);
    }
  }
  return out;
}

// `actor`'s pitch on `node` at `step`, which must be shown there.
double at(const Seen& node, const std::string& actor, long step) {
  auto poses = node.pitch.find(actor);
  if (poses == node.pitch.end() || !poses->second.count(step)) {
    ADD_FAILURE() << actor << " has no pose at step " << step;
    return NAN;
  }
  return poses->second.at(step);
}

// Three saves: a changed script and a new action; a new actor; the actor removed again. Every
// running node reloads each at the same step; the node that joins between them runs what the
// stage runs; the body nodes' own copy is never read for it.
TEST(NetReload, EveryNodeRunsTheSavedFilesFromTheSameStepAndTheCastMayChange) {
  NatsServer server;
  const fs::path folder =
      fs::temp_directory_path() / ("improv-net-reload-" + std::to_string(getpid()));
  fs::remove_all(folder);
  fs::create_directories(folder / "minds");
  fs::create_directories(folder / "bodies");
  const fs::path mine = folder / "minds" / "scene.improv",
                 theirs = folder / "bodies" / "scene.improv";
  save_as_editors_do(mine, kScene);
  save_as_editors_do(theirs, kScene);
  const std::string minds_trace = (folder / "minds.jsonl").string(),
                    bodies_trace = (folder / "bodies.jsonl").string(),
                    late_trace = (folder / "late.jsonl").string();
  auto node = [&](const fs::path& scene, const std::string& trace, bool bodies) {
    std::vector<std::string> args = {"serve",  scene.string(), "--no-page", "--seconds",
                                     "10",     "--dofs",       "--trace",   trace,
                                     "--nats", server.url(),   "--stage",   "reload"};
    if (bodies) args.push_back("--bodies");
    return std::make_unique<Improv>(args);
  };
  auto minds = node(mine, minds_trace, false);
  std::this_thread::sleep_for(1s);
  auto bodies = node(theirs, bodies_trace, true);
  std::this_thread::sleep_for(2s);
  save_as_editors_do(mine, kSaved);
  std::this_thread::sleep_for(1500ms);
  save_as_editors_do(mine, std::string(kSaved) + "define ACTOR \"Izzy\" { }\n");
  std::this_thread::sleep_for(1500ms);
  auto late = node(theirs, late_trace, true);  // with the old copy
  std::this_thread::sleep_for(1500ms);
  save_as_editors_do(mine, kSaved);
  ASSERT_EQ(minds->wait(15s), 0);
  ASSERT_EQ(bodies->wait(15s), 0);
  ASSERT_EQ(late->wait(15s), 0);
  EXPECT_EQ(read(theirs), kScene);  // the body nodes' own copy was never written

  const Seen m = seen(read_trace(minds_trace)), b = seen(read_trace(bodies_trace)),
             l = seen(read_trace(late_trace));
  ASSERT_EQ(m.reloads.size(), 3u);
  EXPECT_EQ(b.times(), m.times());  // the same steps
  ASSERT_EQ(l.reloads.size(), 1u);  // it began with the second reload's scene
  EXPECT_EQ(l.times().front(), m.times().back());
  EXPECT_EQ(m.reloads[0]["added"], json::parse(R"([{"kind":"action","name":"Lower"}])"));
  EXPECT_EQ(m.reloads[0]["changed"],
            json::parse(R"([{"kind":"group","name":"Arms"},{"kind":"script","name":"Go"}])"));
  EXPECT_EQ(b.reloads[0]["changed"], m.reloads[0]["changed"]);
  EXPECT_EQ(m.reloads[1]["added"], json::parse(R"([{"kind":"actor","name":"Izzy"}])"));
  EXPECT_EQ(m.reloads[2]["removed"], json::parse(R"([{"kind":"actor","name":"Izzy"}])"));
  EXPECT_EQ(b.reloads[2]["removed"], m.reloads[2]["removed"]);

  // Otto's arm, raised to 30° before the first reload, is lowered to -40° after, on every node.
  const std::vector<double> t = m.times();
  auto step = [](double time) { return std::lround(time * 60); };
  EXPECT_NEAR(at(m, "Otto", step(t[0]) - 1), 30, 0.5);
  EXPECT_NEAR(at(b, "Otto", step(t[0]) - 1), 30, 0.5);
  const long settled = step(t[0]) + 60;  // 1 s after: the transition is over
  EXPECT_NEAR(at(m, "Otto", settled), -40, 0.5);
  EXPECT_NEAR(at(b, "Otto", settled), -40, 0.5);
  for (long s = settled; s < settled + 30; ++s) {
    EXPECT_NEAR(at(b, "Otto", s), at(m, "Otto", s), 1e-3) << s;
  }
  EXPECT_NEAR(l.pitch.at("Otto").rbegin()->second, -40, 0.5);
  // The body node heard of "Lower", which only the saved scene has.
  EXPECT_NE(std::find(b.selected.begin(), b.selected.end(), "Lower"), b.selected.end());

  // Izzy comes with the second reload — the mind node, which asked for every mind, runs his —
  // lowers his arm as Otto did, on every node, and goes with the third.
  const long came = step(t[1]), went = step(t[2]);
  EXPECT_FALSE(m.pitch.at("Izzy").count(came - 1));
  EXPECT_NEAR(at(m, "Izzy", came + 60), -40, 0.5);
  EXPECT_NEAR(at(b, "Izzy", came + 60), at(m, "Izzy", came + 60), 1e-3);
  EXPECT_NEAR(at(l, "Izzy", went - 1), at(m, "Izzy", went - 1), 1e-3);
  for (const Seen* n : {&m, &b, &l}) {
    EXPECT_LT(n->pitch.at("Izzy").rbegin()->first, went + 1);  // no pose after he went
  }
  fs::remove_all(folder);
}

}  // namespace
}  // namespace improv::net
