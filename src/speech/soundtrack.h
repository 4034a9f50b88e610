#pragma once
// The stage's sound track (`improv run --audio FILE.wav`): every utterance at its stage time,
// mixed into one mono 16-bit track for the whole run — overlapping voices summed, and clipped
// to 16 bits only when written.

#include <cstdint>
#include <cstdio>
#include <span>
#include <string>
#include <vector>

namespace improv::speech {

class Soundtrack {
 public:
  // A track of `sample_rate` samples a second (eSpeak NG's 22050).
  explicit Soundtrack(int sample_rate = 22050) : sample_rate_(sample_rate) {}

  int sample_rate() const { return sample_rate_; }
  // Mixes `samples` in from stage second `start` on (>= 0; rounded to the nearest sample).
  void add(double start, std::span<const std::int16_t> samples);
  // The mix of sample `index` (0 past what was added).
  std::int32_t at(std::size_t index) const { return index < mix_.size() ? mix_[index] : 0; }

  // Writes the track as a WAV file of exactly `seconds` (longer sounds are cut, a shorter mix
  // ends in silence) to `out`, which stays open; false, with the reason in `error`, when it
  // cannot be written.
  bool write_wav(std::FILE* out, double seconds, std::string* error) const;

 private:
  int sample_rate_;
  std::vector<std::int32_t> mix_;  // unclipped sums
};

}  // namespace improv::speech
