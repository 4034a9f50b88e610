#pragma once
// `improv serve`'s live reload (docs/ARCHITECTURE.md, "Live reload"): when a file of the scene
// is saved, the scene is loaded again. With errors, the stage goes on unchanged and every page
// shows them (the viewer server's scene.errors) until they are fixed; without, a stage of the
// new scene takes over the running one (world::Stage::take_over) between two ticks.

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "base/source.h"
#include "lang/scene.h"
#include "server/file_watcher.h"
#include "server/viewer_server.h"
#include "world/live_stage.h"
#include "world/stage.h"

namespace improv::apps {

// A scene as loaded, with its files and its stage: what a reload replaces.
struct LoadedStage {
  std::unique_ptr<SourceSet> sources;
  std::unique_ptr<lang::Scene> scene;
  std::unique_ptr<world::Stage> stage;
};

class LiveReload {
 public:
  // Reloads `files` (the command line's) for `live`, which runs `first`'s stage; `options` are
  // the stage's; `server` (may be null) shows the errors; what happens is said on `say`.
  LiveReload(world::LiveStage& live, std::vector<std::string> files, LoadedStage first,
             world::StageOptions options, server::ViewerServer* server, int max_errors,
             std::FILE* say);
  ~LiveReload();

  // Watches every file the scene was loaded from; false, with the reason on standard error,
  // when it cannot.
  bool watch();
  // Loads the files again now (on the stage's thread): true when the new scene took over.
  bool reload();

 private:
  std::vector<std::string> watched(const SourceSet& sources) const;

  world::LiveStage& live_;
  std::vector<std::string> files_;
  LoadedStage now_;
  world::StageOptions options_;
  server::ViewerServer* server_;
  int max_errors_;
  std::FILE* say_;
  server::FileWatcher watcher_;
  std::vector<std::string> watching_;
};

}  // namespace improv::apps
