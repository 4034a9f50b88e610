// Who runs each mind (docs/NETWORK.md, "Who runs a mind"): `improv serve --nats --minds` nodes
// against a real nats-server — two nodes that split the cast, and a node that takes over the
// minds of one that dies.

#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "improv_process.h"
#include "nats_server.h"
#include "net/connection.h"
#include "net/key_value.h"
#include "net/stage_keys.h"
#include "net/stage_record.h"
#include "traces.h"

namespace improv::net {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;
using testing::NatsServer;
using testing::read_trace;
using testing::temp_path;
using Improv = testing::ImprovProcess;

const std::string kScene = IMPROV_SOURCE_DIR "/examples/joke.improv";

// A stage's client: directs it, and reads its bucket.
struct Client {
  explicit Client(const NatsServer& server, std::string stage) : stage(std::move(stage)) {
    ConnectOptions options;
    options.url = server.url();
    Result<Connection> made = Connection::connect(options);
    if (!made) throw std::runtime_error(describe(made.error()));
    connection.emplace(std::move(*made));
  }
  // The reply to `line`, asking again (for a bounded time) while no node answers.
  std::string direct(std::string_view line) {
    for (int attempt = 0; attempt < 100; ++attempt) {
      Result<std::string> reply = connection->request("improv." + stage + ".direct", line, 2s);
      if (reply) return *reply;
      if (reply.error().kind != ErrorKind::no_responders &&
          reply.error().kind != ErrorKind::timeout) {
        return describe(reply.error());
      }
      std::this_thread::sleep_for(50ms);
    }
    return "no node answered";
  }
  // The stage's bucket, once a node has begun the stage.
  KeyValue& bucket() {
    for (int attempt = 0; !kv && attempt < 100; ++attempt) {
      BucketOptions options;
      options.name = bucket_name(stage);
      Result<Entry> begun = Error{};
      if (Result<KeyValue> opened = KeyValue::open(*connection, options)) {
        if ((begun = opened->get(kStageKey))) kv.emplace(std::move(*opened));
      }
      if (!kv) std::this_thread::sleep_for(50ms);
    }
    if (!kv) throw std::runtime_error("the stage did not begin");
    return *kv;
  }
  // Stage seconds now, by the stage's epoch.
  double stage_time() {
    std::optional<StageRecord> record = StageRecord::parse(bucket().get(kStageKey)->value);
    return std::chrono::duration<double>(std::chrono::system_clock::now() - record->epoch).count();
  }

  std::string stage;
  std::optional<Connection> connection;
  std::optional<KeyValue> kv;
};

// The actors each script.start of a trace is about: a node tells only of the minds it runs.
std::set<std::string> starters(const std::vector<json>& events) {
  std::set<std::string> actors;
  for (const json& e : events) {
    if (e["event"] == "script.start") actors.insert(e["actor"].get<std::string>());
  }
  return actors;
}

TEST(NetClaims, TwoNodesSplitTheCastAndEachAnswersForItsOwn) {
  NatsServer server;
  const std::string first_trace = temp_path("improv-split-1"),
                    second_trace = temp_path("improv-split-2");
  Improv first({"serve", kScene, "--no-page", "--seconds", "5", "--trace", first_trace, "--nats",
                server.url(), "--stage", "split", "--minds", "Otto,Elli"});
  Client client(server, "split");
  // Until `key` is written (bounded).
  auto await_key = [&](const std::string& key) {
    for (int i = 0; i < 200 && !client.bucket().get(key); ++i) std::this_thread::sleep_for(50ms);
    return static_cast<bool>(client.bucket().get(key));
  };
  // The first node holds its minds (and listens for their cues) before the second one comes.
  ASSERT_TRUE(await_key("claim.Otto"));
  ASSERT_TRUE(await_key("claim.Elli"));
  std::this_thread::sleep_for(300ms);
  Improv second({"serve", kScene, "--no-page", "--seconds", "5", "--trace", second_trace, "--nats",
                 server.url(), "--stage", "split", "--minds", "Izzy"});
  ASSERT_TRUE(await_key("claim.Izzy"));
  const std::string izzy = json::parse(client.bucket().get("claim.Izzy")->value)["node"];
  const std::string otto = json::parse(client.bucket().get("claim.Otto")->value)["node"];
  EXPECT_NE(izzy, otto);
  EXPECT_EQ(json::parse(client.bucket().get("claim.Elli")->value)["node"], otto);

  // Each directive is answered once, by the node that runs that mind.
  EXPECT_EQ(client.direct("Otto \"Wave_left\""), R"({"ok":true})");
  EXPECT_EQ(client.direct("Izzy \"Wave_left\""), R"({"ok":true})");
  ASSERT_EQ(first.wait(10s), 0);
  ASSERT_EQ(second.wait(10s), 0);
  const std::vector<json> first_events = read_trace(first_trace),
                          second_events = read_trace(second_trace);
  std::remove(first_trace.c_str());
  std::remove(second_trace.c_str());
  EXPECT_EQ(starters(first_events), (std::set<std::string>{"Otto", "Elli"}));
  EXPECT_EQ(starters(second_events), (std::set<std::string>{"Izzy"}));
  // Izzy's joke cues Elli to listen: the cue crosses to the node that runs Elli's mind.
  bool listened = false;
  for (const json& e : first_events) {
    listened |= e["event"] == "script.start" && e["actor"] == "Elli" &&
                e["script"] == "Listen To Joke" && e.value("by", "") == "Izzy";
  }
  EXPECT_TRUE(listened);
  // Yet each shows every actor: the other node's selections come through the bucket.
  auto waved = [](const std::vector<json>& events, const std::string& actor) {
    for (const json& e : events) {
      if (e["event"] == "action.select" && e["actor"] == actor && e["action"] == "Wave_left") {
        return true;
      }
    }
    return false;
  };
  EXPECT_TRUE(waved(first_events, "Izzy"));
  EXPECT_TRUE(waved(second_events, "Otto"));
  // A node that stops gives its minds up at once.
  EXPECT_FALSE(client.bucket().get("claim.Otto"));
}

TEST(NetClaims, TheMindsOfANodeThatDiesAreTakenOverAndGoOnFromTheBlackboard) {
  NatsServer server;
  const std::string trace = temp_path("improv-takeover");
  auto first = std::make_unique<Improv>(
      std::vector<std::string>{"serve", kScene, "--no-page", "--seconds", "30", "--nats",
                               server.url(), "--stage", "takeover"});
  Client client(server, "takeover");
  // The first node holds every mind before the second one comes.
  for (const char* key : {"claim.Izzy", "claim.Otto", "claim.Elli"}) {
    for (int i = 0; i < 200 && !client.bucket().get(key); ++i) std::this_thread::sleep_for(50ms);
    ASSERT_TRUE(client.bucket().get(key)) << key;
  }
  Improv second({"serve", kScene, "--no-page", "--seconds", "14", "--trace", trace, "--nats",
                 server.url(), "--stage", "takeover"});
  std::this_thread::sleep_for(3s);
  EXPECT_EQ(client.direct("\"Izzy\" set my \"mood\" to .25"), R"({"ok":true})");
  std::this_thread::sleep_for(500ms);
  first->kill();
  const double killed = client.stage_time();
  // What the blackboard says Izzy was doing when her node died.
  const std::string behaving = json::parse(client.bucket().get("actor.Izzy.script.BEHAVIOR")->value)
                                   .value("script", json())
                                   .get<std::string>();

  ASSERT_NE(behaving, "Idle");  // else a mind started afresh would look the same
  ASSERT_EQ(second.wait(20s), 0);
  const std::vector<json> events = read_trace(trace);
  std::remove(trace.c_str());
  // The second node ran no mind until the first died; then, within a few seconds, every one.
  double taken = -1;
  std::set<std::string> resumed;
  for (const json& e : events) {
    if (e["event"] != "script.start") continue;
    const double t = e["t"].get<double>();
    EXPECT_GT(t, killed) << e.dump();
    if (taken < 0) taken = t;
    if (e["actor"] == "Izzy" && e["group"] == "BEHAVIOR") resumed.insert(e["script"]);
  }
  ASSERT_GT(taken, 0) << "no mind was taken over";
  EXPECT_LT(taken - killed, 5.0);
  // Izzy goes on with the script the blackboard said she ran (not the group's first again).
  ASSERT_FALSE(resumed.empty());
  EXPECT_TRUE(resumed.contains(behaving)) << behaving;
  // and the mood set on the first node stays: the new node does not write the scene's first
  // values over the blackboard's.
  EXPECT_EQ(json::parse(client.bucket().get("actor.Izzy.property.mood")->value)["value"], 0.25);
}

// The server dies under a running stage and comes back: every node steps its bodies all the
// while, reconnects, and the bucket ends up holding what the minds did, outage or not.
TEST(NetRestart, NodesKeepSteppingThroughAServerRestartAndResynchronise) {
  NatsServer server;  // a file store, which outlives the server's process
  const std::string minds_trace = temp_path("improv-restart-minds"),
                    bodies_trace = temp_path("improv-restart-bodies");
  Improv minds({"serve", kScene, "--no-page", "--seconds", "12", "--trace", minds_trace, "--nats",
                server.url(), "--stage", "restart"});
  std::optional<Client> client(std::in_place, server, "restart");
  client->bucket();
  Improv bodies({"serve", kScene, "--no-page", "--seconds", "10", "--dofs", "--trace", bodies_trace,
                 "--nats", server.url(), "--stage", "restart", "--minds", "none"});
  std::this_thread::sleep_for(2500ms);
  const double killed = client->stage_time();
  client.reset();
  server.kill();
  std::this_thread::sleep_for(2s);
  server.restart();
  client.emplace(server, "restart");
  const double restarted = client->stage_time();
  EXPECT_EQ(client->direct("Otto \"Wave_left\""), R"({"ok":true})");
  ASSERT_EQ(bodies.wait(15s), 0);
  ASSERT_EQ(minds.wait(15s), 0);
  const std::vector<json> mind_events = read_trace(minds_trace),
                          body_events = read_trace(bodies_trace);
  std::remove(minds_trace.c_str());
  std::remove(bodies_trace.c_str());

  // The body node posed its actors at every step, through the outage too.
  EXPECT_LT(testing::widest_pose_gap(body_events), 3.5 / 60) << "a gap in the poses";
  double last_pose = 0;
  for (const json& e : body_events) {
    if (e["event"] == "pose") last_pose = e["t"].get<double>();
  }
  EXPECT_GT(last_pose, restarted + 2);
  // The directive given after the restart reached it through the bucket.
  bool waved = false;
  for (const json& e : body_events) {
    waved |= e["event"] == "action.select" && e["actor"] == "Otto" && e["action"] == "Wave_left" &&
             e["t"].get<double>() > killed;
  }
  EXPECT_TRUE(waved);
  // The bucket holds each group's latest selection as the mind node made it.
  std::map<std::string, std::string> latest;  // actor.group → action
  for (const json& e : mind_events) {
    if (e["event"] == "action.select") {
      latest[e["actor"].get<std::string>() + "." + e["group"].get<std::string>()] = e["action"];
    }
  }
  ASSERT_FALSE(latest.empty());
  for (const auto& [where, action] : latest) {
    const std::string actor = where.substr(0, where.find('.')),
                      group = where.substr(where.find('.') + 1);
    Result<Entry> entry =
        client->bucket().get("actor." + encode_name(actor) + ".selection." + encode_name(group));
    ASSERT_TRUE(entry) << where;
    EXPECT_EQ(json::parse(entry->value)["action"], action) << where;
  }
}

}  // namespace
}  // namespace improv::net
