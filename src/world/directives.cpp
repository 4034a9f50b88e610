#include "world/directives.h"

#include <fmt/format.h>

#include "lang/lexer.h"
#include "lang/parser.h"
#include "lang/resolver.h"

namespace improv::world {
namespace {

// Compiles one line's tokens after the time: the actor's name, then commands.
std::optional<Directive> compile_line(std::vector<lang::Token> tokens, double time,
                                      lang::Scene& scene, SourcePos line_start,
                                      Diagnostics& diagnostics) {
  using lang::TokenKind;
  if (tokens.empty()) {
    diagnostics.error(line_start, "expected the actor's name and a command");
    return std::nullopt;
  }
  const lang::Token& who = tokens.front();
  if (who.kind != TokenKind::string &&
      !(who.kind == TokenKind::word && who.keyword == lang::Keyword::none)) {
    diagnostics.error(who.pos, "expected the name of the actor to direct");
    return std::nullopt;
  }
  std::string name =
      who.kind == TokenKind::string ? lang::string_value(who) : std::string(who.text);
  Symbol symbol = scene.names.find(name);
  Id actor = kNoId;
  std::vector<std::string_view> known;
  for (Id a = 0; a < scene.actors.size(); ++a) {
    known.push_back(scene.names.text(scene.actors[a].name));
    if (scene.actors[a].name == symbol) actor = a;
  }
  if (actor == kNoId) {
    std::string suggestion = lang::closest_name(name, known);
    diagnostics.error(
        who.pos, suggestion.empty()
                     ? fmt::format("unknown actor \"{}\"", name)
                     : fmt::format("unknown actor \"{}\"; did you mean \"{}\"?", name, suggestion));
    return std::nullopt;
  }
  tokens.erase(tokens.begin());
  if (tokens.empty()) {
    diagnostics.error(who.pos, "expected a command after the actor's name");
    return std::nullopt;
  }
  lang::Token end;
  end.kind = TokenKind::end;
  end.pos = tokens.back().pos;
  end.pos.column += static_cast<std::uint32_t>(tokens.back().text.size());
  tokens.push_back(end);
  int errors = diagnostics.error_count();
  auto commands = lang::parse_commands(tokens, diagnostics);
  if (diagnostics.error_count() != errors) return std::nullopt;
  for (const auto& command : commands) {
    if (command->kind == lang::ast::CommandKind::hold ||
        command->kind == lang::ast::CommandKind::repeat) {
      diagnostics.error(
          command->pos,
          "wait, continue and repeat belong inside a script; a directive runs at once");
    }
  }
  if (diagnostics.error_count() != errors) return std::nullopt;
  auto clause = lang::resolve_commands(scene, commands, diagnostics);
  if (!clause) return std::nullopt;
  return Directive{time, actor, *clause};
}

}  // namespace

std::optional<std::vector<Directive>> parse_directives(const std::string& path, std::string text,
                                                       lang::Scene& scene, SourceSet& sources,
                                                       Diagnostics& diagnostics) {
  std::uint32_t id = sources.add(path, std::move(text));
  int errors = diagnostics.error_count();
  std::vector<lang::Token> tokens = lang::lex(sources.file(id), id, diagnostics);
  std::vector<Directive> directives;
  std::size_t i = 0;
  while (tokens[i].kind != lang::TokenKind::end) {
    std::uint32_t line = tokens[i].pos.line;
    std::size_t end = i;
    while (tokens[end].kind != lang::TokenKind::end && tokens[end].pos.line == line) ++end;
    std::vector<lang::Token> line_tokens(tokens.begin() + static_cast<std::ptrdiff_t>(i),
                                         tokens.begin() + static_cast<std::ptrdiff_t>(end));
    i = end;
    const lang::Token& first = line_tokens.front();
    if (first.kind != lang::TokenKind::number) {
      diagnostics.error(
          first.pos, "a directive starts with its time in seconds, as in: 2.5 Otto \"Wave_left\"");
      continue;
    }
    double time = first.number;
    line_tokens.erase(line_tokens.begin());
    if (auto directive =
            compile_line(std::move(line_tokens), time, scene, first.pos, diagnostics)) {
      directives.push_back(*directive);
    }
  }
  if (diagnostics.error_count() != errors) return std::nullopt;
  return directives;
}

std::optional<Directive> parse_directive_line(std::string line, double time, lang::Scene& scene,
                                              SourceSet& sources, Diagnostics& diagnostics) {
  std::uint32_t id = sources.add("<directive>", std::move(line));
  std::vector<lang::Token> tokens = lang::lex(sources.file(id), id, diagnostics);
  tokens.pop_back();  // the end token; compile_line adds its own
  return compile_line(std::move(tokens), time, scene, SourcePos{id, 1, 1}, diagnostics);
}

std::optional<Directive> DirectiveCompiler::compile(std::string line, double time,
                                                    SourceSet& sources, Diagnostics& diagnostics) {
  last_ = scene_.extent();
  const int errors = diagnostics.error_count();
  auto directive = parse_directive_line(std::move(line), time, scene_, sources, diagnostics);
  last_name_bytes_ = 0;
  for (std::uint32_t id = last_.names; id < scene_.names.size(); ++id) {
    last_name_bytes_ += scene_.names.text(Symbol{id}).size();
  }
  if (directive && new_name_bytes_ + last_name_bytes_ > kMaxNewNameBytes) {
    diagnostics.error({}, fmt::format("this directive names what the scene does not, and the "
                                      "stage has learned {} MiB of such names already; use the "
                                      "scene's names",
                                      kMaxNewNameBytes >> 20));
  }
  if (!directive || diagnostics.error_count() != errors) {
    scene_.truncate(last_);  // nothing of it stays
    scene_.truncate_names(last_);
    last_name_bytes_ = 0;
    return std::nullopt;
  }
  new_name_bytes_ += last_name_bytes_;
  return directive;
}

void DirectiveCompiler::withdraw() {
  scene_.truncate(last_);
  scene_.truncate_names(last_);
  new_name_bytes_ -= last_name_bytes_;
  last_name_bytes_ = 0;
}

std::string player_refusal(const lang::Scene& scene, Id actor, const Directive& directive) {
  const std::string& mine = scene.names.text(scene.actors[actor].name);
  if (directive.actor != actor) {
    return fmt::format("you play \"{}\": you may direct \"{}\" only", mine, mine);
  }
  for (std::uint32_t i = 0; i < directive.clause.count; ++i) {
    const lang::Command& c = scene.commands[directive.clause.first + i];
    if (std::holds_alternative<lang::Command::Cue>(c.what)) {
      return fmt::format("you play \"{}\": a player's directive cues nobody", mine);
    }
    const auto* set = std::get_if<lang::Command::Set>(&c.what);
    if (set && set->property && set->property->owner.kind != lang::SubjectKind::me) {
      return fmt::format("you play \"{}\": a player sets only its own properties (set my …)", mine);
    }
  }
  return "";
}

}  // namespace improv::world
