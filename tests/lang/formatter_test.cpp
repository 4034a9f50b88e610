#include "lang/formatter.h"

#include <gtest/gtest.h>

#include "base/read_file.h"

namespace improv::lang {
namespace {

std::optional<std::string> format(std::string text, std::string* errors = nullptr) {
  SourceSet sources;
  Diagnostics diagnostics;
  auto out = format_source("t.improv", std::move(text), sources, diagnostics);
  if (errors) *errors = diagnostics.render(sources);
  return out;
}

TEST(Formatter, WritesTheCanonicalText) {
  auto out = format("define   PLACE \"door\"   at 1 0 2\n\n\n  define ACTOR \"Ann\" {at \"door\"}");
  ASSERT_TRUE(out);
  EXPECT_EQ(*out, "define PLACE \"door\" at 1 0 2\n\ndefine ACTOR \"Ann\"\n{\n  at \"door\"\n}\n");
}

TEST(Formatter, KeepsTheCommentsBetweenDeclarations) {
  auto out = format(
      "-- the door\ndefine PLACE \"door\" at 1 0 2\n-- who stands there\n"
      "-- (two lines)\ndefine PLACE \"hall\" at 0 0 0\n-- the end\n");
  ASSERT_TRUE(out);
  EXPECT_EQ(*out,
            "-- the door\ndefine PLACE \"door\" at 1 0 2\n\n-- who stands there\n-- (two lines)\n"
            "define PLACE \"hall\" at 0 0 0\n\n-- the end\n");
}

TEST(Formatter, KeepsABlankLineAfterAComment) {
  auto out = format("-- a header\n\n-- the door\ndefine PLACE \"door\" at 1 0 2\n-- the end\n\n");
  ASSERT_TRUE(out);
  EXPECT_EQ(*out, "-- a header\n\n-- the door\ndefine PLACE \"door\" at 1 0 2\n\n-- the end\n");
}

TEST(Formatter, RefusesAFileWithSyntaxErrors) {
  std::string errors;
  EXPECT_FALSE(format("define PLACE \"door\" at", &errors));
  EXPECT_NE(errors.find("error"), std::string::npos);
}

TEST(Formatter, RefusesToLoseACommentInsideADeclaration) {
  std::string errors;
  EXPECT_FALSE(format("define ACTOR \"Ann\" {\n  -- why\n  at 0 0 0 }\n", &errors));
  EXPECT_NE(errors.find("t.improv:2:3: error: cannot format"), std::string::npos) << errors;
}

TEST(Formatter, ADashInsideANameIsNoComment) {
  auto out = format("define PLACE \"a--b\" at 0 0 0\n");
  ASSERT_TRUE(out);
  EXPECT_EQ(*out, "define PLACE \"a--b\" at 0 0 0\n");
}

// Every bundled example whose comments stand between declarations formats, and formatting the
// result changes nothing.
TEST(Formatter, FormattingTwiceIsFormattingOnce) {
  for (const char* name : {"joke", "gestures", "rock-paper-scissors", "greeting"}) {
    Diagnostics diagnostics;
    std::string path = std::string(IMPROV_SOURCE_DIR) + "/examples/" + name + ".improv";
    auto text = read_file(path, {}, diagnostics);
    ASSERT_TRUE(text) << path;
    std::string errors;
    auto once = format(*text, &errors);
    if (!once) {
      // A comment inside a declaration: refused, and said where.
      EXPECT_NE(errors.find("cannot format"), std::string::npos) << name << errors;
      continue;
    }
    auto twice = format(*once);
    ASSERT_TRUE(twice) << name;
    EXPECT_EQ(*twice, *once) << name;
  }
}

}  // namespace
}  // namespace improv::lang
