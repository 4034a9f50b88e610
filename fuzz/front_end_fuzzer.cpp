// The whole front end under libFuzzer: any bytes, as one scene file, must load or be reported
// without a crash, a hang or an out-of-bounds read; and whatever parses cleanly must print to
// text that parses to the same text again (the printer's round trip).

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "lang/lexer.h"
#include "lang/loader.h"
#include "lang/parser.h"
#include "lang/printer.h"

namespace {

std::string print_or_empty(const std::string& text, bool* clean) {
  improv::SourceSet sources;
  improv::Diagnostics diagnostics;
  std::uint32_t id = sources.add("fuzz", text);
  auto tokens = improv::lang::lex(sources.file(id), id, diagnostics);
  auto file = improv::lang::parse_file(tokens, id, diagnostics);
  *clean = !diagnostics.has_errors();
  for (const auto& d : diagnostics.all()) {
    if (d.pos.file != id || d.pos.line == 0 || d.pos.line > sources.file(id).line_count()) {
      std::fprintf(stderr, "diagnostic outside the file: %s\n", d.message.c_str());
      std::abort();
    }
  }
  return *clean ? improv::lang::print(file) : std::string();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  {
    improv::SourceSet sources;
    improv::Diagnostics diagnostics;
    auto scene = improv::lang::load_scene_text({{"fuzz.improv", text}}, sources, diagnostics);
    (void)diagnostics.render(sources);
    if (scene) (void)scene->summary();
  }
  bool clean = false;
  std::string once = print_or_empty(text, &clean);
  if (!clean) return 0;
  bool clean_again = false;
  std::string twice = print_or_empty(once, &clean_again);
  if (!clean_again || once != twice) {
    std::fprintf(stderr, "round trip failed\n--- once ---\n%s\n--- twice ---\n%s\n", once.c_str(),
                 twice.c_str());
    std::abort();
  }
  return 0;
}
