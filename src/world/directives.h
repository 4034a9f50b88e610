#pragma once
// Directives: what a user or an outside program tells actors, as lines `TIME ACTOR COMMAND`
// where COMMAND is any clause command of the language run as that actor:
//   2.5 Otto "Wave_left"
//   3 Otto set my "mood" to .3
//   4 Izzy do "Tell Joke"
// The paper's outside programs send the same thing without a time ("Gregor Sit").

#include <optional>
#include <string>
#include <vector>

#include "base/diagnostics.h"
#include "lang/scene.h"
#include "world/stage.h"

namespace improv::world {

// Parses a directives file's text (registered in `sources` as `path`) and compiles its commands
// against `scene` (appending them to scene.commands). Every line's errors are reported with its
// line and column; nothing is returned when there was one.
std::optional<std::vector<Directive>> parse_directives(const std::string& path, std::string text,
                                                       lang::Scene& scene, SourceSet& sources,
                                                       Diagnostics& diagnostics);

// One directive without a time (`Otto "Wave_left"`, `"Otto" set my "mood" to .3`), as the web
// page and outside programs send it; `time` is when it applies.
std::optional<Directive> parse_directive_line(std::string line, double time, lang::Scene& scene,
                                              SourceSet& sources, Diagnostics& diagnostics);

// Why a player of `actor` may not give `directive` (docs/PROTOCOL.md, "Roles": a player directs
// its own actor only, cues nobody and sets only its own properties), or "" when it may. The
// page's player seats and the NATS subject improv.<stage>.direct.<actor> (docs/NETWORK.md) both
// hold their directives to this rule.
std::string player_refusal(const lang::Scene& scene, Id actor, const Directive& directive);

// The directives of a long-running stage (a page's, an outside program's), compiled one line at
// a time without growing the scene for good: each one's commands go at the end of the scene's
// compiled lists, and forget() takes them all back once the stage has applied them. A directive
// that fails to compile, or is withdrawn before it runs, leaves nothing at all. The names that
// applied directives bring (a new `say` text, a new property) stay, since the stage may hold
// them; past kMaxNewNameBytes of them, directives that bring more are refused.
// Where a directive goes whose actor's mind runs on another node: an adapter that knows the
// network sends it there (the page of any node directs every actor).
class DirectiveForwarder {
 public:
  virtual ~DirectiveForwarder() = default;
  // Sends directive `line` to the node that runs `actor`'s mind; `player`: under a player's
  // rules. From the stage's thread; the answer comes back, if it is a refusal, as a warning.
  virtual void forward(const std::string& line, Id actor, bool player) = 0;
};

class DirectiveCompiler {
 public:
  static constexpr std::size_t kMaxNewNameBytes = 16 << 20;

  explicit DirectiveCompiler(lang::Scene& scene) : scene_(scene), base_(scene.extent()) {}

  // As parse_directive_line: the line's commands, appended to the scene's compiled lists.
  std::optional<Directive> compile(std::string line, double time, SourceSet& sources,
                                   Diagnostics& diagnostics);
  // Takes back the directive compile() just returned: it will not be given to the stage.
  void withdraw();
  // Call when the stage has applied every directive compiled here (!Stage::directing()).
  void forget() { scene_.truncate(base_); }

  // Where directives to minds that run elsewhere go (nullptr: none; not owned).
  void forward_with(DirectiveForwarder* forwarder) { forwarder_ = forwarder; }
  DirectiveForwarder* forwarder() const { return forwarder_; }

 private:
  DirectiveForwarder* forwarder_ = nullptr;
  lang::Scene& scene_;
  lang::Scene::Extent base_;         // the scene as loaded
  lang::Scene::Extent last_;         // the scene before the last compile()
  std::size_t new_name_bytes_ = 0;   // of names that directives brought and that stay
  std::size_t last_name_bytes_ = 0;  // of those, the last compile()'s
};

}  // namespace improv::world
