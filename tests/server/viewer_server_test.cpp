// The viewer server as a browser uses it: the page over HTTP, the scene, poses and events over
// the WebSocket, directives back; a malformed message gets an error and the stage goes on.

// Boost 1.74's asio uses std::exchange without including <utility> under C++20.
#include <utility>
// clang-format off
#include "server/viewer_server.h"
// clang-format on

#include <gtest/gtest.h>

#include <boost/asio.hpp>
#include <boost/beast.hpp>
#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <thread>

#include "lang/loader.h"

namespace improv::server {
namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;

// A real server on a free loopback port, in its own thread, for the length of a test.
class Served : public ::testing::Test {
 protected:
  void SetUp() override {
    namespace fs = std::filesystem;
    scene_ = lang::load_scene({(fs::path(IMPROV_SOURCE_DIR) / "examples/joke.improv").string()},
                              sources_, diagnostics_);
    ASSERT_TRUE(scene_) << diagnostics_.render(sources_);
    ServeOptions options;
    options.port = 0;
    options.web_root = (fs::path(IMPROV_SOURCE_DIR) / "web").string();
    options.sources = &sources_;
    server_ = std::make_unique<ViewerServer>(*scene_, options);
    thread_ = std::thread([this] { server_->run(); });
  }
  void TearDown() override {
    if (server_) server_->stop();
    if (thread_.joinable()) thread_.join();
  }

  std::string get(const std::string& target, unsigned* status) {
    asio::io_context io;
    beast::tcp_stream stream(io);
    stream.connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), server_->port()));
    http::request<http::empty_body> request{http::verb::get, target, 11};
    request.set(http::field::host, "127.0.0.1");
    http::write(stream, request);
    beast::flat_buffer buffer;
    http::response<http::string_body> response;
    http::read(stream, buffer, response);
    *status = response.result_int();
    return response.body();
  }

  struct Client {
    asio::io_context io;
    websocket::stream<beast::tcp_stream> ws{io};
    beast::flat_buffer buffer;

    explicit Client(std::uint16_t port) {
      beast::get_lowest_layer(ws).connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), port));
      ws.handshake("127.0.0.1", "/ws");
    }
    // The next message; `binary` tells which kind it was.
    std::string next(bool* binary) {
      buffer.consume(buffer.size());
      ws.read(buffer);
      *binary = ws.got_binary();
      return beast::buffers_to_string(buffer.data());
    }
    // Reads until a text message contains every part (at most `limit` messages).
    std::string until(std::initializer_list<std::string_view> parts, int limit = 20000) {
      for (int i = 0; i < limit; ++i) {
        bool binary = false;
        std::string m = next(&binary);
        if (binary) continue;
        bool all = true;
        for (std::string_view p : parts) all = all && m.find(p) != std::string::npos;
        if (all) return m;
      }
      return "";
    }
  };

  SourceSet sources_;
  Diagnostics diagnostics_;
  std::optional<lang::Scene> scene_;
  std::unique_ptr<ViewerServer> server_;
  std::thread thread_;
};

TEST_F(Served, ThePageComesOverHttp) {
  unsigned status = 0;
  std::string page = get("/", &status);
  EXPECT_EQ(status, 200u);
  EXPECT_NE(page.find("<html"), std::string::npos);
  get("/no-such-file.js", &status);
  EXPECT_EQ(status, 404u);
  get("/../CMakeLists.txt", &status);
  EXPECT_EQ(status, 400u);
}

TEST_F(Served, AClientGetsTheSceneThenPosesAndEvents) {
  Client client(server_->port());
  bool binary = true;
  auto hello = nlohmann::json::parse(client.next(&binary));
  EXPECT_FALSE(binary);
  EXPECT_EQ(hello["type"], "hello");
  ASSERT_EQ(hello["actors"].size(), 3u);
  EXPECT_EQ(hello["actors"][0]["name"], "Izzy");
  EXPECT_EQ(hello["actors"][0]["parts"].size(), 16u);  // the humanoid
  // A pose frame: "IMPV", version 1, the time, 3 actors of 16 parts.
  std::string frame;
  for (int i = 0; i < 1000 && frame.empty(); ++i) {
    std::string m = client.next(&binary);
    if (binary) frame = m;
  }
  ASSERT_GE(frame.size(), 20u);
  std::uint32_t magic, version, count, first, parts;
  std::memcpy(&magic, frame.data(), 4);
  std::memcpy(&version, frame.data() + 4, 4);
  std::memcpy(&count, frame.data() + 16, 4);
  std::memcpy(&first, frame.data() + 20, 4);
  std::memcpy(&parts, frame.data() + 24, 4);
  EXPECT_EQ(magic, 0x56504d49u);
  EXPECT_EQ(version, 1u);
  EXPECT_EQ(count, 3u);
  EXPECT_EQ(first, 0u);
  EXPECT_EQ(parts, 16u);
  EXPECT_EQ(frame.size(), 20u + 3u * (4 + 4 + 16 * 16 * 4 + 4 + 2 * 4));
}

TEST_F(Served, ADirectiveFromTheClientShowsUpAsThatSelection) {
  Client client(server_->port());
  client.ws.write(asio::buffer(std::string("\"Otto\" \"Shrug\"")));
  std::string ok = client.until({"\"type\":\"ok\""});
  EXPECT_FALSE(ok.empty());
  std::string selected =
      client.until({"\"event\":\"action.select\"", "\"actor\":\"Otto\"", "\"action\":\"Shrug\""});
  EXPECT_FALSE(selected.empty());
}

TEST_F(Served, AMalformedMessageGetsAnErrorAndTheStageGoesOn) {
  Client client(server_->port());
  client.ws.write(asio::buffer(std::string("\"Otto\" \"Shrugg\"")));
  std::string error = client.until({"\"type\":\"error\""});
  EXPECT_NE(error.find("did you mean"), std::string::npos) << error;
  client.ws.write(asio::buffer(std::string("{{{ not a directive")));
  EXPECT_FALSE(client.until({"\"type\":\"error\""}).empty());
  client.ws.write(asio::buffer(std::string("\"Otto\" wait 3 seconds")));
  EXPECT_FALSE(client.until({"\"type\":\"error\""}).empty());
  client.ws.binary(true);
  client.ws.write(asio::buffer(std::string("binary")));
  EXPECT_FALSE(client.until({"\"type\":\"error\"", "text messages"}).empty());
  // The stage still runs, and a new client is served.
  Client another(server_->port());
  bool binary = false;
  EXPECT_NE(another.next(&binary).find("\"hello\""), std::string::npos);
  client.ws.binary(false);
  client.ws.write(asio::buffer(std::string("\"Elli\" \"Nod\"")));
  EXPECT_FALSE(client.until({"\"type\":\"ok\""}).empty());
}

TEST_F(Served, AnInspectingClientGetsItsActorsScriptsWeightsPropertiesAndDofs) {
  Client client(server_->port());
  client.ws.write(asio::buffer(std::string(R"({"type":"inspect","actor":"Izzy"})")));
  // Izzy tells the joke from the start: the BEHAVIOR group runs "Tell Joke", at a clause of the
  // joke's file.
  auto m = nlohmann::json::parse(client.until({"\"type\":\"inspect\"", "\"dofs\":{\""}));
  EXPECT_EQ(m["actor"], "Izzy");
  ASSERT_FALSE(m["scripts"].empty());
  EXPECT_EQ(m["scripts"][0]["group"], "BEHAVIOR");
  EXPECT_EQ(m["scripts"][0]["script"], "Tell Joke");
  EXPECT_LT(m["scripts"][0]["clause"].get<int>(), m["scripts"][0]["clauses"].get<int>());
  EXPECT_NE(m["scripts"][0]["file"].get<std::string>().find("joke.improv"), std::string::npos);
  EXPECT_EQ(m["scripts"][0]["text"].get<std::string>().front(), '{');
  double stand = -1;
  for (const auto& group : m["actions"]) {
    if (group["group"] == "Stances") stand = group["weights"]["Stand"].get<double>();
  }
  EXPECT_GE(stand, 0);
  EXPECT_DOUBLE_EQ(m["properties"]["mood"].get<double>(), 0.7);
  EXPECT_TRUE(m["dofs"].contains("HEAD.pitch"));  // "Stand" moves the head
  EXPECT_EQ(m["location"][2], -1);
  // Others are not sent inspections unless they ask, and a bad request is an error.
  Client other(server_->port());
  EXPECT_TRUE(other.until({"\"type\":\"inspect\""}, 200).empty());
  other.ws.write(asio::buffer(std::string(R"({"type":"inspect","actor":"Nobody"})")));
  EXPECT_NE(other.until({"\"type\":\"error\""}).find("no such actor"), std::string::npos);
  for (std::string bad : {R"({"type":"explode"})", R"({"type":5})", R"([1,2])", "{", "{}"}) {
    other.ws.write(asio::buffer(bad));
    EXPECT_FALSE(other.until({"\"type\":\"error\""}).empty()) << bad;
  }
  other.ws.write(asio::buffer(std::string(R"({"type":"inspect","actor":7})")));
  EXPECT_FALSE(other.until({"\"type\":\"error\""}).empty());
  // And null stops them.
  client.ws.write(asio::buffer(std::string(R"({"type":"inspect","actor":null})")));
  client.ws.write(asio::buffer(std::string("\"Izzy\" \"Nod\"")));
  EXPECT_FALSE(client.until({"\"type\":\"ok\""}).empty());  // after this, nothing is queued
  EXPECT_TRUE(client.until({"\"type\":\"inspect\""}, 200).empty());
}

TEST_F(Served, TextThatIsNotUtf8ClosesThatClientOnly) {
  {
    Client rude(server_->port());
    beast::error_code error;
    rude.ws.write(asio::buffer(std::string("\x01\xff\xfe")), error);
    for (int i = 0; i < 100000 && !error; ++i) {
      rude.buffer.consume(rude.buffer.size());
      rude.ws.read(rude.buffer, error);
    }
    EXPECT_TRUE(error);  // a protocol error: the WebSocket closes
  }
  Client polite(server_->port());
  bool binary = false;
  EXPECT_NE(polite.next(&binary).find("\"hello\""), std::string::npos);
}

TEST_F(Served, ATooLongMessageClosesThatClientOnly) {
  {
    Client greedy(server_->port());
    beast::error_code error;
    greedy.ws.write(asio::buffer(std::string(100000, 'x')), error);
    for (int i = 0; i < 100000 && !error; ++i) {
      greedy.buffer.consume(greedy.buffer.size());
      greedy.ws.read(greedy.buffer, error);
    }
    EXPECT_TRUE(error);  // closed
  }
  Client polite(server_->port());
  bool binary = false;
  EXPECT_NE(polite.next(&binary).find("\"hello\""), std::string::npos);
}

}  // namespace
}  // namespace improv::server
