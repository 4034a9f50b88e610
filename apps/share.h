#pragma once
// Where the improv command finds what it serves: an installed improv finds its page beside
// itself (PREFIX/bin/improv → PREFIX/share/improv/web), so that it works from any folder; one
// run from the build tree finds the source tree's.

#include <string>

namespace improv::apps {

std::string web_root();

}  // namespace improv::apps
