#pragma once
// `improv serve`'s live reload (docs/ARCHITECTURE.md, "Live reload"): when a file of the scene
// is saved, the scene is loaded again. With errors, the stage goes on unchanged and every page
// shows them (the viewer server's scene.errors) until they are fixed; without, a stage of the
// new scene takes over the running one (world::Stage::take_over) between two ticks.
//
// On a stage on NATS (docs/NETWORK.md, the `scene` key) a node does not take its own files
// over: it publishes them, for a step half a second ahead, and every node — itself too —
// loads what was published (follow()) and takes it over just before that step.

#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "base/source.h"
#include "lang/loader.h"
#include "lang/scene.h"
#include "net/published_scene.h"
#include "net/stage_node.h"
#include "server/file_watcher.h"
#include "server/viewer_server.h"
#include "world/live_stage.h"
#include "world/stage.h"

namespace improv::apps {

// A scene as loaded, with its files and its stage: what a reload replaces.
struct LoadedStage {
  std::unique_ptr<SourceSet> sources;
  lang::LoadedFiles files;  // as parsed: what the next reload compares (Renaming::note_changes)
  std::unique_ptr<lang::Scene> scene;
  std::unique_ptr<world::Stage> stage;
};

// The scene `published` holds, loaded from its text alone, its files placed in the folder of
// `first` (this node's first scene file); its warnings or, when it does not load or its digest
// is not `published.scene`, its errors (at most `max_errors` a file) are written to `report`.
std::optional<LoadedStage> load_published(const net::PublishedScene& published,
                                          const std::string& first, int max_errors,
                                          std::string& report);

class LiveReload {
 public:
  // How far ahead of the stage a published scene takes over, in seconds: time for every node to
  // hear of it and load it.
  static constexpr double kNetworkLead = 0.5;

  // Reloads `files` (the command line's) for `live`, which runs `first`'s stage; `options` are
  // the stage's; `server` (may be null) shows the errors; what happens is said on `say`. With
  // `node` (may be null), the stage is on NATS: a reload is published there, and scenes
  // published by any node are followed.
  LiveReload(world::LiveStage& live, std::vector<std::string> files, LoadedStage first,
             world::StageOptions options, server::ViewerServer* server, int max_errors,
             std::FILE* say, net::StageNode* node = nullptr);
  ~LiveReload();

  // Watches every file the scene was loaded from; false, with the reason on standard error,
  // when it cannot.
  bool watch();
  // Loads the files again now (on the stage's thread): true when the new scene took over, or,
  // on NATS, was published.
  bool reload();
  // On NATS (BodyNode::Reload): the stage runs `published` from `record`'s step on; true when
  // it loaded here and will take over then.
  bool follow(const net::StageRecord& record, const std::optional<net::PublishedScene>& published);

 private:
  std::vector<std::string> watched(const SourceSet& sources) const;
  // `next` takes the running stage over, now.
  void take_over(LoadedStage next);
  // A reload that cannot go on: said on standard error and on every page.
  void refuse(const std::string& report);

  world::LiveStage& live_;
  std::vector<std::string> files_;
  LoadedStage now_;
  std::optional<LoadedStage> due_;  // follow()'s, until its step
  world::StageOptions options_;
  server::ViewerServer* server_;
  int max_errors_;
  std::FILE* say_;
  net::StageNode* node_;
  server::FileWatcher watcher_;
  bool watching_files_ = false;
  std::vector<std::string> watching_;
};

}  // namespace improv::apps
