// TLS (docs/DEPLOY.md, "Credentials and TLS"): a nats-server with a `tls` block whose certificate
// (for IP 127.0.0.1) a throwaway authority signed, both made by openssl for each test. What
// trusts that authority (ConnectOptions::tls, `improv serve --nats-ca`) reaches the stage through
// the server; what does not is refused at once with the certificate error, not a time-out.
//
// OPENSSL_BINARY (a compile definition) is openssl's path.

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "collector.h"
#include "improv_process.h"
#include "nats_server.h"
#include "net/connection.h"
#include "traces.h"

namespace improv::net {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;
using testing::Collector;
using testing::NatsServer;
using testing::read_trace;
using testing::temp_path;
using Improv = testing::ImprovProcess;

const std::string kScene = IMPROV_SOURCE_DIR "/examples/joke.improv";

// A folder of PEM files: an authority (ca.pem, ca.key), a server certificate it signed for IP
// 127.0.0.1 (server.pem, server.key) and a client certificate it signed (client.pem,
// client.key). P-256 keys: quick to make on a loaded machine. The destructor removes the folder.
class Authority {
 public:
  Authority() {
    char pattern[] = "/tmp/improv-tls-XXXXXX";
    if (mkdtemp(pattern) == nullptr) throw std::runtime_error("cannot make a folder in /tmp");
    folder_ = pattern;
    std::ofstream(folder_ / "server.ext") << "subjectAltName=IP:127.0.0.1\n";
    std::ofstream(folder_ / "client.ext") << "extendedKeyUsage=clientAuth\n";
    const std::string key = "-newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes";
    openssl("req -x509 " + key + " -keyout ca.key -out ca.pem -days 2 -subj '/CN=Improv test CA'");
    for (const std::string name : {"server", "client"}) {
      openssl("req " + key + " -keyout " + name + ".key -out " + name + ".csr -subj '/CN=improv-" +
              name + "'");
      openssl("x509 -req -in " + name + ".csr -CA ca.pem -CAkey ca.key -set_serial " +
              std::to_string(++serial_) + " -days 2 -out " + name + ".pem -extfile " + name +
              ".ext");
    }
  }
  ~Authority() {
    std::error_code ignored;
    std::filesystem::remove_all(folder_, ignored);
  }
  Authority(const Authority&) = delete;
  Authority& operator=(const Authority&) = delete;

  std::string path(const std::string& file) const { return (folder_ / file).string(); }

  // A server configuration: TLS with the server's certificate; with `verify_clients`, clients
  // must show a certificate of this authority too.
  std::string server_config(bool verify_clients = false) const {
    std::string config = "tls {\n  cert_file: \"" + path("server.pem") + "\"\n  key_file: \"" +
                         path("server.key") + "\"\n";
    if (verify_clients) config += "  ca_file: \"" + path("ca.pem") + "\"\n  verify: true\n";
    return config + "}\n";
  }

 private:
  void openssl(const std::string& arguments) {
    const std::string command =
        "cd '" + folder_.string() + "' && " OPENSSL_BINARY " " + arguments + " >>openssl.log 2>&1";
    if (std::system(command.c_str()) != 0) {
      std::ifstream in(folder_ / "openssl.log");
      std::stringstream log;
      log << in.rdbuf();
      std::error_code ignored;
      std::filesystem::remove_all(folder_, ignored);
      throw std::runtime_error("openssl failed: " + command + "\n" + log.str());
    }
  }

  std::filesystem::path folder_;
  int serial_ = 0;
};

std::string tls_url(const NatsServer& server) {
  return "tls://127.0.0.1:" + std::to_string(server.port());
}

ConnectOptions options_for(std::string url, std::string ca_file = {}) {
  ConnectOptions options;
  options.url = std::move(url);
  options.name = "tls test";
  options.tls.ca_file = std::move(ca_file);
  return options;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// A message published over `connection` comes back to its subscription.
void expect_round_trip(Connection& connection) {
  Collector<std::string> heard;
  auto subscription = connection.subscribe(
      "improv.test.tls", [&](Message message) { heard.add(std::string(message.data())); });
  ASSERT_TRUE(subscription) << describe(subscription.error());
  ASSERT_TRUE(connection.flush());
  ASSERT_TRUE(connection.publish("improv.test.tls", "hello"));
  ASSERT_TRUE(heard.wait_for(1, 5s));
  EXPECT_EQ(heard.items().front(), "hello");
}

TEST(NetTls, AnyTlsUrlOfTheListAsksForTls) {
  EXPECT_TRUE(wants_tls("tls://127.0.0.1:4222"));
  EXPECT_TRUE(wants_tls("TLS://stage.example:4222"));
  EXPECT_TRUE(wants_tls("nats://a:4222, tls://b:4222"));
  EXPECT_FALSE(wants_tls("nats://127.0.0.1:4222"));
  EXPECT_FALSE(wants_tls("127.0.0.1:4222"));
  EXPECT_FALSE(wants_tls("nats://tls:4222"));
  EXPECT_FALSE(wants_tls(""));
}

TEST(NetTls, AConnectionThatTrustsTheAuthorityReachesTheServer) {
  Authority authority;
  NatsServer server(authority.server_config());
  auto connection = Connection::connect(options_for(tls_url(server), authority.path("ca.pem")));
  ASSERT_TRUE(connection) << describe(connection.error());
  EXPECT_TRUE(connection->connected());
  expect_round_trip(*connection);
  // nats.c goes by the server, not the URL's scheme: a nats:// URL to a server that requires TLS
  // is TLS as well (and a CA given asks for TLS anyway).
  auto plain_url = Connection::connect(options_for(server.url(), authority.path("ca.pem")));
  ASSERT_TRUE(plain_url) << describe(plain_url.error());
  expect_round_trip(*plain_url);
}

TEST(NetTls, AConnectionWithoutTheAuthorityIsRefusedAtOnce) {
  Authority authority;
  NatsServer server(authority.server_config());
  // Only the system's authorities, which do not know this one: the handshake fails on the
  // certificate, whether the URL says tls:// or nats:// (nats.c turns to TLS as the server asks).
  for (const std::string& url : {tls_url(server), server.url()}) {
    const auto started = std::chrono::steady_clock::now();
    auto connection = Connection::connect(options_for(url));
    ASSERT_FALSE(connection) << url;
    EXPECT_LT(std::chrono::steady_clock::now() - started, 2s) << url;
    EXPECT_EQ(connection.error().kind, ErrorKind::connection) << url;
    EXPECT_TRUE(contains(connection.error().text, "SSL handshake error"))
        << connection.error().text;
    EXPECT_TRUE(contains(connection.error().text, "unable to get local issuer certificate"))
        << connection.error().text;
  }
  // An authority that did not sign the server's certificate is no better.
  Authority other;
  auto stranger = Connection::connect(options_for(tls_url(server), other.path("ca.pem")));
  ASSERT_FALSE(stranger);
  EXPECT_TRUE(contains(stranger.error().text, "certificate")) << stranger.error().text;
  // The certificate names 127.0.0.1, not localhost.
  auto misnamed = Connection::connect(
      options_for("tls://localhost:" + std::to_string(server.port()), authority.path("ca.pem")));
  ASSERT_FALSE(misnamed);
  EXPECT_TRUE(contains(misnamed.error().text, "hostname mismatch")) << misnamed.error().text;
}

TEST(NetTls, TlsAskedOfAServerWithoutItIsRefused) {
  Authority authority;
  NatsServer plain;
  // tls:// or a CA: TLS or nothing, never the same words in the clear.
  for (const ConnectOptions& options :
       {options_for(tls_url(plain)), options_for(plain.url(), authority.path("ca.pem"))}) {
    auto connection = Connection::connect(options);
    ASSERT_FALSE(connection) << options.url;
    EXPECT_EQ(connection.error().kind, ErrorKind::connection);
    EXPECT_TRUE(contains(connection.error().text, "Secure Connection not available"))
        << connection.error().text;
  }
}

TEST(NetTls, ABadTlsFileIsAnErrorNamingItBeforeAnyConnection) {
  Authority authority;
  // No server at all: each error comes before connecting.
  const std::string url = "tls://127.0.0.1:" + std::to_string(NatsServer::free_port());
  const std::string missing = authority.path("missing.pem");
  auto absent = Connection::connect(options_for(url, missing));
  ASSERT_FALSE(absent);
  EXPECT_EQ(absent.error().kind, ErrorKind::invalid);
  EXPECT_TRUE(contains(absent.error().text, "the CA file " + missing)) << absent.error().text;
  EXPECT_TRUE(contains(absent.error().text, "No such file")) << absent.error().text;
  // A key is no certificate.
  auto not_a_certificate = Connection::connect(options_for(url, authority.path("ca.key")));
  ASSERT_FALSE(not_a_certificate);
  EXPECT_EQ(not_a_certificate.error().kind, ErrorKind::invalid);
  EXPECT_TRUE(contains(not_a_certificate.error().text, authority.path("ca.key")))
      << not_a_certificate.error().text;
  // A certificate without its key, and a key that is not the certificate's.
  ConnectOptions options = options_for(url, authority.path("ca.pem"));
  options.tls.cert_file = authority.path("client.pem");
  auto keyless = Connection::connect(options);
  ASSERT_FALSE(keyless);
  EXPECT_EQ(keyless.error().kind, ErrorKind::invalid);
  options.tls.key_file = authority.path("server.key");
  auto wrong_key = Connection::connect(options);
  ASSERT_FALSE(wrong_key);
  EXPECT_EQ(wrong_key.error().kind, ErrorKind::invalid);
  EXPECT_TRUE(contains(wrong_key.error().text, authority.path("client.pem")))
      << wrong_key.error().text;
}

TEST(NetTls, AServerThatVerifiesClientsTakesOnlyThoseWithACertificate) {
  Authority authority;
  NatsServer server(authority.server_config(true));
  ConnectOptions options = options_for(tls_url(server), authority.path("ca.pem"));
  auto anonymous = Connection::connect(options);
  EXPECT_FALSE(anonymous);
  options.tls.cert_file = authority.path("client.pem");
  options.tls.key_file = authority.path("client.key");
  auto shown = Connection::connect(options);
  ASSERT_TRUE(shown) << describe(shown.error());
  expect_round_trip(*shown);
}

// The stage through the TLS server: a node that runs the minds, and a body node that joins
// once their events flow and shows their selections.
TEST(NetTls, NodesThatTrustTheAuthorityShareAStageThroughTheServer) {
  Authority authority;
  NatsServer server(authority.server_config());
  const std::string url = tls_url(server), ca = authority.path("ca.pem");
  const std::string minds_trace = temp_path("improv-tls-minds"),
                    bodies_trace = temp_path("improv-tls-bodies");
  Improv minds({"serve", kScene, "--no-page", "--seconds", "5", "--trace", minds_trace, "--nats",
                url, "--nats-ca", ca, "--stage", "tls"});
  // The mind node's events, heard over a connection of this test's own.
  auto listener = Connection::connect(options_for(url, ca));
  ASSERT_TRUE(listener) << describe(listener.error());
  Collector<std::string> events;
  auto subscription = listener->subscribe(
      "improv.tls.events.>", [&](Message message) { events.add(std::string(message.data())); });
  ASSERT_TRUE(subscription) << describe(subscription.error());
  ASSERT_TRUE(listener->flush());
  ASSERT_TRUE(events.wait_for(1, 10s));
  Improv bodies({"serve", kScene, "--no-page", "--seconds", "5", "--trace", bodies_trace, "--nats",
                 url, "--nats-ca", ca, "--stage", "tls", "--bodies"});
  EXPECT_EQ(minds.wait(15s), 0);
  EXPECT_EQ(bodies.wait(15s), 0);
  const std::vector<json> mind_events = read_trace(minds_trace);
  const std::vector<json> body_events = read_trace(bodies_trace);
  std::remove(minds_trace.c_str());
  std::remove(bodies_trace.c_str());
  auto selections = [](const std::vector<json>& trace) {
    std::size_t count = 0;
    for (const json& e : trace) count += e["event"] == "action.select";
    return count;
  };
  EXPECT_GT(selections(mind_events), 0u);
  EXPECT_GT(selections(body_events), 0u);  // a body node selects nothing itself
}

// `improv serve` without the authority: it stops at once, saying why and what to give.
TEST(NetTls, ANodeWithoutTheAuthorityStopsAtOnceWithTheCertificateError) {
  Authority authority;
  NatsServer server(authority.server_config());
  const std::string errors = temp_path("improv-tls-errors");
  for (const std::string& url : {tls_url(server), server.url()}) {
    const auto started = std::chrono::steady_clock::now();
    Improv node({"serve", kScene, "--no-page", "--seconds", "3", "--nats", url, "--stage", "tls"},
                errors);
    EXPECT_EQ(node.wait(10s), 1) << url;
    EXPECT_LT(std::chrono::steady_clock::now() - started, 5s) << url;
    const std::string text = read_text(errors);
    EXPECT_TRUE(contains(text, "error: cannot join the stage on " + url)) << text;
    EXPECT_TRUE(contains(text, "unable to get local issuer certificate")) << text;
    EXPECT_TRUE(contains(text, "--nats-ca FILE")) << text;
  }
  const std::string missing = authority.path("missing.pem");
  Improv node({"serve", kScene, "--no-page", "--seconds", "3", "--nats", tls_url(server),
               "--nats-ca", missing, "--stage", "tls"},
              errors);
  EXPECT_EQ(node.wait(10s), 1);
  const std::string text = read_text(errors);
  EXPECT_TRUE(contains(text, "the CA file " + missing + ": cannot read it")) << text;
  std::remove(errors.c_str());
}

}  // namespace
}  // namespace improv::net
