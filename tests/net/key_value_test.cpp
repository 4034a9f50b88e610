// net::KeyValue against a real nats-server (tests/net/nats_server.h).

#include "net/key_value.h"

#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <string>
#include <thread>

#include "nats_server.h"

namespace improv::net {
namespace {

using namespace std::chrono_literals;
using testing::NatsServer;

struct Bucket {
  NatsServer server;
  Connection connection = connect();
  KeyValue store = open(connection, "stage");

  Connection connect() {
    ConnectOptions options;
    options.url = server.url();
    options.name = "key-value test";
    auto connected = Connection::connect(options);
    if (!connected) throw std::runtime_error(describe(connected.error()));
    return std::move(connected).value();
  }
  static KeyValue open(Connection& connection, std::string name) {
    BucketOptions options;
    options.name = std::move(name);
    auto opened = KeyValue::open(connection, options);
    if (!opened) throw std::runtime_error(describe(opened.error()));
    return std::move(opened).value();
  }
};

TEST(NetKeyValue, PutThenGetGivesTheValueAndItsRevision) {
  Bucket bucket;
  auto first = bucket.store.put("Gregor.mood", "0.3");
  ASSERT_TRUE(first) << describe(first.error());
  auto second = bucket.store.put("Otto.mood", std::string("\0\x01", 2));
  ASSERT_TRUE(second) << describe(second.error());
  EXPECT_GT(*second, *first);

  auto entry = bucket.store.get("Gregor.mood");
  ASSERT_TRUE(entry) << describe(entry.error());
  EXPECT_EQ(entry->key, "Gregor.mood");
  EXPECT_EQ(entry->value, "0.3");
  EXPECT_EQ(entry->revision, *first);
  EXPECT_EQ(entry->operation, Operation::put);
  EXPECT_EQ(bucket.store.get("Otto.mood")->value, std::string("\0\x01", 2));

  auto absent = bucket.store.get("Nobody.mood");
  ASSERT_FALSE(absent);
  EXPECT_EQ(absent.error().kind, ErrorKind::not_found) << describe(absent.error());
}

TEST(NetKeyValue, CreateIsAConflictWhenTheKeyHasAValue) {
  Bucket bucket;
  auto created = bucket.store.create("tray.holder", "Gregor");
  ASSERT_TRUE(created) << describe(created.error());
  auto again = bucket.store.create("tray.holder", "Otto");
  ASSERT_FALSE(again);
  EXPECT_EQ(again.error().kind, ErrorKind::conflict) << describe(again.error());
  EXPECT_EQ(bucket.store.get("tray.holder")->value, "Gregor");

  // Once the key is deleted it may be created again.
  ASSERT_TRUE(bucket.store.erase("tray.holder"));
  auto after = bucket.store.create("tray.holder", "Otto");
  ASSERT_TRUE(after) << describe(after.error());
  EXPECT_EQ(bucket.store.get("tray.holder")->value, "Otto");
}

TEST(NetKeyValue, UpdateIsACompareAndSetOnTheRevision) {
  Bucket bucket;
  auto first = bucket.store.put("claim.Gregor", "node-a");
  ASSERT_TRUE(first);
  auto renewed = bucket.store.update("claim.Gregor", "node-a", *first);
  ASSERT_TRUE(renewed) << describe(renewed.error());
  EXPECT_GT(*renewed, *first);

  auto stale = bucket.store.update("claim.Gregor", "node-b", *first);
  ASSERT_FALSE(stale);
  EXPECT_EQ(stale.error().kind, ErrorKind::conflict) << describe(stale.error());
  EXPECT_EQ(bucket.store.get("claim.Gregor")->value, "node-a");
}

TEST(NetKeyValue, AnErasedKeyIsNotFound) {
  Bucket bucket;
  ASSERT_TRUE(bucket.store.put("Gregor.script", "Walk"));
  ASSERT_TRUE(bucket.store.erase("Gregor.script"));
  auto gone = bucket.store.get("Gregor.script");
  ASSERT_FALSE(gone);
  EXPECT_EQ(gone.error().kind, ErrorKind::not_found) << describe(gone.error());
}

TEST(NetKeyValue, OpeningAnExistingBucketBindsToItsValues) {
  Bucket bucket;
  ASSERT_TRUE(bucket.store.put("epoch", "1700000000.25"));
  Connection other = bucket.connect();
  KeyValue same = Bucket::open(other, "stage");
  EXPECT_EQ(same.bucket(), "stage");
  auto entry = same.get("epoch");
  ASSERT_TRUE(entry) << describe(entry.error());
  EXPECT_EQ(entry->value, "1700000000.25");
}

TEST(NetKeyValue, ABadBucketNameIsAnError) {
  Bucket bucket;
  BucketOptions options;
  options.name = "no spaces.or dots";
  auto opened = KeyValue::open(bucket.connection, options);
  ASSERT_FALSE(opened);
  EXPECT_EQ(opened.error().kind, ErrorKind::invalid) << describe(opened.error());
}

TEST(NetKeyValue, AKeyOutsideNatsRulesIsInvalid) {
  Bucket bucket;
  for (std::string key : {"", "two words", ".leading", "trailing.", "star*"}) {
    auto put = bucket.store.put(key, "x");
    ASSERT_FALSE(put) << key;
    EXPECT_EQ(put.error().kind, ErrorKind::invalid) << describe(put.error());
  }
}

TEST(NetKeyValue, ANewBucketsValuesLiveForItsTtl) {
  Bucket bucket;
  BucketOptions options;
  options.name = "ephemeral";
  options.storage = Storage::memory;
  options.ttl = 300ms;
  auto opened = KeyValue::open(bucket.connection, options);
  ASSERT_TRUE(opened) << describe(opened.error());
  ASSERT_TRUE(opened->put("Gregor.location", "1,2"));
  EXPECT_TRUE(opened->get("Gregor.location"));
  auto deadline = std::chrono::steady_clock::now() + 3s;
  while (opened->get("Gregor.location") && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(50ms);
  }
  auto expired = opened->get("Gregor.location");
  ASSERT_FALSE(expired);
  EXPECT_EQ(expired.error().kind, ErrorKind::not_found) << describe(expired.error());
}

TEST(NetKeyValue, ARefusedWriteIsAPermissionErrorAtOnceNotATimeOut) {
  NatsServer server(R"(
authorization {
  users = [
    { user: "director", password: "d" }
    { user: "viewer", password: "v", permissions: { publish: { deny: ["$KV.stage.holder.>"] } } }
  ]
}
)");
  auto open_as = [&](std::string user, std::string password) {
    ConnectOptions options;
    options.url = server.url();
    options.credentials = UserPassword{std::move(user), std::move(password)};
    auto connection = Connection::connect(options);
    if (!connection) throw std::runtime_error(describe(connection.error()));
    return std::make_unique<Connection>(std::move(connection).value());
  };
  auto director = open_as("director", "d");
  auto director_store = Bucket::open(*director, "stage");
  ASSERT_TRUE(director_store.create("holder.tray", "Otto"));

  auto viewer = open_as("viewer", "v");
  KeyValue store = Bucket::open(*viewer, "stage");
  ASSERT_TRUE(store.put("Gregor.mood", "0.3"));  // what it may write, it writes
  auto started = std::chrono::steady_clock::now();
  auto taken = store.update("holder.tray", "Gregor", 1);
  ASSERT_FALSE(taken);
  EXPECT_EQ(taken.error().kind, ErrorKind::not_permitted) << describe(taken.error());
  EXPECT_NE(taken.error().text.find("Permissions Violation"), std::string::npos);
  EXPECT_NE(taken.error().text.find("$KV.stage.holder.tray"), std::string::npos);
  auto created = store.create("holder.cup", "Gregor");
  ASSERT_FALSE(created);
  EXPECT_EQ(created.error().kind, ErrorKind::not_permitted) << describe(created.error());
  EXPECT_LT(std::chrono::steady_clock::now() - started, 1s);
  // Reading the key is allowed.
  EXPECT_EQ(store.get("holder.tray")->value, "Otto");
}

}  // namespace
}  // namespace improv::net
