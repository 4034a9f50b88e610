#pragma once
// How the improv command's stages speak: eSpeak NG on a thread of its own (speech::SpeechWorker),
// for `run`, `plot` and `serve` alike, so that each gives a say the same length.

#include <memory>

#include "speech/speech_worker.h"

namespace improv::apps {

// The stage's speaker; nothing when eSpeak NG cannot start, after saying so once on standard
// error (each say then waits an estimate of its words' length).
std::unique_ptr<speech::SpeechWorker> open_speech();

}  // namespace improv::apps
