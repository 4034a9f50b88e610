#include "base/diagnostics.h"

#include <gtest/gtest.h>

#include "base/names.h"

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
