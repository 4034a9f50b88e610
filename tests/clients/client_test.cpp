// The C client library (clients/c) against a real nats-server on a free loopback port: what it
// sends on docs/NETWORK.md's subjects, how it reads a stage's answers, and that no dead server,
// missing stage, bad argument or small buffer makes it crash or wait past its timeout. A
// responder on the direct subject stands in for the stage here, so that each answer a stage may
// give can be given on purpose; tests/net/ runs the library against a real stage.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <improv/client.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "../net/improv_process.h"
#include "../net/nats_server.h"
#include "net/connection.h"
#include "net/key_value.h"

namespace {

using improv::net::Connection;
using improv::net::ConnectOptions;
using improv::net::describe;
using improv::net::Message;
using improv::net::testing::NatsServer;
using Clock = std::chrono::steady_clock;

// A stand-in for a stage's direct subject: answers each directive as `answer` says, and keeps
// what it was sent.
class Responder {
 public:
  Responder(const NatsServer& server, std::string subject,
            std::function<std::string(std::string_view)> answer)
      : answer_(std::move(answer)) {
    ConnectOptions options;
    options.url = server.url();
    auto connected = Connection::connect(options);
    if (!connected) throw std::runtime_error(describe(connected.error()));
    connection_.emplace(std::move(connected).value());
    auto subscribed = connection_->subscribe(subject, [this](Message message) {
      std::string directive(message.data());
      {
        std::lock_guard lock(mutex_);
        received_.push_back(directive);
      }
      (void)message.respond(answer_(directive));
    });
    if (!subscribed) throw std::runtime_error(describe(subscribed.error()));
    subscription_.emplace(std::move(subscribed).value());
    (void)connection_->flush();
  }
  std::vector<std::string> received() {
    std::lock_guard lock(mutex_);
    return received_;
  }
  Connection& connection() { return *connection_; }

 private:
  std::function<std::string(std::string_view)> answer_;
  std::optional<Connection> connection_;
  std::optional<improv::net::Subscription> subscription_;
  std::mutex mutex_;
  std::vector<std::string> received_;
};

struct Client {
  improv_client* c = nullptr;
  ~Client() { improv_close(c); }
};

TEST(CClient, SendsADirectiveAndReadsTheStagesAnswer) {
  NatsServer server;
  Responder stage(server, "improv.lobby.direct", [](std::string_view d) {
    return d.starts_with("Gregor") ? std::string(R"({"ok":true})")
                                   : std::string(R"({"error":"<directive>:1:1: error: unknown )"
                                                 R"(actor \"Grgor\"; did you mean \"Gregor\"?"})");
  });
  Client client;
  ASSERT_EQ(improv_connect(server.url().c_str(), "lobby", &client.c), 0) << improv_error(client.c);
  EXPECT_EQ(improv_send(client.c, "Gregor \"Sit\""), 0) << improv_error(client.c);
  EXPECT_EQ(improv_send(client.c, "Grgor \"Sit\""), IMPROV_EREFUSED);
  EXPECT_STREQ(improv_error(client.c),
               "<directive>:1:1: error: unknown actor \"Grgor\"; did you mean \"Gregor\"?");
  EXPECT_EQ(stage.received(), (std::vector<std::string>{"Gregor \"Sit\"", "Grgor \"Sit\""}));
}

TEST(CClient, ReceivesEveryActorsEventsOrOneActorsAsTraceJson) {
  NatsServer server;
  Responder stage(server, "improv.lobby.direct", [](std::string_view) { return "{\"ok\":true}"; });
  Client all, otto;
  ASSERT_EQ(improv_connect(server.url().c_str(), "lobby", &all.c), 0) << improv_error(all.c);
  const std::string url = server.url();
  improv_options options;
  improv_options_init(&options);
  options.url = url.c_str();
  options.stage = "lobby";
  options.actor = "Otto the Bold";  // its events subject: Otto_the_Bold
  ASSERT_EQ(improv_connect_with(&options, &otto.c), 0) << improv_error(otto.c);
  const std::string gregor = R"({"t":0.5,"actor":"Gregor","event":"action.select"})";
  const std::string bold = R"({"t":1,"actor":"Otto the Bold","event":"say","text":"hi"})";
  ASSERT_TRUE(stage.connection().publish("improv.lobby.events.Gregor", gregor));
  ASSERT_TRUE(stage.connection().publish("improv.lobby.events.Otto_the_Bold", bold));
  ASSERT_TRUE(stage.connection().flush());
  char buffer[256];
  ASSERT_EQ(improv_receive(all.c, 2000, buffer, sizeof buffer), static_cast<int>(gregor.size()));
  EXPECT_EQ(std::string(buffer), gregor);
  ASSERT_EQ(improv_receive(all.c, 2000, buffer, sizeof buffer), static_cast<int>(bold.size()));
  EXPECT_EQ(std::string(buffer), bold);
  ASSERT_EQ(improv_receive(otto.c, 2000, buffer, sizeof buffer), static_cast<int>(bold.size()));
  EXPECT_EQ(std::string(buffer), bold);
  EXPECT_EQ(improv_receive(otto.c, 100, buffer, sizeof buffer), 0);  // Gregor's is not Otto's
}

TEST(CClient, ABufferTooSmallIsAnErrorThatLosesNoEvent) {
  NatsServer server;
  Responder stage(server, "improv.lobby.direct", [](std::string_view) { return "{\"ok\":true}"; });
  Client client;
  ASSERT_EQ(improv_connect(server.url().c_str(), "lobby", &client.c), 0);
  const std::string event = R"({"t":2,"actor":"Izzy","event":"say","text":"A man walks in"})";
  ASSERT_TRUE(stage.connection().publish("improv.lobby.events.Izzy", event));
  ASSERT_TRUE(stage.connection().flush());
  char small[8];
  EXPECT_EQ(improv_receive(client.c, 2000, small, sizeof small), IMPROV_EBUFFER);
  EXPECT_EQ(improv_pending_size(client.c), event.size() + 1);
  EXPECT_NE(std::string(improv_error(client.c)).find(std::to_string(event.size() + 1)),
            std::string::npos);
  char exact[128];
  ASSERT_EQ(improv_receive(client.c, 0, exact, event.size() + 1), static_cast<int>(event.size()));
  EXPECT_EQ(std::string(exact), event);
  EXPECT_EQ(improv_pending_size(client.c), 0u);
}

// A tls:// URL insists on TLS: against a server without it the client does not go in the clear.
TEST(CClient, ATlsUrlToAServerWithoutTlsIsAConnectError) {
  NatsServer server;
  std::string url = server.url();
  url.replace(0, url.find("://"), "tls");
  Client client;
  EXPECT_EQ(improv_connect(url.c_str(), "lobby", &client.c), IMPROV_ECONNECT);
  EXPECT_NE(std::string(improv_error(client.c)).find("Secure"), std::string::npos)
      << improv_error(client.c);
  Client plain;
  EXPECT_EQ(improv_connect(server.url().c_str(), "lobby", &plain.c), 0) << improv_error(plain.c);
}

TEST(CClient, NoServerIsAConnectErrorWithinItsTimeout) {
  // A port nobody listens on: the server's, after it has gone.
  std::string url;
  {
    NatsServer server;
    url = server.url();
  }
  improv_options options;
  improv_options_init(&options);
  options.url = url.c_str();
  options.stage = "lobby";
  options.timeout_ms = 500;
  Client client;
  const auto start = Clock::now();
  EXPECT_EQ(improv_connect_with(&options, &client.c), IMPROV_ECONNECT);
  EXPECT_LT(Clock::now() - start, std::chrono::seconds(5));
  EXPECT_NE(std::string(improv_error(client.c)).find(url), std::string::npos)
      << improv_error(client.c);
  // Every call on a client that did not connect is an error, never a crash.
  char buffer[16];
  EXPECT_EQ(improv_send(client.c, "Otto \"Wave\""), IMPROV_ECONNECT);
  EXPECT_EQ(improv_send_as(client.c, "Otto", "Otto \"Wave\""), IMPROV_ECONNECT);
  EXPECT_EQ(improv_receive(client.c, 10, buffer, sizeof buffer), IMPROV_ECONNECT);
  EXPECT_EQ(improv_property(client.c, "Otto", "mood", buffer, sizeof buffer), IMPROV_ECONNECT);
}

TEST(CClient, AStageThatIsNotRunningOrDoesNotAnswerIsSaidSo) {
  NatsServer server;
  Client client;
  const std::string url = server.url();
  improv_options options;
  improv_options_init(&options);
  options.url = url.c_str();
  options.stage = "lobby";
  options.timeout_ms = 300;
  ASSERT_EQ(improv_connect_with(&options, &client.c), 0) << improv_error(client.c);
  EXPECT_EQ(improv_send(client.c, "Otto \"Wave\""), IMPROV_ENOSTAGE);
  EXPECT_NE(std::string(improv_error(client.c)).find("lobby"), std::string::npos);
  // A stage that hears but never answers: the send ends at its timeout.
  ConnectOptions silent_options;
  silent_options.url = server.url();
  auto silent = Connection::connect(silent_options);
  ASSERT_TRUE(silent);
  auto hears = silent->subscribe("improv.lobby.direct", [](Message) {});
  ASSERT_TRUE(hears);
  ASSERT_TRUE(silent->flush());
  const auto start = Clock::now();
  EXPECT_EQ(improv_send(client.c, "Otto \"Wave\""), IMPROV_ETIMEOUT);
  EXPECT_LT(Clock::now() - start, std::chrono::seconds(3));
  // A stage whose answer is not what NETWORK.md says.
  Responder odd(server, "improv.other.direct", [](std::string_view) { return "\x01garbage"; });
  Client other;
  ASSERT_EQ(improv_connect(server.url().c_str(), "other", &other.c), 0);
  EXPECT_EQ(improv_send(other.c, "Otto \"Wave\""), IMPROV_EOTHER);
}

// Whatever a stage (or an impostor on its subject) answers, the library reads it or says it
// cannot, within the buffer it has.
TEST(CClient, AnyAnswerIsReadOrRefusedNeverOverrun) {
  NatsServer server;
  const std::string long_reason(5000, 'r');
  const std::vector<std::pair<std::string, std::string>> answers = {
      {"escaped", R"({"error":"a \"quoted\" name\nand a tab\t\u0041\u00e9"})"},
      {"unterminated", R"({"error":"no end)"},
      {"bad escape", R"({"error":"\q"})"},
      {"short unicode", R"({"error":"\u00"})"},
      {"long", "{\"error\":\"" + long_reason + "\"}"},
      {"empty", ""},
      {"ok with more", R"({"ok":true,"extra":1})"},
  };
  Responder stage(server, "improv.lobby.direct", [&](std::string_view d) {
    for (const auto& [directive, answer] : answers) {
      if (d == directive) return answer;
    }
    return std::string("?");
  });
  Client client;
  ASSERT_EQ(improv_connect(server.url().c_str(), "lobby", &client.c), 0);
  EXPECT_EQ(improv_send(client.c, "escaped"), IMPROV_EREFUSED);
  EXPECT_STREQ(improv_error(client.c), "a \"quoted\" name\nand a tab\tA?");
  EXPECT_EQ(improv_send(client.c, "unterminated"), IMPROV_EOTHER);
  EXPECT_EQ(improv_send(client.c, "bad escape"), IMPROV_EOTHER);
  EXPECT_EQ(improv_send(client.c, "short unicode"), IMPROV_EOTHER);
  EXPECT_EQ(improv_send(client.c, "long"), IMPROV_EREFUSED);  // the reason, cut to fit
  EXPECT_GT(std::string(improv_error(client.c)).size(), 1000u);
  EXPECT_EQ(improv_send(client.c, "empty"), IMPROV_EOTHER);
  EXPECT_EQ(improv_send(client.c, "ok with more"), 0);
}

TEST(CClient, ReadsAPropertyFromTheStagesBucket) {
  NatsServer server;
  Responder stage(server, "improv.lobby.direct", [](std::string_view) { return "{\"ok\":true}"; });
  improv::net::BucketOptions bucket_options;
  bucket_options.name = "improv_lobby";
  auto bucket = improv::net::KeyValue::open(stage.connection(), bucket_options);
  ASSERT_TRUE(bucket) << describe(bucket.error());
  ASSERT_TRUE(bucket->put("actor.Otto=20the=20Bold.property.mood", R"({"value":0.7})"));
  ASSERT_TRUE(
      bucket->put("actor.Otto=20the=20Bold.property.friend", R"({"value":{"actor":"Izzy"}})"));
  ASSERT_TRUE(bucket->put("actor.Izzy.property.mood", "not json"));
  Client client;
  ASSERT_EQ(improv_connect(server.url().c_str(), "lobby", &client.c), 0);
  char buffer[64];
  ASSERT_EQ(improv_property(client.c, "Otto the Bold", "mood", buffer, sizeof buffer), 3)
      << improv_error(client.c);
  EXPECT_STREQ(buffer, "0.7");
  ASSERT_GT(improv_property(client.c, "Otto the Bold", "friend", buffer, sizeof buffer), 0);
  EXPECT_STREQ(buffer, R"({"actor":"Izzy"})");
  EXPECT_EQ(improv_property(client.c, "Otto the Bold", "hunger", buffer, sizeof buffer),
            IMPROV_ENOTFOUND);
  EXPECT_EQ(improv_property(client.c, "Izzy", "mood", buffer, sizeof buffer), IMPROV_EOTHER);
  EXPECT_EQ(improv_property(client.c, "Otto the Bold", "friend", buffer, 4), IMPROV_EBUFFER);
  // A stage with no bucket on this server.
  Client elsewhere;
  ASSERT_EQ(improv_connect(server.url().c_str(), "nowhere", &elsewhere.c), 0);
  EXPECT_EQ(improv_property(elsewhere.c, "Otto", "mood", buffer, sizeof buffer), IMPROV_ENOSTAGE);
}

// The paper's outside program against a real stage: it directs two actors, sees their
// selections among the events, reads a mood from the blackboard, and is told why a directive
// it got wrong was refused.
TEST(CClient, DirectsARealStageAndHearsItsEvents) {
  NatsServer server;
  improv::net::testing::ImprovProcess stage({"serve", IMPROV_SOURCE_DIR "/examples/joke.improv",
                                             "--no-page", "--seconds", "30", "--seed", "5",
                                             "--nats", server.url(), "--stage", "joke"});
  Client client;
  ASSERT_EQ(improv_connect(server.url().c_str(), "joke", &client.c), 0) << improv_error(client.c);
  int sent = IMPROV_ENOSTAGE;
  for (int attempt = 0; attempt < 200 && sent == IMPROV_ENOSTAGE; ++attempt) {
    sent = improv_send(client.c, "Otto \"Wave_left\"");
    if (sent == IMPROV_ENOSTAGE) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_EQ(sent, 0) << improv_error(client.c);
  ASSERT_EQ(improv_send(client.c, "Elli \"Wave_right\""), 0) << improv_error(client.c);
  EXPECT_EQ(improv_send(client.c, "Elli \"Wave_rihgt\""), IMPROV_EREFUSED);
  EXPECT_NE(std::string(improv_error(client.c)).find("Wave_right"), std::string::npos)
      << improv_error(client.c);  // did you mean "Wave_right"?
  bool otto_waved = false, elli_waved = false;
  char event[8192];
  const auto end = Clock::now() + std::chrono::seconds(10);
  while (Clock::now() < end && !(otto_waved && elli_waved)) {
    const int n = improv_receive(client.c, 500, event, sizeof event);
    ASSERT_GE(n, 0) << improv_error(client.c);
    const std::string e(event, n > 0 ? static_cast<std::size_t>(n) : 0);
    if (e.find("\"event\":\"action.select\"") == std::string::npos) continue;
    otto_waved |= e.find("\"actor\":\"Otto\"") != std::string::npos &&
                  e.find("\"action\":\"Wave_left\"") != std::string::npos;
    elli_waved |= e.find("\"actor\":\"Elli\"") != std::string::npos &&
                  e.find("\"action\":\"Wave_right\"") != std::string::npos;
  }
  EXPECT_TRUE(otto_waved);
  EXPECT_TRUE(elli_waved);
  // Izzy's mood, as the scene gives it (.7), once the mind node has written it.
  char mood[64] = "";
  int n = IMPROV_ENOTFOUND;
  for (int attempt = 0; attempt < 100 && n < 0; ++attempt) {
    n = improv_property(client.c, "Izzy", "mood", mood, sizeof mood);
    if (n < 0) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_GT(n, 0) << improv_error(client.c);
  EXPECT_EQ(std::stod(mood), 0.7) << mood;
}

TEST(CClient, TheCallbackFormHearsEveryEventUntilItIsStopped) {
  NatsServer server;
  Responder stage(server, "improv.lobby.direct", [](std::string_view) { return "{\"ok\":true}"; });
  Client client;
  ASSERT_EQ(improv_connect(server.url().c_str(), "lobby", &client.c), 0);
  struct Heard {
    std::mutex mutex;
    std::vector<std::string> events;
  } heard;
  auto handler = [](const char* event, std::size_t length, void* user) {
    auto* h = static_cast<Heard*>(user);
    std::lock_guard lock(h->mutex);
    h->events.emplace_back(event, length);
  };
  ASSERT_EQ(improv_on_event(client.c, handler, &heard), 0) << improv_error(client.c);
  char buffer[64];
  EXPECT_EQ(improv_receive(client.c, 10, buffer, sizeof buffer), IMPROV_EARGUMENT);
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(stage.connection().publish("improv.lobby.events.Otto",
                                           R"({"t":)" + std::to_string(i) + "}"));
  }
  ASSERT_TRUE(stage.connection().flush());
  const auto end = Clock::now() + std::chrono::seconds(5);
  for (;;) {
    {
      std::lock_guard lock(heard.mutex);
      if (heard.events.size() == 3 || Clock::now() > end) break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_EQ(improv_on_event(client.c, nullptr, nullptr), 0);  // back to improv_receive
  EXPECT_EQ(heard.events, (std::vector<std::string>{R"({"t":0})", R"({"t":1})", R"({"t":2})"}));
  ASSERT_TRUE(stage.connection().publish("improv.lobby.events.Otto", R"({"t":3})"));
  ASSERT_TRUE(stage.connection().flush());
  EXPECT_EQ(improv_receive(client.c, 2000, buffer, sizeof buffer), 7);
  EXPECT_STREQ(buffer, R"({"t":3})");
  std::lock_guard lock(heard.mutex);
  EXPECT_EQ(heard.events.size(), 3u);
}

TEST(CClientEvent, ReadsAFieldsTextOrNumber) {
  const char* e = R"({"t":3.5,"actor":"Otto the Bold","event":"choice","weights":[1,{"a":"}"}],)"
                  R"("text":"say \"hi\"\n\u00e9\ud83d\ude00","n":-2e3})";
  char text[64];
  double number = 0;
  EXPECT_EQ(improv_event_number(e, "t", &number), 0);
  EXPECT_EQ(number, 3.5);
  EXPECT_EQ(improv_event_text(e, "actor", text, sizeof text), 13);
  EXPECT_STREQ(text, "Otto the Bold");
  EXPECT_EQ(improv_event_text(e, "text", text, sizeof text), 15);
  EXPECT_STREQ(text, "say \"hi\"\n\xc3\xa9\xf0\x9f\x98\x80");
  EXPECT_EQ(improv_event_number(e, "n", &number), 0);  // after a nested array and object
  EXPECT_EQ(number, -2000);
  EXPECT_EQ(improv_event_text(e, "missing", text, sizeof text), IMPROV_ENOTFOUND);
  EXPECT_EQ(improv_event_text(e, "t", text, sizeof text), IMPROV_ENOTFOUND);  // not a text
  EXPECT_EQ(improv_event_number(e, "actor", &number), IMPROV_ENOTFOUND);      // not a number
  EXPECT_EQ(improv_event_text(e, "actor", text, 5), IMPROV_EBUFFER);
  EXPECT_STREQ(text, "Otto");  // cut, and terminated
}

TEST(CClientEvent, AnythingThatIsNotAnEventIsAnErrorNotACrash) {
  char text[16];
  double number;
  for (const char* bad : {"", "[]", "\"x\"", "{", "{\"t\"", "{\"t\":", "{\"a\":\"\\u12\"}",
                          "{\"a\":\"\\ud800\",\"t\":1}", "{\"a\":[[[[[[[[[", "{\"a\":1 \"t\":2}",
                          "{\"a\":\"unterminated", "{\"a\":}", "{\"a\":x,\"t\":1}"}) {
    EXPECT_LT(improv_event_number(bad, "t", &number), 0) << bad;
    EXPECT_LT(improv_event_text(bad, "a", text, sizeof text), 0) << bad;
  }
  EXPECT_EQ(improv_event_number("{}", "t", &number), IMPROV_ENOTFOUND);
  EXPECT_EQ(improv_event_text(nullptr, "t", text, sizeof text), IMPROV_EARGUMENT);
  EXPECT_EQ(improv_event_text("{}", nullptr, text, sizeof text), IMPROV_EARGUMENT);
  EXPECT_EQ(improv_event_number("{}", "t", nullptr), IMPROV_EARGUMENT);
  const std::string deep = "{\"a\":" + std::string(100000, '[') + ",\"t\":1}";
  EXPECT_LT(improv_event_number(deep.c_str(), "t", &number), 0);
}

TEST(CClient, BadArgumentsAreErrorsThatSendNothing) {
  NatsServer server;
  Responder stage(server, "improv.lobby.direct", [](std::string_view) { return "{\"ok\":true}"; });
  EXPECT_EQ(improv_connect(server.url().c_str(), "lobby", nullptr), IMPROV_EARGUMENT);
  EXPECT_NE(std::string(improv_error(nullptr)), "");
  const std::string too_long(65, 'a');
  for (const char* stage_name : {static_cast<const char*>(nullptr), "", too_long.c_str()}) {
    Client bad;
    EXPECT_EQ(improv_connect(server.url().c_str(), stage_name, &bad.c), IMPROV_EARGUMENT);
    EXPECT_NE(std::string(improv_error(bad.c)).find("stage"), std::string::npos);
  }
  // A stage's name as `improv serve` spells it in subjects: "lob.by" is the stage lob_by.
  Responder other(server, "improv.lob_by.direct", [](std::string_view) { return "{\"ok\":true}"; });
  Client spelled;
  ASSERT_EQ(improv_connect(server.url().c_str(), "lob.by", &spelled.c), 0);
  EXPECT_EQ(improv_send(spelled.c, "Otto Nod"), 0) << improv_error(spelled.c);
  Client client;
  ASSERT_EQ(improv_connect(server.url().c_str(), "lobby", &client.c), 0);
  EXPECT_EQ(improv_send(client.c, nullptr), IMPROV_EARGUMENT);
  EXPECT_EQ(improv_send(client.c, ""), IMPROV_EARGUMENT);
  EXPECT_EQ(improv_send(client.c, "Otto \xff\xfe"), IMPROV_EARGUMENT);
  const std::string huge(IMPROV_MAX_DIRECTIVE + 1, 'x');
  EXPECT_EQ(improv_send(client.c, huge.c_str()), IMPROV_EARGUMENT);
  EXPECT_EQ(improv_send(nullptr, "Otto \"Wave\""), IMPROV_EARGUMENT);
  EXPECT_EQ(improv_receive(client.c, 10, nullptr, 10), IMPROV_EARGUMENT);
  EXPECT_EQ(improv_receive(client.c, -1, nullptr, 0), IMPROV_EARGUMENT);
  EXPECT_EQ(improv_receive(nullptr, 10, nullptr, 0), IMPROV_EARGUMENT);
  EXPECT_TRUE(stage.received().empty());
  improv_close(nullptr);
}

// improv_send_as checks what improv_send checks, and its actor: none of these is sent.
TEST(CClient, BadArgumentsToSendAsAreErrorsThatSendNothing) {
  NatsServer server;
  Responder otto(server, "improv.lobby.direct.Otto",
                 [](std::string_view) { return "{\"ok\":true}"; });
  Client client;
  ASSERT_EQ(improv_connect(server.url().c_str(), "lobby", &client.c), 0);
  EXPECT_EQ(improv_send_as(nullptr, "Otto", "Otto \"Wave\""), IMPROV_EARGUMENT);
  EXPECT_EQ(improv_send_as(client.c, nullptr, "Otto \"Wave\""), IMPROV_EARGUMENT);
  EXPECT_NE(std::string(improv_error(client.c)).find("actor"), std::string::npos);
  EXPECT_EQ(improv_send_as(client.c, "", "Otto \"Wave\""), IMPROV_EARGUMENT);
  EXPECT_NE(std::string(improv_error(client.c)).find("actor"), std::string::npos);
  const std::string long_name(1025, 'O');
  EXPECT_EQ(improv_send_as(client.c, long_name.c_str(), "Otto \"Wave\""), IMPROV_EARGUMENT);
  EXPECT_EQ(improv_send_as(client.c, "Otto", nullptr), IMPROV_EARGUMENT);
  EXPECT_EQ(improv_send_as(client.c, "Otto", ""), IMPROV_EARGUMENT);
  EXPECT_EQ(improv_send_as(client.c, "Otto", "Otto \xff\xfe"), IMPROV_EARGUMENT);
  const std::string huge(IMPROV_MAX_DIRECTIVE + 1, 'x');
  EXPECT_EQ(improv_send_as(client.c, "Otto", huge.c_str()), IMPROV_EARGUMENT);
  EXPECT_TRUE(otto.received().empty());
  // The longest name is sent (its subject is 3 bytes a byte long): nobody answers it here.
  const std::string longest(1024, ' ');
  EXPECT_EQ(improv_send_as(client.c, longest.c_str(), "Otto \"Wave\""), IMPROV_ENOSTAGE)
      << improv_error(client.c);
}

// improv_send_as sends on the actor's own subject, the name encoded as the stage encodes it
// (docs/NETWORK.md, "Names"), and reads the answer as improv_send does.
TEST(CClient, SendAsSendsOnTheActorsSubjectItsNameEncoded) {
  NatsServer server;
  Responder director(server, "improv.lobby.direct",
                     [](std::string_view) { return "{\"ok\":true}"; });
  Responder bold(server, "improv.lobby.direct.Otto=20the=20Bold",
                 [](std::string_view) { return "{\"ok\":true}"; });
  Responder cafe(server, "improv.lobby.direct.Caf=C3=A9", [](std::string_view) {
    return R"({"error":"you play \"Café\": a player's directive cues nobody"})";
  });
  Client client;
  ASSERT_EQ(improv_connect(server.url().c_str(), "lobby", &client.c), 0);
  EXPECT_EQ(improv_send_as(client.c, "Otto the Bold", "\"Otto the Bold\" \"Wave\""), 0)
      << improv_error(client.c);
  EXPECT_EQ(improv_send_as(client.c, "Caf\xc3\xa9", "Caf\xc3\xa9 cue { Otto } to \"Wave\""),
            IMPROV_EREFUSED);
  EXPECT_STREQ(improv_error(client.c),
               "you play \"Caf\xc3\xa9\": a player's directive cues nobody");
  EXPECT_EQ(bold.received(), (std::vector<std::string>{"\"Otto the Bold\" \"Wave\""}));
  EXPECT_EQ(cafe.received().size(), 1u);
  EXPECT_TRUE(director.received().empty());  // the director's subject is not the player's
}

}  // namespace

namespace {

// A stage `lobby` secured by `improv creds` (docs/NETWORK.md, "Security") with a player of Otto:
// the command's files in a folder of their own, and a nats-server that loads its account.
class SecuredLobby {
 public:
  SecuredLobby() {
    char pattern[] = "/tmp/improv-client-creds-XXXXXX";
    if (mkdtemp(pattern) == nullptr) throw std::runtime_error("cannot make a folder in /tmp");
    folder_ = pattern;
    improv::net::testing::ImprovProcess creds({"creds", IMPROV_SOURCE_DIR "/examples/joke.improv",
                                               "--stage", "lobby", "--out", folder_, "--player",
                                               "Otto"});
    if (creds.wait(std::chrono::seconds(30)) != 0) throw std::runtime_error("improv creds failed");
    std::ifstream in(folder_ + "/lobby.accounts.conf");
    std::stringstream account;
    account << in.rdbuf();
    server_.emplace("accounts {\n" + account.str() + "}\n");
  }
  ~SecuredLobby() {
    server_.reset();
    std::error_code ignored;
    std::filesystem::remove_all(folder_, ignored);
  }
  SecuredLobby(const SecuredLobby&) = delete;
  SecuredLobby& operator=(const SecuredLobby&) = delete;

  const std::string& folder() const { return folder_; }
  std::string url() const { return server_->url(); }
  std::string creds(const std::string& role) const { return folder_ + "/lobby." + role + ".creds"; }
  // Connects with a credentials file; 0 or the library's code.
  int connect(const std::string& file, improv_client** client, int timeout_ms = 5000) const {
    const std::string url = this->url();
    improv_options options;
    improv_options_init(&options);
    options.url = url.c_str();
    options.stage = "lobby";
    options.credentials_file = file.c_str();
    options.timeout_ms = timeout_ms;
    return improv_connect_with(&options, client);
  }

 private:
  std::string folder_;
  std::optional<NatsServer> server_;
};

}  // namespace

// On a stage secured by `improv creds` (docs/NETWORK.md, "Security"), the library connects with
// a credentials file of the command, and a directive its user may not send is refused at once
// as IMPROV_EDENIED with the server's reason, long before the directive's timeout.
TEST(CClient, ADirectiveTheCredentialsDoNotAllowIsDeniedAtOnce) {
  SecuredLobby stage;
  for (const char* role : {"viewer", "player-Otto"}) {
    Client client;
    ASSERT_EQ(stage.connect(stage.creds(role), &client.c), 0)
        << role << ": " << improv_error(client.c);
    const auto start = Clock::now();
    EXPECT_EQ(improv_send(client.c, "Otto \"Wave_left\""), IMPROV_EDENIED) << role;
    EXPECT_LT(Clock::now() - start, std::chrono::milliseconds(500)) << role;
    const std::string why = improv_error(client.c);
    EXPECT_NE(why.find("permission denied"), std::string::npos) << why;
    EXPECT_NE(why.find("improv.lobby.direct"), std::string::npos) << why;
    // And again: the refusal is kept, not only the first time.
    EXPECT_EQ(improv_send(client.c, "Otto \"Wave_left\""), IMPROV_EDENIED) << role;
  }
  // The wrong password is no connection.
  {
    std::ofstream(stage.folder() + "/wrong.creds") << "user: lobby.viewer\npassword: wrong\n";
    Client client;
    EXPECT_EQ(stage.connect(stage.folder() + "/wrong.creds", &client.c), IMPROV_EDENIED)
        << improv_error(client.c);
  }
}

// A program holding a player's credential directs its actor with improv_send_as, on the
// actor's subject, against a real stage: Otto waves; Izzy's subject is the server's to refuse
// (at once); a directive about Izzy on Otto's subject is the stage's to refuse, with its reason;
// and the director's subject stays closed to the player.
TEST(CClient, APlayersCredentialDirectsItsActorWithSendAs) {
  SecuredLobby stage;
  improv::net::testing::ImprovProcess node(
      {"serve", IMPROV_SOURCE_DIR "/examples/joke.improv", "--no-page", "--seconds", "30", "--seed",
       "5", "--nats", stage.url(), "--stage", "lobby", "--creds", stage.creds("director")});
  Client player;
  ASSERT_EQ(stage.connect(stage.creds("player-Otto"), &player.c, 2000), 0)
      << improv_error(player.c);
  // Until the node subscribes, nobody answers: ask again, for a bounded time.
  int sent = IMPROV_ENOSTAGE;
  for (int attempt = 0; attempt < 200 && sent == IMPROV_ENOSTAGE; ++attempt) {
    sent = improv_send_as(player.c, "Otto", "Otto \"Wave_left\"");
    if (sent == IMPROV_ENOSTAGE) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_EQ(sent, 0) << improv_error(player.c);
  bool waved = false;
  char event[8192];
  for (const auto end = Clock::now() + std::chrono::seconds(10); Clock::now() < end && !waved;) {
    const int n = improv_receive(player.c, 500, event, sizeof event);
    ASSERT_GE(n, 0) << improv_error(player.c);
    const std::string e(event, n > 0 ? static_cast<std::size_t>(n) : 0);
    waved = e.find("\"event\":\"action.select\"") != std::string::npos &&
            e.find("\"actor\":\"Otto\"") != std::string::npos &&
            e.find("\"action\":\"Wave_left\"") != std::string::npos;
  }
  EXPECT_TRUE(waved);

  // Refused by the server, at once: Izzy's subject, and the director's.
  auto start = Clock::now();
  EXPECT_EQ(improv_send_as(player.c, "Izzy", "Izzy \"Nod\""), IMPROV_EDENIED)
      << improv_error(player.c);
  EXPECT_LT(Clock::now() - start, std::chrono::milliseconds(500));
  EXPECT_NE(std::string(improv_error(player.c)).find("improv.lobby.direct.Izzy"), std::string::npos)
      << improv_error(player.c);
  start = Clock::now();
  EXPECT_EQ(improv_send(player.c, "Otto \"Wave_left\""), IMPROV_EDENIED) << improv_error(player.c);
  EXPECT_LT(Clock::now() - start, std::chrono::milliseconds(500));

  // Refused by the node that runs Otto's mind, by the player's rules.
  EXPECT_EQ(improv_send_as(player.c, "Otto", "Izzy \"Nod\""), IMPROV_EREFUSED);
  EXPECT_STREQ(improv_error(player.c), "you play \"Otto\": you may direct \"Otto\" only");
  // And the player's own subject still works after the refusals.
  EXPECT_EQ(improv_send_as(player.c, "Otto", "Otto \"Wave_right\""), 0) << improv_error(player.c);

  // The director may use an actor's subject too.
  Client director;
  ASSERT_EQ(stage.connect(stage.creds("director"), &director.c, 2000), 0)
      << improv_error(director.c);
  EXPECT_EQ(improv_send_as(director.c, "Izzy", "Izzy \"Nod\""), 0) << improv_error(director.c);
}
