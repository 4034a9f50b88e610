#include "lang/lexer.h"

#include <gtest/gtest.h>

namespace improv::lang {
namespace {

struct Lexed {
  std::vector<Token> tokens;
  Diagnostics diagnostics;
  SourceSet sources;
};

std::unique_ptr<Lexed> run(std::string text) {
  auto out = std::make_unique<Lexed>();
  std::uint32_t id = out->sources.add("t", std::move(text));
  out->tokens = lex(out->sources.file(id), id, out->diagnostics);
  return out;
}

std::vector<TokenKind> kinds(const Lexed& lexed) {
  std::vector<TokenKind> out;
  for (const Token& t : lexed.tokens) out.push_back(t.kind);
  return out;
}

TEST(Lexer, ReadsAPartLineOfTheTalkGesture) {
  auto l = run("R_HAND     -40:25 75:-25 120   { N1 N2 0 }");
  using T = TokenKind;
  EXPECT_EQ(kinds(*l), (std::vector<T>{T::word, T::minus, T::number, T::colon, T::number, T::number,
                                       T::colon, T::minus, T::number, T::number, T::lbrace, T::word,
                                       T::word, T::number, T::rbrace, T::end}));
  EXPECT_TRUE(l->diagnostics.all().empty());
}

TEST(Lexer, NumbersMayStartOrEndWithTheirPoint) {
  auto l = run(".5 0.3 25 1.");
  ASSERT_EQ(l->tokens.size(), 5u);
  EXPECT_DOUBLE_EQ(l->tokens[0].number, 0.5);
  EXPECT_DOUBLE_EQ(l->tokens[1].number, 0.3);
  EXPECT_DOUBLE_EQ(l->tokens[2].number, 25);
  EXPECT_DOUBLE_EQ(l->tokens[3].number, 1);
}

TEST(Lexer, KeywordsAreCaseInsensitive) {
  auto l = run("define DEFINE Define dEfInE");
  for (int i = 0; i < 4; ++i) EXPECT_EQ(l->tokens[i].keyword, Keyword::define);
}

TEST(Lexer, OtherWordsAreBareNames) {
  auto l = run("Walk center N0");
  for (int i = 0; i < 3; ++i) EXPECT_EQ(l->tokens[i].keyword, Keyword::none);
}

TEST(Lexer, QuotedNamesHoldSpacesAndApostrophes) {
  auto l = run("\"Those I'd be attracted to\" \"say \\\"hi\\\"\"");
  EXPECT_EQ(string_value(l->tokens[0]), "Those I'd be attracted to");
  EXPECT_EQ(string_value(l->tokens[1]), "say \"hi\"");
}

TEST(Lexer, TypographicQuotesPastedFromThePaperWork) {
  auto l = run("\xE2\x80\x9CTalk Gesture1\xE2\x80\x9D");
  ASSERT_EQ(l->tokens[0].kind, TokenKind::string);
  EXPECT_EQ(string_value(l->tokens[0]), "Talk Gesture1");
  EXPECT_TRUE(l->diagnostics.all().empty());
}

TEST(Lexer, CommentsRunToTheEndOfTheLine) {
  auto l = run("a -- b c\nd");
  ASSERT_EQ(l->tokens.size(), 3u);
  EXPECT_EQ(l->tokens[1].text, "d");
  EXPECT_EQ(l->tokens[1].pos.line, 2u);
  EXPECT_EQ(l->tokens[1].pos.column, 1u);
}

TEST(Lexer, PronounsAndContractionsAreOneWord) {
  auto l = run("his/her doesn't R_HAND.x");
  EXPECT_EQ(l->tokens[0].keyword, Keyword::his_her);
  EXPECT_EQ(l->tokens[1].keyword, Keyword::doesnt);
  EXPECT_EQ(l->tokens[2].text, "R_HAND.x");
}

TEST(Lexer, MarksWhetherSpacePrecedesAToken) {
  auto l = run("{ N0 -N1 }");
  EXPECT_TRUE(l->tokens[2].space_before);   // -
  EXPECT_FALSE(l->tokens[3].space_before);  // N1
}

TEST(Lexer, ReportsMalformedNumbersAndGoesOn) {
  auto l = run("1.2.3 5abc 7");
  ASSERT_EQ(l->diagnostics.error_count(), 2);
  EXPECT_EQ(l->diagnostics.all()[0].message, "malformed number '1.2.3'");
  EXPECT_EQ(l->diagnostics.all()[1].message, "malformed number '5abc'");
  EXPECT_DOUBLE_EQ(l->tokens[2].number, 7);
}

TEST(Lexer, ReportsAnUnterminatedNameAtItsQuote) {
  auto l = run("x \"open\ny");
  ASSERT_EQ(l->diagnostics.error_count(), 1);
  EXPECT_EQ(l->diagnostics.all()[0].pos.column, 3u);
  EXPECT_EQ(l->tokens.back().kind, TokenKind::end);
}

TEST(Lexer, ReportsAStrayCharacter) {
  auto l = run("a @ b");
  ASSERT_EQ(l->diagnostics.error_count(), 1);
  EXPECT_EQ(l->diagnostics.all()[0].message, "unexpected character '@'");
  EXPECT_EQ(l->tokens.size(), 3u);
}

}  // namespace
}  // namespace improv::lang

namespace improv::lang {
namespace {

TEST(Lexer, TheTypographicApostropheWorksInDoesnt) {
  auto l = run("doesn\xE2\x80\x99t");
  ASSERT_EQ(l->tokens.size(), 2u);
  EXPECT_EQ(l->tokens[0].keyword, Keyword::doesnt);
  EXPECT_TRUE(l->diagnostics.all().empty());
}

}  // namespace
}  // namespace improv::lang

namespace improv::lang {
namespace {

TEST(Lexer, ARunOfStrayCharactersIsOneErrorAtItsFirst) {
  auto l = run("a " + std::string(30000, '@') + " b");
  ASSERT_EQ(l->diagnostics.error_count(), 1);
  EXPECT_EQ(l->diagnostics.all()[0].message, "unexpected characters '@@@@@@@@…' (30000 of them)");
  EXPECT_EQ(l->diagnostics.all()[0].pos.column, 3u);
  EXPECT_EQ(l->tokens.size(), 3u);  // a, b, end
}

TEST(Lexer, ARunQuotesControlCharactersAndBytesThatAreNotUtf8AsEscapes) {
  using namespace std::string_literals;
  auto l = run("a @\0\xff# b"s);
  ASSERT_EQ(l->diagnostics.error_count(), 1);
  EXPECT_EQ(l->diagnostics.all()[0].message, "unexpected characters '@\\x00\\xff#' (4 of them)");
}

TEST(Lexer, ANulIsABadCharacterAtItsPositionAndTheRestIsStillRead) {
  using namespace std::string_literals;
  auto l = run("a\n b \0 c @\n d"s);
  ASSERT_EQ(l->diagnostics.error_count(), 2);
  EXPECT_EQ(l->diagnostics.all()[0].message, "unexpected control character (code 0)");
  EXPECT_EQ(l->diagnostics.all()[0].pos.line, 2u);
  EXPECT_EQ(l->diagnostics.all()[0].pos.column, 4u);
  EXPECT_EQ(l->diagnostics.all()[1].message, "unexpected character '@'");
  EXPECT_EQ(l->tokens.size(), 5u);  // a, b, c, d, end
}

TEST(Lexer, AByteThatIsNotUtf8IsAnErrorNamingIt) {
  auto l = run("a \xC3( b");
  ASSERT_EQ(l->diagnostics.error_count(), 1);
  EXPECT_EQ(l->diagnostics.all()[0].message, "unexpected byte 0xc3: the file is not UTF-8 here");
  EXPECT_EQ(l->diagnostics.all()[0].pos.column, 3u);
}

TEST(Lexer, ANameOrTextMustBeUtf8) {
  auto l = run("\"Wave\" \"caf\xE9 au lait\" \"café\"");
  ASSERT_EQ(l->diagnostics.error_count(), 1);
  EXPECT_EQ(l->diagnostics.all()[0].message,
            "a quoted name or text must be UTF-8, and byte 0xe9 here is not");
  EXPECT_EQ(l->diagnostics.all()[0].pos.column, 12u);
  EXPECT_EQ(l->tokens.size(), 4u);  // the name is still a token
}

}  // namespace
}  // namespace improv::lang

namespace improv::lang {
namespace {

TEST(Lexer, ANameMayStandBareOnlyWhenNoKeywordNoiseOrTimeReadsTheSame) {
  EXPECT_TRUE(bare_name("Wave"));
  EXPECT_TRUE(bare_name("Talk_Gesture1"));
  for (const char* word :
       {"", "1st", "Walk To", "mood.level", "Café", "wait", "Repeat", "N1", "t"}) {
    EXPECT_FALSE(bare_name(word)) << word;
  }
}

}  // namespace
}  // namespace improv::lang
