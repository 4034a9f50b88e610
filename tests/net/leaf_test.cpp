// LANs and the WAN (docs/DEPLOY.md): a hub that holds the stage's bucket and two leaf servers
// without JetStream — the paper's per-LAN routers — with a node on each LAN, as
// deploy/local-topology starts them. The hub goes away and comes back under a running stage.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "improv_process.h"
#include "nats_server.h"
#include "net/connection.h"
#include "net/permissions.h"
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

// The text of the file at `path`.
std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// A secured stage across the leaf links (docs/DEPLOY.md, "Credentials and TLS" and "LANs and the
// WAN"): the stage's account on the hub and on each LAN's server, each LAN's link bound to it,
// and credentials that grant the hub's JetStream domain.
TEST(NetLeaf, ASecuredStageRunsAcrossTheLeafLinksWithTheDomainsCredentials) {
  char pattern[] = "/tmp/improv-leaf-creds-XXXXXX";
  ASSERT_NE(mkdtemp(pattern), nullptr);
  const std::filesystem::path folder = std::filesystem::path(pattern) / "creds";
  const std::string scene = IMPROV_SOURCE_DIR "/examples/joke.improv";
  Improv creds({"creds", scene, "--stage", "sleaf", "--out", folder.string(), "--nats-domain",
                "hub", "--player", "Otto"});
  ASSERT_EQ(creds.wait(30s), 0);
  const std::string account = "accounts {\n" + read_file(folder / "sleaf.accounts.conf") + "}\n";
  const std::uint16_t link = NatsServer::free_port();
  NatsServer hub(account + "jetstream { domain: hub }\nleafnodes { listen: \"127.0.0.1:" +
                 std::to_string(link) +
                 "\"\n  authorization { users: [ { user: lan, password: lan-secret, account: "
                 "improv_sleaf } ] } }\n");
  const std::string to_hub =
      account + "leafnodes { remotes: [ { url: \"nats-leaf://lan:lan-secret@127.0.0.1:" +
      std::to_string(link) + "\", account: improv_sleaf } ] }\n";
  NatsServer lan_a(to_hub, testing::JetStream::off), lan_b(to_hub, testing::JetStream::off);
  std::this_thread::sleep_for(1500ms);  // the leaf links come up
  const std::string minds_trace = temp_path("improv-sleaf"), bodies_trace = minds_trace + ".bodies";
  Improv minds({"serve", scene, "--no-page", "--seconds", "6", "--trace", minds_trace, "--nats",
                lan_a.url(), "--nats-domain", "hub", "--stage", "sleaf", "--creds",
                (folder / "sleaf.director.creds").string()});
  std::this_thread::sleep_for(1s);
  Improv bodies({"serve", scene, "--no-page", "--seconds", "5", "--trace", bodies_trace, "--nats",
                 lan_b.url(), "--nats-domain", "hub", "--stage", "sleaf", "--bodies", "--creds",
                 (folder / "sleaf.viewer.creds").string()});
  // A player on the body node's LAN directs Otto, whose mind runs on the other LAN.
  ConnectOptions player;
  player.url = lan_b.url();
  auto player_credentials = parse_credentials(read_file(folder / "sleaf.player-Otto.creds"));
  ASSERT_TRUE(player_credentials) << player_credentials.error().text;
  player.credentials = *player_credentials;
  auto connection = Connection::connect(player);
  ASSERT_TRUE(connection) << describe(connection.error());
  Result<std::string> waved = Error{ErrorKind::no_responders, 0, "not sent"};
  for (int attempt = 0; attempt < 100; ++attempt) {  // until the minds' node listens
    waved = connection->request("improv.sleaf.direct.Otto", "Otto \"Wave_left\"", 2s);
    if (waved || waved.error().kind != ErrorKind::no_responders) break;
    std::this_thread::sleep_for(50ms);
  }
  ASSERT_TRUE(waved) << describe(waved.error());
  EXPECT_EQ(*waved, R"({"ok":true})");
  EXPECT_EQ(bodies.wait(20s), 0);
  EXPECT_EQ(minds.wait(20s), 0);
  const std::vector<json> mind_events = read_trace(minds_trace),
                          body_events = read_trace(bodies_trace);
  std::remove(minds_trace.c_str());
  std::remove(bodies_trace.c_str());
  std::filesystem::remove_all(pattern);
  // The body node, a viewer across two leaf links from the bucket, shows the minds' selections.
  const Selections made = selections(mind_events, 0, true),
                   shown = selections(body_events, 0, false);
  ASSERT_FALSE(shown.empty()) << "the body node showed nothing";
  for (const auto& [where, actions] : shown) {
    ASSERT_TRUE(made.contains(where)) << where;
    EXPECT_EQ(actions.back(), made.at(where).back()) << where;
  }
  EXPECT_TRUE(shown.contains("Otto/Waving")) << json(shown).dump();
}

}  // namespace
}  // namespace improv::net
