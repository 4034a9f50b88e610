#include "base/utf8.h"

#include <gtest/gtest.h>

namespace improv::utf8 {
namespace {

TEST(Utf8, MeasuresWellFormedCharacters) {
  EXPECT_EQ(char_length("a", 0), 1u);
  EXPECT_EQ(char_length("é", 0), 2u);
  EXPECT_EQ(char_length("“", 0), 3u);
  EXPECT_EQ(char_length("😀", 0), 4u);
  EXPECT_EQ(char_length("\xF4\x8F\xBF\xBF", 0), 4u);  // U+10FFFF, the last code point
}

TEST(Utf8, RejectsWhatIsNotACharacter) {
  EXPECT_EQ(char_length("\x80", 0), 0u);              // a stray continuation byte
  EXPECT_EQ(char_length("\xFF", 0), 0u);              // never in UTF-8
  EXPECT_EQ(char_length("\xC0\x80", 0), 0u);          // an overlong NUL
  EXPECT_EQ(char_length("\xE0\x80\xAF", 0), 0u);      // an overlong '/'
  EXPECT_EQ(char_length("\xED\xA0\x80", 0), 0u);      // a surrogate
  EXPECT_EQ(char_length("\xF4\x90\x80\x80", 0), 0u);  // past U+10FFFF
  EXPECT_EQ(char_length("\xE2\x80", 0), 0u);          // cut short by the end
  EXPECT_EQ(char_length("\xE2\x80x", 0), 0u);         // cut short by another character
}

TEST(Utf8, FindsTheFirstInvalidByte) {
  EXPECT_EQ(find_invalid("plain and “curly”"), std::string_view::npos);
  EXPECT_EQ(find_invalid("ab\xFF"
                         "cd\xFF"),
            2u);
  EXPECT_EQ(find_invalid(""), std::string_view::npos);
}

TEST(Utf8, ReplacesEachInvalidByteWithTheReplacementCharacter) {
  std::string out;
  append_valid(out, "a\xFF\xC0\x80é");
  EXPECT_EQ(out, "a\uFFFD\uFFFD\uFFFDé");
  EXPECT_EQ(find_invalid(out), std::string_view::npos);
}

TEST(Utf8, CountsUtf16UnitsAsEditorsDo) {
  EXPECT_EQ(utf16_length("abc"), 3u);
  EXPECT_EQ(utf16_length("é“x”"), 4u);  // each below U+10000 is one unit
  EXPECT_EQ(utf16_length("😀a"), 3u);    // above it, a surrogate pair
  EXPECT_EQ(utf16_length("a\xFF"
                         "b"),
            3u);  // a byte that is no character shows as one U+FFFD
}

TEST(Utf8, FindsTheByteOfAUtf16Column) {
  EXPECT_EQ(offset_of_utf16("abc", 2), 2u);
  EXPECT_EQ(offset_of_utf16("é“x", 2), 5u);  // é is 2 bytes, “ is 3
  EXPECT_EQ(offset_of_utf16("😀a", 2), 4u);
  EXPECT_EQ(offset_of_utf16("😀a", 1), 0u);   // inside the pair: the character's start
  EXPECT_EQ(offset_of_utf16("ab", 10), 2u);  // past the end: the end
}

}  // namespace
}  // namespace improv::utf8
