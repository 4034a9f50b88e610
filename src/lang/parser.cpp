#include "lang/parser.h"

#include <fmt/format.h>

#include <cmath>

#include "lang/lexer.h"

namespace improv::lang {
namespace {

using ast::ExprKind;
using ast::ExprPtr;
using K = Keyword;
using T = TokenKind;

// Thrown after a syntax error has been reported, to unwind to the declaration loop, which
// resynchronises. It never leaves this file: the parser's callers get diagnostics as values.
struct SyntaxError {};

constexpr int kMaxDepth = 200;  // nesting of braces, parentheses and expressions

std::string describe(const Token& token) {
  switch (token.kind) {
    case T::end:
      return "the end of the file";
    case T::string:
      return fmt::format("the name {}", token.text);
    case T::number:
      return fmt::format("the number {}", token.text);
    case T::word:
      return fmt::format("'{}'", token.text);
    default:
      return fmt::format("'{}'", token.text);
  }
}

bool is_noise_word(std::string_view word) {
  return word.size() == 2 && (word[0] == 'N' || word[0] == 'n') && word[1] >= '0' && word[1] <= '9';
}

class Parser {
 public:
  Parser(const std::vector<Token>& tokens, std::uint32_t file_id, Diagnostics& diagnostics)
      : tokens_(tokens), file_id_(file_id), diagnostics_(diagnostics) {}

  ast::File parse_file() {
    ast::File file;
    file.file_id = file_id_;
    while (!at(T::end)) {
      std::size_t start = index_;
      try {
        parse_declaration(file);
      } catch (const SyntaxError&) {
        // `define KIND NAME …`: remember NAME, if the error came after it.
        if (index_ > start + 2 && tokens_[start].keyword == K::define &&
            (tokens_[start + 2].kind == T::string ||
             (tokens_[start + 2].kind == T::word && tokens_[start + 2].keyword == K::none))) {
          const Token& name = tokens_[start + 2];
          file.broken.push_back(
              {name.kind == T::string ? string_value(name) : std::string(name.text), name.pos,
               name.kind == T::string});
        }
        synchronize(start);
      }
    }
    return file;
  }

  std::vector<ast::CommandPtr> parse_commands() {
    std::vector<ast::CommandPtr> commands;
    try {
      while (!at(T::end)) commands.push_back(parse_command());
    } catch (const SyntaxError&) {
      commands.clear();
    }
    return commands;
  }

 private:
  // --- token access ------------------------------------------------------------------------

  const Token& peek(std::size_t ahead = 0) const {
    std::size_t i = std::min(index_ + ahead, tokens_.size() - 1);
    return tokens_[i];
  }
  bool at(T kind) const { return peek().kind == kind; }
  bool at(K keyword) const { return peek().kind == T::word && peek().keyword == keyword; }
  bool at_ahead(std::size_t ahead, K keyword) const {
    return peek(ahead).kind == T::word && peek(ahead).keyword == keyword;
  }
  const Token& advance() {
    const Token& token = peek();
    if (index_ < tokens_.size() - 1) ++index_;
    return token;
  }
  bool accept(T kind) {
    if (!at(kind)) return false;
    advance();
    return true;
  }
  // A word that is a keyword only here, so that it stays free as a bare name elsewhere (a place
  // may be called center).
  bool accept_word(std::string_view lower) {
    if (!at_word(lower)) return false;
    advance();
    return true;
  }
  bool at_word(std::string_view lower, std::size_t ahead = 0) const {
    const Token& token = peek(ahead);
    if (token.kind != T::word || token.text.size() != lower.size()) return false;
    for (std::size_t i = 0; i < lower.size(); ++i) {
      char c = token.text[i];
      if ((c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c) != lower[i]) return false;
    }
    return true;
  }
  bool accept(K keyword) {
    if (!at(keyword)) return false;
    advance();
    return true;
  }

  [[noreturn]] void fail(const Token& token, std::string message) {
    diagnostics_.error(token.pos, std::move(message));
    throw SyntaxError{};
  }
  [[noreturn]] void fail_at(SourcePos pos, std::string message) {
    diagnostics_.error(pos, std::move(message));
    throw SyntaxError{};
  }
  [[noreturn]] void fail_expected(std::string_view what) {
    fail(peek(), fmt::format("expected {}, found {}", what, describe(peek())));
  }
  const Token& expect(T kind, std::string_view what) {
    if (!at(kind)) fail_expected(what);
    return advance();
  }
  const Token& expect(K keyword) {
    if (!at(keyword)) fail_expected(fmt::format("'{}'", keyword_text(keyword)));
    return advance();
  }

  // Guards recursion so that no input can overflow the stack.
  struct DepthGuard {
    explicit DepthGuard(Parser& parser) : parser(parser) {
      if (++parser.depth_ > kMaxDepth) {
        parser.fail(parser.peek(), "this is nested too deeply");
      }
    }
    ~DepthGuard() { --parser.depth_; }
    Parser& parser;
  };

  // After an error: skip to the next token that starts a top-level declaration: define,
  // include, SCRIPT "s" { or ACTION "a" { without define, or the listing GROUP G ACTION a.
  void synchronize(std::size_t start) {
    if (index_ == start) advance();
    while (!at(T::end)) {
      if (at(K::define) || at(K::include)) return;
      if ((at(K::script) || at(K::action)) && peek(2).kind == T::lbrace) return;
      if (at(K::group) && (at_ahead(2, K::action) || at_ahead(2, K::script))) return;
      advance();
    }
  }

  // --- names and numbers -------------------------------------------------------------------

  bool at_name() const { return at(T::string) || (at(T::word) && peek().keyword == K::none); }

  ast::Name parse_name(std::string_view what) {
    if (at(T::string)) {
      const Token& token = advance();
      return ast::Name{string_value(token), token.pos, true};
    }
    if (at(T::word) && peek().keyword == K::none) {
      const Token& token = advance();
      return ast::Name{std::string(token.text), token.pos, false};
    }
    if (at(T::word)) {
      fail(peek(), fmt::format("expected {}, found the keyword '{}' (quote it to use it as a name)",
                               what, peek().text));
    }
    fail_expected(what);
  }

  // A number literal, with an optional sign.
  double parse_signed_number(std::string_view what) {
    bool negative = false;
    if (accept(T::minus))
      negative = true;
    else
      accept(T::plus);
    const Token& token = expect(T::number, what);
    return negative ? -token.number : token.number;
  }

  bool at_signed_number() const { return at_signed_number_ahead(0); }
  bool at_signed_number_ahead(std::size_t ahead) const {
    const T kind = peek(ahead).kind;
    return kind == T::number ||
           ((kind == T::minus || kind == T::plus) && peek(ahead + 1).kind == T::number);
  }

  ast::Vec3 parse_vec3(std::string_view what) {
    ast::Vec3 v;
    v.x = parse_signed_number(what);
    v.y = parse_signed_number(what);
    v.z = parse_signed_number(what);
    return v;
  }

  // --- declarations ------------------------------------------------------------------------

  template <typename Decl>
  static std::uint32_t push(std::vector<Decl>& list, Decl decl) {
    list.push_back(std::move(decl));
    return static_cast<std::uint32_t>(list.size() - 1);
  }

  void parse_declaration(ast::File& file) {
    using Kind = ast::File::Kind;
    const Token& first = peek();
    if (accept(K::include)) {
      ast::IncludeDecl decl{first.pos, {}};
      if (!at(T::string)) fail_expected("the quoted name of the file to include");
      decl.path = parse_name("a file name");
      file.order.emplace_back(Kind::include, push(file.includes, std::move(decl)));
      return;
    }
    if (accept(K::script)) {  // SCRIPT "Rock Paper Scissors" { ... }, without define
      auto decl = parse_script(first.pos);
      decl.defined = false;
      file.order.emplace_back(Kind::script, push(file.scripts, std::move(decl)));
      return;
    }
    if (accept(K::action)) {
      file.order.emplace_back(Kind::action, push(file.actions, parse_action(first.pos)));
      return;
    }
    if (accept(K::group)) {  // the paper's table: GROUP Stances ACTION Stand ACTION Walk
      file.order.emplace_back(Kind::group, push(file.groups, parse_group_table(first.pos)));
      return;
    }
    if (!accept(K::define)) {
      fail(first, fmt::format("expected a declaration such as 'define ACTION', found {}",
                              describe(first)));
    }
    const Token& kind = peek();
    if (kind.kind != T::word) {
      fail_expected(
          "what to define (ACTION, SCRIPT, GROUP, DECISION_RULE, SUBSET, ACTOR, PROP, "
          "PLACE, BUFFER or MODEL)");
    }
    switch (kind.keyword) {
      case K::action:
        advance();
        accept(T::colon);
        file.order.emplace_back(Kind::action, push(file.actions, parse_action(first.pos)));
        return;
      case K::script:
        advance();
        accept(T::colon);
        file.order.emplace_back(Kind::script, push(file.scripts, parse_script(first.pos)));
        return;
      case K::group:
        advance();
        accept(T::colon);
        file.order.emplace_back(Kind::group, push(file.groups, parse_group(first.pos)));
        return;
      case K::decision_rule:
      case K::decision: {
        advance();
        auto spelling = ast::RuleSpelling::underscore;
        if (kind.keyword == K::decision) {
          if (accept(T::minus)) spelling = ast::RuleSpelling::hyphen;
          expect(K::rule);
        }
        file.order.emplace_back(Kind::rule, push(file.rules, parse_rule(first.pos, spelling)));
        return;
      }
      case K::subset:
        advance();
        file.order.emplace_back(Kind::subset, push(file.subsets, parse_subset(first.pos)));
        return;
      case K::actor:
      case K::prop:
        advance();
        accept(T::colon);
        file.order.emplace_back(Kind::actor,
                                push(file.actors, parse_actor(first.pos, kind.keyword == K::prop)));
        return;
      case K::place:
        advance();
        accept(T::colon);
        file.order.emplace_back(Kind::place, push(file.places, parse_place(first.pos)));
        return;
      case K::buffer:
        advance();
        accept(T::colon);
        file.order.emplace_back(Kind::buffer, push(file.buffers, parse_buffer(first.pos)));
        return;
      case K::model:
        advance();
        accept(T::colon);
        file.order.emplace_back(Kind::model, push(file.models, parse_model(first.pos)));
        return;
      default:
        fail(kind, fmt::format("cannot define '{}': expected ACTION, SCRIPT, GROUP, DECISION_RULE, "
                               "SUBSET, ACTOR, PROP, PLACE, BUFFER or MODEL",
                               kind.text));
    }
  }

  // "confidence" is .6   /   "sympathy toward" "Elli" is .2
  bool at_property_decl() const {
    if (!at(T::string)) return false;
    if (at_ahead(1, K::is)) return true;
    return (peek(1).kind == T::string || (peek(1).kind == T::word && peek(1).keyword == K::none) ||
            at_ahead(1, K::player)) &&
           at_ahead(2, K::is);
  }

  ast::PropertyDecl parse_property_decl() {
    ast::PropertyDecl decl;
    decl.pos = peek().pos;
    decl.name = parse_name("a property name");
    if (!at(K::is)) decl.argument = parse_subject_name();
    expect(K::is);
    decl.value = parse_expression();
    return decl;
  }

  ast::Name parse_subject_name() {
    if (at(K::player)) {
      const Token& token = advance();
      return ast::Name{"player", token.pos, false};
    }
    return parse_name("a name");
  }

  // is "reactive" and "conversational"
  ast::TagsDecl parse_tags() {
    ast::TagsDecl decl;
    decl.pos = expect(K::is).pos;
    decl.tags.push_back(parse_name("a quoted tag such as \"reactive\""));
    while (at(K::and_) && peek(1).kind == T::string) {
      advance();
      decl.tags.push_back(parse_name("a tag"));
    }
    return decl;
  }

  ast::Duration parse_duration() {
    ast::Duration duration;
    if (accept(K::between)) {
      duration.seconds = parse_expression();
      expect(K::and_);
      duration.seconds_high = parse_expression();
    } else {
      duration.seconds = parse_expression();
    }
    const Token& unit = peek();
    switch (unit.keyword) {
      case K::second:
        duration.singular = true;
        break;
      case K::seconds:
        break;
      case K::minute:
        duration.singular = true;
        duration.minutes = true;
        break;
      case K::minutes:
        duration.minutes = true;
        break;
      default:
        fail_expected("'seconds' (or 'minutes') after the duration");
    }
    if (unit.kind != T::word) fail_expected("'seconds'");
    advance();
    return duration;
  }

  ast::ActionDecl parse_action(SourcePos pos) {
    ast::ActionDecl decl;
    decl.pos = pos;
    decl.name = parse_name("the action's name");
    if (at(K::from)) {
      advance();
      ast::MotionImport motion;
      motion.pos = peek().pos;
      if (!at(T::string)) fail_expected("the motion file's name in quotes, such as \"walk.bvh\"");
      motion.path = string_value(advance());
      decl.motion = std::move(motion);
      if (!at(T::lbrace)) return decl;  // the whole file, as it is
    }
    expect(T::lbrace, "'{' to open the action");
    while (!accept(T::rbrace)) {
      if (at(T::end)) fail_expected("'}' to close the action");
      if (decl.motion && parse_motion_option(*decl.motion)) continue;
      if (at_property_decl()) {
        decl.properties.push_back(parse_property_decl());
      } else if (at(K::is)) {
        decl.tags.push_back(parse_tags());
      } else if (accept(K::tempo)) {
        decl.tempo = parse_signed_number("the tempo (cycles per second)");
      } else if (accept(K::transition)) {
        decl.transition = parse_duration();
      } else if (accept(K::lasts)) {
        decl.lasts = parse_duration();
      } else if (accept(K::moves)) {
        expect(K::to);
        decl.moves_to = parse_target();
        if (accept(K::speed)) decl.speed = parse_signed_number("the speed in metres per second");
      } else if (accept(K::turns)) {
        if (!accept(K::toward)) expect(K::towards);
        decl.turns_toward = parse_target();
      } else if (at_word("weighted") && at_ahead(1, K::by)) {
        advance();
        advance();
        decl.weighted_by = parse_weight();
      } else if (at(T::word) && peek().keyword == K::none) {
        decl.lines.push_back(parse_action_line());
      } else {
        fail_expected("a part line such as 'R_UP_ARM 25:55 0 0 { N0 0 0 }', a property, or '}'");
      }
    }
    return decl;
  }

  // One option of an imported action, if one starts here (its words are matched by text, so
  // they stay free as names elsewhere): from A to B seconds, at speed N, loops, once, in place,
  // only PARTS, joint "NAME" is PART.
  bool parse_motion_option(ast::MotionImport& motion) {
    if (accept(K::from)) {
      motion.first = parse_signed_number("the time in the file where the action begins");
      expect(K::to);
      motion.last = parse_signed_number("the time in the file where the action ends");
      if (!accept(K::seconds) && !accept(K::second)) fail_expected("'seconds' after the times");
      return true;
    }
    if (at(K::at) && at_ahead(1, K::speed)) {
      advance();
      advance();
      motion.speed = parse_signed_number("the speed (1 plays the file as it is, 2 twice as fast)");
      return true;
    }
    if (accept_word("loops")) {
      motion.loops = true;
      return true;
    }
    if (accept_word("once")) {
      motion.loops = false;
      return true;
    }
    if (at_word("in") && at_ahead(1, K::place)) {
      advance();
      advance();
      motion.in_place = true;
      return true;
    }
    if (at_word("clip") && peek(1).kind == T::string) {
      advance();
      motion.clip = parse_name("the name of the file's animation");
      return true;
    }
    if (at_word("joint") && peek(1).kind == T::string) {
      advance();
      ast::JointMapping mapping;
      mapping.joint = parse_name("the file's joint name");
      expect(K::is);
      mapping.part = parse_name("the part it moves, such as L_UP_ARM");
      motion.joints.push_back(std::move(mapping));
      return true;
    }
    if (accept_word("only")) {
      do {
        ast::OnlyPart part;
        if (at_word("the")) {
          advance();
          part.set = true;
        }
        if (!at(T::word) || peek().keyword != K::none) {
          fail_expected(
              "the parts it moves: part names, or the arms, the legs, the head, the torso");
        }
        const Token& name = advance();
        part.name = ast::Name{std::string(name.text), name.pos, false};
        motion.only.push_back(std::move(part));
      } while (accept(K::and_) || (at(T::word) && peek().keyword == K::none && !at_word("joint") &&
                                   !at_word("only") && !at_word("once") && !at_word("loops") &&
                                   !at_word("in") && !at_signed_number_ahead(1)));
      return true;
    }
    return false;
  }

  // `{ EXPR }` after `weighted by`: one interpolant, in the braces' syntax of a part line's.
  ast::ExprPtr parse_weight() {
    expect(T::lbrace, "'{' and the weight (such as { clamp(my \"mood\", 0, 1) })");
    DepthGuard guard(*this);
    bool saved = in_list_;
    in_list_ = true;
    ast::ExprPtr weight = parse_expression();
    in_list_ = saved;
    expect(T::rbrace, "'}' after the weight (one expression)");
    return weight;
  }

  ast::ActionLine parse_action_line() {
    ast::ActionLine line;
    const Token& part = advance();
    line.pos = part.pos;
    line.target = ast::Name{std::string(part.text), part.pos, false};
    while (at_signed_number()) {
      ast::Range range;
      range.low = parse_signed_number("an angle");
      range.high = range.low;
      if (accept(T::colon)) {
        range.high = parse_signed_number("the end of the interval after ':'");
        range.interval = true;
      }
      line.ranges.push_back(range);
    }
    if (line.ranges.empty()) {
      fail_expected(fmt::format("the angle intervals of {} (such as 25:55 0 -35:65)", part.text));
    }
    expect(T::lbrace, "'{' and the interpolants (such as { N0 0 N0 })");
    DepthGuard guard(*this);
    bool saved = in_list_;
    in_list_ = true;
    while (!accept(T::rbrace)) {
      if (at(T::end)) fail_expected("'}' to close the interpolants");
      line.interpolants.push_back(parse_expression());
    }
    in_list_ = saved;
    return line;
  }

  ast::ScriptDecl parse_script(SourcePos pos) {
    ast::ScriptDecl decl;
    decl.pos = pos;
    decl.name = parse_name("the script's name");
    expect(T::lbrace, "'{' to open the script");
    ast::Clause* loose = nullptr;  // commands written straight inside the script's braces
    while (!accept(T::rbrace)) {
      if (at(T::end)) fail_expected("'}' to close the script");
      if (at_property_decl()) {
        decl.properties.push_back(parse_property_decl());
        loose = nullptr;
      } else if (at(K::is)) {
        decl.tags.push_back(parse_tags());
        loose = nullptr;
      } else if (at(T::lbrace)) {
        decl.clauses.push_back(parse_clause());
        loose = nullptr;
      } else {
        if (loose == nullptr) {
          decl.clauses.emplace_back();
          loose = &decl.clauses.back();
          loose->pos = peek().pos;
          loose->braced = false;
        }
        loose->commands.push_back(parse_command());
      }
    }
    return decl;
  }

  ast::Clause parse_clause() {
    ast::Clause clause;
    clause.pos = expect(T::lbrace, "'{'").pos;
    DepthGuard guard(*this);
    while (!accept(T::rbrace)) {
      if (at(T::end)) fail_expected("'}' to close the clause");
      clause.commands.push_back(parse_command());
    }
    return clause;
  }

  // define GROUP "Gestures" of actions [transition .3 seconds] { "No_waving" "Wave_left" }
  ast::GroupDecl parse_group(SourcePos pos) {
    ast::GroupDecl decl;
    decl.pos = pos;
    decl.name = parse_name("the group's name");
    expect(K::of);
    if (accept(K::actions) || accept(K::action))
      decl.kind = ast::GroupKind::actions;
    else if (accept(K::scripts) || accept(K::script))
      decl.kind = ast::GroupKind::scripts;
    else
      fail_expected("'actions' or 'scripts'");
    if (accept(K::transition)) decl.transition = parse_duration();
    expect(T::lbrace, "'{' and the group's members");
    while (!accept(T::rbrace)) {
      if (at(T::end)) fail_expected("'}' to close the group");
      if (accept(T::comma)) continue;
      decl.members.push_back(parse_name("a member's name"));
    }
    return decl;
  }

  // GROUP Stances  ACTION Stand  ACTION Walk   (the paper's listing)
  ast::GroupDecl parse_group_table(SourcePos pos) {
    ast::GroupDecl decl;
    decl.pos = pos;
    decl.table_form = true;
    decl.name = parse_name("the group's name");
    bool any = false;
    while ((at(K::action) || at(K::script)) && peek(2).kind != T::lbrace) {
      auto kind = at(K::action) ? ast::GroupKind::actions : ast::GroupKind::scripts;
      if (any && kind != decl.kind) {
        fail(peek(), "a group holds either actions or scripts, not both");
      }
      decl.kind = kind;
      any = true;
      advance();
      decl.members.push_back(parse_name("a member's name"));
    }
    if (!any) fail_expected("the group's members, each as ACTION Name or SCRIPT Name");
    return decl;
  }

  ast::RuleDecl parse_rule(SourcePos pos, ast::RuleSpelling spelling) {
    ast::RuleDecl decl;
    decl.pos = pos;
    decl.spelling = spelling;
    decl.colon = accept(T::colon);
    decl.name = parse_name("the decision rule's name");
    decl.braced = accept(T::lbrace);
    decl.sections.emplace_back();
    decl.sections.back().pos = peek().pos;
    for (;;) {
      if (decl.braced && accept(T::rbrace)) break;
      if (at(K::subset)) {
        ast::RuleSection section;
        section.pos = advance().pos;
        section.subset = parse_name("the subset's name");
        if (accept(K::scale)) section.scale = parse_signed_number("the subset's scale");
        decl.sections.push_back(std::move(section));
      } else if (at(K::factor)) {
        ast::Factor factor;
        factor.pos = advance().pos;
        expect(T::lbrace, "'{' and the factor's condition");
        factor.condition = parse_condition();
        expect(T::rbrace, "'}' to close the factor");
        if (accept(K::influence)) factor.influence = parse_signed_number("the factor's influence");
        decl.sections.back().factors.push_back(std::move(factor));
      } else if (decl.braced) {
        fail_expected("'subset', 'factor' or '}'");
      } else {
        break;  // an unbraced rule ends where its factors end
      }
    }
    if (decl.sections.front().factors.empty() && decl.sections.size() > 1) {
      decl.sections.erase(decl.sections.begin());
    }
    return decl;
  }

  ast::SubsetDecl parse_subset(SourcePos pos) {
    ast::SubsetDecl decl;
    decl.pos = pos;
    decl.colon = accept(T::colon);
    decl.name = parse_name("the subset's name");
    expect(T::lbrace, "'{' and the subset's condition");
    decl.condition = parse_condition();
    expect(T::rbrace, "'}' to close the subset");
    return decl;
  }

  ast::ActorDecl parse_actor(SourcePos pos, bool prop) {
    ast::ActorDecl decl;
    decl.pos = pos;
    decl.prop = prop;
    decl.name = parse_name(prop ? "the prop's name" : "the actor's name");
    expect(T::lbrace, prop ? "'{' to open the prop" : "'{' to open the actor");
    while (!accept(T::rbrace)) {
      if (at(T::end)) fail_expected("'}' to close the actor");
      if (at_property_decl()) {
        decl.properties.push_back(parse_property_decl());
      } else if (at(K::is)) {
        decl.tags.push_back(parse_tags());
      } else if (accept(K::model)) {
        decl.model = parse_name("the model's name");
      } else if (accept(K::controlled)) {
        expect(K::by);
        expect(K::user);
        decl.controlled_by_user = true;
      } else if (accept(K::at)) {
        if (at_signed_number())
          decl.position = parse_vec3("a coordinate");
        else
          decl.place = parse_name("a place or three coordinates");
      } else if (accept(K::uses)) {
        std::vector<ast::Name> groups;
        bool braced = accept(T::lbrace);
        do {
          groups.push_back(parse_name("a group's name"));
          accept(T::comma);
        } while (braced ? !at(T::rbrace) && !at(T::end) : at(T::string));
        if (braced) expect(T::rbrace, "'}' to close the list of groups");
        decl.uses = std::move(groups);
      } else if (at(K::starts)) {
        decl.starts_with_pos = advance().pos;
        expect(K::with);
        expect(T::lbrace, "'{' and the commands the actor starts with");
        while (!accept(T::rbrace)) {
          if (at(T::end)) fail_expected("'}'");
          decl.starts_with.push_back(parse_command());
        }
      } else {
        fail_expected(
            "a property (\"Courage\" is .7), 'model', 'controlled by user', 'at', "
            "'uses', 'starts with' or '}'");
      }
    }
    return decl;
  }

  ast::PlaceDecl parse_place(SourcePos pos) {
    ast::PlaceDecl decl;
    decl.pos = pos;
    decl.name = parse_name("the place's name");
    expect(K::at);
    decl.at = parse_vec3("a coordinate (x y z in metres)");
    return decl;
  }

  ast::BufferDecl parse_buffer(SourcePos pos) {
    ast::BufferDecl decl;
    decl.pos = pos;
    decl.buffer = parse_name("the buffering action's name");
    expect(K::for_);
    decl.buffered = parse_name("the name of the action it buffers");
    return decl;
  }

  ast::ModelDecl parse_model(SourcePos pos) {
    ast::ModelDecl decl;
    decl.pos = pos;
    decl.name = parse_name("the model's name");
    if (accept(K::from)) {
      if (!at(T::string)) fail_expected("the model file's name in quotes, such as \"robot.glb\"");
      const Token& path = advance();
      decl.from = ast::Name{string_value(path), path.pos, true};
      if (!at(T::lbrace)) return decl;  // the file's skeleton, as it is
    }
    expect(T::lbrace, "'{' to open the model");
    while (!accept(T::rbrace)) {
      if (at(T::end)) fail_expected("'}' to close the model");
      if (decl.from && at(K::part)) {
        fail(peek(), "a model from a file has the file's parts: only 'deform' lines may follow it");
      }
      if (at(K::part)) {
        ast::PartDecl part;
        part.pos = advance().pos;
        part.name = parse_name("the part's name");
        for (;;) {
          if (accept(K::on))
            part.parent = parse_name("the parent part's name");
          else if (accept(K::at))
            part.at = parse_vec3("a coordinate (x y z in metres)");
          else if (accept(K::size))
            part.size = parse_vec3("a size (x y z in metres)");
          else if (accept_word("center"))
            part.center = parse_vec3("the shape's centre (x y z in metres)");
          else if (accept_word("flip")) {
            if (!accept_word("pitch")) fail_expected("'pitch' after 'flip'");
            part.flip_pitch = true;
          } else if (accept(K::shape))
            part.shape = parse_name("a shape (box, sphere, cylinder)");
          else if (accept(K::color))
            part.color = parse_name("a colour such as \"#c08040\"");
          else
            break;
        }
        decl.parts.push_back(std::move(part));
      } else if (at(K::deform)) {
        ast::DeformDecl deform;
        deform.pos = advance().pos;
        deform.name = parse_name("the deformation's name (such as SMILE)");
        if (accept(K::on)) deform.part = parse_name("the part it deforms");
        decl.deforms.push_back(std::move(deform));
      } else {
        fail_expected("'part', 'deform' or '}'");
      }
    }
    return decl;
  }

  // --- commands ----------------------------------------------------------------------------

  ast::CommandPtr parse_command() {
    DepthGuard guard(*this);
    auto command = std::make_unique<ast::Command>();
    const Token& first = peek();
    command->pos = first.pos;
    if (first.kind == T::word) {
      switch (first.keyword) {
        case K::do_:
          advance();
          command->explicit_do = true;
          if (at(K::choose)) {
            command->kind = ast::CommandKind::choose;
            advance();
            command->choice = parse_choice_rest(first.pos);
          } else {
            command->name = parse_name("the name of an action or script to do");
          }
          parse_run_modifiers(*command);
          return command;
        case K::choose:
          advance();
          command->kind = ast::CommandKind::choose;
          command->choice = parse_choice_rest(first.pos);
          parse_run_modifiers(*command);
          return command;
        case K::wait:
        case K::continue_:
          advance();
          command->kind = ast::CommandKind::hold;
          command->hold_word =
              first.keyword == K::wait ? ast::HoldWord::wait : ast::HoldWord::continue_;
          if (accept(K::until)) {
            if (accept(T::lbrace)) {
              command->until = parse_condition();
              expect(T::rbrace, "'}' to close the condition");
            } else {
              command->until = parse_condition();
            }
          } else {
            accept(K::for_);
            command->duration = parse_duration();
          }
          return command;
        case K::repeat:
          advance();
          command->kind = ast::CommandKind::repeat;
          return command;
        case K::set:
          advance();
          command->kind = ast::CommandKind::set;
          command->property = parse_unary();
          if (command->property->kind != ExprKind::property) {
            fail_at(command->property->pos,
                    "'set' needs a property, such as: set my \"Appetite\" to 0");
          }
          expect(K::to);
          command->value = parse_expression();
          return command;
        case K::cue:
          advance();
          command->kind = ast::CommandKind::cue;
          if (at(T::lbrace) || at(T::lparen))
            command->recipients = parse_item_list();
          else
            command->recipients.items.push_back(parse_item());
          expect(K::to);
          command->name = parse_name("the name of the script to cue");
          if (accept(K::to)) command->target = parse_target();
          return command;
        case K::say:
          advance();
          command->kind = ast::CommandKind::say;
          if (!at(T::string)) fail_expected("the quoted text to say");
          command->name = parse_name("the text to say");
          return command;
        case K::show:
          advance();
          parse_show(*command);
          return command;
        case K::hide:
          advance();
          command->kind = ast::CommandKind::hide;
          command->name = parse_name("the label of the widget to hide");
          return command;
        case K::steer:
          advance();
          command->kind = ast::CommandKind::steer;
          command->steer = parse_steer();
          return command;
        case K::take:
        case K::drop:
          advance();
          command->kind =
              first.keyword == K::take ? ast::CommandKind::take : ast::CommandKind::drop;
          if (!at_subject_word() && !at(K::choose)) {
            fail_expected(first.keyword == K::take ? "the prop to take, such as: take \"Tray\""
                                                   : "the prop to drop, such as: drop \"Tray\"");
          }
          command->target = parse_target();
          if (first.keyword == K::take && accept(K::otherwise)) {
            if (accept(T::lbrace)) {
              while (!accept(T::rbrace)) {
                if (at(T::end)) fail_expected("'}' to close what to do otherwise");
                command->body.push_back(parse_command());
              }
            } else {
              command->body.push_back(parse_command());
            }
          }
          return command;
        case K::if_:
          fail(peek(),
               "'if' is reserved for a later version of the language; to act on a condition, "
               "hold a clause with 'wait until { … }', or weigh the choices with a decision rule");
        default:
          break;
      }
    }
    if (!at_name()) {
      fail_expected(
          "a command (an action or script name, do, choose, wait, continue, repeat, "
          "set, cue, say, show, hide, steer, take or drop)");
    }
    command->name = parse_name("an action or script name");
    parse_run_modifiers(*command);
    return command;
  }

  ast::Steer parse_steer() {
    static constexpr std::pair<std::string_view, ast::Steer> kWords[] = {
        {"forward", ast::Steer::forward}, {"back", ast::Steer::back},
        {"stop", ast::Steer::stop},       {"left", ast::Steer::left},
        {"right", ast::Steer::right},     {"straight", ast::Steer::straight}};
    if (at(T::word)) {
      for (const auto& [word, steer] : kWords) {
        if (peek().text == word) {
          advance();
          return steer;
        }
      }
    }
    fail_expected("forward, back, stop, left, right or straight after 'steer'");
  }

  void parse_run_modifiers(ast::Command& command) {
    for (;;) {
      if (at(K::for_) && !command.duration) {
        advance();
        command.duration = parse_duration();
      } else if (at(K::to) && !command.target) {
        advance();
        command.target = parse_target();
      } else if ((at(K::toward) || at(K::towards)) && !command.target) {
        advance();
        command.toward = true;
        command.target = parse_target();
      } else {
        return;
      }
    }
  }

  // show button "Tell a joke" to do "Tell Joke"
  // show slider "Mood" for my "mood" [from 0 to 1]
  // show choice "Gesture" from { "Wave_left" "Wave_right" }
  void parse_show(ast::Command& command) {
    command.kind = ast::CommandKind::show;
    if (accept(K::button)) {
      command.widget = ast::WidgetKind::button;
      command.name = parse_name("the button's label");
      expect(K::to);
      if (accept(T::lbrace)) {
        while (!accept(T::rbrace)) {
          if (at(T::end)) fail_expected("'}'");
          command.body.push_back(parse_command());
        }
      } else {
        command.body.push_back(parse_command());
      }
    } else if (accept(K::slider)) {
      command.widget = ast::WidgetKind::slider;
      command.name = parse_name("the slider's label");
      expect(K::for_);
      command.property = parse_unary();
      if (command.property->kind != ExprKind::property) {
        fail_at(command.property->pos,
                "a slider sets a property, such as: show slider \"Mood\" for my \"mood\"");
      }
      if (accept(K::from)) {
        command.low = parse_expression();
        expect(K::to);
        command.high = parse_expression();
      }
    } else if (accept(K::choice)) {
      command.widget = ast::WidgetKind::choice;
      command.name = parse_name("the choice list's label");
      expect(K::from);
      bool braced = at(T::lbrace);
      if (!braced && !at(T::lparen)) fail_expected("'{' and the options");
      advance();
      while (!accept(braced ? T::rbrace : T::rparen)) {
        if (at(T::end)) fail_expected(braced ? "'}'" : "')'");
        command.options.push_back(parse_name("an option (an action or script name)"));
      }
    } else {
      fail_expected("'button', 'slider' or 'choice' after 'show'");
    }
  }

  // After `choose`: from LIST [based on "rule"].
  std::shared_ptr<ast::Choice> parse_choice_rest(SourcePos pos) {
    auto choice = std::make_shared<ast::Choice>();
    choice->pos = pos;
    expect(K::from);
    choice->from = parse_item_list();
    if (accept(K::based)) {
      expect(K::on);
      choice->rule = parse_name("the decision rule's name");
    }
    return choice;
  }

  ast::ItemList parse_item_list() {
    ast::ItemList list;
    DepthGuard guard(*this);
    T close = T::rbrace;
    if (accept(T::lparen)) {
      list.parenthesized = true;
      close = T::rparen;
    } else {
      expect(T::lbrace, "'{' and the list of candidates");
    }
    while (!accept(close)) {
      if (at(T::end)) fail_expected(close == T::rbrace ? "'}' to close the list" : "')'");
      if (accept(T::comma)) continue;
      list.items.push_back(parse_item());
    }
    return list;
  }

  bool at_subject_word() const { return at(K::player) || at(K::me) || at(K::it) || at_name(); }

  ast::Item parse_item() {
    ast::Item item;
    item.pos = peek().pos;
    if (accept(K::entire)) {
      item.kind = ast::ItemKind::entire_set;
      expect(K::set);
      expect(K::of);
      item.name = parse_name("the name of a group");
    } else if (at(K::others) || at(K::everyone)) {
      item.kind = at(K::others) ? ast::ItemKind::others : ast::ItemKind::everyone;
      advance();
      if (accept(K::except)) {
        do {
          item.except.push_back(parse_primary());
          accept(T::comma);
        } while (at_subject_word());
      }
    } else if (at(K::player) || at(K::me) || at(K::it)) {
      item.kind = ast::ItemKind::subject;
      item.subject = at(K::player) ? ast::Subject::player
                     : at(K::me)   ? ast::Subject::me
                                   : ast::Subject::it;
      advance();
    } else {
      item.kind = ast::ItemKind::name;
      item.name = parse_name("a candidate (a name, 'entire set of', 'others' or 'everyone')");
      if (at_signed_number()) item.weight = parse_signed_number("a weight");
    }
    return item;
  }

  // A target: "Camera", me, player, center, choose from { ... }.
  ExprPtr parse_target() {
    if (at(K::choose)) {
      auto expr = std::make_unique<ast::Expr>();
      expr->kind = ExprKind::choose;
      expr->pos = advance().pos;
      expr->choice = parse_choice_rest(expr->pos);
      return expr;
    }
    return parse_primary();
  }

  // --- conditions --------------------------------------------------------------------------

  ast::ConditionPtr make_condition(ast::ConditionKind kind, SourcePos pos) {
    auto condition = std::make_unique<ast::Condition>();
    condition->kind = kind;
    condition->pos = pos;
    return condition;
  }

  ast::ConditionPtr parse_condition() {
    DepthGuard guard(*this);
    auto left = parse_and_condition();
    while (at(K::or_)) {
      SourcePos pos = advance().pos;
      auto node = make_condition(ast::ConditionKind::either, pos);
      node->operands.push_back(std::move(left));
      node->operands.push_back(parse_and_condition());
      left = std::move(node);
    }
    return left;
  }

  ast::ConditionPtr parse_and_condition() {
    auto left = parse_not_condition();
    while (at(K::and_)) {
      SourcePos pos = advance().pos;
      auto node = make_condition(ast::ConditionKind::both, pos);
      node->operands.push_back(std::move(left));
      node->operands.push_back(parse_not_condition());
      left = std::move(node);
    }
    return left;
  }

  ast::ConditionPtr parse_not_condition() {
    DepthGuard guard(*this);
    if (at(K::not_)) {
      SourcePos pos = advance().pos;
      auto node = make_condition(ast::ConditionKind::negation, pos);
      node->operands.push_back(parse_not_condition());
      return node;
    }
    return parse_comparison();
  }

  ast::ConditionPtr parse_comparison() {
    SourcePos pos = peek().pos;
    ExprPtr left;
    if (at(T::lparen)) {
      // ( condition ), or a parenthesised expression that a comparison follows.
      advance();
      auto inner = parse_condition();
      expect(T::rparen, "')'");
      bool arithmetic = at(T::plus) || at(T::minus) || at(T::star) || at(T::slash);
      if (inner->kind != ast::ConditionKind::value || !(at_comparator() || arithmetic)) {
        return inner;
      }
      left = std::move(inner->left);
      left = parse_binary_rest(std::move(left));
    } else {
      left = parse_expression();
    }
    return parse_comparator(std::move(left), pos);
  }

  bool at_comparator() const {
    return at(K::equals) || at(K::equal) || at(K::is) || at(K::does) || at(K::doesnt);
  }

  ast::ConditionPtr parse_comparator(ExprPtr left, SourcePos pos) {
    using ast::Comparison;
    using ast::ConditionKind;
    using ast::Wording;
    if (accept(K::equals)) {
      return finish_compare(std::move(left), pos, Comparison::equals, false, Wording::plain);
    }
    if (at(K::does) || at(K::doesnt)) {
      Wording wording = Wording::doesnt;
      if (accept(K::does)) {
        expect(K::not_);
        wording = Wording::does_not;
      } else {
        advance();
      }
      expect(K::equal);
      return finish_compare(std::move(left), pos, Comparison::equals, true, wording);
    }
    if (!at(K::is)) {
      auto node = make_condition(ConditionKind::value, pos);
      node->left = std::move(left);
      return node;
    }
    advance();  // is
    bool negated = accept(K::not_);
    Wording wording = negated ? Wording::is_not : Wording::plain;
    if (accept(K::greater)) {
      expect(K::than);
      return finish_compare(std::move(left), pos, Comparison::greater_than, negated, wording);
    }
    if (accept(K::less)) {
      expect(K::than);
      return finish_compare(std::move(left), pos, Comparison::less_than, negated, wording);
    }
    if (accept(K::equal)) {
      expect(K::to);
      return finish_compare(std::move(left), pos, Comparison::equals, negated, wording);
    }
    if (accept(K::between)) {
      auto node = make_condition(ConditionKind::compare, pos);
      node->comparison = Comparison::between;
      node->negated = negated;
      node->wording = wording;
      node->left = std::move(left);
      node->right = parse_expression();
      expect(K::and_);
      node->right_high = parse_expression();
      parse_spread(*node);
      return node;
    }
    if (accept(K::done)) {
      auto node = make_condition(ConditionKind::is_done, pos);
      node->negated = negated;
      bool named = left->kind == ExprKind::text ||
                   (left->kind == ExprKind::subject && left->subject == ast::Subject::named);
      if (!named) {
        fail_at(left->pos, "'is done' needs the name of an action, such as: \"bow\" is done");
      }
      node->tag = left->kind == ExprKind::text ? left->name : left->owner;
      return node;
    }
    if (accept(K::held)) {
      auto node = make_condition(ConditionKind::is_held, pos);
      node->negated = negated;
      node->left = std::move(left);
      if (accept(K::by)) node->right = parse_primary();
      return node;
    }
    if (at(T::string)) return parse_tag_run(std::move(left), negated);
    fail_expected(
        "'greater than', 'less than', 'equal to', 'between', 'done', 'held' or a quoted tag "
        "after 'is'");
  }

  // it is "reactive" and "conversational" or "generic": tags of one subject, `and` binding
  // tighter than `or`.
  ast::ConditionPtr parse_tag_run(ExprPtr subject, bool negated) {
    auto make_tag = [&] {
      auto node = make_condition(ast::ConditionKind::is_tag, peek().pos);
      node->negated = negated;
      node->wording = negated ? ast::Wording::is_not : ast::Wording::plain;
      node->left = clone(*subject);
      node->tag = parse_name("a quoted tag");
      return node;
    };
    auto tag_follows = [&] {
      if (!(at(K::and_) || at(K::or_)) || peek(1).kind != T::string) return false;
      const Token& after = peek(2);
      return after.kind == T::rbrace || after.kind == T::rparen || after.kind == T::end ||
             (after.kind == T::word && (after.keyword == K::and_ || after.keyword == K::or_));
    };
    auto join = [&](ast::ConditionKind kind, SourcePos pos, ast::ConditionPtr a,
                    ast::ConditionPtr b) {
      auto node = make_condition(kind, pos);
      node->operands.push_back(std::move(a));
      node->operands.push_back(std::move(b));
      return node;
    };
    ast::ConditionPtr result;  // the terms joined by `or` so far
    SourcePos or_pos;
    ast::ConditionPtr term = make_tag();
    while (tag_follows()) {
      bool is_and = at(K::and_);
      SourcePos pos = advance().pos;
      if (is_and) {
        term = join(ast::ConditionKind::both, pos, std::move(term), make_tag());
      } else {
        result = result
                     ? join(ast::ConditionKind::either, or_pos, std::move(result), std::move(term))
                     : std::move(term);
        or_pos = pos;
        term = make_tag();
      }
    }
    if (!result) return term;
    return join(ast::ConditionKind::either, or_pos, std::move(result), std::move(term));
  }

  ast::ConditionPtr finish_compare(ExprPtr left, SourcePos pos, ast::Comparison comparison,
                                   bool negated, ast::Wording wording) {
    auto node = make_condition(ast::ConditionKind::compare, pos);
    node->comparison = comparison;
    node->negated = negated;
    node->wording = wording;
    node->left = std::move(left);
    node->right = parse_expression();
    parse_spread(*node);
    return node;
  }

  // to within S | to within S below [and S above] | to within S above [and S below]
  void parse_spread(ast::Condition& node) {
    if (!(at(K::to) && at_ahead(1, K::within))) return;
    advance();
    advance();
    ExprPtr first = parse_expression();
    auto side = [&]() -> int {
      if (accept(K::below)) return -1;
      if (accept(K::above)) return 1;
      return 0;
    };
    int first_side = side();
    if (first_side == 0) {
      node.spread.both = std::move(first);
      return;
    }
    (first_side < 0 ? node.spread.below : node.spread.above) = std::move(first);
    // `and S above`: only when a number and the other side follow; else `and` joins conditions.
    if (!at(K::and_)) return;
    std::size_t number_at =
        peek(1).kind == T::number                                                              ? 1
        : ((peek(1).kind == T::minus || peek(1).kind == T::plus) && peek(2).kind == T::number) ? 2
                                                                                               : 0;
    K other = first_side < 0 ? K::above : K::below;
    if (number_at == 0 || !at_ahead(number_at + 1, other)) return;
    advance();  // and
    ExprPtr second = parse_expression();
    expect(other);
    (first_side < 0 ? node.spread.above : node.spread.below) = std::move(second);
  }

  static ExprPtr clone(const ast::Expr& expr) {
    auto copy = std::make_unique<ast::Expr>();
    copy->kind = expr.kind;
    copy->pos = expr.pos;
    copy->number = expr.number;
    copy->name = expr.name;
    copy->subject = expr.subject;
    copy->owner = expr.owner;
    copy->choice = expr.choice;
    copy->of_form = expr.of_form;
    for (const ExprPtr& operand : expr.operands) copy->operands.push_back(clone(*operand));
    return copy;
  }

  // --- expressions -------------------------------------------------------------------------

  ExprPtr make_expr(ExprKind kind, SourcePos pos) {
    auto expr = std::make_unique<ast::Expr>();
    expr->kind = kind;
    expr->pos = pos;
    return expr;
  }

  ExprPtr parse_expression() {
    DepthGuard guard(*this);
    return parse_binary_rest(parse_term());
  }

  // Inside an interpolant list `{ N0 -N1 0 }`, a sign with space before it and none after
  // starts the next interpolant, as in MATLAB's brackets; `N0 - N1` and `N0-N1` subtract.
  bool sign_starts_new_item() const {
    return in_list_ && peek().space_before && !peek(1).space_before;
  }

  ExprPtr parse_binary_rest(ExprPtr left) {
    for (;;) {
      if (at(T::star) || at(T::slash)) {
        // Only reached when `left` came from a parenthesised condition; parse_term handles
        // ordinary products.
        left = parse_term_rest(std::move(left));
        continue;
      }
      if (!(at(T::plus) || at(T::minus)) || sign_starts_new_item()) return left;
      ExprKind kind = at(T::plus) ? ExprKind::add : ExprKind::subtract;
      SourcePos pos = advance().pos;
      auto node = make_expr(kind, pos);
      node->operands.push_back(std::move(left));
      node->operands.push_back(parse_term());
      left = std::move(node);
    }
  }

  ExprPtr parse_term() { return parse_term_rest(parse_unary()); }

  ExprPtr parse_term_rest(ExprPtr left) {
    while (at(T::star) || at(T::slash)) {
      ExprKind kind = at(T::star) ? ExprKind::multiply : ExprKind::divide;
      SourcePos pos = advance().pos;
      auto node = make_expr(kind, pos);
      node->operands.push_back(std::move(left));
      node->operands.push_back(parse_unary());
      left = std::move(node);
    }
    return left;
  }

  ExprPtr parse_unary() {
    DepthGuard guard(*this);
    if (at(T::minus)) {
      SourcePos pos = advance().pos;
      if (at(T::number)) {  // fold -3 into a number so it prints back as written
        auto expr = make_expr(ExprKind::number, pos);
        expr->number = -advance().number;
        return expr;
      }
      auto node = make_expr(ExprKind::negate, pos);
      node->operands.push_back(parse_unary());
      return node;
    }
    if (accept(T::plus)) return parse_unary();
    return parse_primary();
  }

  ast::Subject pronoun_subject(K keyword) const {
    switch (keyword) {
      case K::my:
      case K::me:
        return ast::Subject::me;
      case K::its:
      case K::it:
        return ast::Subject::it;
      default:
        return ast::Subject::his_her;
    }
  }

  // After a property's name: its argument, as in my "sympathy toward" player.
  void parse_property_argument(ast::Expr& property) {
    if (in_list_) return;
    if (at(K::player) || at(K::me) || at(K::it) || at(T::string) ||
        (at(T::word) && peek().keyword == K::none && !is_noise_word(peek().text))) {
      property.operands.push_back(parse_primary());
    }
  }

  ExprPtr parse_primary() {
    DepthGuard guard(*this);
    const Token& token = peek();
    switch (token.kind) {
      case T::number: {
        advance();
        auto expr = make_expr(ExprKind::number, token.pos);
        expr->number = token.number;
        return expr;
      }
      case T::string: {
        advance();
        ast::Name name{string_value(token), token.pos, true};
        if (accept(K::of)) {  // "mood" of "Otto"
          auto expr = make_expr(ExprKind::property, token.pos);
          expr->name = std::move(name);
          expr->of_form = true;
          set_owner(*expr, parse_primary());
          return expr;
        }
        auto expr = make_expr(ExprKind::text, token.pos);
        expr->name = std::move(name);
        return expr;
      }
      case T::lparen: {
        advance();
        bool saved = in_list_;
        in_list_ = false;
        auto inner = parse_expression();
        in_list_ = saved;
        expect(T::rparen, "')'");
        return inner;
      }
      case T::word:
        break;
      default:
        fail_expected("a value (a number, a name, or a property such as my \"mood\")");
    }
    advance();
    switch (token.keyword) {
      case K::my:
      case K::its:
      case K::his:
      case K::her:
      case K::his_her:
      case K::their: {
        if (accept(K::location)) {
          auto expr = make_expr(ExprKind::location, token.pos);
          expr->subject = pronoun_subject(token.keyword);
          return expr;
        }
        auto expr = make_expr(ExprKind::property, token.pos);
        expr->subject = pronoun_subject(token.keyword);
        if (!at(T::string))
          fail_expected(fmt::format("a quoted property name after '{}'", token.text));
        expr->name = parse_name("a property name");
        parse_property_argument(*expr);
        return expr;
      }
      case K::location: {
        auto expr = make_expr(ExprKind::location, token.pos);
        expr->of_form = true;
        expect(K::of);
        set_owner(*expr, parse_primary());
        return expr;
      }
      case K::me:
      case K::it:
      case K::player: {
        auto expr = make_expr(ExprKind::subject, token.pos);
        expr->subject = token.keyword == K::me   ? ast::Subject::me
                        : token.keyword == K::it ? ast::Subject::it
                                                 : ast::Subject::player;
        return expr;
      }
      case K::current: {
        auto expr = make_expr(ExprKind::subject, token.pos);
        expr->subject = ast::Subject::current;
        expr->owner = parse_name("the name of a script group after 'current'");
        return expr;
      }
      case K::choose: {
        auto expr = make_expr(ExprKind::choose, token.pos);
        expr->choice = parse_choice_rest(token.pos);
        return expr;
      }
      case K::true_:
      case K::false_:
      case K::yes:
      case K::no: {
        auto expr = make_expr(ExprKind::truth, token.pos);
        expr->number = (token.keyword == K::true_ || token.keyword == K::yes) ? 1 : 0;
        expr->name = ast::Name{std::string(token.text), token.pos, false};
        return expr;
      }
      case K::none:
        break;
      default:
        fail(token, fmt::format("expected a value, found the keyword '{}'", token.text));
    }
    std::string_view word = token.text;
    if (is_noise_word(word)) {
      auto expr = make_expr(ExprKind::noise, token.pos);
      expr->number = word[1] - '0';
      return expr;
    }
    if (word == "t") return make_expr(ExprKind::time, token.pos);
    if (word == "pi") {
      auto expr = make_expr(ExprKind::number, token.pos);
      expr->number = M_PI;
      expr->name = ast::Name{"pi", token.pos, false};
      return expr;
    }
    if (at(T::lparen) && !peek().space_before) {  // a call: sin(t), or a native signal
      auto expr = make_expr(ExprKind::call, token.pos);
      expr->name = ast::Name{std::string(word), token.pos, false};
      advance();
      bool saved = in_list_;
      in_list_ = false;
      if (!at(T::rparen)) {
        do {
          expr->operands.push_back(parse_expression());
        } while (accept(T::comma));
      }
      in_list_ = saved;
      expect(T::rparen, "')' to close the call");
      return expr;
    }
    auto expr = make_expr(ExprKind::subject, token.pos);
    expr->subject = ast::Subject::named;
    expr->owner = ast::Name{std::string(word), token.pos, false};
    return expr;
  }

  // Moves a reference expression (me, player, "Otto", current "G") into `expr`'s owner.
  void set_owner(ast::Expr& expr, ExprPtr owner) {
    if (owner->kind == ExprKind::subject) {
      expr.subject = owner->subject;
      expr.owner = owner->owner;
    } else if (owner->kind == ExprKind::text) {
      expr.subject = ast::Subject::named;
      expr.owner = owner->name;
    } else {
      fail_at(owner->pos, "expected whose property this is (me, it, player or a name) after 'of'");
    }
  }

  const std::vector<Token>& tokens_;
  std::uint32_t file_id_;
  Diagnostics& diagnostics_;
  std::size_t index_ = 0;
  int depth_ = 0;
  bool in_list_ = false;
};

}  // namespace

ast::File parse_file(const std::vector<Token>& tokens, std::uint32_t file_id,
                     Diagnostics& diagnostics) {
  return Parser(tokens, file_id, diagnostics).parse_file();
}

std::vector<ast::CommandPtr> parse_commands(const std::vector<Token>& tokens,
                                            Diagnostics& diagnostics) {
  return Parser(tokens, SourcePos::kNoFile, diagnostics).parse_commands();
}

}  // namespace improv::lang
