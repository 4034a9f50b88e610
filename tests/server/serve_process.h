#pragma once
// `improv serve` as a process for the tests, with the page: its port and director's token.

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <fstream>
#include <regex>
#include <string>
#include <thread>
#include <vector>

namespace improv::server {

// `improv serve SCENE --port 0 ARGS…`, started under `prefix` (e.g. prlimit), killed when it
// goes; the port and the director's token from the URL it prints.
class ServeProcess {
 public:
  explicit ServeProcess(const std::string& scene, std::vector<std::string> prefix = {},
                        const std::vector<std::string>& args_after = {}) {
    int out[2];
    if (pipe(out) != 0) return;
    std::vector<std::string> args = std::move(prefix);
    for (std::string a : {std::string(IMPROV_BINARY), std::string("serve"), scene,
                          std::string("--port"), std::string("0")}) {
      args.push_back(a);
    }
    args.insert(args.end(), args_after.begin(), args_after.end());
    pid_ = fork();
    if (pid_ == 0) {
      dup2(out[1], 1);
      close(out[0]);
      close(out[1]);
      std::vector<char*> argv;
      for (std::string& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      execvp(argv[0], argv.data());
      _exit(127);
    }
    close(out[1]);
    // The first line: "Improv is serving SCENE at http://127.0.0.1:PORT/?token=T (...)".
    std::string printed;
    auto end = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    std::smatch found;
    static const std::regex url(R"(http://127\.0\.0\.1:(\d+)/\?token=([0-9a-f]+))");
    while (std::chrono::steady_clock::now() < end && !std::regex_search(printed, found, url)) {
      pollfd p{out[0], POLLIN, 0};
      if (poll(&p, 1, 100) <= 0) continue;
      char chunk[512];
      ssize_t n = read(out[0], chunk, sizeof chunk);
      if (n <= 0) break;
      printed.append(chunk, static_cast<std::size_t>(n));
    }
    close(out[0]);
    if (found.size() == 3) {
      port_ = static_cast<std::uint16_t>(std::stoi(found[1]));
      token_ = found[2];
    }
  }
  ~ServeProcess() {
    if (pid_ > 0 && !exited_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }

  std::uint16_t port() const { return port_; }
  const std::string& token() const { return token_; }

  // SIGTERM; whether it then exits within `seconds`.
  bool stops_within(double seconds) {
    kill(pid_, SIGTERM);
    auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < end) {
      if (waitpid(pid_, nullptr, WNOHANG) == pid_) return exited_ = true;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
  }

  // Its resident memory, in KB.
  long resident_kb() const {
    std::ifstream status("/proc/" + std::to_string(pid_) + "/status");
    std::string line;
    while (std::getline(status, line)) {
      if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
    }
    return -1;
  }

 private:
  pid_t pid_ = -1;
  bool exited_ = false;
  std::uint16_t port_ = 0;
  std::string token_;
};

}  // namespace improv::server
