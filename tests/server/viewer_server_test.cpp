// The viewer server as a browser uses it: the page over HTTP, the scene, poses and events over
// the WebSocket, directives back; a malformed message gets an error and the stage goes on.

// Boost 1.74's asio uses std::exchange without including <utility> under C++20.
#include <utility>
// clang-format off
#include "server/viewer_server.h"
// clang-format on

#include <gtest/gtest.h>
#include <unistd.h>

#include <boost/asio.hpp>
#include <boost/beast.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "clients.h"
#include "lang/loader.h"

namespace improv::server {
namespace {

// A real server on a free loopback port, in its own thread, for the length of a test.
class Served : public ::testing::Test {
 protected:
  void SetUp() override { serve(example("joke.improv"), source("web")); }
  // Serves `scene` (a file) with the page in `web_root`, and a player's token for Otto when
  // the scene has him.
  void serve(const std::string& scene, const std::string& web_root,
             std::vector<bool> minds_here = {}) {
    stop();
    sources_ = SourceSet{};
    diagnostics_ = Diagnostics{};
    scene_ = lang::load_scene({scene}, sources_, diagnostics_);
    ASSERT_TRUE(scene_) << diagnostics_.render(sources_);
    ServeOptions options;
    options.port = 0;
    options.web_root = web_root;
    options.sources = &sources_;
    for (lang::Id a = 0; a < scene_->actors.size(); ++a) {
      if (scene_->names.text(scene_->actors[a].name) == "Otto") options.players.push_back(a);
    }
    stage_ = std::make_unique<world::Stage>(*scene_,
                                            world::StageOptions{60, 0, true, nullptr, minds_here});
    live_ = std::make_unique<world::LiveStage>(*stage_, *scene_);
    server_ = std::make_unique<ViewerServer>(*live_, options);
    thread_ = std::thread([this] { live_->run(); });
  }
  void stop() {
    if (live_) live_->stop();
    if (thread_.joinable()) thread_.join();
    server_.reset();
    live_.reset();
    stage_.reset();
  }
  static std::string source(const std::string& path) {
    return (std::filesystem::path(IMPROV_SOURCE_DIR) / path).string();
  }
  static std::string example(const std::string& file) { return source("examples/" + file); }

  void TearDown() override { stop(); }

  std::string get(const std::string& target, unsigned* status, std::string host = "127.0.0.1") {
    return http_get(server_->port(), target, status, host);
  }
  const ViewerServer::Tokens& tokens() const { return server_->tokens(); }

  using Client = PageClient;

  SourceSet sources_;
  Diagnostics diagnostics_;
  std::optional<lang::Scene> scene_;
  std::unique_ptr<world::Stage> stage_;
  std::unique_ptr<world::LiveStage> live_;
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
  EXPECT_EQ(status, 404u);
}

TEST_F(Served, AClientGetsTheSceneThenPosesAndEvents) {
  Client client(server_->port(), tokens().director);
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
  EXPECT_EQ(frame.size(), 20u + 3u * (4 + 4 + 16 * 16 * 4 + 4 + 3 * 4));  // SMILE, BLINK, MOUTH
}

TEST_F(Served, ADirectiveFromTheClientShowsUpAsThatSelection) {
  Client client(server_->port(), tokens().director);
  client.ws.write(asio::buffer(std::string("\"Otto\" \"Shrug\"")));
  std::string ok = client.until({"\"type\":\"ok\""});
  EXPECT_FALSE(ok.empty());
  std::string selected =
      client.until({"\"event\":\"action.select\"", "\"actor\":\"Otto\"", "\"action\":\"Shrug\""});
  EXPECT_FALSE(selected.empty());
}

// The page of a node that does not run Otto's mind (a stage on NATS) hands his directives to
// the node that does (net::Forwarder), and says so.
TEST_F(Served, ADirectiveToAMindThatRunsElsewhereIsForwarded) {
  struct Recorder final : world::DirectiveForwarder {
    void forward(const std::string& line, lang::Id actor, bool player) override {
      std::lock_guard lock(mutex);
      lines.push_back(line);
      actors.push_back(actor);
      players.push_back(player);
    }
    std::mutex mutex;
    std::vector<std::string> lines;
    std::vector<lang::Id> actors;
    std::vector<bool> players;
  } recorder;
  serve(example("joke.improv"), source("web"), {true, false, true});  // Otto's mind elsewhere
  live_->post([&] { live_->directives().forward_with(&recorder); });
  Client client(server_->port(), tokens().director);
  client.ws.write(asio::buffer(std::string("\"Otto\" \"Shrug\"")));
  std::string ok = client.until({"\"type\":\"ok\"", "\"forwarded\":true"});
  EXPECT_FALSE(ok.empty());
  client.ws.write(asio::buffer(std::string("\"Izzy\" \"Shrug\"")));  // her mind is here
  EXPECT_FALSE(client.until({"\"event\":\"action.select\"", "\"actor\":\"Izzy\""}).empty());
  live_->stop();
  thread_.join();
  ASSERT_EQ(recorder.lines, std::vector<std::string>{"\"Otto\" \"Shrug\""});
  EXPECT_EQ(scene_->names.text(scene_->actors[recorder.actors[0]].name), "Otto");
  EXPECT_FALSE(recorder.players[0]);  // the director's
  live_->directives().forward_with(nullptr);
}

TEST_F(Served, AMalformedMessageGetsAnErrorAndTheStageGoesOn) {
  Client client(server_->port(), tokens().director);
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
  Client another(server_->port(), tokens().director);
  bool binary = false;
  EXPECT_NE(another.next(&binary).find("\"hello\""), std::string::npos);
  client.ws.binary(false);
  client.ws.write(asio::buffer(std::string("\"Elli\" \"Nod\"")));
  EXPECT_FALSE(client.until({"\"type\":\"ok\""}).empty());
}

TEST_F(Served, AnInspectingClientGetsItsActorsScriptsWeightsPropertiesAndDofs) {
  Client client(server_->port(), tokens().director);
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
  Client other(server_->port(), tokens().director);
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
    Client rude(server_->port(), tokens().director);
    beast::error_code error;
    rude.ws.write(asio::buffer(std::string("\x01\xff\xfe")), error);
    for (int i = 0; i < 100000 && !error; ++i) {
      rude.buffer.consume(rude.buffer.size());
      rude.ws.read(rude.buffer, error);
    }
    EXPECT_TRUE(error);  // a protocol error: the WebSocket closes
  }
  Client polite(server_->port(), tokens().director);
  bool binary = false;
  EXPECT_NE(polite.next(&binary).find("\"hello\""), std::string::npos);
}

TEST_F(Served, ATooLongMessageClosesThatClientOnly) {
  {
    Client greedy(server_->port(), tokens().director);
    beast::error_code error;
    greedy.ws.write(asio::buffer(std::string(100000, 'x')), error);
    for (int i = 0; i < 100000 && !error; ++i) {
      greedy.buffer.consume(greedy.buffer.size());
      greedy.ws.read(greedy.buffer, error);
    }
    EXPECT_TRUE(error);  // closed
  }
  Client polite(server_->port(), tokens().director);
  bool binary = false;
  EXPECT_NE(polite.next(&binary).find("\"hello\""), std::string::npos);
}

// --- what a stranger may not do (issue: "Nothing a page or a stranger sends may read files") ---

TEST_F(Served, NoPathReachesAFileOutsideThePage) {
  for (std::string target : std::vector<std::string>{
           "//etc/passwd", "/%2F%2Fetc/passwd", "/..%2F..%2Fetc/passwd", "/../../../etc/passwd",
           "/%2e%2e/%2e%2e/etc/passwd", "/.\\./etc/passwd", "/./index.html",
           "//" + source("CMakeLists.txt"), "/node_modules/../../CMakeLists.txt",
           "/.package-lock.json", "/node_modules/.bin/playwright-core"}) {
    unsigned status = 0;
    std::string body = get(target, &status);
    EXPECT_EQ(status, 404u) << target;
    EXPECT_EQ(body.find("root:"), std::string::npos) << target;
  }
  unsigned status = 0;
  get("/index.html?v=1", &status);
  EXPECT_EQ(status, 200u);
  get("/node_modules/three/build/three.module.js", &status);
  EXPECT_EQ(status, 200u);
}

TEST_F(Served, ASymlinkInThePageFolderPointingOutIsNotFollowed) {
  namespace fs = std::filesystem;
  fs::path web = fs::temp_directory_path() / ("improv-web-" + std::to_string(::getpid()));
  fs::remove_all(web);
  fs::create_directories(web);
  std::ofstream(web / "index.html") << "<html>here</html>";
  fs::create_symlink("/etc/passwd", web / "passwd.js");
  fs::create_symlink("/etc", web / "etc");
  fs::create_symlink(web / "index.html", web / "inside.html");  // stays inside: fine
  TearDown();
  serve(example("joke.improv"), web.string());
  unsigned status = 0;
  get("/passwd.js", &status);
  EXPECT_EQ(status, 404u);
  get("/etc/passwd", &status);
  EXPECT_EQ(status, 404u);
  EXPECT_EQ(get("/inside.html", &status), "<html>here</html>");
  EXPECT_EQ(status, 200u);
  fs::remove_all(web);
}

TEST_F(Served, AForeignHostGetsNothing) {
  unsigned status = 0;
  // DNS rebinding: a page of evil.example whose name now points here names itself as Host.
  std::string port = ":" + std::to_string(server_->port());
  for (std::string host : std::vector<std::string>{"evil.example" + port, "evil.example",
                                                   "127.0.0.1.evil.example", ""}) {
    get("/", &status, host);
    EXPECT_EQ(status, 403u) << host;
    get("/scene.json?token=" + tokens().director, &status, host);
    EXPECT_EQ(status, 403u) << host;
  }
  for (std::string host : std::vector<std::string>{"127.0.0.1" + port, "localhost" + port,
                                                   "[::1]" + port, "LOCALHOST"}) {
    get("/", &status, host);
    EXPECT_EQ(status, 200u) << host;
  }
}

TEST_F(Served, ThePageOfAnotherOriginCannotOpenTheSocket) {
  EXPECT_THROW(Client(server_->port(), tokens().director, "http://evil.example"),
               boost::system::system_error);
  EXPECT_THROW(Client(server_->port(), tokens().director, "null"), boost::system::system_error);
  // The page's own origin may.
  Client page(server_->port(), tokens().director,
              "http://127.0.0.1:" + std::to_string(server_->port()));
  bool binary = false;
  EXPECT_NE(page.next(&binary).find("\"hello\""), std::string::npos);
}

TEST_F(Served, WithoutItsTokenAPageGetsNothing) {
  EXPECT_THROW(Client(server_->port(), ""), boost::system::system_error);
  EXPECT_THROW(Client(server_->port(), "0123456789abcdef0123456789abcdef"),
               boost::system::system_error);
  EXPECT_THROW(Client(server_->port(), tokens().director + "0"), boost::system::system_error);
  unsigned status = 0;
  get("/scene.json", &status);
  EXPECT_EQ(status, 403u);
  EXPECT_NE(get("/scene.json?token=" + tokens().viewer, &status).find("\"actors\""),
            std::string::npos);
  EXPECT_EQ(status, 200u);
  // Tokens are random: 128 bits each, all different.
  EXPECT_EQ(tokens().director.size(), 32u);
  EXPECT_NE(tokens().director, tokens().viewer);
  ASSERT_EQ(tokens().players.size(), 1u);
  EXPECT_NE(tokens().players[0], tokens().director);
}

TEST_F(Served, EachTokenDirectsWhatItsSeatAllows) {
  bool binary = false;
  Client director(server_->port(), tokens().director);
  EXPECT_NE(director.next(&binary).find(R"("role":"director")"), std::string::npos);
  director.ws.write(asio::buffer(std::string(R"("Izzy" "Nod")")));
  EXPECT_FALSE(director.until({"\"type\":\"ok\""}).empty());

  Client player(server_->port(), tokens().players[0]);
  std::string hello = player.next(&binary);
  EXPECT_NE(hello.find(R"("role":"player")"), std::string::npos);
  EXPECT_NE(hello.find(R"("seat":"Otto")"), std::string::npos);
  player.ws.write(asio::buffer(std::string(R"("Otto" "Shrug")")));
  EXPECT_FALSE(player.until({"\"type\":\"ok\""}).empty());
  for (std::string other :
       {R"("Izzy" "Nod")", R"("Elli" set my "mood" to 0)",
        R"("Otto" cue everyone to "React To Joke")", R"("Otto" set "mood" of "Izzy" to 0)"}) {
    player.ws.write(asio::buffer(other));
    std::string error = player.until({"\"type\":\"error\""});
    EXPECT_NE(error.find("you play"), std::string::npos) << other << " → " << error;
  }
  player.ws.write(asio::buffer(std::string(R"("Otto" set my "mood" to .9)")));
  EXPECT_FALSE(player.until({"\"type\":\"ok\""}).empty());

  Client viewer(server_->port(), tokens().viewer);
  EXPECT_NE(viewer.next(&binary).find(R"("role":"viewer")"), std::string::npos);
  viewer.ws.write(asio::buffer(std::string(R"("Otto" "Shrug")")));
  EXPECT_NE(viewer.until({"\"type\":\"error\""}).find("directs nobody"), std::string::npos);
  // A viewer may take a free player's seat: Otto is controlled by the user.
  viewer.ws.write(asio::buffer(std::string(R"({"type":"seat"})")));
  EXPECT_NE(viewer.until({"\"type\":\"seat\""}).find(R"("seat":"Otto")"), std::string::npos);
  viewer.ws.write(asio::buffer(std::string(R"("Otto" "Shrug")")));
  EXPECT_FALSE(viewer.until({"\"type\":\"ok\""}).empty());
  viewer.ws.write(asio::buffer(std::string(R"("Izzy" "Nod")")));
  EXPECT_FALSE(viewer.until({"\"type\":\"error\"", "you play"}).empty());
  {
    // While it is taken, a second viewer cannot have it...
    Client second(server_->port(), tokens().viewer);
    second.ws.write(asio::buffer(std::string(R"({"type":"seat"})")));
    EXPECT_FALSE(second.until({"\"type\":\"error\"", "taken"}).empty());
    second.ws.write(asio::buffer(std::string(R"({"type":"seat","actor":"Izzy"})")));
    EXPECT_FALSE(second.until({"\"type\":\"error\"", "no such seat"}).empty());
  }
  viewer.ws.close(websocket::close_code::normal);
  // ...and once the first has gone, it is free again.
  Client third(server_->port(), tokens().viewer);
  for (int i = 0; i < 50; ++i) {
    third.ws.write(asio::buffer(std::string(R"({"type":"seat"})")));
    std::string m = third.until({"\"type\":\""});
    if (m.find("\"type\":\"seat\"") != std::string::npos) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  third.ws.write(asio::buffer(std::string(R"("Otto" "Shrug")")));
  EXPECT_FALSE(third.until({"\"type\":\"ok\""}).empty());
}

TEST_F(Served, AHugeBadDirectiveGetsAShortReplyAndNobodyWaits) {
  Client watcher(server_->port(), tokens().viewer);
  Client sender(server_->port(), tokens().director);
  auto start = std::chrono::steady_clock::now();
  sender.ws.write(asio::buffer(std::string(16000, '@')));
  std::string error = sender.until({"\"type\":\"error\""});
  double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_FALSE(error.empty());
  EXPECT_LE(error.size(), 8192u);  // a few KB, not hundreds of MB
  EXPECT_LT(waited, 2.0);
  sender.ws.write(asio::buffer(R"("Otto" )" + std::string(15000, '"')));
  EXPECT_LE(sender.until({"\"type\":\"error\""}).size(), 8192u);
  sender.ws.write(asio::buffer(R"("Otto" )" + std::string(15000, '{')));
  EXPECT_LE(sender.until({"\"type\":\"error\""}).size(), 8192u);
  // The other page's poses keep coming at the stage's rate (60 a second) meanwhile.
  EXPECT_GT(frames_for(watcher, 1.0), 20);
}

TEST_F(Served, ManyWidgetsCannotLockOutALatePage) {
  // 5,000 buttons from one page: an actor shows at most a few dozen, with a warning.
  Client sender(server_->port(), tokens().director);
  for (int batch = 0; batch < 10; ++batch) {
    for (int i = 0; i < 500; ++i) {
      sender.ws.write(asio::buffer(R"("Otto" show button "b)" + std::to_string(batch * 500 + i) +
                                   R"(" to "Shrug")"));
    }
    // Read what came back, so that this page is not the one that falls behind.
    for (int oks = 0; oks < 500;) {
      bool binary = false;
      std::string m = sender.next(&binary);
      oks += !binary && m.find("\"type\":\"ok\"") != std::string::npos;
    }
  }
  EXPECT_FALSE(sender.until({"\"event\":\"warning\"", "widgets at once"}).empty());
  Client late(server_->port(), tokens().director);
  bool binary = false;
  EXPECT_NE(late.next(&binary).find("\"type\":\"hello\""), std::string::npos);
  auto widgets = nlohmann::json::parse(late.next(&binary));
  EXPECT_EQ(widgets["type"], "widgets");
  EXPECT_GE(widgets["widgets"].size(), 32u);
  EXPECT_LE(widgets["widgets"].size(), 128u);
  EXPECT_EQ(widgets["widgets"][0]["event"], "widget.show");
  EXPECT_GT(frames_for(late, 0.5), 5);  // and the late page is served on
}

TEST_F(Served, ALatePageGetsTheWidgetsInTheOrderTheyWereShown) {
  // ../shared/reports/author-trial/widgets-sorted-by-label.improv: not sorted by label.
  Client sender(server_->port(), tokens().director);
  for (std::string label : {"Wave to Nana", "Mood", "Hands", "Mood"}) {
    sender.ws.write(asio::buffer(R"("Otto" show button ")" + label + R"(" to "Shrug")"));
    EXPECT_FALSE(sender.until({"\"type\":\"ok\""}).empty());
  }
  sender.ws.write(asio::buffer(std::string(R"("Otto" hide "Hands")")));
  EXPECT_FALSE(sender.until({"\"type\":\"ok\""}).empty());
  EXPECT_FALSE(sender.until({"widget.hide", "Hands"}).empty());  // applied at the step
  Client late(server_->port(), tokens().director);
  bool binary = false;
  late.next(&binary);  // hello
  auto widgets = nlohmann::json::parse(late.next(&binary));
  std::vector<std::string> labels;
  for (const auto& w : widgets["widgets"]) {
    if (w["actor"] == "Otto" && w["label"] != "Laugh at the joke" && w["label"] != "Otto's mood") {
      labels.push_back(w["label"]);
    }
  }
  EXPECT_EQ(labels, (std::vector<std::string>{"Wave to Nana", "Mood"}));
}

}  // namespace
}  // namespace improv::server
