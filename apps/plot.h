#pragma once
// `improv plot`: draws chosen DOFs and group weights of an actor over time as an SVG, so an
// author sees the ease and the noise instead of reading numbers.

#include <cstdint>
#include <string>
#include <vector>

#include "report.h"

namespace improv::apps {

struct PlotOptions {
  std::vector<std::string> files;
  std::string actor;                // "" : the first actor with a body
  std::vector<std::string> dofs;    // "R_UP_ARM.pitch", "SMILE", ...
  std::vector<std::string> groups;  // action groups whose weights to draw
  double seconds = 10;
  double rate = 60;
  std::uint64_t seed = 0;
  std::string directives;
  std::string out = "curves.svg";
  int max_errors = kDefaultMaxErrors;  // errors shown per file (0: all)
};

int plot(const PlotOptions& options);

}  // namespace improv::apps
