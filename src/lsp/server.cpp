#include "lsp/server.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>

#include "base/diagnostics.h"
#include "base/source.h"
#include "base/utf8.h"
#include "lang/aliasing.h"
#include "lang/formatter.h"
#include "lang/lexer.h"
#include "lang/loader.h"
#include "lang/name_index.h"
#include "lang/printer.h"
#include "lang/resolver.h"
#include "lsp/keyword_help.h"

namespace improv::lsp {

using json = nlohmann::json;
namespace ast = lang::ast;

namespace {

// JSON-RPC's and LSP's error codes.
constexpr int kParseError = -32700;
constexpr int kInvalidRequest = -32600;
constexpr int kMethodNotFound = -32601;
constexpr int kInvalidParams = -32602;
constexpr int kInternalError = -32603;
constexpr int kServerNotInitialized = -32002;
constexpr int kRequestFailed = -32803;

// A message the server sends never holds what is not UTF-8 (nlohmann would throw on it).
std::string dump(const json& message) {
  return message.dump(-1, ' ', false, json::error_handler_t::replace);
}

json response(const json& id, json result) {
  return {{"jsonrpc", "2.0"}, {"id", id}, {"result", std::move(result)}};
}

json error_response(const json& id, int code, std::string_view message) {
  return {{"jsonrpc", "2.0"}, {"id", id}, {"error", {{"code", code}, {"message", message}}}};
}

// An error that a handler raises to answer its request with.
struct RequestError {
  int code;
  std::string message;
};

// LSP positions: 0-based lines and UTF-16 columns; SourcePos: 1-based lines and byte columns.
json lsp_position(const SourceFile& file, std::uint32_t line, std::uint32_t column) {
  std::string_view text = file.line(line);
  std::size_t bytes = std::min<std::size_t>(column > 0 ? column - 1 : 0, text.size());
  return {{"line", line > 0 ? line - 1 : 0},
          {"character", utf8::utf16_length(text.substr(0, bytes))}};
}

json lsp_range(const SourceFile& file, std::uint32_t line, std::uint32_t column,
               std::uint32_t end_column) {
  return {{"start", lsp_position(file, line, column)},
          {"end", lsp_position(file, line, std::max(end_column, column))}};
}

// The byte column (1-based) of an LSP position on `line` (1-based).
std::uint32_t byte_column(const SourceFile& file, std::uint32_t line, std::size_t character) {
  return static_cast<std::uint32_t>(utf8::offset_of_utf16(file.line(line), character) + 1);
}

int symbol_kind(lang::NameKind kind) {
  using K = lang::NameKind;
  switch (kind) {  // LSP's SymbolKind
    case K::actor:
      return 5;  // Class
    case K::prop:
      return 19;  // Object
    case K::action:
      return 12;  // Function
    case K::script:
      return 6;  // Method
    case K::group:
      return 3;  // Namespace
    case K::property:
      return 7;  // Property
    case K::place:
      return 14;  // Constant
    case K::rule:
      return 25;  // Operator
    case K::subset:
      return 10;  // Enum
    case K::model:
      return 23;  // Struct
    case K::part:
      return 8;  // Field
    case K::deformation:
      return 22;  // EnumMember
  }
  return 13;  // Variable
}

int completion_kind(lang::NameKind kind) {
  using K = lang::NameKind;
  switch (kind) {  // LSP's CompletionItemKind
    case K::actor:
      return 7;  // Class
    case K::prop:
      return 7;
    case K::action:
      return 3;  // Function
    case K::script:
      return 2;  // Method
    case K::group:
      return 9;  // Module
    case K::property:
      return 10;  // Property
    case K::place:
      return 21;  // Constant
    case K::rule:
      return 24;  // Operator
    case K::subset:
      return 13;  // Enum
    case K::model:
      return 22;  // Struct
    case K::part:
      return 5;  // Field
    case K::deformation:
      return 20;  // EnumMember
  }
  return 6;
}

lang::NameKind first_kind(lang::NameKinds kinds) {
  for (unsigned bit = 0; bit < 32; ++bit) {
    if (kinds & (1u << bit)) return static_cast<lang::NameKind>(bit);
  }
  return lang::NameKind::actor;
}

}  // namespace

// One open document and its last compilation.
struct Server::Document {
  std::string uri;
  std::string path;  // as given to the loader (the URI's path, or the URI)
  std::string text;
  std::int64_t version = 0;
  // The compilation of the scene this document is the root of.
  SourceSet sources;
  lang::LoadedFiles loaded;
  Diagnostics diagnostics;
  lang::NameIndex index;
  std::uint32_t file = SourcePos::kNoFile;  // this document's id in `sources`
};

namespace {

class Handler {
 public:
  Handler(std::map<std::string, std::unique_ptr<Server::Document>>& documents,
          const MotionReader& motion)
      : documents_(documents), motion_(motion) {}

  // Compiles `document` (with the open documents standing in for their files) and returns its
  // publishDiagnostics notification.
  json compile(Server::Document& d) {
    lang::FileOverlay overlay;
    for (const auto& [uri, open] : documents_)
      overlay[lang::canonical_path(open->path)] = open->text;
    d.sources = SourceSet();
    d.diagnostics = Diagnostics();
    d.loaded = lang::check_scene({d.path}, d.sources, d.diagnostics, overlay, motion_).loaded;
    d.file = d.loaded.files.size() > 1 ? d.loaded.files.back().file_id : SourcePos::kNoFile;
    d.index = lang::NameIndex::build(d.loaded.files, d.sources);

    json list = json::array();
    for (const Diagnostic& diagnostic : d.diagnostics.all()) {
      int severity = diagnostic.severity == Severity::error     ? 1
                     : diagnostic.severity == Severity::warning ? 2
                                                                : 3;
      std::string message;
      utf8::append_valid(message, diagnostic.message.substr(0, 2000));
      json range;
      if (diagnostic.pos.file == d.file && d.file != SourcePos::kNoFile) {
        const SourceFile& file = d.sources.file(d.file);
        range = lsp_range(file, diagnostic.pos.line, diagnostic.pos.column,
                          extent_end(file.line(diagnostic.pos.line), diagnostic.pos.column));
      } else {
        // Another file's (an included one's), or none: at the top, saying where.
        if (diagnostic.severity == Severity::note) continue;
        if (diagnostic.pos.file < d.sources.size()) {
          message = fmt::format("{}:{}:{}: {}", d.sources.file(diagnostic.pos.file).path(),
                                diagnostic.pos.line, diagnostic.pos.column, message);
        }
        range = {{"start", {{"line", 0}, {"character", 0}}},
                 {"end", {{"line", 0}, {"character", 0}}}};
      }
      list.push_back(
          {{"range", range}, {"severity", severity}, {"source", "improv"}, {"message", message}});
    }
    return {{"jsonrpc", "2.0"},
            {"method", "textDocument/publishDiagnostics"},
            {"params", {{"uri", d.uri}, {"version", d.version}, {"diagnostics", list}}}};
  }

  // The publishDiagnostics of every other open document whose scene includes `changed`,
  // compiled again with its new text.
  std::vector<json> recompile_includers(const Server::Document& changed) {
    const std::string path = lang::canonical_path(changed.path);
    std::vector<json> published;
    for (auto& [uri, open] : documents_) {
      if (open.get() == &changed) continue;
      bool includes = false;
      for (std::uint32_t id = 0; id < open->sources.size() && !includes; ++id) {
        includes = id != open->file && lang::canonical_path(open->sources.file(id).path()) == path;
      }
      if (includes) published.push_back(compile(*open));
    }
    return published;
  }

  Server::Document& document(const json& params) {
    const std::string& uri = params.at("textDocument").at("uri").get_ref<const std::string&>();
    auto found = documents_.find(uri);
    if (found == documents_.end()) throw RequestError{kInvalidParams, "the document is not open"};
    return *found->second;
  }

  // The URI of file `id` of `d`'s compilation, or "" for one that is no file (the prelude).
  std::string uri_of(const Server::Document& d, std::uint32_t id) const {
    if (id == d.file) return d.uri;
    if (id >= d.sources.size()) return "";
    const std::string& path = d.sources.file(id).path();
    if (path.empty() || path.front() == '<') return "";
    std::error_code error;
    std::filesystem::path absolute = std::filesystem::absolute(path, error);
    std::string canonical = lang::canonical_path(error ? path : absolute.string());
    for (const auto& [uri, open] : documents_) {
      if (lang::canonical_path(open->path) == canonical) return uri;
    }
    return path_to_uri(canonical);
  }

  json location(const Server::Document& d, const lang::NameSite& site) const {
    const SourceFile& file = d.sources.file(site.pos.file);
    return {{"uri", uri_of(d, site.pos.file)},
            {"range", lsp_range(file, site.pos.line, site.pos.column, site.end_column)}};
  }

  // The name under the cursor of a TextDocumentPositionParams.
  const lang::NameSite* site_at(const Server::Document& d, const json& params) const {
    if (d.file == SourcePos::kNoFile) return nullptr;
    const json& position = params.at("position");
    auto line = position.at("line").get<std::uint32_t>() + 1;
    auto character = position.at("character").get<std::size_t>();
    const SourceFile& file = d.sources.file(d.file);
    return d.index.at(d.file, line, byte_column(file, line, character));
  }

  json document_symbols(const Server::Document& d) const {
    json symbols = json::array();
    if (d.file == SourcePos::kNoFile) return symbols;
    const SourceFile& file = d.sources.file(d.file);
    for (const lang::NameSite* site : d.index.declarations()) {
      if (site->pos.file != d.file) continue;
      lang::NameKind kind = first_kind(site->kinds);
      // Properties and parts are parts of declarations, not declarations of the file.
      if (kind == lang::NameKind::property || kind == lang::NameKind::part ||
          kind == lang::NameKind::deformation)
        continue;
      json range = lsp_range(file, site->pos.line, site->pos.column, site->end_column);
      symbols.push_back({{"name", site->text},
                         {"detail", std::string(lang::name_kind_text(kind))},
                         {"kind", symbol_kind(kind)},
                         {"range", range},
                         {"selectionRange", range}});
    }
    return symbols;
  }

  json formatting(const Server::Document& d) const {
    SourceSet sources;
    Diagnostics diagnostics;
    std::optional<std::string> text = lang::format_source(d.path, d.text, sources, diagnostics);
    if (!text) {
      std::string why = "cannot format a file with errors";
      if (!diagnostics.all().empty()) {
        const Diagnostic& first = diagnostics.all().front();
        why = fmt::format("{}:{}: {}", first.pos.line, first.pos.column, first.message);
      }
      throw RequestError{kRequestFailed, why};
    }
    json edits = json::array();
    if (*text == d.text) return edits;
    SourceFile whole(d.path, d.text);
    std::uint32_t last = whole.line_count();
    json end = {{"line", last - 1}, {"character", utf8::utf16_length(whole.line(last))}};
    edits.push_back({{"range", {{"start", {{"line", 0}, {"character", 0}}}, {"end", end}}},
                     {"newText", *text}});
    return edits;
  }

  json definition(const Server::Document& d, const json& params) const {
    const lang::NameSite* site = site_at(d, params);
    if (!site) return nullptr;
    json locations = json::array();
    for (const lang::NameSite* declaration : d.index.declarations_of(*site)) {
      if (!uri_of(d, declaration->pos.file).empty()) locations.push_back(location(d, *declaration));
    }
    return locations;
  }

  json references(const Server::Document& d, const json& params) const {
    const lang::NameSite* site = site_at(d, params);
    if (!site) return nullptr;
    bool declarations =
        params.contains("context") && params["context"].value("includeDeclaration", true);
    json locations = json::array();
    for (const lang::NameSite* reference : d.index.references_of(*site)) {
      if (reference->declaration && !declarations) continue;
      if (!uri_of(d, reference->pos.file).empty()) locations.push_back(location(d, *reference));
    }
    return locations;
  }

  json rename(const Server::Document& d, const json& params) const {
    const lang::NameSite* site = site_at(d, params);
    if (!site) throw RequestError{kRequestFailed, "there is no name here to rename"};
    const std::string& name = params.at("newName").get_ref<const std::string&>();
    if (name.empty() || name.find('\n') != std::string::npos ||
        utf8::find_invalid(name) != std::string::npos)
      throw RequestError{kInvalidParams, "a name must be one line of UTF-8 and not empty"};
    json changes = json::object();
    for (const lang::NameSite* reference : d.index.references_of(*site)) {
      std::string uri = uri_of(d, reference->pos.file);
      if (uri.empty()) {
        throw RequestError{
            kRequestFailed,
            fmt::format("\"{}\" is built in (the prelude), so it cannot be renamed", site->text)};
      }
      const SourceFile& file = d.sources.file(reference->pos.file);
      std::string text = !reference->quoted && lang::bare_name(name) ? name : lang::quoted(name);
      changes[uri].push_back({{"range", lsp_range(file, reference->pos.line, reference->pos.column,
                                                  reference->end_column)},
                              {"newText", text}});
    }
    return {{"changes", changes}};
  }

  // What a declaration holds, for hover: an action's parts, a rule's factors, a group's members.
  std::string describe(const Server::Document& d, const lang::NameSite& declaration) const {
    auto same = [&](const ast::Name& name) {
      return name.pos.file == declaration.pos.file && name.pos.line == declaration.pos.line &&
             name.pos.column == declaration.pos.column;
    };
    std::string out;
    for (const ast::File& file : d.loaded.files) {
      for (const ast::ActionDecl& action : file.actions) {
        if (!same(action.name)) continue;
        std::vector<std::string> parts;
        for (const ast::ActionLine& line : action.lines) parts.push_back(line.target.text);
        if (!parts.empty()) out += fmt::format("\n\nmoves: {}", fmt::join(parts, ", "));
        if (action.tempo) out += fmt::format("\n\ntempo {}", *action.tempo);
        if (action.lasts && action.lasts->seconds)
          out += fmt::format("\n\nlasts {} seconds", lang::print(*action.lasts->seconds));
        if (action.weighted_by)
          out += fmt::format("\n\nweighted by {{ {} }}", lang::print(*action.weighted_by));
      }
      for (const ast::RuleDecl& rule : file.rules) {
        if (!same(rule.name)) continue;
        out += "\n\nfactors:";
        for (const ast::RuleSection& section : rule.sections) {
          if (section.subset) out += fmt::format("\n- subset \"{}\":", section.subset->text);
          for (const ast::Factor& factor : section.factors) {
            out += fmt::format("\n- `{}`", factor.condition ? lang::print(*factor.condition) : "");
            if (factor.influence) out += fmt::format(" (influence {})", *factor.influence);
          }
        }
      }
      for (const ast::GroupDecl& group : file.groups) {
        if (!same(group.name)) continue;
        std::vector<std::string> members;
        for (const ast::Name& member : group.members) members.push_back(lang::quoted(member.text));
        out += fmt::format("\n\nof {}: {}",
                           group.kind == ast::GroupKind::actions ? "actions" : "scripts",
                           fmt::join(members, " "));
      }
      for (const ast::ScriptDecl& script : file.scripts) {
        if (same(script.name))
          out += fmt::format("\n\n{} clause{}", script.clauses.size(),
                             script.clauses.size() == 1 ? "" : "s");
      }
    }
    return out;
  }

  json hover(const Server::Document& d, const json& params) const {
    if (d.file == SourcePos::kNoFile) return nullptr;
    if (const lang::NameSite* site = site_at(d, params)) {
      std::vector<const lang::NameSite*> declarations = d.index.declarations_of(*site);
      std::string text;
      if (declarations.empty()) {
        text = fmt::format("{} (not declared)", lang::quoted(site->text));
      } else {
        const lang::NameSite& declaration = *declarations.front();
        const std::string& path = d.sources.file(declaration.pos.file).path();
        text = fmt::format("**{}** {} — {}:{}", lang::name_kind_text(first_kind(declaration.kinds)),
                           lang::quoted(site->text),
                           std::filesystem::path(path).filename().string(), declaration.pos.line);
        if (declarations.size() > 1) text += fmt::format(" (and {} more)", declarations.size() - 1);
        text += describe(d, declaration);
      }
      const SourceFile& file = d.sources.file(d.file);
      return {{"contents", {{"kind", "markdown"}, {"value", text}}},
              {"range", lsp_range(file, site->pos.line, site->pos.column, site->end_column)}};
    }
    // A keyword: the word under the cursor.
    const SourceFile& file = d.sources.file(d.file);
    const json& position = params.at("position");
    auto line = position.at("line").get<std::uint32_t>() + 1;
    std::string_view text = file.line(line);
    std::size_t at = byte_column(file, line, position.at("character").get<std::size_t>()) - 1;
    auto letter = [](char c) {
      return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
    };
    std::size_t begin = at, end = at;
    while (begin > 0 && letter(text[begin - 1])) --begin;
    while (end < text.size() && letter(text[end])) ++end;
    std::string_view help = keyword_help(text.substr(begin, end - begin));
    if (help.empty()) return nullptr;
    return {{"contents", {{"kind", "markdown"}, {"value", std::string(help)}}},
            {"range", lsp_range(file, line, static_cast<std::uint32_t>(begin + 1),
                                static_cast<std::uint32_t>(end + 1))}};
  }

  json completion(const Server::Document& d, const json& params) const {
    json items = json::array();
    // What the line says before the cursor picks the kind of name that fits.
    std::string before;
    bool in_quotes = false;
    if (d.file != SourcePos::kNoFile) {
      const SourceFile& file = d.sources.file(d.file);
      const json& position = params.at("position");
      auto line = position.at("line").get<std::uint32_t>() + 1;
      std::string_view text = file.line(line);
      std::size_t at = byte_column(file, line, position.at("character").get<std::size_t>()) - 1;
      before = std::string(text.substr(0, at));
      in_quotes = std::count(before.begin(), before.end(), '"') % 2 == 1;
      if (in_quotes) before.erase(before.rfind('"'));
      while (!before.empty() && before.back() == ' ') before.pop_back();
      for (char& c : before) {
        if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
      }
    }
    auto ends = [&](std::string_view tail) {
      return before.size() >= tail.size() &&
             before.compare(before.size() - tail.size(), tail.size(), tail) == 0;
    };
    lang::NameKinds wanted = lang::kAnyKind;
    if (ends("based on")) wanted = lang::kind_bit(lang::NameKind::rule);
    if (ends("entire set of") || ends("current") || ends("uses {"))
      wanted = lang::kind_bit(lang::NameKind::group);
    if (ends(" my") || ends(" its") || ends(" his/her") || ends(" their") || ends(" his") ||
        ends(" her") || before == "my" || before == "its")
      wanted = lang::kind_bit(lang::NameKind::property);
    if (ends("subset")) wanted = lang::kind_bit(lang::NameKind::subset);
    if (ends("model")) wanted = lang::kind_bit(lang::NameKind::model);

    std::set<std::pair<std::string, int>> seen;
    for (const lang::NameSite* site : d.index.declarations()) {
      if ((site->kinds & wanted) == 0) continue;
      lang::NameKind kind = first_kind(site->kinds);
      if (!seen.insert({site->text, static_cast<int>(kind)}).second) continue;
      items.push_back({{"label", site->text},
                       {"kind", completion_kind(kind)},
                       {"detail", std::string(lang::name_kind_text(kind))},
                       {"insertText", in_quotes ? site->text : lang::quoted(site->text)}});
    }
    if (wanted == lang::kAnyKind && !in_quotes) {
      for (std::string_view keyword : lang::keyword_texts()) {
        json item = {{"label", std::string(keyword)}, {"kind", 14}};  // Keyword
        std::string_view help = keyword_help(keyword);
        if (!help.empty()) item["documentation"] = {{"kind", "markdown"}, {"value", help}};
        items.push_back(std::move(item));
      }
    }
    return {{"isIncomplete", false}, {"items", items}};
  }

 private:
  std::map<std::string, std::unique_ptr<Server::Document>>& documents_;
  const MotionReader& motion_;
};

json capabilities() {
  return {{"textDocumentSync", {{"openClose", true}, {"change", 1}}},  // 1: the full text
          {"documentSymbolProvider", true},
          {"documentFormattingProvider", true},
          {"definitionProvider", true},
          {"referencesProvider", true},
          {"renameProvider", true},
          {"hoverProvider", true},
          {"completionProvider", {{"triggerCharacters", {"\""}}}}};
}

}  // namespace

Server::Server(MotionReader motion) : motion_(std::move(motion)) {}
Server::~Server() = default;
Server::Server(Server&&) noexcept = default;
Server& Server::operator=(Server&&) noexcept = default;

std::string Server::frame_error(std::string_view why) const {
  return dump(error_response(nullptr, kParseError, why));
}

std::vector<std::string> Server::receive(std::string_view body) {
  try {
    return handle(body);
  } catch (const std::exception& e) {
    // Nothing a client sends may end the server; what escaped the handlers answers as internal.
    return {dump(error_response(nullptr, kInternalError, e.what()))};
  }
}

std::vector<std::string> Server::handle(std::string_view body) {
  json message = json::parse(body, nullptr, false);
  if (message.is_discarded()) return {dump(error_response(nullptr, kParseError, "not JSON"))};
  if (!message.is_object())
    return {dump(error_response(nullptr, kInvalidRequest, "a message must be a JSON object"))};
  json id = nullptr;
  bool request = message.contains("id");
  if (request) {
    id = message["id"];
    if (!id.is_string() && !id.is_number_integer() && !id.is_null())
      return {dump(error_response(nullptr, kInvalidRequest, "an id must be a number or a string"))};
  }
  if (!message.contains("method")) {
    if (message.contains("result") || message.contains("error")) return {};  // a response
    return {dump(error_response(id, kInvalidRequest, "a message without a method"))};
  }
  if (!message["method"].is_string())
    return {dump(error_response(id, kInvalidRequest, "a method must be a string"))};
  const std::string method = message["method"].get<std::string>();
  const json params = message.value("params", json::object());
  if (!params.is_object() && !params.is_array())
    return {dump(error_response(id, kInvalidRequest, "params must be an object or an array"))};

  std::vector<std::string> out;
  auto answer = [&](json result) {
    if (request) out.push_back(dump(response(id, std::move(result))));
  };
  auto fail = [&](int code, std::string_view why) {
    if (request) out.push_back(dump(error_response(id, code, why)));
  };

  if (method == "exit") {
    exited_ = true;
    return out;
  }
  if (method == "initialize") {
    initialized_ = true;
    answer({{"capabilities", capabilities()}, {"serverInfo", {{"name", "improv"}}}});
    return out;
  }
  if (!initialized_) {
    fail(kServerNotInitialized, "the server has not been initialized");
    return out;
  }
  if (shut_down_) {
    fail(kInvalidRequest, "the server has been shut down");
    return out;
  }
  if (method == "initialized" || method == "$/cancelRequest" || method == "$/setTrace" ||
      method == "workspace/didChangeConfiguration" || method == "textDocument/didSave")
    return out;
  if (method == "shutdown") {
    shut_down_ = true;
    answer(nullptr);
    return out;
  }

  Handler handler(documents_, motion_);
  try {
    if (method == "textDocument/didOpen") {
      const json& item = params.at("textDocument");
      auto document = std::make_unique<Document>();
      document->uri = item.at("uri").get<std::string>();
      document->path = uri_to_path(document->uri);
      document->text = item.at("text").get<std::string>();
      document->version = item.value("version", std::int64_t{0});
      Document& d = *document;
      documents_[d.uri] = std::move(document);
      out.push_back(dump(handler.compile(d)));
      for (json& other : handler.recompile_includers(d)) out.push_back(dump(other));
    } else if (method == "textDocument/didChange") {
      Document& d = handler.document(params);
      const json& changes = params.at("contentChanges");
      if (!changes.is_array() || changes.empty()) throw RequestError{kInvalidParams, "no change"};
      // Full sync: the last change holds the whole text.
      d.text = changes.back().at("text").get<std::string>();
      d.version = params.at("textDocument").value("version", d.version);
      out.push_back(dump(handler.compile(d)));
      for (json& other : handler.recompile_includers(d)) out.push_back(dump(other));
    } else if (method == "textDocument/didClose") {
      auto found = documents_.find(params.at("textDocument").at("uri").get<std::string>());
      if (found != documents_.end()) {
        json clear = {{"jsonrpc", "2.0"},
                      {"method", "textDocument/publishDiagnostics"},
                      {"params", {{"uri", found->first}, {"diagnostics", json::array()}}}};
        documents_.erase(found);
        out.push_back(dump(clear));
      }
    } else if (method == "textDocument/documentSymbol") {
      answer(handler.document_symbols(handler.document(params)));
    } else if (method == "textDocument/formatting") {
      answer(handler.formatting(handler.document(params)));
    } else if (method == "textDocument/definition") {
      answer(handler.definition(handler.document(params), params));
    } else if (method == "textDocument/references") {
      answer(handler.references(handler.document(params), params));
    } else if (method == "textDocument/rename") {
      answer(handler.rename(handler.document(params), params));
    } else if (method == "textDocument/hover") {
      answer(handler.hover(handler.document(params), params));
    } else if (method == "textDocument/completion") {
      answer(handler.completion(handler.document(params), params));
    } else if (request) {
      fail(kMethodNotFound, fmt::format("no method {}", method));
    }
  } catch (const RequestError& e) {
    fail(e.code, e.message);
  } catch (const json::exception& e) {
    fail(kInvalidParams, fmt::format("invalid params: {}", e.what()));
  }
  return out;
}

std::string uri_to_path(std::string_view uri) {
  constexpr std::string_view kScheme = "file://";
  if (uri.substr(0, kScheme.size()) != kScheme) return std::string(uri);
  std::string_view rest = uri.substr(kScheme.size());
  std::size_t slash = rest.find('/');  // file://host/path: the host is dropped
  rest = slash == std::string_view::npos ? std::string_view() : rest.substr(slash);
  std::string path;
  auto hex = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
  };
  for (std::size_t i = 0; i < rest.size(); ++i) {
    if (rest[i] == '%' && i + 2 < rest.size() && hex(rest[i + 1]) >= 0 && hex(rest[i + 2]) >= 0) {
      path += static_cast<char>(hex(rest[i + 1]) * 16 + hex(rest[i + 2]));
      i += 2;
    } else {
      path += rest[i];
    }
  }
  return path;
}

std::string path_to_uri(std::string_view path) {
  std::string uri = "file://";
  for (char c : path) {
    auto byte = static_cast<unsigned char>(c);
    bool plain = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                 c == '/' || c == '-' || c == '_' || c == '.' || c == '~';
    if (plain) {
      uri += c;
    } else {
      uri += fmt::format("%{:02X}", byte);
    }
  }
  return uri;
}

}  // namespace improv::lsp
