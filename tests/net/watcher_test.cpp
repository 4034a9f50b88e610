// net::Watcher (a key-value bucket's watch on its own thread) against a real nats-server.

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <string>
#include <thread>
#include <variant>
#include <vector>

#include "collector.h"
#include "nats_server.h"
#include "net/key_value.h"

namespace improv::net {
namespace {

using namespace std::chrono_literals;
using testing::Collector;
using testing::NatsServer;

// An event as text: "KEY=VALUE@REVISION", "-KEY@REVISION" for a delete, "done", "ended: …".
std::string text_of(const WatchEvent& event) {
  if (const auto* entry = std::get_if<Entry>(&event)) {
    std::string revision = "@" + std::to_string(entry->revision);
    if (entry->operation == Operation::put) return entry->key + "=" + entry->value + revision;
    return "-" + entry->key + revision;
  }
  if (std::holds_alternative<InitialValuesDone>(event)) return "done";
  return "ended: " + describe(std::get<WatchEnded>(event).error);
}

struct Watched {
  NatsServer server;
  Connection connection = connect();
  KeyValue store = open();
  Collector<std::string> events;

  Connection connect() {
    ConnectOptions options;
    options.url = server.url();
    auto connected = Connection::connect(options);
    if (!connected) throw std::runtime_error(describe(connected.error()));
    return std::move(connected).value();
  }
  KeyValue open() {
    BucketOptions options;
    options.name = "stage";
    options.storage = Storage::memory;
    auto opened = KeyValue::open(connection, options);
    if (!opened) throw std::runtime_error(describe(opened.error()));
    return std::move(opened).value();
  }
  std::unique_ptr<Watcher> watch(std::string keys = ">") {
    auto watcher = store.watch(keys, [this](WatchEvent event) { events.add(text_of(event)); });
    if (!watcher) throw std::runtime_error(describe(watcher.error()));
    return std::move(watcher).value();
  }
};

TEST(NetWatcher, SeesTheInitialValuesThenTheEndMarkerThenLiveChanges) {
  Watched watched;
  auto gregor = watched.store.put("Gregor.mood", "0.3");
  ASSERT_TRUE(watched.store.put("Otto.mood", "0.5"));
  ASSERT_TRUE(watched.store.put("Gregor.mood", "0.4"));  // only the latest value comes first
  auto watcher = watched.watch();
  ASSERT_TRUE(watched.events.wait_for(3)) << watched.events.size();

  ASSERT_TRUE(watched.store.put("Otto.mood", "0.9"));
  ASSERT_TRUE(watched.store.erase("Gregor.mood"));
  ASSERT_TRUE(watched.events.wait_for(5));
  EXPECT_EQ(watched.events.items(),
            (std::vector<std::string>{"Otto.mood=0.5@2", "Gregor.mood=0.4@3", "done",
                                      "Otto.mood=0.9@4", "-Gregor.mood@5"}));
  EXPECT_EQ(*gregor, 1u);
}

TEST(NetWatcher, AnEmptyBucketGivesTheEndMarkerFirst) {
  Watched watched;
  auto watcher = watched.watch();
  ASSERT_TRUE(watched.events.wait_for(1));
  ASSERT_TRUE(watched.store.put("Gregor.script", "Walk"));
  ASSERT_TRUE(watched.events.wait_for(2));
  EXPECT_EQ(watched.events.items(), (std::vector<std::string>{"done", "Gregor.script=Walk@1"}));
}

TEST(NetWatcher, WatchesOnlyTheKeysItsPatternMatches) {
  Watched watched;
  ASSERT_TRUE(watched.store.put("Otto.mood", "0.5"));
  auto watcher = watched.watch("Gregor.*");
  ASSERT_TRUE(watched.events.wait_for(1));
  ASSERT_TRUE(watched.store.put("Otto.mood", "0.6"));
  ASSERT_TRUE(watched.store.put("Gregor.mood", "0.1"));
  ASSERT_TRUE(watched.events.wait_for(2));
  EXPECT_EQ(watched.events.items(), (std::vector<std::string>{"done", "Gregor.mood=0.1@3"}));
}

TEST(NetWatcher, StopsPromptlyWhenDestroyedAndCallsNoMore) {
  Watched watched;
  auto watcher = watched.watch();
  ASSERT_TRUE(watched.events.wait_for(1));
  auto started = std::chrono::steady_clock::now();
  watcher.reset();  // its thread is waiting in kvWatcher_Next
  EXPECT_LT(std::chrono::steady_clock::now() - started, 200ms);
  ASSERT_TRUE(watched.store.put("Gregor.mood", "0.3"));
  std::this_thread::sleep_for(100ms);
  EXPECT_EQ(watched.events.size(), 1u);
}

TEST(NetWatcher, HandsEventsToAQueueThatAnotherThreadDrains) {
  Watched watched;
  WatchQueue queue(4);  // fewer slots than events: the watcher waits for room
  auto watcher = watched.store.watch(">", queue);
  ASSERT_TRUE(watcher) << describe(watcher.error());
  // One key each: with a history of 1, a value overwritten before the watch delivers it is gone.
  constexpr int kPuts = 20;
  for (int i = 0; i < kPuts; ++i) ASSERT_TRUE(watched.store.put("step." + std::to_string(i), "x"));
  std::vector<std::string> drained;
  auto deadline = std::chrono::steady_clock::now() + 5s;
  while (drained.size() < kPuts + 1 && std::chrono::steady_clock::now() < deadline) {
    if (auto event = queue.pop()) {
      drained.push_back(text_of(*event));
    } else {
      std::this_thread::sleep_for(1ms);
    }
  }
  ASSERT_EQ(drained.size(), kPuts + 1u) << ::testing::PrintToString(drained);
  // The watch may start before or after the first puts: the initial values, then live ones.
  auto done = std::find(drained.begin(), drained.end(), "done");
  ASSERT_NE(done, drained.end());
  EXPECT_LE(done - drained.begin(), 1);
  drained.erase(done);
  for (int i = 0; i < kPuts; ++i) {
    EXPECT_EQ(drained[i], "step." + std::to_string(i) + "=x@" + std::to_string(i + 1));
  }
}

// Pops `count` events from `queue` as text, waiting at most 5 s for them all.
std::vector<std::string> drain(WatchQueue& queue, std::size_t count) {
  std::vector<std::string> drained;
  auto deadline = std::chrono::steady_clock::now() + 5s;
  while (drained.size() < count && std::chrono::steady_clock::now() < deadline) {
    if (auto event = queue.pop()) {
      drained.push_back(text_of(*event));
    } else {
      std::this_thread::sleep_for(1ms);
    }
  }
  return drained;
}

TEST(NetWatcher, FromARevisionDeliversEveryWriteSinceInOrderThenLiveOnes) {
  NatsServer server;
  ConnectOptions connect;
  connect.url = server.url();
  auto connection = Connection::connect(connect);
  ASSERT_TRUE(connection) << describe(connection.error());
  BucketOptions options;
  options.name = "history";
  options.storage = Storage::memory;
  options.history = 8;
  auto store = KeyValue::open(*connection, options);
  ASSERT_TRUE(store) << describe(store.error());
  ASSERT_TRUE(store->put("Otto.mood", "0.1"));
  ASSERT_TRUE(store->put("Otto.mood", "0.2"));
  ASSERT_TRUE(store->put("Izzy.mood", "0.5"));
  ASSERT_TRUE(store->erase("Otto.mood"));
  ASSERT_TRUE(store->put("Otto.mood", "0.3"));

  WatchQueue queue(16);
  auto watcher = store->watch_from(2, ">", queue);
  ASSERT_TRUE(watcher) << describe(watcher.error());
  // Every write from revision 2, the overwritten and the erased too, then what comes after.
  EXPECT_EQ(drain(queue, 4), (std::vector<std::string>{"Otto.mood=0.2@2", "Izzy.mood=0.5@3",
                                                       "-Otto.mood@4", "Otto.mood=0.3@5"}));
  ASSERT_TRUE(store->put("Izzy.mood", "0.6"));
  EXPECT_EQ(drain(queue, 1), (std::vector<std::string>{"Izzy.mood=0.6@6"}));

  WatchQueue izzy(16);
  auto only_izzy = store->watch_from(1, "Izzy.*", izzy);
  ASSERT_TRUE(only_izzy) << describe(only_izzy.error());
  EXPECT_EQ(drain(izzy, 2), (std::vector<std::string>{"Izzy.mood=0.5@3", "Izzy.mood=0.6@6"}));
  auto started = std::chrono::steady_clock::now();
  only_izzy->reset();
  watcher->reset();
  EXPECT_LT(std::chrono::steady_clock::now() - started, 500ms) << "stopping took too long";
  EXPECT_FALSE(izzy.pop());
}

TEST(NetWatcher, StopsPromptlyWhileWaitingForRoomInItsQueue) {
  Watched watched;
  WatchQueue queue(2);
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(watched.store.put("step." + std::to_string(i), "x"));
  auto watcher = watched.store.watch(">", queue);
  ASSERT_TRUE(watcher) << describe(watcher.error());
  std::this_thread::sleep_for(100ms);  // the queue fills; the watcher's thread waits
  auto started = std::chrono::steady_clock::now();
  watcher->reset();
  EXPECT_LT(std::chrono::steady_clock::now() - started, 200ms);
  EXPECT_TRUE(queue.pop());
  EXPECT_TRUE(queue.pop());
  EXPECT_FALSE(queue.pop());
}

TEST(NetWatcher, GoesOnAfterTheServerRestarts) {
  NatsServer server;  // a file store, which outlives the server's process
  ConnectOptions options;
  options.url = server.url();
  options.reconnect_wait = 20ms;
  options.max_reconnect_wait = 100ms;
  auto connection = Connection::connect(options);
  ASSERT_TRUE(connection) << describe(connection.error());
  BucketOptions bucket;
  bucket.name = "stage";
  auto store = KeyValue::open(*connection, bucket);
  ASSERT_TRUE(store) << describe(store.error());
  Collector<std::string> events;
  auto watcher = store->watch(">", [&](WatchEvent event) { events.add(text_of(event)); });
  ASSERT_TRUE(watcher) << describe(watcher.error());
  ASSERT_TRUE(store->put("Gregor.mood", "0.3"));
  ASSERT_TRUE(events.wait_for(2));

  server.kill();
  server.restart();
  // Another node writes as soon as the server is back, before this one may have reconnected.
  ConnectOptions other_options;
  other_options.url = server.url();
  auto other = Connection::connect(other_options);
  ASSERT_TRUE(other) << describe(other.error());
  auto other_store = KeyValue::open(*other, bucket);
  ASSERT_TRUE(other_store) << describe(other_store.error());
  ASSERT_TRUE(other_store->put("Otto.mood", "0.5"));

  ASSERT_TRUE(events.wait_for(3, 5s)) << server.log();
  auto deadline = std::chrono::steady_clock::now() + 3s;
  while (!connection->connected() && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(10ms);
  }
  ASSERT_TRUE(store->put("Gregor.mood", "0.4"));
  ASSERT_TRUE(events.wait_for(4));
  EXPECT_EQ(events.items(), (std::vector<std::string>{"done", "Gregor.mood=0.3@1",
                                                      "Otto.mood=0.5@2", "Gregor.mood=0.4@3"}));
}

TEST(NetWatcher, EndsWithAnErrorWhenItsConnectionClosesForGood) {
  NatsServer server;
  ConnectOptions options;
  options.url = server.url();
  options.max_reconnects = 0;  // losing the server closes the connection
  auto connection = Connection::connect(options);
  ASSERT_TRUE(connection) << describe(connection.error());
  BucketOptions bucket;
  bucket.name = "stage";
  bucket.storage = Storage::memory;
  auto store = KeyValue::open(*connection, bucket);
  ASSERT_TRUE(store) << describe(store.error());
  Collector<std::string> events;
  auto watcher = store->watch(">", [&](WatchEvent event) { events.add(text_of(event)); });
  ASSERT_TRUE(watcher) << describe(watcher.error());
  ASSERT_TRUE(events.wait_for(1));

  server.kill();
  ASSERT_TRUE(events.wait_for(2, 3s));
  EXPECT_EQ(events.items()[1].rfind("ended: connection", 0), 0u) << events.items()[1];
}

}  // namespace
}  // namespace improv::net
