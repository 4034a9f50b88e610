// The C client library against a live stage on loopback (docs/NETWORK.md): directives a second
// one client sends with their replies, and the time from improv_send to the selection arriving
// at improv_receive, beside NATS's own request round trip measured in the same run.
//
// It starts its own nats-server and `improv serve --nats` (a mind node of examples/joke.improv)
// on 127.0.0.1 and stops them.

#include <benchmark/benchmark.h>
#include <improv/client.h>

#include <algorithm>
#include <chrono>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "../tests/net/improv_process.h"
#include "../tests/net/nats_server.h"
#include "net/connection.h"

namespace {

using Clock = std::chrono::steady_clock;
using improv::net::testing::NatsServer;

// One nats-server and one mind node for the whole run.
struct BenchStage {
  NatsServer server;
  improv::net::testing::ImprovProcess stage{{"serve", IMPROV_SOURCE_DIR "/examples/joke.improv",
                                             "--no-page", "--seconds", "600", "--nats",
                                             server.url(), "--stage", "bench"}};

  // A client whose first directive has been answered (the node is up).
  improv_client* client() {
    improv_client* c = nullptr;
    if (improv_connect(server.url().c_str(), "bench", &c) != 0) return c;
    for (int i = 0; i < 200 && improv_send(c, "Otto \"No waving\"") == IMPROV_ENOSTAGE; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return c;
  }
};

BenchStage& live() {
  static BenchStage stage;
  return stage;
}

void BM_NatsRequestRoundTrip(benchmark::State& state) {
  improv::net::ConnectOptions options;
  options.url = live().server.url();
  auto responder = improv::net::Connection::connect(options);
  auto requester = improv::net::Connection::connect(options);
  auto echo = responder->subscribe(
      "bench.echo", [](improv::net::Message m) { (void)m.respond(R"({"ok":true})"); });
  (void)responder->flush();
  for (auto _ : state) {
    auto reply = requester->request("bench.echo", "Otto \"Wave_left\"", std::chrono::seconds(2));
    if (!reply) state.SkipWithError("no reply");
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_NatsRequestRoundTrip)->UseRealTime();

void BM_DirectiveWithReply(benchmark::State& state) {
  improv_client* c = live().client();
  bool left = false;
  for (auto _ : state) {
    if (improv_send(c, left ? "Otto \"Wave_left\"" : "Otto \"Wave_right\"") != 0) {
      state.SkipWithError(improv_error(c));
      break;
    }
    left = !left;
  }
  state.SetItemsProcessed(state.iterations());
  improv_close(c);
}
BENCHMARK(BM_DirectiveWithReply)->UseRealTime();

// improv_send of a selection to its action.select event at improv_receive: the directive applies
// at the stage's next step (60 a second), so a step's wait is part of it. Each send waits a
// random part of a step first (not timed): sent right after the last event, every send would
// meet the stage at the same phase of its step, and measure only that phase.
void BM_SendToSelectionEvent(benchmark::State& state) {
  improv_client* c = live().client();
  std::vector<double> micros;
  char event[8192];
  bool left = false;
  std::mt19937 random(7);
  std::uniform_int_distribution<int> phase(0, 16666);
  for (auto _ : state) {
    state.PauseTiming();
    std::this_thread::sleep_for(std::chrono::microseconds(phase(random)));
    state.ResumeTiming();
    const char* action = left ? "Wave_left" : "Wave_right";
    const std::string directive = std::string("Otto \"") + action + "\"";
    const std::string wanted = std::string("\"action\":\"") + action + "\"";
    left = !left;
    const auto start = Clock::now();
    if (improv_send(c, directive.c_str()) != 0) {
      state.SkipWithError(improv_error(c));
      break;
    }
    for (;;) {
      int n = improv_receive(c, 2000, event, sizeof event);
      if (n <= 0) {
        state.SkipWithError("no selection event");
        break;
      }
      const std::string e(event, static_cast<std::size_t>(n));
      if (e.find("\"event\":\"action.select\"") != std::string::npos &&
          e.find("\"actor\":\"Otto\"") != std::string::npos &&
          e.find(wanted) != std::string::npos) {
        break;
      }
    }
    micros.push_back(std::chrono::duration<double, std::micro>(Clock::now() - start).count());
  }
  if (!micros.empty()) {
    std::sort(micros.begin(), micros.end());
    state.counters["p50_us"] = micros[micros.size() / 2];
    state.counters["p99_us"] = micros[std::min(micros.size() - 1, micros.size() * 99 / 100)];
  }
  improv_close(c);
}
BENCHMARK(BM_SendToSelectionEvent)->UseRealTime()->Iterations(300);

}  // namespace
