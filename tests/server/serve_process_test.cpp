// `improv serve` as a process, as an operator runs it: under a small open-file limit, stopped by
// SIGTERM while a scene loops, and sent directive after directive for a long time.

#include "serve_process.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <thread>
#include <vector>

#include "clients.h"

namespace improv::server {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::string example(const std::string& file) {
  return (fs::path(IMPROV_SOURCE_DIR) / "examples" / file).string();
}

// A raw connection that says nothing and holds a file descriptor of the server.
int idle_connection(std::uint16_t port) {
  int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(port);
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0) {
    close(fd);
    return -1;
  }
  return fd;
}

TEST(ServeProcess, AcceptsAgainOnceConnectionsPastTheOpenFileLimitHaveClosed) {
  ServeProcess server(example("joke.improv"), {"prlimit", "--nofile=64:64"});
  ASSERT_NE(server.port(), 0) << "improv serve printed no URL";
  // Far more connections than it has file descriptors: its accepts fail (EMFILE) for a while.
  std::vector<int> idle;
  for (int i = 0; i < 150; ++i) idle.push_back(idle_connection(server.port()));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  for (int fd : idle) {
    if (fd >= 0) close(fd);
  }
  // Once they have gone (the server times idle ones out, or sees them close), it serves again.
  unsigned status = 0;
  std::string page;
  auto end = Clock::now() + std::chrono::seconds(20);
  while (status != 200 && Clock::now() < end) {
    try {
      page = http_get(server.port(), "/", &status);
    } catch (const std::exception&) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  }
  ASSERT_EQ(status, 200u);
  EXPECT_NE(page.find("<html"), std::string::npos);
  PageClient client(server.port(), server.token());
  bool binary = false;
  EXPECT_NE(client.next(&binary).find("\"hello\""), std::string::npos);
  EXPECT_TRUE(server.stops_within(1.0));
}

TEST(ServeProcess, AScriptThatCuesItselfForeverFreezesNobodyAndSigtermStopsIt) {
  fs::path scene = fs::temp_directory_path() / ("improv-self-cue-" + std::to_string(getpid()));
  std::ofstream(scene) << "define SCRIPT \"s\" { { cue me to \"s\" } { repeat } }\n"
                          "define SCRIPT \"idle\" { { wait 1 second } { repeat } }\n"
                          "define GROUP \"G\" of scripts { \"idle\" \"s\" }\n"
                          "define ACTOR \"Z\" { }\n";
  ServeProcess server(scene.string());
  ASSERT_NE(server.port(), 0) << "improv serve printed no URL";
  PageClient director(server.port(), server.token());
  director.ws.write(asio::buffer(std::string(R"("Z" "s")")));
  EXPECT_FALSE(director.until({"\"type\":\"ok\""}).empty());
  EXPECT_FALSE(director.until({"\"event\":\"warning\"", "without waiting"}).empty());
  // HTTP and the stage's steps go on.
  unsigned status = 0;
  http_get(server.port(), "/", &status);
  EXPECT_EQ(status, 200u);
  PageClient watcher(server.port(), server.token());
  auto end = Clock::now() + std::chrono::seconds(1);
  int frames = 0;
  while (Clock::now() < end) {
    bool binary = false;
    watcher.next(&binary);
    frames += binary;
  }
  EXPECT_GT(frames, 20);
  EXPECT_TRUE(server.stops_within(1.0));
  fs::remove(scene);
}

TEST(ServeProcess, AHundredThousandDirectivesLeaveItsMemoryFlat) {
  ServeProcess server(example("joke.improv"));
  ASSERT_NE(server.port(), 0) << "improv serve printed no URL";
  PageClient director(server.port(), server.token());
  // Sends `count` directives in rounds, reading each round's replies before the next.
  auto direct = [&](int count) {
    const std::string directives[] = {R"("Otto" set my "mood" to .5)", R"("Elli" "Nod")",
                                      R"("Izzy" choose from { "Nod" "Shrug" })",
                                      R"("Otto" set my "hunch" to my "mood" + 1)"};
    for (int sent = 0; sent < count;) {
      int round = std::min(500, count - sent);
      for (int i = 0; i < round; ++i) {
        director.ws.write(asio::buffer(directives[(sent + i) % 4]));
      }
      for (int oks = 0; oks < round;) {
        bool binary = false;
        std::string m = director.next(&binary);
        oks += !binary && (m.find("\"type\":\"ok\"") != std::string::npos ||
                           m.find("\"type\":\"error\"") != std::string::npos);
      }
      sent += round;
    }
  };
  direct(10000);  // the server's buffers reach their working size
  long before = server.resident_kb();
  direct(90000);
  long after = server.resident_kb();
  ASSERT_GT(before, 0);
  // 1.3 KB a directive kept would be 117 MB; a flat server stays within a few MB.
  EXPECT_LT(after - before, 8 * 1024) << before << " KB, then " << after << " KB";
  EXPECT_TRUE(server.stops_within(1.0));
}

}  // namespace
}  // namespace improv::server
