#pragma once
// A real nats-server for the network tests, on 127.0.0.1 and a free port, with JetStream and a
// store folder of its own: `nats-server -a 127.0.0.1 -p PORT -js -sd DIR [-c CONFIG]` (or, given
// JetStream::off, without `-js -sd DIR`: a leaf node that leaves JetStream to its hub). Every wait
// is bounded: starting throws std::runtime_error (with the server's log) when it is not ready
// within seconds, stopping ends in SIGKILL. The destructor stops it and removes its folder.
//
// NATS_SERVER_BINARY (a compile definition) is the server's path.

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace improv::net::testing {

enum class JetStream { on, off };

class NatsServer {
 public:
  // Starts a server; `config`, when given, is the text of its config file (an `authorization`
  // block, say); the command line's address, port and store come on top of it.
  explicit NatsServer(std::string config = {}, JetStream jetstream = JetStream::on)
      : config_(std::move(config)), jetstream_(jetstream) {
    char pattern[] = "/tmp/improv-nats-XXXXXX";
    if (mkdtemp(pattern) == nullptr) throw std::runtime_error("cannot make a folder in /tmp");
    folder_ = pattern;
    if (!config_.empty()) std::ofstream(folder_ / "server.conf") << config_;
    // A port free a moment ago may be taken by the time the server binds it: try a few.
    for (int attempt = 0; attempt < 5; ++attempt) {
      port_ = free_port();
      if (launch()) return;
    }
    std::string log = this->log();
    std::filesystem::remove_all(folder_);
    throw std::runtime_error("nats-server did not start:\n" + log);
  }

  ~NatsServer() {
    stop();
    std::error_code ignored;
    std::filesystem::remove_all(folder_, ignored);
  }

  NatsServer(const NatsServer&) = delete;
  NatsServer& operator=(const NatsServer&) = delete;

  std::uint16_t port() const { return port_; }
  std::string url() const { return "nats://127.0.0.1:" + std::to_string(port_); }
  std::filesystem::path store() const { return folder_ / "store"; }
  bool running() const { return pid_ > 0; }

  // Ends the server at once (SIGKILL), as a crash would.
  void kill() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
    pid_ = -1;
  }

  // SIGTERM, then SIGKILL when it has not exited within `bound`.
  void stop(std::chrono::milliseconds bound = std::chrono::seconds(3)) {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGTERM);
    auto deadline = std::chrono::steady_clock::now() + bound;
    while (std::chrono::steady_clock::now() < deadline) {
      if (waitpid(pid_, nullptr, WNOHANG) == pid_) {
        pid_ = -1;
        return;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    kill();
  }

  // Starts it again after kill() or stop(), on the same port and store.
  void restart() {
    if (pid_ > 0) return;
    // The port was the server's a moment ago; the new one may need a few tries to bind it.
    for (int attempt = 0; attempt < 20; ++attempt) {
      if (launch()) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    throw std::runtime_error("nats-server did not start again:\n" + log());
  }

  // A loopback port that was free a moment ago (for a config's leafnode or monitoring port).
  static std::uint16_t free_port() {
    int fd = socket(AF_INET, SOCK_STREAM, 0);
    if (fd < 0) throw std::runtime_error("socket() failed");
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    address.sin_port = 0;
    socklen_t length = sizeof address;
    if (bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0 ||
        getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length) != 0) {
      close(fd);
      throw std::runtime_error("cannot find a free port");
    }
    close(fd);
    return ntohs(address.sin_port);
  }

  // Everything the server has written (all its runs).
  std::string log() const {
    std::ifstream in(folder_ / "server.log");
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  }

 private:
  // Starts the process and waits (at most 5 s) until it says it is ready; false, with the
  // process gone, when it exits or is not ready in time.
  bool launch() {
    std::string log_path = (folder_ / "server.log").string();
    std::size_t log_start = log().size();
    std::vector<std::string> args = {NATS_SERVER_BINARY, "-a", "127.0.0.1", "-p",
                                     std::to_string(port_)};
    if (jetstream_ == JetStream::on) {
      args.insert(args.end(), {"-js", "-sd", store().string()});
    }
    if (!config_.empty()) {
      args.push_back("-c");
      args.push_back((folder_ / "server.conf").string());
    }
    std::vector<char*> argv;
    for (auto& arg : args) argv.push_back(arg.data());
    argv.push_back(nullptr);

    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log_path.c_str(),
                                     O_WRONLY | O_CREAT | O_APPEND, 0644);
    posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
    pid_t pid = -1;
    int failed = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (failed != 0) throw std::runtime_error(std::string("cannot run ") + NATS_SERVER_BINARY);
    pid_ = pid;

    auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    while (std::chrono::steady_clock::now() < deadline) {
      if (waitpid(pid_, nullptr, WNOHANG) == pid_) {  // it gave up (the port is taken, say)
        pid_ = -1;
        return false;
      }
      if (log().find("Server is ready", log_start) != std::string::npos) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    kill();
    return false;
  }

  std::string config_;
  JetStream jetstream_ = JetStream::on;
  std::filesystem::path folder_;
  std::uint16_t port_ = 0;
  pid_t pid_ = -1;
};

}  // namespace improv::net::testing
