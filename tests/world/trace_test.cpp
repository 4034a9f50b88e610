// The trace is a contract (docs/TRACE.md): every line is one valid JSON object whatever the
// bytes, and a trace that cannot be written says so.

#include "world/trace.h"

#include <gtest/gtest.h>

#include <cerrno>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "lang/loader.h"
#include "world/json.h"

namespace improv::world {
namespace {

TEST(Json, QuoteEscapesControlCharactersAndReplacesBytesThatAreNotUtf8) {
  using namespace std::string_literals;
  std::string out;
  json::quote(out, "a\"\\\n\0\x1b é \xff\xc0\x80 \xed\xa0\x80 😀"s);
  nlohmann::json parsed = nlohmann::json::parse(out);  // throws if not JSON
  EXPECT_EQ(parsed.get<std::string>(), "a\"\\\n\0\x1b é \uFFFD\uFFFD\uFFFD \uFFFD\uFFFD\uFFFD 😀"s);
}

struct Staged {
  SourceSet sources;
  Diagnostics diagnostics;
  std::optional<lang::Scene> scene;
};

std::unique_ptr<Staged> load(const std::string& text) {
  auto s = std::make_unique<Staged>();
  s->scene = lang::load_scene_text({{"t.improv", text}}, s->sources, s->diagnostics);
  return s;
}

const char* kScene =
    "define ACTOR \"Zoë\" { starts with { \"Greet\" } }\n"
    "define ACTION \"Wave 👋\" { R_UP_ARM -150:-120 0 0 { N0 0 0 } }\n"
    "define SCRIPT \"Greet\" { { say \"¡Hola, señor! ☺\" } { \"Wave 👋\" } }\n";

TEST(Trace, EveryLineIsJsonWithTextThatIsNotAscii) {
  auto s = load(kScene);
  ASSERT_TRUE(s->scene) << s->diagnostics.render(s->sources);
  std::FILE* out = std::tmpfile();
  ASSERT_TRUE(out);
  Stage stage(*s->scene, {60, 0, true});
  Trace trace(out, true);
  stage.observe(&trace);
  stage.start();
  for (int i = 0; i < 30; ++i) stage.step();
  EXPECT_EQ(trace.flush(), 0);
  std::rewind(out);
  std::string text;
  char buffer[4096];
  while (std::size_t n = std::fread(buffer, 1, sizeof buffer, out)) text.append(buffer, n);
  std::fclose(out);
  std::size_t lines = 0, said = 0;
  for (std::size_t at = 0, end; at < text.size(); at = end + 1) {
    end = text.find('\n', at);
    ASSERT_NE(end, std::string::npos);
    nlohmann::json line = nlohmann::json::parse(text.substr(at, end - at));
    EXPECT_EQ(line["actor"], "Zoë");
    if (line["event"] == "say") {
      EXPECT_EQ(line["text"], "¡Hola, señor! ☺");
      ++said;
    }
    ++lines;
  }
  EXPECT_GT(lines, 30u);
  EXPECT_EQ(said, 1u);
}

TEST(Trace, AWriteThatFailsIsReportedWithItsReason) {
  auto s = load(kScene);
  ASSERT_TRUE(s->scene);
  std::FILE* full = std::fopen("/dev/full", "wb");
  ASSERT_TRUE(full);
  Stage stage(*s->scene, {60, 0, true});
  Trace trace(full, true);
  stage.observe(&trace);
  stage.start();
  for (int i = 0; i < 600 && trace.write_error() == 0; ++i) stage.step();
  EXPECT_EQ(trace.flush(), ENOSPC);
  EXPECT_EQ(trace.write_error(), ENOSPC);
  std::fclose(full);
}

}  // namespace
}  // namespace improv::world
