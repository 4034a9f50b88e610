// net::KeyValue against a real nats-server (tests/net/nats_server.h).

#include "net/key_value.h"

#include <gtest/gtest.h>

#include <chrono>
#include <string>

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

TEST(NatsKeyValue, PutThenGetGivesTheValueAndItsRevision) {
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

TEST(NatsKeyValue, CreateIsAConflictWhenTheKeyHasAValue) {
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

TEST(NatsKeyValue, UpdateIsACompareAndSetOnTheRevision) {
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

TEST(NatsKeyValue, AnErasedKeyIsNotFound) {
  Bucket bucket;
  ASSERT_TRUE(bucket.store.put("Gregor.script", "Walk"));
  ASSERT_TRUE(bucket.store.erase("Gregor.script"));
  auto gone = bucket.store.get("Gregor.script");
  ASSERT_FALSE(gone);
  EXPECT_EQ(gone.error().kind, ErrorKind::not_found) << describe(gone.error());
}

TEST(NatsKeyValue, OpeningAnExistingBucketBindsToItsValues) {
  Bucket bucket;
  ASSERT_TRUE(bucket.store.put("epoch", "1700000000.25"));
  Connection other = bucket.connect();
  KeyValue same = Bucket::open(other, "stage");
  EXPECT_EQ(same.bucket(), "stage");
  auto entry = same.get("epoch");
  ASSERT_TRUE(entry) << describe(entry.error());
  EXPECT_EQ(entry->value, "1700000000.25");
}

TEST(NatsKeyValue, ABadBucketNameIsAnError) {
  Bucket bucket;
  BucketOptions options;
  options.name = "no spaces.or dots";
  auto opened = KeyValue::open(bucket.connection, options);
  ASSERT_FALSE(opened);
  EXPECT_EQ(opened.error().kind, ErrorKind::invalid) << describe(opened.error());
}

}  // namespace
}  // namespace improv::net
