// net::Connection against a real nats-server (tests/net/nats_server.h).

#include "net/connection.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <string>

#include "collector.h"
#include "nats_server.h"

namespace improv::net {
namespace {

using namespace std::chrono_literals;
using testing::Collector;
using testing::NatsServer;

ConnectOptions options_for(const NatsServer& server, std::string name) {
  ConnectOptions options;
  options.url = server.url();
  options.name = std::move(name);
  options.reconnect_wait = 50ms;
  return options;
}

Connection connect_to(const NatsServer& server, std::string name) {
  auto connection = Connection::connect(options_for(server, std::move(name)));
  if (!connection) ADD_FAILURE() << describe(connection.error());
  return std::move(connection).value();
}

TEST(NetConnection, ARequestGetsTheReplyOfItsResponder) {
  NatsServer server;
  Connection responder = connect_to(server, "responder");
  auto echo = responder.subscribe("improv.test.echo", [](Message message) {
    EXPECT_TRUE(message.respond("echo:" + std::string(message.data())));
  });
  ASSERT_TRUE(echo) << describe(echo.error());
  ASSERT_TRUE(responder.flush());

  Connection requester = connect_to(server, "requester");
  auto reply = requester.request("improv.test.echo", "hello", 2s);
  ASSERT_TRUE(reply) << describe(reply.error());
  EXPECT_EQ(*reply, "echo:hello");
  // Binary payloads pass unchanged.
  std::string bytes("\0\x01\xff", 3);
  reply = requester.request("improv.test.echo", bytes, 2s);
  ASSERT_TRUE(reply) << describe(reply.error());
  EXPECT_EQ(*reply, "echo:" + bytes);
}

TEST(NetConnection, ARequestNobodyAnswersFailsAtOnceWithNoResponders) {
  NatsServer server;
  Connection requester = connect_to(server, "requester");
  auto started = std::chrono::steady_clock::now();
  auto reply = requester.request("improv.test.nobody", "hello", 5s);
  ASSERT_FALSE(reply);
  EXPECT_EQ(reply.error().kind, ErrorKind::no_responders) << describe(reply.error());
  EXPECT_LT(std::chrono::steady_clock::now() - started, 1s);
}

TEST(NetConnection, ASubscriberGetsWhatIsPublishedInOrderUntilItUnsubscribes) {
  NatsServer server;
  Connection subscriber = connect_to(server, "subscriber");
  Collector<std::string> received;
  auto subscription = subscriber.subscribe("improv.test.>", [&](Message message) {
    received.add(std::string(message.subject()) + "=" + std::string(message.data()));
  });
  ASSERT_TRUE(subscription) << describe(subscription.error());
  ASSERT_TRUE(subscriber.flush());

  Connection publisher = connect_to(server, "publisher");
  ASSERT_TRUE(publisher.publish("improv.test.a", "1"));
  ASSERT_TRUE(publisher.publish("improv.test.b.c", "2"));
  ASSERT_TRUE(publisher.publish("improv.other", "not for it"));
  ASSERT_TRUE(publisher.publish("improv.test.a", "3"));
  ASSERT_TRUE(received.wait_for(3));
  EXPECT_EQ(received.items(),
            (std::vector<std::string>{"improv.test.a=1", "improv.test.b.c=2", "improv.test.a=3"}));

  subscription->unsubscribe();
  EXPECT_FALSE(subscription->active());
  ASSERT_TRUE(publisher.publish_confirmed("improv.test.a", "4"));
  ASSERT_TRUE(subscriber.flush());
  EXPECT_EQ(received.size(), 3u);
}

TEST(NetConnection, ReconnectsWhenTheServerComesBackOnTheSamePort) {
  NatsServer server;
  Collector<std::string> events;
  ConnectOptions options = options_for(server, "reconnecting");
  options.on_disconnected = [&] { events.add("disconnected"); };
  options.on_reconnected = [&] { events.add("reconnected"); };
  auto connection = Connection::connect(options);
  ASSERT_TRUE(connection) << describe(connection.error());
  Collector<std::string> received;
  auto subscription = connection->subscribe(
      "improv.test.after", [&](Message m) { received.add(std::string(m.data())); });
  ASSERT_TRUE(subscription);
  ASSERT_TRUE(connection->flush());
  EXPECT_TRUE(connection->connected());

  server.kill();
  ASSERT_TRUE(events.wait_for(1, 3s)) << "no disconnected callback";
  EXPECT_FALSE(connection->connected());
  server.restart();
  ASSERT_TRUE(events.wait_for(2, 5s)) << "no reconnected callback\n" << server.log();
  EXPECT_EQ(events.items(), (std::vector<std::string>{"disconnected", "reconnected"}));
  EXPECT_TRUE(connection->connected());

  // Its subscription came back with it (once the server has read it again: a round trip).
  ASSERT_TRUE(connection->flush());
  Connection publisher = connect_to(server, "publisher");
  ASSERT_TRUE(publisher.publish("improv.test.after", "back"));
  ASSERT_TRUE(received.wait_for(1, 3s));
  EXPECT_EQ(received.items().front(), "back");
}

TEST(NetConnection, ARefusedPublishOrRequestIsAPermissionErrorAtOnceNotATimeOut) {
  NatsServer server(R"(
authorization {
  users = [
    { user: "director", password: "d" }
    { user: "viewer", password: "v", permissions: { publish: { deny: ["improv.stage.direct"] } } }
  ]
}
)");
  ConnectOptions director_options = options_for(server, "director");
  director_options.credentials = UserPassword{"director", "d"};
  auto director = Connection::connect(director_options);
  ASSERT_TRUE(director) << describe(director.error());
  auto answering = director->subscribe("improv.stage.>", [](Message m) { (void)m.respond("ok"); });
  ASSERT_TRUE(answering);
  ASSERT_TRUE(director->flush());

  Collector<Error> reported;
  ConnectOptions viewer_options = options_for(server, "viewer");
  viewer_options.credentials = UserPassword{"viewer", "v"};
  viewer_options.on_error = [&](const Error& error) { reported.add(error); };
  auto viewer = Connection::connect(viewer_options);
  ASSERT_TRUE(viewer) << describe(viewer.error());

  // What it may do, it does.
  auto allowed = viewer->request("improv.stage.events", "hi", 2s);
  ASSERT_TRUE(allowed) << describe(allowed.error());
  EXPECT_EQ(*allowed, "ok");

  auto started = std::chrono::steady_clock::now();
  auto refused = viewer->request("improv.stage.direct", "Gregor Sit", 5s);
  auto took = std::chrono::steady_clock::now() - started;
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().kind, ErrorKind::not_permitted) << describe(refused.error());
  EXPECT_NE(refused.error().text.find("Permissions Violation"), std::string::npos);
  EXPECT_NE(refused.error().text.find("improv.stage.direct"), std::string::npos);
  EXPECT_LT(took, 1s);

  Status published = viewer->publish_confirmed("improv.stage.direct", "Gregor Sit");
  ASSERT_FALSE(published);
  EXPECT_EQ(published.error().kind, ErrorKind::not_permitted) << describe(published.error());
  EXPECT_TRUE(viewer->publish_confirmed("improv.stage.events", "fine"));

  ASSERT_TRUE(reported.wait_for(1, 2s));
  EXPECT_EQ(reported.items().front().kind, ErrorKind::not_permitted);
  ASSERT_TRUE(viewer->last_async_error());
  EXPECT_NE(viewer->last_async_error()->text.find("improv.stage.direct"), std::string::npos);
}

TEST(NetConnection, ReconnectionWaitsTwiceAsLongEachTimeUpToItsBound) {
  ConnectOptions options;
  options.reconnect_wait = 100ms;
  options.max_reconnect_wait = 1000ms;
  EXPECT_EQ(options.backoff(1), 100ms);
  EXPECT_EQ(options.backoff(2), 200ms);
  EXPECT_EQ(options.backoff(4), 800ms);
  EXPECT_EQ(options.backoff(5), 1000ms);
  EXPECT_EQ(options.backoff(1000), 1000ms);
}

TEST(NetConnection, NoServerIsAConnectionErrorUnlessItRetriesInTheBackground) {
  std::uint16_t port = 0;
  {
    NatsServer server;  // a port that was just free, and is again
    port = server.port();
  }
  ConnectOptions options;
  options.url = "nats://127.0.0.1:" + std::to_string(port);
  options.connect_timeout = 500ms;
  auto refused = Connection::connect(options);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().kind, ErrorKind::connection) << describe(refused.error());

  options.retry_on_failed_connect = true;
  options.reconnect_wait = 50ms;
  auto pending = Connection::connect(options);
  ASSERT_TRUE(pending) << describe(pending.error());
  EXPECT_FALSE(pending->connected());
}

}  // namespace
}  // namespace improv::net
