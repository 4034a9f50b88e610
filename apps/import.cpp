#include "import.h"

#include <fmt/format.h>

#include <filesystem>
#include <map>
#include <string_view>
#include <vector>

#include "io/bvh_reader.h"
#include "lang/joint_names.h"
#include "lang/printer.h"
#include "report.h"

namespace improv::apps {

int import_file(const std::string& path, int max_errors) {
  SourceSet sources;
  Diagnostics diagnostics;
  std::optional<motion::Clip> clip;
  std::string extension = std::filesystem::path(path).extension().string();
  for (char& c : extension) c = static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
  if (extension != ".bvh") {
    fmt::print(stderr, "error: cannot import {}: motion is read from BVH files (.bvh)\n", path);
    return 1;
  }
  clip = io::read_bvh_file(path, {}, sources, diagnostics);
  if (report(diagnostics, sources, max_errors) || !clip) return 1;

  // The part each joint moves by default: the last joint of the file that names it, as the
  // resolver gives it (lang/joint_names.h).
  std::map<std::string_view, std::size_t> joint_of;
  for (std::size_t j = 0; j < clip->joints.size(); ++j) {
    std::string_view part = lang::default_part(clip->joints[j].name);
    if (!part.empty()) joint_of[part] = j;
  }
  std::vector<std::string_view> part_of(clip->joints.size());
  for (const auto& [part, j] : joint_of) part_of[j] = part;

  const double fps = 1 / clip->frame_time;
  fmt::print("{}: {} joint{}, {} frame{} at {:.4g} a second, {:.4g} seconds\n", path,
             clip->joints.size(), clip->joints.size() == 1 ? "" : "s", clip->frame_count,
             clip->frame_count == 1 ? "" : "s", fps, clip->duration());
  std::vector<int> depth(clip->joints.size(), 0);
  std::vector<std::string_view> unmapped;
  for (std::size_t j = 0; j < clip->joints.size(); ++j) {
    const motion::Joint& joint = clip->joints[j];
    if (joint.parent != motion::kNoJoint) depth[j] = depth[joint.parent] + 1;
    if (part_of[j].empty()) unmapped.push_back(joint.name);
    fmt::print(
        "  {:{}}{}{}\n", "", 2 * depth[j], joint.name,
        part_of[j].empty() ? std::string(" (moves no part)") : fmt::format(" → {}", part_of[j]));
  }
  const std::string name = std::filesystem::path(path).stem().string();
  fmt::print("\n-- the path is relative to the scene file that says it\n");
  if (unmapped.empty()) {
    fmt::print("define ACTION {} from {}\n", lang::quoted(name), lang::quoted(path));
    return 0;
  }
  fmt::print("define ACTION {} from {}\n{{\n", lang::quoted(name), lang::quoted(path));
  for (std::string_view joint : unmapped) {
    fmt::print("  -- joint {} is PART\n", lang::quoted(joint));
  }
  fmt::print("}}\n");
  return 0;
}

}  // namespace improv::apps
