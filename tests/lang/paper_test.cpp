// Every code example of the paper, transcribed into tests/lang/paper/: each parses on its own,
// resolves with the few names it uses declared beside it (NAME.decls.improv), and round-trips
// through the printer.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "lang/lexer.h"
#include "lang/loader.h"
#include "lang/parser.h"
#include "lang/printer.h"

namespace improv::lang {
namespace {

namespace fs = std::filesystem;

std::string read(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

std::vector<fs::path> examples() {
  std::vector<fs::path> out;
  for (const auto& entry :
       fs::directory_iterator(fs::path(IMPROV_SOURCE_DIR) / "tests/lang/paper")) {
    std::string name = entry.path().filename().string();
    if (name.ends_with(".improv") && !name.ends_with(".decls.improv")) out.push_back(entry.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Parses `text` alone; the printed file, or the rendered diagnostics prefixed "ERROR".
std::string parse_and_print(const std::string& name, const std::string& text) {
  SourceSet sources;
  Diagnostics diagnostics;
  std::uint32_t id = sources.add(name, text);
  auto tokens = lex(sources.file(id), id, diagnostics);
  ast::File file = parse_file(tokens, id, diagnostics);
  if (!diagnostics.all().empty()) return "ERROR\n" + diagnostics.render(sources);
  return print(file);
}

class PaperExample : public testing::TestWithParam<fs::path> {};

TEST_P(PaperExample, Parses) {
  std::string printed = parse_and_print(GetParam().filename().string(), read(GetParam()));
  EXPECT_FALSE(printed.starts_with("ERROR")) << printed;
}

TEST_P(PaperExample, ResolvesWithItsDeclarations) {
  fs::path decls = GetParam();
  decls.replace_extension(".decls.improv");
  ASSERT_TRUE(fs::exists(decls)) << decls;
  SourceSet sources;
  Diagnostics diagnostics;
  auto scene = load_scene({GetParam().string(), decls.string()}, sources, diagnostics);
  EXPECT_TRUE(scene.has_value()) << diagnostics.render(sources);
  EXPECT_TRUE(diagnostics.all().empty()) << diagnostics.render(sources);
}

TEST_P(PaperExample, RoundTripsThroughThePrinter) {
  std::string once = parse_and_print("once", read(GetParam()));
  ASSERT_FALSE(once.starts_with("ERROR")) << once;
  std::string twice = parse_and_print("twice", once);
  EXPECT_EQ(once, twice);
}

INSTANTIATE_TEST_SUITE_P(Paper, PaperExample, testing::ValuesIn(examples()),
                         [](const testing::TestParamInfo<fs::path>& info) {
                           std::string name = info.param.stem().string();
                           std::replace_if(
                               name.begin(), name.end(),
                               [](char c) { return !std::isalnum(static_cast<unsigned char>(c)); },
                               '_');
                           return name;
                         });

TEST(PaperExamples, AreAllThere) { EXPECT_EQ(examples().size(), 18u); }

}  // namespace
}  // namespace improv::lang
