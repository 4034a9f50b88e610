#pragma once
// Saving a scene file as editors do — a new file renamed over the old one — for the tests of
// live reload (one node's, and a stage's on NATS).

#include <filesystem>
#include <fstream>
#include <string>

namespace improv::testing {

inline void save_as_editors_do(const std::filesystem::path& path, const std::string& text) {
  const std::filesystem::path temporary = path.string() + ".new";
  std::ofstream(temporary) << text;
  std::filesystem::rename(temporary, path);
}

}  // namespace improv::testing
