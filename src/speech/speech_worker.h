#pragma once
// The stage's speaker (world::Speaker) with eSpeak NG: the stage's `say`s are synthesized on a
// thread of this worker's, in the order asked, so no step waits on synthesis unless it asks
// for an utterance before it is made (docs/ARCHITECTURE.md, "Speech").
//
// Ownership: the worker owns the process's one Synthesizer and its thread; it must outlive the
// stage's use of it. ask() and collect() are the stage's thread's; the synthesis runs on the
// worker's. What was asked and not collected when it is destroyed is dropped.

#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "speech/synthesizer.h"
#include "world/speaker.h"

namespace improv::speech {

class SpeechWorker final : public world::Speaker {
 public:
  // Opens eSpeak NG and starts the thread; nothing, with the reason in `error`, when eSpeak NG
  // cannot start.
  static std::unique_ptr<SpeechWorker> open(std::string* error);
  ~SpeechWorker() override;
  SpeechWorker(const SpeechWorker&) = delete;
  SpeechWorker& operator=(const SpeechWorker&) = delete;

  void ask(world::SpeechRequest request) override;
  // An unknown voice is said in the default one ("en-us"), with a warning; a text eSpeak NG
  // cannot say at all takes the words' estimate (mind::estimated_speech_seconds), with one.
  world::Speech collect(double now) override;

  // Called on the stage's thread with every utterance as it is collected, and the stage time it
  // starts at (a sound track keeps them): the samples are valid during the call.
  void on_heard(std::function<void(double now, const Utterance&)> heard) {
    heard_ = std::move(heard);
  }

 private:
  explicit SpeechWorker(std::unique_ptr<Synthesizer> synthesizer);
  struct Said {
    Utterance utterance;
    std::string warning;
    bool estimated = false;  // eSpeak NG could not say it: `seconds` is the estimate
    double seconds = 0;
  };
  void run();
  Said synthesize(const world::SpeechRequest& request);

  std::unique_ptr<Synthesizer> synthesizer_;
  std::function<void(double, const Utterance&)> heard_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<world::SpeechRequest> asked_;  // not yet synthesized
  std::deque<Said> said_;                   // synthesized, not yet collected
  bool stopping_ = false;
  std::thread thread_;  // last: it starts once the rest is built
};

}  // namespace improv::speech
