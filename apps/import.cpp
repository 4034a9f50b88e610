#include "import.h"

#include <fmt/format.h>

#include <filesystem>
#include <map>
#include <string_view>
#include <vector>

#include "io/motion_files.h"
#include "lang/joint_names.h"
#include "lang/printer.h"
#include "report.h"

namespace improv::apps {
namespace {

// The joints of `clip` as a tree, each with the humanoid part it moves by default (the last
// joint of the file that names a part, as the resolver gives it: lang/joint_names.h), and the
// names of those that move none.
std::vector<std::string_view> print_joints(const motion::Clip& clip) {
  std::map<std::string_view, std::size_t> joint_of;
  for (std::size_t j = 0; j < clip.joints.size(); ++j) {
    std::string_view part = lang::default_part(clip.joints[j].name);
    if (!part.empty()) joint_of[part] = j;
  }
  std::vector<std::string_view> part_of(clip.joints.size());
  for (const auto& [part, j] : joint_of) part_of[j] = part;
  std::vector<int> depth(clip.joints.size(), 0);
  std::vector<std::string_view> unmapped;
  for (std::size_t j = 0; j < clip.joints.size(); ++j) {
    const motion::Joint& joint = clip.joints[j];
    if (joint.parent != motion::kNoJoint) depth[j] = depth[joint.parent] + 1;
    if (part_of[j].empty()) unmapped.push_back(joint.name);
    fmt::print(
        "  {:{}}{}{}\n", "", 2 * depth[j], joint.name,
        part_of[j].empty() ? std::string(" (moves no part)") : fmt::format(" → {}", part_of[j]));
  }
  return unmapped;
}

std::string frames_text(const motion::Clip& clip) {
  return fmt::format("{} frame{} at {:.4g} a second, {:.4g} seconds", clip.frame_count,
                     clip.frame_count == 1 ? "" : "s", 1 / clip.frame_time, clip.duration());
}

}  // namespace

int import_file(const std::string& path, int max_errors) {
  SourceSet sources;
  Diagnostics diagnostics;
  io::MotionFiles files(sources);
  std::shared_ptr<const motion::Imported> imported = files.read(path, {}, diagnostics);
  if (report(diagnostics, sources, max_errors) || !imported) return 1;
  const std::string name = std::filesystem::path(path).stem().string();

  if (!imported->model) {  // a BVH file: one clip
    const motion::Clip& clip = *imported->clips.front();
    fmt::print("{}: {} joint{}, {}\n", path, clip.joints.size(), clip.joints.size() == 1 ? "" : "s",
               frames_text(clip));
    std::vector<std::string_view> unmapped = print_joints(clip);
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

  // A glTF file: its model, then its animations.
  const motion::Model& model = *imported->model;
  fmt::print("{}: a model of {} part{}{}, {} animation{}\n", path, model.parts.size(),
             model.parts.size() == 1 ? "" : "s", model.mesh ? " with a mesh" : "",
             imported->clips.size(), imported->clips.size() == 1 ? "" : "s");
  if (!imported->clips.empty()) {
    print_joints(*imported->clips.front());
  } else {
    for (const motion::Part& part : model.parts) fmt::print("  {}\n", part.name);
  }
  for (const auto& clip : imported->clips) {
    fmt::print("  animation {}: {}\n", lang::quoted(clip->name), frames_text(*clip));
  }
  fmt::print("\n-- the path is relative to the scene file that says it\n");
  fmt::print("define MODEL {} from {}\n", lang::quoted(name), lang::quoted(path));
  for (const auto& clip : imported->clips) {
    fmt::print("define ACTION {} from {} {{ clip {} }}\n", lang::quoted(clip->name),
               lang::quoted(path), lang::quoted(clip->name));
  }
  return 0;
}

}  // namespace improv::apps
