#pragma once
// The tokens of the Improv language.

#include <cstdint>
#include <string_view>
#include <vector>

#include "base/source.h"

namespace improv::lang {

enum class TokenKind : std::uint8_t {
  end,      // end of the file
  word,     // R_UP_ARM, define, seconds, his/her, doesn't, R_HAND.x
  string,   // "Talk Gesture1" (text holds the quotes; see Token::string_value)
  number,   // 25, .5, 0.3, 1.
  lbrace,   // {
  rbrace,   // }
  lparen,   // (
  rparen,   // )
  colon,    // :
  comma,    // ,
  plus,     // +
  minus,    // -
  star,     // *
  slash,    // /
  invalid,  // a character the language does not use; the lexer has reported it
};

// Words with a meaning of their own. Keywords are case-insensitive; any other word is a bare
// name (Walk, center). A name that is also a keyword must be quoted.
enum class Keyword : std::uint8_t {
  none,
  define,
  include,
  action,
  actions,
  script,
  scripts,
  group,
  decision,
  rule,
  decision_rule,
  subset,
  factor,
  influence,
  scale,
  actor,
  prop,
  place,
  buffer,
  model,
  part,
  on,
  at,
  size,
  shape,
  color,
  deform,
  of,
  do_,
  to,
  toward,
  towards,
  wait,
  until,
  continue_,
  for_,
  between,
  and_,
  or_,
  not_,
  repeat,
  set,
  cue,
  choose,
  from,
  based,
  entire,
  others,
  except,
  everyone,
  player,
  me,
  my,
  it,
  its,
  his,
  her,
  his_her,
  their,
  current,
  is,
  does,
  doesnt,
  equal,
  equals,
  greater,
  less,
  than,
  within,
  above,
  below,
  done,
  location,
  second,
  seconds,
  minute,
  minutes,
  say,
  true_,
  false_,
  yes,
  no,
  controlled,
  by,
  user,
  starts,
  with,
  tempo,
  transition,
  lasts,
  moves,
  turns,
  speed,
  uses,
  show,
  hide,
  steer,
  take,
  drop,
  otherwise,
  held,
  button,
  slider,
  choice,
  if_,
  then,
  else_,
};

std::string_view keyword_text(Keyword keyword);
// Every keyword, as keyword_text spells it, in the enum's order (for editors' completion).
std::vector<std::string_view> keyword_texts();

struct Token {
  TokenKind kind = TokenKind::end;
  Keyword keyword = Keyword::none;  // for words
  bool space_before = false;        // whitespace, a comment or a line start precedes it
  SourcePos pos;
  std::string_view text;  // the token as written (a view into the source file)
  double number = 0;      // for numbers
};

}  // namespace improv::lang
