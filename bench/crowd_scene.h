#pragma once
// The crowd of BM_StageStep: N actors, each with three script groups and a humanoid body playing
// the example gesture library (examples/gestures.improv). The benchmarks measure it; the tests
// of a threaded stage run it (tests/world/threads_test.cpp), so both see the same crowd.

#include <fmt/format.h>

#include <fstream>
#include <sstream>
#include <string>

namespace improv::bench {

// The scene's text; `source_dir` is the project's folder (for examples/gestures.improv).
inline std::string crowd_scene(int actors, const std::string& source_dir) {
  std::ifstream in(source_dir + "/examples/gestures.improv");
  std::ostringstream text;
  text << in.rdbuf();
  text << R"(
define DECISION_RULE "fits me" { factor { my "confidence" is greater than its "confidence" to within .3 } }
define GROUP "Plans" of scripts { "Wander" }
define GROUP "Moods" of scripts { "Drift" }
define GROUP "Hands" of scripts { "Fidget" }
define SCRIPT "Wander" { { choose from { entire set of "Stances" } based on "fits me" } { wait between 2 and 6 seconds } { repeat } }
define SCRIPT "Drift" { { set my "confidence" to my "confidence" * .9 + .05 } { wait 1 second } { repeat } }
define SCRIPT "Fidget" { { choose from { entire set of "Gestures" } } { continue for between 1 and 4 seconds } { repeat } }
)";
  for (int i = 0; i < actors; ++i) {
    text << fmt::format("define ACTOR \"A{}\" {{ at {} 0 {} \"confidence\" is .{} }}\n", i, i % 100,
                        i / 100, i % 10);
  }
  return text.str();
}

}  // namespace improv::bench
