// Replication over NATS (docs/NETWORK.md): the time from a mind's change, a selection value put
// through net::Outbox as MindNode writes it, to another node's Watcher delivering it into a
// WatchQueue as BodyNode reads it, on one nats-server and across a leaf node, beside NATS's own
// request round trip through the same servers, measured in the same run; and 10,000 actors'
// selections written and replicated for 10 s of real time (and 20,000's, past the writer's
// ceiling).
//
// It starts its own nats-servers on 127.0.0.1 and free ports and stops them: a hub with JetStream
// that listens for leaf nodes, and a leaf without JetStream whose JetStream requests go to the
// hub's account (both say `default_js_domain: {"$G": ""}`: without it nats-server 2.9 denies
// $JS.API.>, $KV.> and $OBJ.> across the leaf connection).

#include <benchmark/benchmark.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <variant>
#include <vector>

#include "../tests/net/nats_server.h"
#include "net/connection.h"
#include "net/key_value.h"
#include "net/outbox.h"
#include "net/stage_keys.h"
#include "net/stage_node.h"
#include "net/watch_queue.h"
#include "net/watcher.h"

namespace {

using Clock = std::chrono::steady_clock;
using improv::net::BucketOptions;
using improv::net::Connection;
using improv::net::Entry;
using improv::net::InitialValuesDone;
using improv::net::KeyValue;
using improv::net::Outbox;
using improv::net::WatchEvent;
using improv::net::WatchQueue;
using improv::net::testing::JetStream;
using improv::net::testing::NatsServer;

// The hub and its leaf, for the whole run.
struct Servers {
  std::uint16_t leaf_port = NatsServer::free_port();
  NatsServer hub{"leafnodes { listen: 127.0.0.1:" + std::to_string(leaf_port) +
                 " }\ndefault_js_domain: { \"$G\": \"\" }\n"};
  NatsServer leaf{"leafnodes { remotes: [ { url: \"nats-leaf://127.0.0.1:" +
                      std::to_string(leaf_port) + "\" } ] }\ndefault_js_domain: { \"$G\": \"\" }\n",
                  JetStream::off};

  Servers() {
    // The leaf connects on its own (at once, or a second later when the hub was not ready).
    const auto deadline = Clock::now() + std::chrono::seconds(10);
    while (leaf.log().find("Leafnode connection created") == std::string::npos ||
           hub.log().find("Leafnode connection created") == std::string::npos) {
      if (Clock::now() > deadline)
        throw std::runtime_error("the leaf did not connect:\n" + leaf.log());
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
};

Servers& servers() {
  static Servers s;
  return s;
}

enum class Topology { one_server, leaf, leaf_reverse };

// The writer's server and the reader's (the watcher's, the responder's).
std::pair<std::string, std::string> urls(Topology topology) {
  Servers& s = servers();
  switch (topology) {
    case Topology::one_server:
      return {s.hub.url(), s.hub.url()};
    case Topology::leaf:
      return {s.hub.url(), s.leaf.url()};
    case Topology::leaf_reverse:
      return {s.leaf.url(), s.hub.url()};
  }
  return {};
}

std::optional<Connection> connect(const std::string& url) {
  improv::net::ConnectOptions options;
  options.url = url;
  auto c = Connection::connect(options);
  if (!c) return std::nullopt;
  return std::move(*c);
}

// The bucket as a stage's node opens it (docs/NETWORK.md: file store, history 16).
std::optional<KeyValue> open_bucket(Connection& connection, const std::string& name) {
  BucketOptions options;
  options.name = name;
  options.storage = improv::net::Storage::file;
  options.history = improv::net::StageNode::kHistory;
  // Across the leaf the bucket's stream info may not be there at the first try.
  for (int attempt = 0; attempt < 50; ++attempt) {
    auto kv = KeyValue::open(connection, options);
    if (kv) return std::move(*kv);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return std::nullopt;
}

// Drains `queue` until the watch's initial values are done: false after 10 s.
bool await_initial_values(WatchQueue& queue) {
  const auto deadline = Clock::now() + std::chrono::seconds(10);
  while (Clock::now() < deadline) {
    while (std::optional<WatchEvent> e = queue.pop()) {
      if (std::holds_alternative<InitialValuesDone>(*e)) return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return false;
}

// A selection's key and value as StageKeys writes them (docs/NETWORK.md).
std::string selection_key(int actor, const char* group) {
  return "actor." + improv::net::encode_name("Actor " + std::to_string(actor)) + ".selection." +
         group;
}
std::string selection_value(double t, const char* action, int instance) {
  char value[256];
  std::snprintf(value, sizeof value,
                "{\"t\":%.17g,\"action\":\"%s\",\"release\":false,\"instance\":%d,"
                "\"since\":%.17g,\"begun\":%d}",
                t, action, instance, t, instance + 1);
  return value;
}

void percentiles(benchmark::State& state, std::vector<double>& micros) {
  if (micros.empty()) return;
  std::sort(micros.begin(), micros.end());
  state.counters["p50_us"] = micros[micros.size() / 2];
  state.counters["p99_us"] = micros[std::min(micros.size() - 1, micros.size() * 99 / 100)];
  state.counters["max_us"] = micros.back();
}

void BM_ReplicationLatency(benchmark::State& state, Topology topology) {
  auto [writer_url, reader_url] = urls(topology);
  auto writer = connect(writer_url);
  auto reader = connect(reader_url);
  if (!writer || !reader) return state.SkipWithError("cannot connect");
  auto writer_kv = open_bucket(*writer, "improv_latency");
  auto reader_kv = open_bucket(*reader, "improv_latency");
  if (!writer_kv || !reader_kv) return state.SkipWithError("cannot open the bucket");
  WatchQueue queue;  // BodyNode's capacity
  auto watcher = reader_kv->watch("actor.>", queue);
  if (!watcher) return state.SkipWithError(watcher.error().text.c_str());
  if (!await_initial_values(queue)) return state.SkipWithError("no initial values");
  Outbox outbox(*writer, *writer_kv);

  std::vector<double> micros;
  micros.reserve(state.max_iterations);
  int i = 0;
  for (auto _ : state) {
    // 100 actors' selections in turn, each value new (its time and instance).
    const std::string key = selection_key(i % 100, "Gestures");
    std::string value = selection_value(i / 60.0, i % 2 ? "Wave_left" : "Wave_right", i);
    ++i;
    const auto start = Clock::now();
    outbox.send(Outbox::Put{key, value});
    bool seen = false;
    while (!seen) {
      std::optional<WatchEvent> e = queue.pop();
      if (!e) {
        if (Clock::now() - start > std::chrono::seconds(2)) break;
        std::this_thread::yield();
        continue;
      }
      if (const Entry* entry = std::get_if<Entry>(&*e)) seen = entry->value == value;
    }
    if (!seen) return state.SkipWithError("the change did not arrive within 2 s");
    micros.push_back(std::chrono::duration<double, std::micro>(Clock::now() - start).count());
  }
  state.SetItemsProcessed(state.iterations());
  percentiles(state, micros);
}
BENCHMARK_CAPTURE(BM_ReplicationLatency, one_server, Topology::one_server)
    ->UseRealTime()
    ->Iterations(2000)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ReplicationLatency, leaf, Topology::leaf)
    ->UseRealTime()
    ->Iterations(2000)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ReplicationLatency, leaf_reverse, Topology::leaf_reverse)
    ->UseRealTime()
    ->Iterations(2000)
    ->Unit(benchmark::kMicrosecond);

// A plain request to a responder that answers at once, through the same servers: the requester
// where the writer is, the responder where the watcher is.
void BM_NatsRoundTrip(benchmark::State& state, Topology topology) {
  auto [requester_url, responder_url] = urls(topology);
  auto requester = connect(requester_url);
  auto responder = connect(responder_url);
  if (!requester || !responder) return state.SkipWithError("cannot connect");
  auto echo = responder->subscribe("bench.echo", [](improv::net::Message m) {
    (void)m.respond(R"({"stream":"KV_improv_latency","seq":1})");
  });
  if (!echo) return state.SkipWithError("cannot subscribe");
  (void)responder->flush();
  const std::string payload = selection_value(1 / 60.0, "Wave_left", 1);
  // Across the leaf the responder's interest reaches the hub a moment later.
  bool answered = false;
  for (int attempt = 0; attempt < 100 && !answered; ++attempt) {
    answered = bool(requester->request("bench.echo", payload, std::chrono::milliseconds(200)));
    if (!answered) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (!answered) return state.SkipWithError("no responder");
  std::vector<double> micros;
  micros.reserve(state.max_iterations);
  for (auto _ : state) {
    const auto start = Clock::now();
    auto reply = requester->request("bench.echo", payload, std::chrono::seconds(2));
    if (!reply) return state.SkipWithError("no reply");
    micros.push_back(std::chrono::duration<double, std::micro>(Clock::now() - start).count());
  }
  state.SetItemsProcessed(state.iterations());
  percentiles(state, micros);
}
BENCHMARK_CAPTURE(BM_NatsRoundTrip, one_server, Topology::one_server)
    ->UseRealTime()
    ->Iterations(2000)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_NatsRoundTrip, leaf, Topology::leaf)
    ->UseRealTime()
    ->Iterations(2000)
    ->Unit(benchmark::kMicrosecond);

// Bytes each client socket of the server on `port` has sent and received over TCP (the payload
// of the segments: NATS's protocol lines, pings and JetStream's acks included; TCP/IP headers
// not), from the kernel's count for each socket (`ss -ti`), by the socket's local port.
struct WireBytes {
  std::uint64_t sent = 0, received = 0;
};
std::map<std::string, WireBytes> wire_bytes(std::uint16_t port) {
  const std::string command =
      "ss -tinH state established '( dport = :" + std::to_string(port) + " )' 2>/dev/null";
  std::map<std::string, WireBytes> sockets;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return sockets;
  std::string text;
  char buffer[4096];
  while (std::size_t n = fread(buffer, 1, sizeof buffer, pipe)) text.append(buffer, n);
  pclose(pipe);
  // Each socket: a line with its addresses, then one with its counters.
  static const std::regex socket("127\\.0\\.0\\.1:(\\d+)\\s+127\\.0\\.0\\.1:\\d+"),
      acked("bytes_acked:(\\d+)"), received("bytes_received:(\\d+)");
  std::string local;
  std::smatch m;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    if (std::regex_search(line, m, socket)) local = m[1];
    if (local.empty()) continue;
    if (std::regex_search(line, m, acked)) sockets[local].sent = std::stoull(m[1]);
    if (std::regex_search(line, m, received)) sockets[local].received = std::stoull(m[1]);
  }
  return sockets;
}

// 10,000 actors each select an action every 1–4 s (uniform, seeded), for 10 s of real time: each
// 60 Hz tick's selections go to an Outbox as one batch, as MindNode hands them over, and a second
// connection's Watcher delivers them into a WatchQueue that a consumer drains every 1/60 s, as a
// BodyNode's step does. On a server of its own, so that its sockets are the only ones counted.
// 20,000 actors offer twice as much, past what the Outbox's one put a round trip can write: its
// delivered rate is the writer's ceiling.
void BM_ReplicationSustained(benchmark::State& state) {
  const int actors = static_cast<int>(state.range(0));
  constexpr int kRate = 60;
  constexpr int kTicks = 10 * kRate;  // 10 s
  NatsServer server;
  auto writer = connect(server.url());
  auto reader = connect(server.url());
  if (!writer || !reader) return state.SkipWithError("cannot connect");
  auto writer_kv = open_bucket(*writer, "improv_sustained");
  auto reader_kv = open_bucket(*reader, "improv_sustained");
  if (!writer_kv || !reader_kv) return state.SkipWithError("cannot open the bucket");

  static const char* const kGroups[] = {"Stances", "Gestures", "Face"};
  static const char* const kActions[] = {"Wave_left", "Wave_right", "Talk Gesture1",
                                         "Stand",     "Lean back",  "Laugh"};
  std::mt19937 random(7);
  std::uniform_real_distribution<double> interval(1.0, 4.0), phase(0.0, 4.0);
  std::vector<double> next(actors);
  for (double& t : next) t = phase(random);

  for (auto _ : state) {
    WatchQueue queue;
    auto watcher = reader_kv->watch("actor.>", queue);
    if (!watcher) return state.SkipWithError(watcher.error().text.c_str());
    if (!await_initial_values(queue)) return state.SkipWithError("no initial values");

    std::atomic<std::uint64_t> delivered{0};
    std::atomic<bool> stop{false};
    std::atomic<std::size_t> most_in_a_step{0};  // the most events one drain found
    std::thread consumer([&] {
      const auto begin = Clock::now();
      for (std::int64_t step = 1; !stop; ++step) {
        std::size_t n = 0;
        while (std::optional<WatchEvent> e = queue.pop()) {
          if (std::holds_alternative<Entry>(*e)) ++n;
        }
        delivered += n;
        if (n > most_in_a_step) most_in_a_step = n;
        std::this_thread::sleep_until(begin + step * std::chrono::microseconds(1000000 / kRate));
      }
    });

    std::uint64_t offered = 0, payload = 0;
    // Changes handed over and not yet delivered, after each tick's hand-over: summed over each
    // second, and the most.
    std::vector<std::uint64_t> backlog_sum(kTicks / kRate, 0);
    std::uint64_t backlog_most = 0;
    const auto wire_start = wire_bytes(server.port());
    {
      Outbox outbox(*writer, *writer_kv);
      std::vector<Outbox::Item> batch;
      const auto begin = Clock::now();
      for (int tick = 1; tick <= kTicks; ++tick) {
        std::this_thread::sleep_until(begin + tick * std::chrono::microseconds(1000000 / kRate));
        const double t = double(tick) / kRate;
        for (int a = 0; a < actors; ++a) {
          if (next[a] > t) continue;
          std::string key = selection_key(a, kGroups[random() % 3]);
          std::string value = selection_value(t, kActions[random() % 6], int(offered % 1000));
          payload += key.size() + value.size();
          batch.push_back(Outbox::Put{std::move(key), std::move(value)});
          next[a] += interval(random);
        }
        offered += batch.size();
        outbox.send(batch);
        const std::uint64_t backlog = offered - delivered;
        backlog_sum[(tick - 1) / kRate] += backlog;
        backlog_most = std::max(backlog_most, backlog);
      }
      const std::uint64_t delivered_10s = delivered;
      const double seconds = std::chrono::duration<double>(Clock::now() - begin).count();
      // Then every change handed over should arrive (bounded: 20 s).
      const auto end = Clock::now();
      while (delivered + outbox.dropped() < offered &&
             Clock::now() - end < std::chrono::seconds(20)) {
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
      const double catch_up = std::chrono::duration<double>(Clock::now() - end).count();
      const auto wire_end = wire_bytes(server.port());
      stop = true;
      consumer.join();

      state.counters["offered_per_s"] = offered / seconds;
      state.counters["delivered_per_s"] = delivered_10s / seconds;
      for (std::size_t second = 0; second < backlog_sum.size(); ++second) {
        state.counters["backlog_s" + std::to_string(second + 1)] =
            double(backlog_sum[second]) / kRate;
      }
      state.counters["backlog_most"] = double(backlog_most);
      state.counters["most_a_step"] = double(most_in_a_step);
      state.counters["catch_up_s"] = catch_up;
      state.counters["undelivered"] = double(offered - delivered - outbox.dropped());
      state.counters["dropped"] = double(outbox.dropped());
      // Bytes a second per actor: key + value only; and each client socket's TCP bytes over the
      // whole run (catch-up included) — the watcher's socket is the one that received the most.
      std::vector<WireBytes> deltas;
      for (const auto& [port, bytes] : wire_end) {
        WireBytes before = wire_start.count(port) ? wire_start.at(port) : WireBytes{};
        deltas.push_back({bytes.sent - before.sent, bytes.received - before.received});
      }
      std::sort(deltas.begin(), deltas.end(),
                [](const WireBytes& x, const WireBytes& y) { return x.received > y.received; });
      const double per = 1.0 / (actors * seconds);
      state.counters["payload_B_actor_s"] = payload * per;
      state.counters["payload_B_change"] = double(payload) / double(offered);
      state.counters["sockets"] = double(deltas.size());
      if (deltas.size() == 2) {
        state.counters["watcher_in_B_actor_s"] = deltas[0].received * per;
        state.counters["watcher_out_B_actor_s"] = deltas[0].sent * per;
        state.counters["writer_out_B_actor_s"] = deltas[1].sent * per;
        state.counters["writer_in_B_actor_s"] = deltas[1].received * per;
        state.counters["watcher_in_B_change"] = double(deltas[0].received) / double(offered);
        state.counters["writer_out_B_change"] = double(deltas[1].sent) / double(offered);
      }
    }
  }
}
BENCHMARK(BM_ReplicationSustained)
    ->Arg(10000)
    ->Arg(20000)
    ->UseRealTime()
    ->Iterations(1)
    ->Unit(benchmark::kSecond);

}  // namespace
