#pragma once
// The viewer server (`improv serve`): an adapter of a live stage (world/live_stage.h) that serves
// it over HTTP (the page in web/) and a WebSocket (`/ws`): poses as compact binary frames,
// behaviour as JSON messages, and directives back from any number of browsers.
// docs/PROTOCOL.md is the protocol. Every WebSocket comes with a token the server issued, whose
// seat (server/access.h) says what it may direct. Nothing a client sends may crash, hang or
// corrupt the stage: a malformed message gets an error message back and changes nothing.

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "base/source.h"
#include "lang/scene.h"
#include "server/scene_editor.h"
#include "world/live_stage.h"

namespace improv::server {

struct ServeOptions {
  std::string host = "127.0.0.1";       // the address to listen on (loopback by default)
  std::uint16_t port = 8080;            // 0: any free port (see ViewerServer::port)
  std::string web_root;                 // the folder of the page (web/)
  std::size_t max_message = 16 * 1024;  // bytes; a longer client message is refused
  const SourceSet* sources = nullptr;   // the scene's files, for the inspector (may be null)
  double inspect_rate = 20;             // inspect messages per second to an inspecting client
  std::vector<std::string> hosts;       // more names requests may give as Host (see Access)
  std::vector<std::string> origins;     // more origins whose pages may connect (see Access)
  std::vector<lang::Id> players;        // actors to issue a player's token for
  // The editor on the page (server/scene_editor.h): the director's page may edit `files` (the
  // command line's scene files) and save them within their folder.
  bool edit = false;
  std::vector<std::string> files;
  lang::MotionReader motion;  // reads the motion files the scene imports, for checks
};

class ViewerServer final : world::LiveStage::Adapter {
 public:
  // Binds the port and plugs into `live` (which must outlive the server): it serves while
  // live.run() runs, and closes every connection when the live stage stops. Throws
  // std::runtime_error when the port cannot be bound: a program cannot go on without it.
  ViewerServer(world::LiveStage& live, ServeOptions options);
  ~ViewerServer() override;

  std::uint16_t port() const;
  // Whether it listens on a loopback address only (so only this machine can connect).
  bool loopback_only() const;

  // The tokens issued at start: the director's, a viewer's, and a player's for each of
  // ServeOptions::players, in that order.
  struct Tokens {
    std::string director, viewer;
    std::vector<std::string> players;
  };
  const Tokens& tokens() const;
  // The page's URL with `token`: http://HOST:PORT/?token=TOKEN.
  std::string url(std::string_view token) const;

  // Live reload (docs/PROTOCOL.md, "scene.errors"), on the stage's thread. The scene's files
  // have errors, rendered as `text` (empty: none): every page shows them until the next reload.
  void show_errors(std::string text);
  // The sources of the scene the next reload brings (for the inspector; must outlive it).
  void reload_sources(const SourceSet* sources);

 private:
  void stepped() override;
  void stopping() override;
  void reloaded(const lang::Renaming& names) override;

  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace improv::server
