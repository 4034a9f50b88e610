#include "speech/synthesizer.h"

#include <espeak-ng/speak_lib.h>

#include <algorithm>
#include <cstring>
#include <mutex>

namespace improv::speech {
namespace {

// eSpeak NG is one synthesizer per process: who has it, and the lock of its calls.
std::mutex g_espeak;
bool g_open = false;

// What the callback gathers for the utterance being said.
struct Gathering {
  Utterance* utterance = nullptr;
};

int gather(short* samples, int count, espeak_EVENT* events) {
  if (events == nullptr) return 0;
  auto* into = static_cast<Gathering*>(events->user_data);
  if (into == nullptr) return 0;
  Utterance& u = *into->utterance;
  if (samples != nullptr && count > 0) u.samples.insert(u.samples.end(), samples, samples + count);
  for (espeak_EVENT* e = events; e->type != espeakEVENT_LIST_TERMINATED; ++e) {
    const double t = e->audio_position / 1000.0;
    if (e->type == espeakEVENT_PHONEME) {
      const char* name = e->id.string;
      const std::string_view phoneme(name, strnlen(name, sizeof e->id.string));
      u.mouth.push_back({t, mouth_open_for(phoneme)});
    } else if (e->type == espeakEVENT_END || e->type == espeakEVENT_MSG_TERMINATED) {
      u.mouth.push_back({t, 0});
    }
  }
  return 0;  // go on
}

}  // namespace

struct Synthesizer::Impl {
  int sample_rate = 0;
};

float mouth_open_for(std::string_view phoneme) {
  if (phoneme.empty() || phoneme.front() == '_') return 0;  // a pause
  switch (phoneme.front()) {
    case 'a':
    case 'A':
      return 1.0f;
    case 'e':
    case 'E':
    case '&':
      return 0.7f;
    case 'o':
    case 'O':
    case '0':
      return 0.65f;
    case '@':
    case '3':
    case 'V':
      return 0.5f;
    case 'u':
    case 'U':
    case 'i':
    case 'I':
      return 0.4f;
    case 'm':
    case 'b':
    case 'p':
      return 0;  // the lips meet
    case 'f':
    case 'v':
      return 0.1f;  // lip on teeth
    default:
      return 0.25f;  // another consonant: the jaw half shut
  }
}

float Utterance::open_at(double t) const {
  if (mouth.empty() || t < mouth.front().t || t > seconds()) return 0;
  auto after = std::upper_bound(mouth.begin(), mouth.end(), t,
                                [](double at, const MouthShape& s) { return at < s.t; });
  return std::prev(after)->open;
}

std::unique_ptr<Synthesizer> Synthesizer::open(std::string* error) {
  std::lock_guard lock(g_espeak);
  if (g_open) {
    if (error) *error = "eSpeak NG is in use already: one synthesizer a process";
    return nullptr;
  }
  const int rate = espeak_Initialize(AUDIO_OUTPUT_SYNCHRONOUS, 0, nullptr,
                                     espeakINITIALIZE_PHONEME_EVENTS | espeakINITIALIZE_DONT_EXIT);
  if (rate <= 0) {
    if (error) *error = "eSpeak NG cannot start (is espeak-ng-data installed?)";
    return nullptr;
  }
  espeak_SetSynthCallback(gather);
  std::unique_ptr<Synthesizer> synthesizer(new Synthesizer());
  synthesizer->impl_ = std::make_unique<Impl>();
  synthesizer->impl_->sample_rate = rate;
  g_open = true;
  return synthesizer;
}

Synthesizer::~Synthesizer() {
  std::lock_guard lock(g_espeak);
  espeak_Terminate();
  g_open = false;
}

std::optional<Utterance> Synthesizer::say(std::string_view text, const Voice& voice,
                                          std::string* error) {
  auto fail = [&](std::string why) {
    if (error) *error = std::move(why);
    return std::nullopt;
  };
  if (text.size() > kMaxText) return fail("a text to say is at most 16 KB");
  std::lock_guard lock(g_espeak);
  if (espeak_SetVoiceByName(voice.name.c_str()) != EE_OK) {
    return fail("no such voice \"" + voice.name + "\" (espeak-ng --voices lists them)");
  }
  espeak_SetParameter(espeakRATE, std::clamp(voice.words_per_minute, 80, 450), 0);
  espeak_SetParameter(espeakPITCH, std::clamp(voice.pitch, 0, 100), 0);
  Utterance utterance;
  utterance.sample_rate = impl_->sample_rate;
  Gathering gathering{&utterance};
  const std::string terminated(text);  // eSpeak NG reads up to the NUL
  if (espeak_Synth(terminated.c_str(), terminated.size() + 1, 0, POS_CHARACTER, 0, espeakCHARS_UTF8,
                   nullptr, &gathering) != EE_OK) {
    return fail("eSpeak NG could not say it");
  }
  std::stable_sort(utterance.mouth.begin(), utterance.mouth.end(),
                   [](const MouthShape& a, const MouthShape& b) { return a.t < b.t; });
  return utterance;
}

}  // namespace improv::speech
