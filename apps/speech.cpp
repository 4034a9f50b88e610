#include "speech.h"

#include <fmt/format.h>

#include <cstdio>
#include <string>

namespace improv::apps {

std::unique_ptr<speech::SpeechWorker> open_speech() {
  std::string error;
  auto speech = speech::SpeechWorker::open(&error);
  if (!speech) {
    fmt::print(stderr, "warning: no speech: {}; each say waits an estimate of its words' length\n",
               error);
  }
  return speech;
}

}  // namespace improv::apps
