#include "lang/formatter.h"

#include <algorithm>
#include <tuple>
#include <vector>

#include "lang/lexer.h"
#include "lang/parser.h"
#include "lang/printer.h"

namespace improv::lang {
namespace {

struct Comment {
  SourcePos pos;
  std::string_view text;  // from `--` to the end of its line
};

bool is_curly_quote(std::string_view line, std::size_t at) {
  return line.size() - at >= 3 && static_cast<unsigned char>(line[at]) == 0xE2 &&
         static_cast<unsigned char>(line[at + 1]) == 0x80 &&
         (static_cast<unsigned char>(line[at + 2]) == 0x9C ||
          static_cast<unsigned char>(line[at + 2]) == 0x9D);
}

// The comments of `file` (id `id`): `--` outside a quoted name, to the end of the line, as the
// lexer reads them. A quoted name ends at its line's end even when unterminated.
std::vector<Comment> comments(const SourceFile& file, std::uint32_t id) {
  std::vector<Comment> found;
  for (std::uint32_t number = 1; number <= file.line_count(); ++number) {
    std::string_view line = file.line(number);
    bool quoted = false;
    for (std::size_t at = 0; at < line.size(); ++at) {
      if (quoted) {
        if (line[at] == '\\' && at + 1 < line.size()) {
          ++at;
        } else if (line[at] == '"') {
          quoted = false;
        } else if (is_curly_quote(line, at)) {
          quoted = false;
          at += 2;
        }
      } else if (line[at] == '"') {
        quoted = true;
      } else if (is_curly_quote(line, at)) {
        quoted = true;
        at += 2;
      } else if (line[at] == '-' && at + 1 < line.size() && line[at + 1] == '-') {
        std::string_view text = line.substr(at);
        while (!text.empty() && (text.back() == ' ' || text.back() == '\t')) text.remove_suffix(1);
        found.push_back({{id, number, static_cast<std::uint32_t>(at + 1)}, text});
        break;
      }
    }
  }
  return found;
}

// Where each declaration of `file` starts, in the order written.
std::vector<SourcePos> declaration_starts(const ast::File& file) {
  using Kind = ast::File::Kind;
  std::vector<SourcePos> starts;
  for (auto [kind, index] : file.order) {
    switch (kind) {
      case Kind::include:
        starts.push_back(file.includes[index].pos);
        break;
      case Kind::action:
        starts.push_back(file.actions[index].pos);
        break;
      case Kind::script:
        starts.push_back(file.scripts[index].pos);
        break;
      case Kind::group:
        starts.push_back(file.groups[index].pos);
        break;
      case Kind::rule:
        starts.push_back(file.rules[index].pos);
        break;
      case Kind::subset:
        starts.push_back(file.subsets[index].pos);
        break;
      case Kind::actor:
        starts.push_back(file.actors[index].pos);
        break;
      case Kind::place:
        starts.push_back(file.places[index].pos);
        break;
      case Kind::buffer:
        starts.push_back(file.buffers[index].pos);
        break;
      case Kind::model:
        starts.push_back(file.models[index].pos);
        break;
    }
  }
  return starts;
}

bool before(SourcePos a, SourcePos b) {
  return std::tie(a.line, a.column) < std::tie(b.line, b.column);
}

}  // namespace

std::optional<std::string> format_source(std::string path, std::string text, SourceSet& sources,
                                         Diagnostics& diagnostics) {
  const int errors_before = diagnostics.error_count();
  const std::uint32_t id = sources.add(std::move(path), std::move(text));
  const SourceFile& source = sources.file(id);
  std::vector<Token> tokens = lex(source, id, diagnostics);
  ast::File file = parse_file(tokens, id, diagnostics);
  if (diagnostics.error_count() != errors_before) return std::nullopt;

  // Each comment goes before the declaration whose first token follows it (the end: none).
  const std::vector<SourcePos> starts = declaration_starts(file);
  std::vector<std::vector<std::string_view>> leading(starts.size() + 1);
  for (const Comment& comment : comments(source, id)) {
    auto next = std::find_if(tokens.begin(), tokens.end(), [&](const Token& token) {
      return token.kind == TokenKind::end || before(comment.pos, token.pos);
    });
    std::size_t declaration = starts.size();
    if (next->kind != TokenKind::end) {
      auto start = std::find_if(starts.begin(), starts.end(), [&](SourcePos p) {
        return p.line == next->pos.line && p.column == next->pos.column;
      });
      if (start == starts.end()) {
        diagnostics.error(comment.pos,
                          "cannot format this file: this comment is inside a declaration, where "
                          "the canonical text has no place for it (move it before the "
                          "declaration)");
        return std::nullopt;
      }
      declaration = static_cast<std::size_t>(start - starts.begin());
    }
    leading[declaration].push_back(comment.text);
    // A blank line after a comment stays (an empty entry), so a file's header stays apart.
    std::string_view after = source.line(comment.pos.line + 1);
    if (comment.pos.line < source.line_count() &&
        after.find_first_not_of(" \t") == std::string_view::npos)
      leading[declaration].push_back({});
  }

  const std::string printed = print(file);
  // Where the declarations start in the printed text, from parsing it again.
  SourceSet scratch;
  Diagnostics ignored;
  const std::uint32_t printed_id = scratch.add("<printed>", printed);
  ast::File reparsed =
      parse_file(lex(scratch.file(printed_id), printed_id, ignored), printed_id, ignored);
  const std::vector<SourcePos> printed_starts = declaration_starts(reparsed);
  if (ignored.has_errors() || printed_starts.size() != starts.size()) {
    diagnostics.error({id, 1, 1}, "internal: the canonical text of this file does not parse");
    return std::nullopt;
  }

  std::string out;
  const SourceFile& lines = scratch.file(printed_id);
  std::size_t declaration = 0;
  for (std::uint32_t number = 1; number <= lines.line_count(); ++number) {
    while (declaration < printed_starts.size() && printed_starts[declaration].line == number) {
      for (std::string_view comment : leading[declaration]) {
        out += comment;
        out += '\n';
      }
      ++declaration;
    }
    std::string_view line = lines.line(number);
    if (number == lines.line_count() && line.empty()) break;  // the final line break's
    out += line;
    out += '\n';
  }
  while (!leading.back().empty() && leading.back().back().empty()) leading.back().pop_back();
  if (!leading.back().empty()) {
    if (!out.empty()) out += '\n';
    for (std::string_view comment : leading.back()) {
      out += comment;
      out += '\n';
    }
  }
  return out;
}

}  // namespace improv::lang
