#include "base/diagnostics.h"

#include <gtest/gtest.h>

#include "base/names.h"
#include "base/utf8.h"

namespace improv {
namespace {

TEST(Diagnostics, RendersFileLineColumnSourceLineAndCaret) {
  SourceSet sources;
  std::uint32_t id =
      sources.add("scene.improv", "define SCRIPT \"a\"\n{ { \"Talk Gesture 1\" } }\n");
  Diagnostics diagnostics;
  diagnostics.error({id, 2, 5}, "unknown action \"Talk Gesture 1\"");
  EXPECT_EQ(diagnostics.render(sources),
            "scene.improv:2:5: error: unknown action \"Talk Gesture 1\"\n"
            "  { { \"Talk Gesture 1\" } }\n"
            "      ^\n");
  EXPECT_TRUE(diagnostics.has_errors());
  EXPECT_EQ(diagnostics.error_count(), 1);
}

TEST(Diagnostics, KeepsTabsSoTheCaretLinesUp) {
  SourceSet sources;
  std::uint32_t id = sources.add("t.improv", "GROUP\tStances\n");
  Diagnostics diagnostics;
  diagnostics.error({id, 1, 7}, "x");
  EXPECT_EQ(diagnostics.render(sources), "t.improv:1:7: error: x\n  GROUP\tStances\n       \t^\n");
}

TEST(Diagnostics, WarningsAndNotesAreNotErrors) {
  Diagnostics diagnostics;
  diagnostics.warning({}, "w");
  diagnostics.note({}, "n");
  EXPECT_FALSE(diagnostics.has_errors());
  SourceSet sources;
  EXPECT_EQ(diagnostics.render(sources), "warning: w\nnote: n\n");
}

// A later pass may find an error above one an earlier pass found: the author reads them top
// down, each with its notes, files in the order they were loaded.
TEST(Diagnostics, RendersInLineOrderWithinAFileEachErrorWithItsNotes) {
  SourceSet sources;
  std::uint32_t first = sources.add("a.improv", "one\ntwo\nthree\n");
  std::uint32_t second = sources.add("b.improv", "four\n");
  Diagnostics diagnostics;
  diagnostics.error({second, 1, 1}, "in b");
  diagnostics.error({first, 3, 1}, "on three");
  diagnostics.note({first, 1, 1}, "see one");
  diagnostics.warning({first, 2, 2}, "on two");
  diagnostics.error({first, 2, 1}, "also on two");
  EXPECT_EQ(diagnostics.render(sources),
            "a.improv:2:1: error: also on two\n  two\n  ^\n"
            "a.improv:2:2: warning: on two\n  two\n   ^\n"
            "a.improv:3:1: error: on three\n  three\n  ^\n"
            "a.improv:1:1: note: see one\n  one\n  ^\n"
            "b.improv:1:1: error: in b\n  four\n  ^\n");
  // The limit shows a file's first lines, not its first reports.
  std::string limited = diagnostics.render(sources, {.max_per_file = 1, .more_hint = ""});
  EXPECT_NE(limited.find("also on two"), std::string::npos);
  EXPECT_EQ(limited.find("on three"), std::string::npos);
  EXPECT_NE(limited.find("a.improv: too many errors (2 more not shown)"), std::string::npos);
}

TEST(Diagnostics, APositionPastTheEndOfTheFileStillRenders) {
  SourceSet sources;
  std::uint32_t id = sources.add("t.improv", "a");
  Diagnostics diagnostics;
  diagnostics.error({id, 9, 1}, "x");
  EXPECT_EQ(diagnostics.render(sources), "t.improv:9:1: error: x\n");
}

TEST(SourceFile, SplitsLinesAndDropsCarriageReturns) {
  SourceFile file("f", "one\r\ntwo\nthree");
  EXPECT_EQ(file.line_count(), 3u);
  EXPECT_EQ(file.line(1), "one");
  EXPECT_EQ(file.line(2), "two");
  EXPECT_EQ(file.line(3), "three");
  EXPECT_EQ(file.line(0), "");
  EXPECT_EQ(file.line(4), "");
}

TEST(Names, InternsEachNameOnceAndIsCaseSensitive) {
  Names names;
  Symbol walk = names.intern("Walk");
  EXPECT_EQ(names.intern("Walk"), walk);
  EXPECT_NE(names.intern("walk"), walk);
  EXPECT_EQ(names.text(walk), "Walk");
  EXPECT_EQ(names.find("Walk"), walk);
  EXPECT_FALSE(names.find("Run").valid());
}

}  // namespace
}  // namespace improv

namespace improv {
namespace {

// The number of columns a terminal gives `text`: one per character.
std::size_t columns(std::string_view text) {
  std::size_t n = 0;
  for (unsigned char c : text) n += (c & 0xC0) != 0x80;
  return n;
}

TEST(Diagnostics, QuotesALongLineOnlyAroundTheCaretWithTheCaretUnderItsCharacter) {
  std::string line = std::string(5000, 'a') + "X" + std::string(5000, 'b');
  SourceSet sources;
  std::uint32_t id = sources.add("t.improv", line);
  Diagnostics diagnostics;
  diagnostics.error({id, 1, 5001}, "here");
  std::string out = diagnostics.render(sources);
  std::size_t first_break = out.find('\n');
  std::size_t second_break = out.find('\n', first_break + 1);
  std::string quoted = out.substr(first_break + 1, second_break - first_break - 1);
  std::string marks = out.substr(second_break + 1);
  EXPECT_TRUE(quoted.starts_with("  …a")) << quoted;
  EXPECT_TRUE(quoted.ends_with("b…")) << quoted;
  EXPECT_LE(columns(quoted), Diagnostics::kMaxQuotedColumns + 4);
  // The caret sits in the column of the X.
  std::size_t x_column = columns(quoted.substr(0, quoted.find('X')));
  EXPECT_EQ(marks, std::string(x_column, ' ') + "^\n");
}

TEST(Diagnostics, QuotesTheStartOfALongLineWhenTheCaretIsNearIt) {
  SourceSet sources;
  std::uint32_t id = sources.add("t.improv", "@" + std::string(30000, '@'));
  Diagnostics diagnostics;
  diagnostics.error({id, 1, 2}, "x");
  std::string out = diagnostics.render(sources);
  EXPECT_EQ(out, "t.improv:1:2: error: x\n  " + std::string(Diagnostics::kMaxQuotedColumns, '@') +
                     "…\n   ^\n");
}

TEST(Diagnostics, CutsALongMessage) {
  SourceSet sources;
  Diagnostics diagnostics;
  diagnostics.error({}, "unknown action \"" + std::string(100000, 'x') + "\"");
  std::string out = diagnostics.render(sources);
  EXPECT_LE(out.size(), Diagnostics::kMaxMessageBytes + 20);
  EXPECT_TRUE(out.ends_with("xxx…\n")) << out;
}

TEST(Diagnostics, ShowsTwentyErrorsAFileThenHowManyMoreWhileCountingAll) {
  SourceSet sources;
  std::uint32_t a = sources.add("a.improv", "x\n");
  std::uint32_t b = sources.add("b.improv", "y\n");
  Diagnostics diagnostics;
  for (int i = 0; i < 25; ++i) diagnostics.error({a, 1, 1}, "in a");
  diagnostics.error({b, 1, 1}, "in b");
  EXPECT_EQ(diagnostics.error_count(), 26);
  std::string out = diagnostics.render(sources, {.more_hint = "; --max-errors N shows more"});
  std::size_t shown = 0;
  for (std::size_t at = out.find("error: in a"); at != std::string::npos;
       at = out.find("error: in a", at + 1))
    ++shown;
  EXPECT_EQ(shown, 20u);
  EXPECT_NE(out.find("b.improv:1:1: error: in b"), std::string::npos);
  EXPECT_TRUE(
      out.ends_with("a.improv: too many errors (5 more not shown); --max-errors N shows "
                    "more\n"))
      << out;
}

TEST(Diagnostics, ALimitOfZeroShowsEveryOne) {
  SourceSet sources;
  Diagnostics diagnostics;
  for (int i = 0; i < 100; ++i) diagnostics.error({}, "e");
  std::string out = diagnostics.render(sources, {.max_per_file = 0, .more_hint = {}});
  EXPECT_EQ(out.size(), 100 * std::string("error: e\n").size());
}

TEST(Diagnostics, ANoteIsShownWithTheErrorItFollows) {
  SourceSet sources;
  Diagnostics diagnostics;
  diagnostics.error({}, "first");
  diagnostics.note({}, "about first");
  diagnostics.error({}, "second");
  diagnostics.note({}, "about second");
  EXPECT_EQ(diagnostics.render(sources, {.max_per_file = 1, .more_hint = {}}),
            "error: first\nnote: about first\ntoo many errors (1 more not shown)\n");
}

TEST(Diagnostics, RendersValidUtf8WithoutControlCharactersWhateverTheSource) {
  SourceSet sources;
  using namespace std::string_literals;
  std::uint32_t id = sources.add("t\xff.improv", "a\0b\xff\x1b[2Jc"s);
  Diagnostics diagnostics;
  diagnostics.error({id, 1, 7}, "bad \xc0\x80 \x07 name");
  std::string out = diagnostics.render(sources);
  EXPECT_EQ(out.find('\0'), std::string::npos);
  EXPECT_EQ(out.find('\x1b'), std::string::npos);
  EXPECT_EQ(out.find('\x07'), std::string::npos);
  EXPECT_EQ(utf8::find_invalid(out), std::string::npos) << out;
  // Each replaced byte is one column, so the caret stays under column 7's '2'.
  EXPECT_EQ(out,
            "t\uFFFD.improv:1:7: error: bad \uFFFD\uFFFD \uFFFD name\n"
            "  a\uFFFDb\uFFFD\uFFFD[2Jc\n"
            "        ^\n");
}

TEST(Diagnostics, AReportStaysSmallWhateverTheInput) {
  // A 16,000-byte directive of bad characters, one error each: a reply of a few KB, not 385 MB.
  SourceSet sources;
  std::uint32_t id = sources.add("<directive>", std::string(16000, '@'));
  Diagnostics diagnostics;
  for (std::uint32_t column = 1; column <= 16000; ++column) diagnostics.error({id, 1, column}, "@");
  EXPECT_EQ(diagnostics.error_count(), 16000);
  EXPECT_LT(diagnostics.render(sources, {.max_per_file = 3, .more_hint = {}}).size(), 4096u);
  EXPECT_LT(diagnostics.render(sources).size(), 20 * 300u);
}

}  // namespace
}  // namespace improv
