#include "speech/speech_worker.h"

#include "mind/mind.h"

namespace improv::speech {

std::unique_ptr<SpeechWorker> SpeechWorker::open(std::string* error) {
  std::unique_ptr<Synthesizer> synthesizer = Synthesizer::open(error);
  if (!synthesizer) return nullptr;
  return std::unique_ptr<SpeechWorker>(new SpeechWorker(std::move(synthesizer)));
}

SpeechWorker::SpeechWorker(std::unique_ptr<Synthesizer> synthesizer)
    : synthesizer_(std::move(synthesizer)), thread_([this] { run(); }) {}

SpeechWorker::~SpeechWorker() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  changed_.notify_all();
  thread_.join();
}

void SpeechWorker::ask(world::SpeechRequest request) {
  {
    std::lock_guard lock(mutex_);
    asked_.push_back(std::move(request));
  }
  changed_.notify_all();
}

world::Speech SpeechWorker::collect(double now) {
  Said said;
  {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [&] { return !said_.empty(); });
    said = std::move(said_.front());
    said_.pop_front();
  }
  world::Speech speech;
  speech.seconds = said.estimated ? said.seconds : said.utterance.seconds();
  speech.mouth = std::move(said.utterance.mouth);
  speech.warning = std::move(said.warning);
  if (heard_ && !said.estimated) heard_(now, said.utterance);
  return speech;
}

void SpeechWorker::run() {
  for (;;) {
    world::SpeechRequest request;
    {
      std::unique_lock lock(mutex_);
      changed_.wait(lock, [&] { return stopping_ || !asked_.empty(); });
      if (stopping_) return;
      request = std::move(asked_.front());
      asked_.pop_front();
    }
    Said said = synthesize(request);
    {
      std::lock_guard lock(mutex_);
      said_.push_back(std::move(said));
    }
    changed_.notify_all();
  }
}

SpeechWorker::Said SpeechWorker::synthesize(const world::SpeechRequest& request) {
  Said said;
  Voice voice{request.voice, request.words_per_minute, request.pitch};
  std::string error;
  std::optional<Utterance> utterance = synthesizer_->say(request.text, voice, &error);
  if (!utterance && voice.name != Voice{}.name) {
    said.warning = error + "; said in the voice \"" + Voice{}.name + "\"";
    voice.name = Voice{}.name;
    utterance = synthesizer_->say(request.text, voice, &error);
  }
  if (!utterance) {
    said.estimated = true;
    said.seconds = mind::estimated_speech_seconds(request.text);
    said.warning = error + "; the words' length is estimated";
    return said;
  }
  said.utterance = std::move(*utterance);
  return said;
}

}  // namespace improv::speech
