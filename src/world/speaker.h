#pragma once
// Who says a stage's `say`s aloud (docs/ARCHITECTURE.md, "Speech"). An adapter implements it —
// speech::SpeechWorker, eSpeak NG on a thread of its own — and the stage only asks and collects,
// so no layer below the adapters knows how speech is made.
//
// The rule that keeps the trace the same on every machine: a `say` asked in step n is collected
// at the start of step n + 1, whatever the machine's speed (the stage waits for it there if it
// is not ready), and the utterance starts then. Collection is in the order asked.

#include <string>
#include <vector>

#include "anim/mouth.h"
#include "lang/scene.h"

namespace improv::world {

// What to say, and how: read from the speaker's properties at the moment it says it.
struct SpeechRequest {
  lang::Id actor = lang::kNoId;
  std::string text;             // UTF-8
  std::string voice = "en-us";  // an eSpeak NG voice: "en-us", "en-us+f3", "de"
  int words_per_minute = 175;   // 80 to 450
  int pitch = 50;               // 0 to 100; 50 is the voice's own
};

// What saying it gave.
struct Speech {
  double seconds = 0;                   // how long the words take, from their start
  std::vector<anim::MouthShape> mouth;  // the mouth's shapes, in time order (lip sync)
  std::string warning;                  // how it could not be said as asked, and what was done
};

class Speaker {
 public:
  virtual ~Speaker() = default;
  // Starts saying `request` (returns at once: the words are made elsewhere). The stage's thread.
  virtual void ask(SpeechRequest request) = 0;
  // The oldest utterance asked and not yet collected, waiting for it if need be; it is heard
  // from stage time `now` on. The stage's thread, once for every ask, in order.
  virtual Speech collect(double now) = 0;
};

}  // namespace improv::world
