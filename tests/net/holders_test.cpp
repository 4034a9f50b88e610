// The object agrees to be picked up (docs/NETWORK.md, `holder.<P>`): takes are compare-and-sets
// on a real nats-server — two nodes grabbing one tray a thousand times, and two `improv serve`
// nodes whose waiters reach for the tray of examples/tray.improv.

#include "net/holders.h"

#include <gtest/gtest.h>

#include <barrier>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "improv_process.h"
#include "nats_server.h"
#include "net/connection.h"
#include "net/key_value.h"
#include "traces.h"

namespace improv::net {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;
using testing::NatsServer;
using Improv = testing::ImprovProcess;

struct Node {
  explicit Node(const NatsServer& server) {
    ConnectOptions options;
    options.url = server.url();
    Result<Connection> made = Connection::connect(options);
    if (!made) throw std::runtime_error(describe(made.error()));
    connection.emplace(std::move(*made));
    BucketOptions bucket_options;
    bucket_options.name = "improv_tray";
    Result<KeyValue> opened = KeyValue::open(*connection, bucket_options);
    if (!opened) throw std::runtime_error(describe(opened.error()));
    bucket.emplace(std::move(*opened));
  }
  std::optional<Connection> connection;
  std::optional<KeyValue> bucket;
};

TEST(NetHolders, ATrayTakenAThousandTimesAtOnceFromTwoNodesNeverHasTwoHolders) {
  NatsServer server;
  Node otto_node(server), izzy_node(server);
  constexpr int kRounds = 1000;
  std::vector<int> granted(kRounds, 0);
  std::vector<std::string> winner(kRounds);
  std::barrier rounds(2);
  std::mutex mutex;
  auto reach = [&](Node& node, const std::string& name) {
    const std::string mine = json{{"holder", name}, {"t", 0}}.dump();
    for (int round = 0; round < kRounds; ++round) {
      rounds.arrive_and_wait();  // both reach at once
      const bool got = take_holder(*node.bucket, "holder.Tray", mine, name);
      if (got) {
        std::lock_guard lock(mutex);
        ++granted[round];
        winner[round] = name;
      }
      rounds.arrive_and_wait();  // both have their answer
      if (got) {
        ASSERT_TRUE(node.bucket->put("holder.Tray", R"({"holder":null,"t":0})"));
      }
    }
  };
  std::thread otto(reach, std::ref(otto_node), "Otto");
  reach(izzy_node, "Izzy");
  otto.join();
  int otto_won = 0;
  for (int round = 0; round < kRounds; ++round) {
    ASSERT_EQ(granted[round], 1) << "round " << round;
    otto_won += winner[round] == "Otto";
  }
  // Both nodes win some: the takes really were concurrent, not one node always first.
  EXPECT_GT(otto_won, 0);
  EXPECT_LT(otto_won, kRounds);
  // Taking what one holds is granted; what another holds, refused.
  ASSERT_TRUE(take_holder(*otto_node.bucket, "holder.Tray", R"({"holder":"Otto","t":1})", "Otto"));
  EXPECT_TRUE(take_holder(*otto_node.bucket, "holder.Tray", R"({"holder":"Otto","t":1})", "Otto"));
  EXPECT_FALSE(take_holder(*izzy_node.bucket, "holder.Tray", R"({"holder":"Izzy","t":1})", "Izzy"));
}

std::vector<json> takes_in(const std::string& path) {
  std::vector<json> takes;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    json e = json::parse(line, nullptr, false);
    if (e.is_object() && (e["event"] == "take" || e["event"] == "drop")) takes.push_back(e);
  }
  return takes;
}

// examples/tray.improv with Otto's mind on one node and Izzy's on another: Otto gets the tray,
// Izzy is refused while he holds it, and gets it once he has put it down.
TEST(NetHolders, TwoWaitersOnTwoNodesAgreeWhoHoldsTheTray) {
  NatsServer server;
  const std::string scene = IMPROV_SOURCE_DIR "/examples/tray.improv";
  const std::string otto_trace = testing::temp_path("improv-tray-otto");
  const std::string izzy_trace = otto_trace + ".izzy";
  Improv otto({"serve", scene, "--no-page", "--seconds", "9", "--trace", otto_trace, "--nats",
               server.url(), "--stage", "tray", "--minds", "Otto"});
  {
    // Otto's node begins the stage and holds his mind before Izzy's comes.
    Node watcher(server);
    for (int i = 0; i < 200 && !watcher.bucket->get("claim.Otto"); ++i) {
      std::this_thread::sleep_for(50ms);
    }
    ASSERT_TRUE(watcher.bucket->get("claim.Otto"));
  }
  Improv izzy({"serve", scene, "--no-page", "--seconds", "9", "--trace", izzy_trace, "--nats",
               server.url(), "--stage", "tray", "--minds", "Izzy"});
  ASSERT_EQ(otto.wait(15s), 0);
  ASSERT_EQ(izzy.wait(15s), 0);
  const std::vector<json> otto_takes = takes_in(otto_trace), izzy_takes = takes_in(izzy_trace);
  std::remove(otto_trace.c_str());
  std::remove(izzy_trace.c_str());
  // Each node tells of its own waiter's takes.
  ASSERT_GE(otto_takes.size(), 2u);
  EXPECT_EQ(otto_takes[0]["actor"], "Otto");
  EXPECT_EQ(otto_takes[0]["event"], "take");
  EXPECT_EQ(otto_takes[0]["granted"], true);
  EXPECT_EQ(otto_takes[1]["event"], "drop");
  const double otto_took = otto_takes[0]["t"], otto_dropped = otto_takes[1]["t"];
  ASSERT_GE(izzy_takes.size(), 2u);
  for (const json& e : izzy_takes) EXPECT_EQ(e["actor"], "Izzy");
  EXPECT_EQ(izzy_takes[0]["granted"], false);  // Otto held it
  EXPECT_GT(izzy_takes[0]["t"].get<double>(), otto_took);
  EXPECT_LT(izzy_takes[0]["t"].get<double>(), otto_dropped);
  EXPECT_EQ(izzy_takes[1]["granted"], true);  // once he had put it down
  EXPECT_GT(izzy_takes[1]["t"].get<double>(), otto_dropped);
}

}  // namespace
}  // namespace improv::net
