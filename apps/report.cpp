#include "report.h"

#include <fmt/format.h>

#include <cstdio>

namespace improv::apps {

RenderLimits render_limits(int max_errors) {
  return {.max_per_file = max_errors, .more_hint = "; --max-errors N shows more"};
}

bool report(const Diagnostics& diagnostics, const SourceSet& sources, int max_errors) {
  std::string text = diagnostics.render(sources, render_limits(max_errors));
  std::fwrite(text.data(), 1, text.size(), stderr);
  if (!diagnostics.has_errors()) return false;
  fmt::print(stderr, "{} error{}\n", diagnostics.error_count(),
             diagnostics.error_count() == 1 ? "" : "s");
  return true;
}

}  // namespace improv::apps
