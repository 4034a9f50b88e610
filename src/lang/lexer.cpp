#include "lang/lexer.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <unordered_map>

#include "base/utf8.h"

namespace improv::lang {
namespace {

struct KeywordEntry {
  std::string_view text;
  Keyword keyword;
};

constexpr KeywordEntry kKeywords[] = {
    {"define", Keyword::define},
    {"include", Keyword::include},
    {"action", Keyword::action},
    {"actions", Keyword::actions},
    {"script", Keyword::script},
    {"scripts", Keyword::scripts},
    {"group", Keyword::group},
    {"decision", Keyword::decision},
    {"rule", Keyword::rule},
    {"decision_rule", Keyword::decision_rule},
    {"subset", Keyword::subset},
    {"factor", Keyword::factor},
    {"influence", Keyword::influence},
    {"scale", Keyword::scale},
    {"actor", Keyword::actor},
    {"prop", Keyword::prop},
    {"place", Keyword::place},
    {"buffer", Keyword::buffer},
    {"model", Keyword::model},
    {"part", Keyword::part},
    {"on", Keyword::on},
    {"at", Keyword::at},
    {"size", Keyword::size},
    {"shape", Keyword::shape},
    {"color", Keyword::color},
    {"deform", Keyword::deform},
    {"of", Keyword::of},
    {"do", Keyword::do_},
    {"to", Keyword::to},
    {"toward", Keyword::toward},
    {"towards", Keyword::towards},
    {"wait", Keyword::wait},
    {"until", Keyword::until},
    {"continue", Keyword::continue_},
    {"for", Keyword::for_},
    {"between", Keyword::between},
    {"and", Keyword::and_},
    {"or", Keyword::or_},
    {"not", Keyword::not_},
    {"repeat", Keyword::repeat},
    {"set", Keyword::set},
    {"cue", Keyword::cue},
    {"choose", Keyword::choose},
    {"from", Keyword::from},
    {"based", Keyword::based},
    {"entire", Keyword::entire},
    {"others", Keyword::others},
    {"except", Keyword::except},
    {"everyone", Keyword::everyone},
    {"player", Keyword::player},
    {"me", Keyword::me},
    {"my", Keyword::my},
    {"it", Keyword::it},
    {"its", Keyword::its},
    {"his", Keyword::his},
    {"her", Keyword::her},
    {"his/her", Keyword::his_her},
    {"their", Keyword::their},
    {"current", Keyword::current},
    {"is", Keyword::is},
    {"does", Keyword::does},
    {"doesn't", Keyword::doesnt},
    {"equal", Keyword::equal},
    {"equals", Keyword::equals},
    {"greater", Keyword::greater},
    {"less", Keyword::less},
    {"than", Keyword::than},
    {"within", Keyword::within},
    {"above", Keyword::above},
    {"below", Keyword::below},
    {"done", Keyword::done},
    {"location", Keyword::location},
    {"second", Keyword::second},
    {"seconds", Keyword::seconds},
    {"minute", Keyword::minute},
    {"minutes", Keyword::minutes},
    {"say", Keyword::say},
    {"true", Keyword::true_},
    {"false", Keyword::false_},
    {"yes", Keyword::yes},
    {"no", Keyword::no},
    {"controlled", Keyword::controlled},
    {"by", Keyword::by},
    {"user", Keyword::user},
    {"starts", Keyword::starts},
    {"with", Keyword::with},
    {"tempo", Keyword::tempo},
    {"transition", Keyword::transition},
    {"lasts", Keyword::lasts},
    {"moves", Keyword::moves},
    {"turns", Keyword::turns},
    {"speed", Keyword::speed},
    {"uses", Keyword::uses},
    {"show", Keyword::show},
    {"hide", Keyword::hide},
    {"steer", Keyword::steer},
    {"take", Keyword::take},
    {"drop", Keyword::drop},
    {"otherwise", Keyword::otherwise},
    {"held", Keyword::held},
    {"button", Keyword::button},
    {"slider", Keyword::slider},
    {"choice", Keyword::choice},
    {"if", Keyword::if_},
    {"then", Keyword::then},
    {"else", Keyword::else_},
};

constexpr std::size_t kLongestKeyword = 16;

const std::unordered_map<std::string_view, Keyword>& keyword_table() {
  static const auto* table = [] {
    auto* map = new std::unordered_map<std::string_view, Keyword>();
    for (const KeywordEntry& entry : kKeywords) map->emplace(entry.text, entry.keyword);
    return map;
  }();
  return *table;
}

Keyword classify(std::string_view word) {
  if (word.size() > kLongestKeyword) return Keyword::none;
  std::array<char, kLongestKeyword> lower{};
  for (std::size_t i = 0; i < word.size(); ++i) {
    char c = word[i];
    lower[i] = (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c;
  }
  auto found = keyword_table().find(std::string_view(lower.data(), word.size()));
  return found == keyword_table().end() ? Keyword::none : found->second;
}

bool is_alpha(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; }
bool is_digit(char c) { return c >= '0' && c <= '9'; }
bool is_word_char(char c) { return is_alpha(c) || is_digit(c); }

// Typographic quotes pasted from a PDF: “ and ” in UTF-8. Both open and close a name.
bool is_curly_quote(std::string_view text, std::size_t at) {
  return at + 2 < text.size() && static_cast<unsigned char>(text[at]) == 0xE2 &&
         static_cast<unsigned char>(text[at + 1]) == 0x80 &&
         (static_cast<unsigned char>(text[at + 2]) == 0x9C ||
          static_cast<unsigned char>(text[at + 2]) == 0x9D);
}

class Lexer {
 public:
  Lexer(const SourceFile& file, std::uint32_t file_id, Diagnostics& diagnostics)
      : text_(file.text()), file_id_(file_id), diagnostics_(diagnostics) {}

  std::vector<Token> run() {
    std::vector<Token> tokens;
    tokens.reserve(text_.size() / 4 + 1);
    for (;;) {
      bool space = skip_space_and_comments();
      Token token;
      token.space_before = space || tokens.empty();
      token.pos = here();
      if (at_ >= text_.size()) {
        token.kind = TokenKind::end;
        tokens.push_back(token);
        return tokens;
      }
      if (lex_one(token)) tokens.push_back(token);
    }
  }

 private:
  SourcePos here() const {
    return SourcePos{file_id_, line_, static_cast<std::uint32_t>(at_ - line_start_ + 1)};
  }

  bool skip_space_and_comments() {
    bool skipped = false;
    while (at_ < text_.size()) {
      char c = text_[at_];
      if (c == '\n') {
        ++at_;
        ++line_;
        line_start_ = at_;
      } else if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
        ++at_;
      } else if (c == '-' && at_ + 1 < text_.size() && text_[at_ + 1] == '-') {
        while (at_ < text_.size() && text_[at_] != '\n') ++at_;
      } else {
        break;
      }
      skipped = true;
    }
    return skipped;
  }

  // Lexes one token at at_ into `token`; false if the input there was skipped as malformed.
  bool lex_one(Token& token) {
    std::size_t begin = at_;
    char c = text_[at_];
    auto single = [&](TokenKind kind) {
      ++at_;
      token.kind = kind;
      token.text = text_.substr(begin, 1);
      return true;
    };
    switch (c) {
      case '{':
        return single(TokenKind::lbrace);
      case '}':
        return single(TokenKind::rbrace);
      case '(':
        return single(TokenKind::lparen);
      case ')':
        return single(TokenKind::rparen);
      case ':':
        return single(TokenKind::colon);
      case ',':
        return single(TokenKind::comma);
      case '+':
        return single(TokenKind::plus);
      case '-':
        return single(TokenKind::minus);
      case '*':
        return single(TokenKind::star);
      case '/':
        return single(TokenKind::slash);
      case '"':
        return lex_string(token, 1);
      default:
        break;
    }
    if (is_curly_quote(text_, at_)) return lex_string(token, 3);
    if (is_digit(c) || (c == '.' && at_ + 1 < text_.size() && is_digit(text_[at_ + 1]))) {
      return lex_number(token);
    }
    if (is_alpha(c)) return lex_word(token);
    bad_characters(token.pos);
    return false;
  }

  // True when no token can start at at_: a stray character, a control character, a byte that is
  // not UTF-8, or a point that no digit follows.
  bool at_bad_character() const {
    char c = text_[at_];
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v') return false;
    if (std::string_view("{}():,+-*/\"").find(c) != std::string_view::npos) return false;
    if (is_digit(c) || is_alpha(c) || is_curly_quote(text_, at_)) return false;
    return !(c == '.' && at_ + 1 < text_.size() && is_digit(text_[at_ + 1]));
  }

  // Skips a run of bad characters from at_ and reports it once, at its first character, quoting
  // at most a few of them: a line of 30,000 '@' is one error, not 30,000.
  void bad_characters(SourcePos pos) {
    constexpr std::size_t kQuoted = 8;
    std::size_t begin = at_, count = 0;
    std::string quoted;
    while (at_ < text_.size() && at_bad_character()) {
      std::size_t length = utf8::char_length(text_, at_);
      auto byte = static_cast<unsigned char>(text_[at_]);
      if (count < kQuoted) {
        if (length == 0 || byte < 0x20 || byte == 0x7f)
          quoted += fmt::format("\\x{:02x}", byte);
        else
          quoted += text_.substr(at_, length);
      }
      at_ += std::max<std::size_t>(length, 1);
      ++count;
    }
    auto lead = static_cast<unsigned char>(text_[begin]);
    if (count > 1) {
      diagnostics_.error(pos, fmt::format("unexpected characters '{}{}' ({} of them)", quoted,
                                          count > kQuoted ? "…" : "", count));
    } else if (lead == '.') {
      diagnostics_.error(pos, "a number needs a digit after its decimal point");
    } else if (lead < 0x20 || lead == 0x7f) {
      diagnostics_.error(pos, fmt::format("unexpected control character (code {})", lead));
    } else if (utf8::char_length(text_, begin) == 0) {
      diagnostics_.error(pos,
                         fmt::format("unexpected byte 0x{:02x}: the file is not UTF-8 here", lead));
    } else {
      diagnostics_.error(pos, fmt::format("unexpected character '{}'", quoted));
    }
  }

  bool lex_string(Token& token, std::size_t quote_length) {
    std::size_t begin = at_;
    at_ += quote_length;
    for (;;) {
      if (at_ >= text_.size() || text_[at_] == '\n') {
        diagnostics_.error(token.pos,
                           "unterminated name: a quoted name must end with \" on the same line");
        token.kind = TokenKind::string;
        token.text = text_.substr(begin, at_ - begin);
        return true;
      }
      char c = text_[at_];
      if (c == '\\' && at_ + 1 < text_.size() &&
          (text_[at_ + 1] == '"' || text_[at_ + 1] == '\\')) {
        at_ += 2;
        continue;
      }
      if (c == '"') {
        ++at_;
        break;
      }
      if (is_curly_quote(text_, at_)) {
        at_ += 3;
        break;
      }
      ++at_;
    }
    token.kind = TokenKind::string;
    token.text = text_.substr(begin, at_ - begin);
    // Names and texts reach the trace, the page and other programs, which all read UTF-8.
    if (std::size_t bad = utf8::find_invalid(token.text); bad != std::string_view::npos) {
      SourcePos pos = token.pos;
      pos.column += static_cast<std::uint32_t>(bad);
      diagnostics_.error(pos, fmt::format("a quoted name or text must be UTF-8, and byte 0x{:02x} "
                                          "here is not",
                                          static_cast<unsigned char>(token.text[bad])));
    }
    return true;
  }

  bool lex_number(Token& token) {
    std::size_t begin = at_;
    while (at_ < text_.size() && is_digit(text_[at_])) ++at_;
    if (at_ < text_.size() && text_[at_] == '.') {
      ++at_;
      while (at_ < text_.size() && is_digit(text_[at_])) ++at_;
    }
    // A number runs into letters, digits or another point: "1.2.3", "5abc", "3x".
    if (at_ < text_.size() && (is_word_char(text_[at_]) || text_[at_] == '.')) {
      while (at_ < text_.size() && (is_word_char(text_[at_]) || text_[at_] == '.')) ++at_;
      diagnostics_.error(token.pos,
                         fmt::format("malformed number '{}'", text_.substr(begin, at_ - begin)));
      token.kind = TokenKind::number;
      token.text = text_.substr(begin, at_ - begin);
      token.number = 0;
      return true;
    }
    token.kind = TokenKind::number;
    token.text = text_.substr(begin, at_ - begin);
    std::string_view digits = token.text;
    std::string padded;
    if (digits.front() == '.') {
      padded = "0";
      padded += digits;
      digits = padded;
    }
    if (digits.back() == '.') digits.remove_suffix(1);
    auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), token.number);
    if (error != std::errc() || end != digits.data() + digits.size()) {
      diagnostics_.error(token.pos, fmt::format("malformed number '{}'", token.text));
      token.number = 0;
    }
    return true;
  }

  bool lex_word(Token& token) {
    std::size_t begin = at_;
    auto run = [&] {
      while (at_ < text_.size() && is_word_char(text_[at_])) ++at_;
    };
    run();
    // "doesn't": one apostrophe inside a word; the typographic one (U+2019) as well.
    if (at_ + 1 < text_.size() && text_[at_] == '\'' && is_alpha(text_[at_ + 1])) {
      ++at_;
      run();
    } else if (at_ + 3 < text_.size() && static_cast<unsigned char>(text_[at_]) == 0xE2 &&
               static_cast<unsigned char>(text_[at_ + 1]) == 0x80 &&
               static_cast<unsigned char>(text_[at_ + 2]) == 0x99 && is_alpha(text_[at_ + 3])) {
      std::size_t before = at_ - begin;
      at_ += 3;
      run();
      std::string plain(text_.substr(begin, before));
      plain += '\'';
      plain += text_.substr(begin + before + 3, at_ - begin - before - 3);
      token.kind = TokenKind::word;
      token.text = text_.substr(begin, at_ - begin);
      token.keyword = classify(plain);
      return true;
    }
    // "R_HAND.x": a part and one of its DOFs.
    if (at_ + 1 < text_.size() && text_[at_] == '.' && is_alpha(text_[at_ + 1])) {
      ++at_;
      run();
    }
    std::string_view word = text_.substr(begin, at_ - begin);
    // "his/her" is one pronoun.
    if (at_ < text_.size() && text_[at_] == '/' && classify(word) == Keyword::his) {
      std::size_t after = at_ + 1;
      std::size_t end = after;
      while (end < text_.size() && is_word_char(text_[end])) ++end;
      if (classify(text_.substr(after, end - after)) == Keyword::her) {
        at_ = end;
        token.kind = TokenKind::word;
        token.text = text_.substr(begin, at_ - begin);
        token.keyword = Keyword::his_her;
        return true;
      }
    }
    token.kind = TokenKind::word;
    token.text = word;
    token.keyword = classify(word);
    return true;
  }

  std::string_view text_;
  std::uint32_t file_id_;
  Diagnostics& diagnostics_;
  std::size_t at_ = 0;
  std::size_t line_start_ = 0;
  std::uint32_t line_ = 1;
};

}  // namespace

std::string_view keyword_text(Keyword keyword) {
  for (const KeywordEntry& entry : kKeywords) {
    if (entry.keyword == keyword) return entry.text;
  }
  return "";
}

std::vector<std::string_view> keyword_texts() {
  std::vector<std::string_view> words;
  for (int k = 1; k <= static_cast<int>(Keyword::else_); ++k) {
    const std::string_view text = keyword_text(static_cast<Keyword>(k));
    if (!text.empty()) words.push_back(text);
  }
  return words;
}

std::vector<Token> lex(const SourceFile& file, std::uint32_t file_id, Diagnostics& diagnostics) {
  return Lexer(file, file_id, diagnostics).run();
}

std::string string_value(const Token& token) {
  std::string_view raw = token.text;
  // Strip the opening and, when present, the closing quote (one byte or a 3-byte curly quote).
  std::size_t open = raw.size() >= 3 && static_cast<unsigned char>(raw[0]) == 0xE2 ? 3 : 1;
  raw.remove_prefix(std::min(open, raw.size()));
  if (!raw.empty() && raw.back() == '"') {
    raw.remove_suffix(1);
  } else if (raw.size() >= 3 && static_cast<unsigned char>(raw[raw.size() - 3]) == 0xE2 &&
             static_cast<unsigned char>(raw[raw.size() - 2]) == 0x80 &&
             (static_cast<unsigned char>(raw.back()) == 0x9C ||
              static_cast<unsigned char>(raw.back()) == 0x9D)) {
    raw.remove_suffix(3);
  }
  std::string value;
  value.reserve(raw.size());
  for (std::size_t i = 0; i < raw.size(); ++i) {
    if (raw[i] == '\\' && i + 1 < raw.size() && (raw[i + 1] == '"' || raw[i + 1] == '\\')) ++i;
    value += raw[i];
  }
  return value;
}

bool bare_name(std::string_view word) {
  if (word.empty() || !is_alpha(word.front())) return false;
  if (!std::all_of(word.begin(), word.end(), is_word_char)) return false;
  if (word == "t" || (word.size() == 2 && word[0] == 'N' && is_digit(word[1]))) return false;
  return classify(word) == Keyword::none;
}

}  // namespace improv::lang
