#pragma once
// How the improv command reports a scene's errors: on standard error, the way compilers do, at
// most --max-errors a file.

#include "base/diagnostics.h"
#include "base/source.h"

namespace improv::apps {

// What every subcommand's --max-errors defaults to.
inline constexpr int kDefaultMaxErrors = 20;

// At most `max_errors` diagnostics a file (0: all), then a line that says how to see more.
RenderLimits render_limits(int max_errors);

// Writes the diagnostics to standard error within render_limits(max_errors), then "N errors"
// (every error, shown or not) when there are any. Returns whether there were.
bool report(const Diagnostics& diagnostics, const SourceSet& sources, int max_errors);

}  // namespace improv::apps
