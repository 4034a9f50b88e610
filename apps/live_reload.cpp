#include "live_reload.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "io/motion_files.h"
#include "lang/aliasing.h"
#include "lang/loader.h"
#include "lang/renaming.h"
#include "net/stage_record.h"
#include "report.h"

namespace improv::apps {

std::optional<LoadedStage> load_published(const net::PublishedScene& published,
                                          const std::string& first, int max_errors,
                                          std::string& report) {
  std::string root = std::filesystem::path(first).parent_path().string();
  if (root.empty()) root = ".";
  const lang::FileOverlay files = published.overlay(root);
  LoadedStage loaded;
  loaded.sources = std::make_unique<SourceSet>();
  Diagnostics diagnostics;
  io::MotionFiles motion(*loaded.sources, files);
  auto scene = lang::load_scene_from(published.paths(root), files, *loaded.sources, diagnostics,
                                     nullptr, &motion, &loaded.files);
  report = diagnostics.render(*loaded.sources, render_limits(max_errors));
  if (!scene || diagnostics.has_errors()) return std::nullopt;
  if (const std::string digest = net::scene_digest(*loaded.sources); digest != published.scene) {
    report += fmt::format("error: the published files hash to {}, not to {} as the stage says\n",
                          digest, published.scene);
    return std::nullopt;
  }
  loaded.scene = std::make_unique<lang::Scene>(std::move(*scene));
  return loaded;
}

LiveReload::LiveReload(world::LiveStage& live, std::vector<std::string> files, LoadedStage first,
                       world::StageOptions options, server::ViewerServer* server, int max_errors,
                       std::FILE* say, net::StageNode* node)
    : live_(live),
      files_(std::move(files)),
      now_(std::move(first)),
      options_(std::move(options)),
      server_(server),
      max_errors_(max_errors),
      say_(say),
      node_(node),
      watcher_(live.io(), [this] { reload(); }) {
  if (node_) {
    node_->on_reload([this](const net::StageRecord& record,
                            const std::optional<net::PublishedScene>& published) {
      return follow(record, published);
    });
  }
}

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
  watching_files_ = true;
  watching_ = watched(*now_.sources);
  std::string error;
  if (watcher_.watch(watching_, &error)) return true;
  fmt::print(stderr, "warning: live reload cannot watch {}\n", error);
  return false;
}

void LiveReload::refuse(const std::string& report) {
  fmt::print(stderr, "{}", report);
  if (server_) server_->show_errors(report);
}

bool LiveReload::reload() {
  LoadedStage next;
  next.sources = std::make_unique<SourceSet>();
  Diagnostics diagnostics;
  io::MotionFiles motion(*next.sources);  // what the scene's actions import
  auto scene = lang::load_scene(files_, *next.sources, diagnostics, nullptr, &motion, &next.files);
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
  if (!node_) {
    next.stage = std::make_unique<world::Stage>(*next.scene, options_);
    take_over(std::move(next));
    return true;
  }
  // On NATS: published, for every node to take over at the same step.
  net::Result<net::PublishedScene> published = net::PublishedScene::of(*next.sources, files_);
  if (!published) {
    refuse(fmt::format("error: {}\n", published.error().text));
    return false;
  }
  const world::Stage& stage = live_.stage();
  const auto lead = static_cast<std::uint64_t>(std::ceil(kNetworkLead * stage.rate()));
  const std::uint64_t step = stage.steps() + std::max<std::uint64_t>(lead, 1);
  if (net::Status status = node_->publish(*published, step); !status) {
    refuse(fmt::format("error: cannot publish the saved files on the stage {}: {}\n", node_->name(),
                       net::describe(status.error())));
    return false;
  }
  fmt::print(say_, "published {} on the stage {} for step {}\n", files_.front(), node_->name(),
             step);
  std::fflush(say_);
  return true;
}

bool LiveReload::follow(const net::StageRecord& record,
                        const std::optional<net::PublishedScene>& published) {
  if (!published) {
    refuse(
        fmt::format("error: the stage {} was reloaded, but its bucket holds none of the files "
                    "of that scene ({}): this node goes on with the scene as it was\n",
                    node_->name(), record.scene));
    return false;
  }
  std::string report;
  std::optional<LoadedStage> next = load_published(*published, files_.front(), max_errors_, report);
  if (!next) {
    refuse(
        fmt::format("{}error: the scene the stage {} was reloaded with does not load here: "
                    "this node goes on with the scene as it was\n",
                    report, node_->name()));
    return false;
  }
  std::fputs(report.c_str(), stderr);  // its warnings
  // Every mind runs elsewhere until the claims say otherwise: Stage::take_over keeps those that
  // ran here, and the claims take on new actors' (net::Claims::reloaded).
  world::StageOptions options = options_;
  options.minds_here.assign(next->scene->actors.size(), false);
  next->stage = std::make_unique<world::Stage>(*next->scene, options);
  due_ = std::move(next);
  live_.replace_before(record.reloaded, [this] {
    LoadedStage due = std::move(*due_);
    due_.reset();
    take_over(std::move(due));
  });
  return true;
}

void LiveReload::take_over(LoadedStage next) {
  lang::Renaming names(*now_.scene, *next.scene);
  names.note_changes(now_.files, next.files);
  next.stage->take_over(*now_.stage, names);
  if (server_) server_->reload_sources(next.sources.get());
  live_.replace(*next.stage, *next.scene, names);
  std::string changes;
  for (const auto& d : names.added()) changes += fmt::format(", added {} \"{}\"", d.kind, d.name);
  for (const auto& d : names.removed()) {
    changes += fmt::format(", removed {} \"{}\"", d.kind, d.name);
  }
  for (const auto& d : names.changed()) {
    changes += fmt::format(", changed {} \"{}\"", d.kind, d.name);
  }
  fmt::print(say_, "reloaded {} at {:.2f} s{}\n", files_.front(), next.stage->time(), changes);
  std::fflush(say_);
  now_ = std::move(next);  // the old stage, scene and files go now, with nothing left using them
  if (!watching_files_) return;
  watching_ = watched(*now_.sources);
  watcher_.watch(watching_, nullptr);
}

}  // namespace improv::apps
