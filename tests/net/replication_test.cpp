// A stage on NATS end to end (docs/NETWORK.md): `improv serve --nats` processes against a real
// nats-server — a node that runs the minds, a node that joins late and shows the bodies, and
// directives sent by a plain NATS request.

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "collector.h"
#include "improv_process.h"
#include "nats_server.h"
#include "net/connection.h"
#include "traces.h"

namespace improv::net {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;
using testing::Collector;
using testing::NatsServer;
using testing::read_trace;
using testing::temp_path;

const std::string kScene = IMPROV_SOURCE_DIR "/examples/joke.improv";

using Improv = testing::ImprovProcess;

// A selection as the test compares them: actor, group, action.
using Selection = std::tuple<std::string, std::string, std::string>;

// The paper's "one mind, many bodies": a body node that joins 3 s after the mind node shows the
// same selections (a few steps later: the network's latency) and, once its first transitions
// are over, the same poses at the same stage times. Away from transitions a body is a pure
// function of its selections and the stage time, so the poses must agree to the trace's own
// rounding (1e-4) except on the few steps where a selection reached the body node late
// (its transition then begins a step or two behind the mind node's).
TEST(NetReplication, ALateBodyNodeShowsTheMindNodesSelectionsAndPoses) {
  NatsServer server;
  const std::string minds_trace = temp_path("improv-minds"),
                    bodies_trace = temp_path("improv-bodies");
  const std::string seconds = "8";
  Improv minds({"serve", kScene, "--no-page", "--seconds", seconds, "--seed", "5", "--dofs",
                "--trace", minds_trace, "--nats", server.url(), "--stage", "late"});
  std::this_thread::sleep_for(3s);
  Improv bodies({"serve", kScene, "--no-page", "--seconds", seconds, "--dofs", "--trace",
                 bodies_trace, "--nats", server.url(), "--stage", "late", "--bodies"});
  ASSERT_EQ(minds.wait(10s), 0);
  ASSERT_EQ(bodies.wait(10s), 0);
  const std::vector<json> mind_events = read_trace(minds_trace);
  const std::vector<json> body_events = read_trace(bodies_trace);
  std::remove(minds_trace.c_str());
  std::remove(bodies_trace.c_str());
  ASSERT_FALSE(body_events.empty());
  const double joined = body_events.front()["t"].get<double>();
  EXPECT_GT(joined, 2.5);
  EXPECT_LT(joined, 4.5);

  // Selections made after the body node had caught up (its first step's are the bucket's
  // current values): the same, in the same order, each a little later.
  constexpr double kLatency = 0.5;  // seconds: far more than a loopback server takes
  std::vector<Selection> made, shown;
  std::vector<double> made_at, shown_at;
  for (const json& e : mind_events) {
    const double t = e["t"].get<double>();
    if (e["event"] == "action.select" && t > joined + kLatency && t < 8 - kLatency) {
      made.emplace_back(e["actor"], e["group"], e["action"]);
      made_at.push_back(t);
    }
  }
  for (const json& e : body_events) {
    const double t = e["t"].get<double>();
    if (e["event"] == "action.select" && t > joined + kLatency) {
      shown.emplace_back(e["actor"], e["group"], e["action"]);
      shown_at.push_back(t);
    }
  }
  ASSERT_FALSE(made.empty());
  ASSERT_GE(shown.size(), made.size());
  shown.resize(made.size());
  EXPECT_EQ(shown, made);
  for (std::size_t i = 0; i < made.size(); ++i) {
    EXPECT_GE(shown_at[i], made_at[i]) << i;
    EXPECT_LE(shown_at[i], made_at[i] + kLatency) << i;
  }

  // Poses at the same steps, from 0.5 s after the join on. A DOF that one trace lists and the
  // other does not (never driven there) is at rest, 0. MOUTH too: the mind node publishes each
  // utterance's mouth shapes (actor.<A>.speech), so a body node's mouths move with the words.
  std::size_t spoken = 0;  // utterances begun after the join, each as late as a selection
  for (const json& e : mind_events) {
    if (e["event"] == "say" && e["t"].get<double>() > joined + kLatency) ++spoken;
  }
  std::map<std::pair<long, std::string>, const json*> mind_poses;
  for (const json& e : mind_events) {
    if (e["event"] == "pose") {
      mind_poses[{std::lround(e["t"].get<double>() * 60), e["actor"]}] = &e;
    }
  }
  constexpr double kTolerance = 2e-4;  // degrees or metres: the trace's rounding, twice
  std::size_t compared = 0, differing = 0, mouth_open = 0;
  for (const json& e : body_events) {
    if (e["event"] != "pose" || e["t"].get<double>() < joined + kLatency) continue;
    auto found = mind_poses.find({std::lround(e["t"].get<double>() * 60), e["actor"]});
    if (found == mind_poses.end()) continue;
    ++compared;
    const json& a = e["dofs"];
    const json& b = (*found->second)["dofs"];
    double worst = 0;
    for (const auto& [dof, value] : a.items()) {
      worst = std::max(worst, std::abs(value.get<double>() - b.value(dof, 0.0)));
    }
    for (const auto& [dof, value] : b.items()) {
      worst = std::max(worst, std::abs(value.get<double>() - a.value(dof, 0.0)));
    }
    if (worst > kTolerance) ++differing;
    if (e["actor"] == "Izzy" && a.value("MOUTH", 0.0) > 0.05) ++mouth_open;
  }
  EXPECT_GT(compared, 500u);
  // Izzy's joke began before the body node joined (the bucket's speech key gave it the
  // utterance): his mouth moves there too, with the words.
  EXPECT_GT(mouth_open, 30u);
  // The steps a late transition touches: a step or two for each selection, no more.
  EXPECT_LE(differing, 2 * (made.size() + spoken) + 3) << "of " << compared << " poses compared";
}

// Directing a stage with nothing but a NATS client: a directive is answered {"ok":true} and
// shows on the events subject; every kind of bad one gets an error and changes nothing.
TEST(NetDirect, ADirectiveByAPlainRequestIsAnsweredAndItsEventsPublished) {
  NatsServer server;
  const std::string trace = temp_path("improv-directed");
  Improv minds({"serve", kScene, "--no-page", "--seconds", "6", "--seed", "5", "--trace", trace,
                "--nats", server.url(), "--stage", "directed"});
  ConnectOptions options;
  options.url = server.url();
  Result<Connection> connection = Connection::connect(options);
  ASSERT_TRUE(connection) << describe(connection.error());
  Collector<std::string> otto;
  auto subscription = connection->subscribe("improv.directed.events.Otto",
                                            [&](Message m) { otto.add(std::string(m.data())); });
  ASSERT_TRUE(subscription);
  ASSERT_TRUE(connection->flush());

  auto direct = [&](std::string_view line) -> std::string {
    // Until the node subscribes, nobody answers: ask again, for a bounded time.
    for (int attempt = 0; attempt < 100; ++attempt) {
      Result<std::string> reply = connection->request("improv.directed.direct", line, 2s);
      if (reply) return *reply;
      if (reply.error().kind != ErrorKind::no_responders) return describe(reply.error());
      std::this_thread::sleep_for(50ms);
    }
    return "no node answered";
  };

  auto error_of = [](const std::string& reply) {
    json doc = json::parse(reply, nullptr, false);
    return doc.is_object() && doc.contains("error") ? doc["error"].get<std::string>() : "";
  };
  // Each refused one would make Otto wave right, which nothing else in the scene does.
  EXPECT_NE(error_of(direct("Otto \"Wave_rihgt\"")), "");                       // no such action
  EXPECT_NE(error_of(direct("Nobody \"Wave_right\"")), "");                     // no such actor
  EXPECT_NE(error_of(direct("Otto \"Wave_right\" \xff\xfe")), "");              // not UTF-8
  EXPECT_NE(error_of(direct("Otto \"Wave_right\"\nOtto \"Wave_right\"")), "");  // two lines
  const std::string too_long = error_of(direct("Otto \"Wave_right\"" + std::string(5000, ' ')));
  EXPECT_NE(too_long.find("4096"), std::string::npos) << too_long;
  EXPECT_NE(error_of(direct("Otto \"Wave_right")), "");  // malformed
  const std::string unknown = error_of(direct("Nobody \"Wave_right\""));
  EXPECT_NE(unknown.find("Nobody"), std::string::npos) << unknown;

  EXPECT_EQ(direct("Otto \"Wave_left\""), R"({"ok":true})");
  EXPECT_TRUE(otto.wait_until(
      [](const std::string& text) {
        json e = json::parse(text, nullptr, false);
        return e.is_object() && e["event"] == "action.select" && e["action"] == "Wave_left";
      },
      3s));
  ASSERT_EQ(minds.wait(10s), 0);
  const std::vector<json> events = read_trace(trace);
  std::remove(trace.c_str());
  int waved_left = 0;
  for (const json& e : events) {
    if (e["event"] != "action.select") continue;
    EXPECT_NE(e["action"], "Wave_right");
    if (e["actor"] == "Otto" && e["action"] == "Wave_left") ++waved_left;
  }
  EXPECT_EQ(waved_left, 1);
}

}  // namespace
}  // namespace improv::net
