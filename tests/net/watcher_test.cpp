// net::Watcher (a key-value bucket's watch on its own thread) against a real nats-server.

#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <variant>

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

TEST(NatsWatcher, SeesTheInitialValuesThenTheEndMarkerThenLiveChanges) {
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

TEST(NatsWatcher, AnEmptyBucketGivesTheEndMarkerFirst) {
  Watched watched;
  auto watcher = watched.watch();
  ASSERT_TRUE(watched.events.wait_for(1));
  ASSERT_TRUE(watched.store.put("Gregor.script", "Walk"));
  ASSERT_TRUE(watched.events.wait_for(2));
  EXPECT_EQ(watched.events.items(), (std::vector<std::string>{"done", "Gregor.script=Walk@1"}));
}

TEST(NatsWatcher, WatchesOnlyTheKeysItsPatternMatches) {
  Watched watched;
  ASSERT_TRUE(watched.store.put("Otto.mood", "0.5"));
  auto watcher = watched.watch("Gregor.*");
  ASSERT_TRUE(watched.events.wait_for(1));
  ASSERT_TRUE(watched.store.put("Otto.mood", "0.6"));
  ASSERT_TRUE(watched.store.put("Gregor.mood", "0.1"));
  ASSERT_TRUE(watched.events.wait_for(2));
  EXPECT_EQ(watched.events.items(), (std::vector<std::string>{"done", "Gregor.mood=0.1@3"}));
}

TEST(NatsWatcher, StopsPromptlyWhenDestroyedAndCallsNoMore) {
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

}  // namespace
}  // namespace improv::net
