#pragma once
// Speech out (docs/ARCHITECTURE.md, "Speech"): text in a voice to the sound of it and the
// shapes of the mouth saying it, with eSpeak NG (libespeak-ng, never seen outside this layer).
//
// eSpeak NG keeps one synthesizer per process: so does this. One Synthesizer at a time may be
// open; its calls may come from any thread, one at a time (they take a lock), and block while
// the text is synthesized — a worker's thread, never a step's. eSpeak NG carries a little state
// from one utterance to the next: the same text in the same voice takes the same time, to a few
// milliseconds, whatever was said before, and exactly the same time after the same utterances
// (a run that says its texts in stage order from a fresh process).

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "anim/mouth.h"

namespace improv::speech {

// How an actor speaks: an eSpeak NG voice ("en-us", "en-us+f3", "de"), its speed in words a
// minute (80–450) and its base pitch (0–100, 50 the voice's own).
struct Voice {
  std::string name = "en-us";
  int words_per_minute = 175;
  int pitch = 50;
};

// How open the mouth is (0 closed … 1 wide) from `t` seconds into the utterance on: the body's
// own type, which it plays on its MOUTH.
using MouthShape = anim::MouthShape;

// What saying a text gave: mono 16-bit samples at `sample_rate`, and the mouth's shapes in time
// order (from the phonemes eSpeak NG spoke: a vowel opens it, `m`, `b`, `p` close it).
struct Utterance {
  int sample_rate = 0;
  std::vector<std::int16_t> samples;
  std::vector<MouthShape> mouth;
  double seconds() const {
    return sample_rate > 0 ? static_cast<double>(samples.size()) / sample_rate : 0;
  }
  // The mouth's openness `t` seconds in (0 before the first shape and after the end).
  float open_at(double t) const;
};

class Synthesizer {
 public:
  // Starts eSpeak NG with its installed voices; nothing, with the reason in `error`, when it
  // cannot (no data, or another Synthesizer is open).
  static std::unique_ptr<Synthesizer> open(std::string* error);
  ~Synthesizer();
  Synthesizer(const Synthesizer&) = delete;
  Synthesizer& operator=(const Synthesizer&) = delete;

  // Says `text` (UTF-8; at most kMaxText bytes) in `voice`; nothing, with the reason in `error`,
  // for an unknown voice, text too long, or eSpeak NG failing.
  std::optional<Utterance> say(std::string_view text, const Voice& voice, std::string* error);

  static constexpr std::size_t kMaxText = 16 * 1024;

 private:
  Synthesizer() = default;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// How open a phoneme of eSpeak NG's (its mnemonic: "a", "aI", "@", "m", "_:") leaves the mouth.
float mouth_open_for(std::string_view phoneme);

}  // namespace improv::speech
