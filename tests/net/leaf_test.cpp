// LANs and the WAN (docs/DEPLOY.md): a hub that holds the stage's bucket and two leaf servers
// without JetStream — the paper's per-LAN routers — with a node on each LAN, as
// deploy/local-topology starts them. The hub goes away and comes back under a running stage.

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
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
using testing::temp_path;
using Improv = testing::ImprovProcess;

// Each actor's and group's selections, in the order a trace has them, from stage time `from`.
// Of those a group made in one step, only the last when `by_step` (a mind's trace): a mind
// writes each key once a step, as the step left it (docs/NETWORK.md).
using Selections = std::map<std::string, std::vector<std::string>>;
Selections selections(const std::vector<json>& events, double from, bool by_step) {
  Selections out;
  std::map<std::string, double> last_t;
  for (const json& e : events) {
    const double t = e["t"].get<double>();
    if (e["event"] != "action.select" || t < from) continue;
    const std::string where = e["actor"].get<std::string>() + "/" + e["group"].get<std::string>();
    std::vector<std::string>& made = out[where];
    auto last = last_t.find(where);
    if (by_step && last != last_t.end() && last->second == t) made.pop_back();
    made.push_back(e["action"]);
    last_t[where] = t;
  }
  return out;
}

TEST(NetLeaf, ALanKeepsAnimatingWhenTheHubIsCutAndBothConvergeWhenItReturns) {
  const std::uint16_t link = NatsServer::free_port();
  NatsServer hub("jetstream { domain: hub }\nleafnodes { listen: \"127.0.0.1:" +
                 std::to_string(link) + "\" }\n");
  const std::string to_hub =
      "leafnodes { remotes: [ { url: \"nats-leaf://127.0.0.1:" + std::to_string(link) +
      "\" } ] }\n";
  NatsServer lan_a(to_hub, testing::JetStream::off), lan_b(to_hub, testing::JetStream::off);
  std::this_thread::sleep_for(1500ms);  // the leaf links come up
  const std::string scene = IMPROV_SOURCE_DIR "/examples/joke.improv";
  const std::string minds_trace = temp_path("improv-leaf"), bodies_trace = minds_trace + ".bodies";
  Improv minds({"serve", scene, "--no-page", "--seconds", "14", "--trace", minds_trace, "--nats",
                lan_a.url(), "--nats-domain", "hub", "--stage", "leaf"});
  std::this_thread::sleep_for(1s);
  Improv bodies({"serve", scene, "--no-page", "--seconds", "15", "--dofs", "--trace", bodies_trace,
                 "--nats", lan_b.url(), "--nats-domain", "hub", "--stage", "leaf", "--minds",
                 "none"});
  std::this_thread::sleep_for(3s);
  hub.kill();  // the WAN is cut: both LANs lose the bucket
  std::this_thread::sleep_for(3s);
  hub.restart();
  ASSERT_EQ(minds.wait(20s), 0);
  ASSERT_EQ(bodies.wait(20s), 0);
  const std::vector<json> mind_events = read_trace(minds_trace),
                          body_events = read_trace(bodies_trace);
  std::remove(minds_trace.c_str());
  std::remove(bodies_trace.c_str());
  ASSERT_FALSE(body_events.empty());

  // The body node's LAN kept animating: a pose at every step, through the cut too.
  EXPECT_LT(testing::widest_pose_gap(body_events), 3.5 / 60) << "a gap in the poses";
  // The minds' LAN kept running: their selections go on through the cut.
  const double joined = body_events.front()["t"].get<double>() + 0.5;
  // Once the link is back, both sides converge with nothing lost or applied twice: the body
  // node shows every selection the minds made after it joined, those made during the cut too,
  // in the order they made them, and never more selections than they made.
  const Selections made = selections(mind_events, joined, true),
                   shown = selections(body_events, 0, false);
  const Selections made_all = selections(mind_events, 0, true);
  ASSERT_FALSE(made.empty());
  const double cut = joined + 2.5, back = cut + 3;  // roughly: it joined, then 3 s, then 3 s cut
  std::size_t during_cut = 0;
  for (const auto& [where, actions] : made) {
    auto seen = shown.find(where);
    ASSERT_TRUE(seen != shown.end()) << where << " never shown; shown: " << json(shown).dump();
    ASSERT_GE(seen->second.size(), actions.size())
        << where << ": made " << json(actions).dump() << ", shown " << json(seen->second).dump();
    EXPECT_TRUE(std::equal(actions.begin(), actions.end(), seen->second.end() - actions.size()))
        << where << ": made " << json(actions).dump() << ", shown " << json(seen->second).dump();
    EXPECT_LE(seen->second.size(), made_all.at(where).size()) << where;
  }
  for (const json& e : mind_events) {
    if (e["event"] == "action.select" && e["t"] > cut && e["t"] < back) ++during_cut;
  }
  EXPECT_GT(during_cut, 1u) << "the cut was too short to test what is made during it";
}

}  // namespace
}  // namespace improv::net
