#pragma once
// The traces the network tests' `improv serve --trace` processes write (docs/TRACE.md): where
// to put them, reading them back, and what the tests ask of their poses.

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace improv::net::testing {

// A trace file's path in the temporary folder, `name` and this process's id.
inline std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          (name + "-" + std::to_string(getpid()) + ".jsonl"))
      .string();
}

// Every event of the trace at `path` (a killed node's last line, cut short, left out).
inline std::vector<nlohmann::json> read_trace(const std::string& path) {
  std::vector<nlohmann::json> events;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    nlohmann::json e = nlohmann::json::parse(line, nullptr, false);
    if (e.is_object()) events.push_back(std::move(e));
  }
  return events;
}

// The widest gap, in stage seconds, between two successive steps' pose events (a node that
// poses every step at 60 Hz: 1/60).
inline double widest_pose_gap(const std::vector<nlohmann::json>& events) {
  double last = -1, widest = 0;
  for (const nlohmann::json& e : events) {
    if (e["event"] != "pose") continue;
    const double t = e["t"].get<double>();
    if (last >= 0) widest = std::max(widest, t - last);
    last = t;
  }
  return widest;
}

}  // namespace improv::net::testing
