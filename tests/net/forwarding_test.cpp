// The page of any node directs every actor (docs/NETWORK.md, "Nodes"): a body node's page sends
// a directive for a mind that runs on another node on to it over NATS (net::Forwarder), says so,
// and then shows what that mind did, replicated back — all of it through `improv serve`
// processes as an operator runs them.

#include <gtest/gtest.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "clients.h"
#include "improv_process.h"
#include "nats_server.h"
#include "serve_process.h"
#include "traces.h"

namespace improv::net {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;
using server::PageClient;
using server::ServeProcess;
using testing::NatsServer;
using testing::read_trace;
using testing::temp_path;

const std::string kScene = IMPROV_SOURCE_DIR "/examples/joke.improv";

TEST(NetForwarding, ABodyNodesPageDirectsAMindOnAnotherNode) {
  NatsServer nats;
  const std::string minds_trace = temp_path("improv-forwarded");
  testing::ImprovProcess minds({"serve", kScene, "--no-page", "--seconds", "6", "--trace",
                                minds_trace, "--nats", nats.url(), "--stage", "forwarded"});
  std::this_thread::sleep_for(1500ms);  // its claims are made
  ServeProcess bodies(
      kScene, {}, {"--nats", nats.url(), "--stage", "forwarded", "--bodies", "--seconds", "20"});
  ASSERT_NE(bodies.port(), 0) << "the body node printed no URL";
  PageClient page(bodies.port(), bodies.token());
  page.ws.write(server::asio::buffer(std::string("\"Otto\" \"Shrug\"")));
  // Answered for the node that runs Otto's mind...
  EXPECT_FALSE(page.until({"\"type\":\"ok\"", "\"forwarded\":true"}).empty());
  // ...which did it: the selection comes back through the bucket to this node's page.
  EXPECT_FALSE(
      page.until({"\"event\":\"action.select\"", "\"actor\":\"Otto\"", "\"action\":\"Shrug\""})
          .empty());
  ASSERT_EQ(minds.wait(20s), 0);
  const std::vector<json> events = read_trace(minds_trace);
  std::remove(minds_trace.c_str());
  bool shrugged = false;
  for (const json& e : events) {
    shrugged = shrugged ||
               (e["event"] == "action.select" && e["actor"] == "Otto" && e["action"] == "Shrug");
  }
  EXPECT_TRUE(shrugged) << "the mind's node never selected Otto's Shrug";

  // Once no node runs Otto's mind, a directive sent on is refused, and the page hears why.
  page.ws.write(server::asio::buffer(std::string("\"Otto\" \"Nod\"")));
  EXPECT_FALSE(page.until({"\"type\":\"ok\"", "\"forwarded\":true"}).empty());
  const std::string refused =
      page.until({"\"event\":\"warning\"", "\"actor\":\"Otto\"", "refused"});
  EXPECT_FALSE(refused.empty()) << "no warning came";
}

}  // namespace
}  // namespace improv::net
