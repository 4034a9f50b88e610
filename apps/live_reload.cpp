#include "live_reload.h"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>

#include "io/motion_files.h"
#include "lang/aliasing.h"
#include "lang/loader.h"
#include "lang/renaming.h"
#include "report.h"

namespace improv::apps {

LiveReload::LiveReload(world::LiveStage& live, std::vector<std::string> files, LoadedStage first,
                       world::StageOptions options, server::ViewerServer* server, int max_errors,
                       std::FILE* say)
    : live_(live),
      files_(std::move(files)),
      now_(std::move(first)),
      options_(std::move(options)),
      server_(server),
      max_errors_(max_errors),
      say_(say),
      watcher_(live.io(), [this] { reload(); }) {}

LiveReload::~LiveReload() { watcher_.close(); }

std::vector<std::string> LiveReload::watched(const SourceSet& sources) const {
  std::vector<std::string> paths;
  for (std::uint32_t i = 0; i < sources.size(); ++i) {
    const std::string& path = sources.file(i).path();
    std::error_code error;
    if (std::filesystem::is_regular_file(path, error)) paths.push_back(path);  // not the prelude
  }
  for (const std::string& file : files_) {
    if (std::find(paths.begin(), paths.end(), file) == paths.end()) paths.push_back(file);
  }
  return paths;
}

bool LiveReload::watch() {
  watching_ = watched(*now_.sources);
  std::string error;
  if (watcher_.watch(watching_, &error)) return true;
  fmt::print(stderr, "warning: live reload cannot watch {}\n", error);
  return false;
}

bool LiveReload::reload() {
  LoadedStage next;
  next.sources = std::make_unique<SourceSet>();
  Diagnostics diagnostics;
  io::MotionFiles motion(*next.sources);  // what the scene's actions import
  auto scene = lang::load_scene(files_, *next.sources, diagnostics, nullptr, &motion);
  if (scene) lang::warn_signals_faster_than_steps(*scene, live_.stage().rate(), diagnostics);
  // A file the broken scene brought in (an include being written) is watched too.
  std::vector<std::string> paths = watched(*next.sources);
  for (const std::string& path : watching_) {
    if (std::find(paths.begin(), paths.end(), path) == paths.end()) paths.push_back(path);
  }
  const std::string report = diagnostics.render(*next.sources, render_limits(max_errors_));
  if (!scene || diagnostics.has_errors()) {
    fmt::print(stderr,
               "{}{} error{} in the saved files: the stage goes on with the scene as it was\n",
               report, diagnostics.error_count(), diagnostics.error_count() == 1 ? "" : "s");
    if (server_) server_->show_errors(report);
    if (paths != watching_) {
      watching_ = std::move(paths);
      watcher_.watch(watching_, nullptr);
    }
    return false;
  }
  std::fputs(report.c_str(), stderr);  // its warnings
  next.scene = std::make_unique<lang::Scene>(std::move(*scene));
  next.stage = std::make_unique<world::Stage>(*next.scene, options_);
  const lang::Renaming names(*now_.scene, *next.scene);
  next.stage->take_over(*now_.stage, names);
  if (server_) server_->reload_sources(next.sources.get());
  live_.replace(*next.stage, *next.scene, names);
  std::string changes;
  for (const auto& d : names.added()) changes += fmt::format(", added {} \"{}\"", d.kind, d.name);
  for (const auto& d : names.removed()) {
    changes += fmt::format(", removed {} \"{}\"", d.kind, d.name);
  }
  fmt::print(say_, "reloaded {} at {:.2f} s{}\n", files_.front(), next.stage->time(), changes);
  std::fflush(say_);
  now_ = std::move(next);  // the old stage, scene and files go now, with nothing left using them
  watching_ = watched(*now_.sources);
  watcher_.watch(watching_, nullptr);
  return true;
}

}  // namespace improv::apps
