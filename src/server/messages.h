#pragma once
// What the clients of the viewer server say to the stage, and what each message gets back
// (docs/PROTOCOL.md): directives, which a client's seat must allow, and requests (`inspect`,
// `seat`). No socket here: the server's sessions and the fuzzer both drive it. Nothing a client
// sends may crash, hang or corrupt the stage, and no reply is longer than a few KB (but the
// editor's, which carry a scene's files and their diagnostics: at most a few MB).

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "base/source.h"
#include "lang/renaming.h"
#include "server/access.h"
#include "server/scene_editor.h"
#include "world/directives.h"
#include "world/stage.h"

namespace improv::server {

// One connected client, as the stage knows it.
struct Client {
  Seat seat;
  lang::Id inspected = lang::kNoId;  // the actor it asked to inspect
  bool seated = false;               // its player's seat came from a `seat` request
};

// A reply's longest text; an error message is cut to fit, with "…".
inline constexpr std::size_t kMaxReply = 4096;

class Messages {
 public:
  // The messages of `stage`'s clients. Directives are compiled by `directives`, the stage's one
  // compiler (against `scene`, the stage's; all three outlive this), which forgets them once the
  // stage has applied them (world/live_stage.h); `sources` (may be null) are the scene's files,
  // for the inspector.
  Messages(world::Stage& stage, lang::Scene& scene, world::DirectiveCompiler& directives,
           const SourceSet* sources);

  // The `hello` a client gets first: the scene, with its role and seat.
  std::string hello(const Client& client) const;
  // The reply to one text message from `client` (JSON: ok, error, inspect or seat; empty for
  // none). A directive it may give applies at the stage's next step.
  std::string handle(Client& client, std::string_view text);
  // The director's page may edit the scene through `editor` (not owned; nullptr: nobody may):
  // the requests `files`, `check` and `apply` (docs/PROTOCOL.md, "Editing").
  void edit_with(const SceneEditor* editor) { editor_ = editor; }

  // `client` has gone: a seat it asked for is free again.
  void leave(Client& client);
  // `client`, of the stage before a reload, is a client of this one: its seat and inspected
  // actor as `names` finds them here (a player whose actor is gone directs nobody).
  void rejoin(Client& client, const lang::Renaming& names);

 private:
  std::string direct(const Client& client, std::string_view text);
  std::string request(Client& client, std::string_view text);
  std::string seat(Client& client, const nlohmann::json& request);
  std::string edit(const Client& client, const nlohmann::json& request);
  // Why `seat` may not give `directive`, or "" when it may.
  std::string refusal(const Seat& seat, const world::Directive& directive) const;

  world::Stage& stage_;
  const lang::Scene& scene_;
  const SourceSet* sources_;
  world::DirectiveCompiler& compiler_;
  nlohmann::json description_;
  std::vector<int> seated_;  // [actor]: clients seated there by a `seat` request
  const SceneEditor* editor_ = nullptr;
};

// `{"type":"error","message":…}` with `message` cut to kMaxReply.
std::string error_message(std::string_view message);

}  // namespace improv::server
