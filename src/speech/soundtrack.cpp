#include "speech/soundtrack.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>
#include <string_view>

namespace improv::speech {
namespace {

void put16(std::vector<unsigned char>& out, std::uint32_t v) {
  out.push_back(static_cast<unsigned char>(v & 0xff));
  out.push_back(static_cast<unsigned char>((v >> 8) & 0xff));
}
void put32(std::vector<unsigned char>& out, std::uint32_t v) {
  put16(out, v & 0xffff);
  put16(out, v >> 16);
}

}  // namespace

void Soundtrack::add(double start, std::span<const std::int16_t> samples) {
  const auto first = static_cast<std::size_t>(std::llround(std::max(0.0, start) * sample_rate_));
  if (mix_.size() < first + samples.size()) mix_.resize(first + samples.size(), 0);
  for (std::size_t i = 0; i < samples.size(); ++i) mix_[first + i] += samples[i];
}

bool Soundtrack::write_wav(std::FILE* out, double seconds, std::string* error) const {
  const auto count = static_cast<std::size_t>(std::llround(std::max(0.0, seconds) * sample_rate_));
  // RIFF sizes are 32 bits: a track of more than about 13 hours at 22050 Hz does not fit.
  if (count > (std::numeric_limits<std::uint32_t>::max() - 44) / 2) {
    if (error) *error = "the run is too long for one WAV file";
    return false;
  }
  const auto bytes = static_cast<std::uint32_t>(count * 2);
  std::vector<unsigned char> data;
  data.reserve(44 + bytes);
  for (char c : std::string_view("RIFF")) data.push_back(static_cast<unsigned char>(c));
  put32(data, 36 + bytes);
  for (char c : std::string_view("WAVEfmt ")) data.push_back(static_cast<unsigned char>(c));
  put32(data, 16);  // the format chunk's size
  put16(data, 1);   // PCM
  put16(data, 1);   // mono
  put32(data, static_cast<std::uint32_t>(sample_rate_));
  put32(data, static_cast<std::uint32_t>(sample_rate_ * 2));  // bytes a second
  put16(data, 2);                                             // bytes a frame
  put16(data, 16);                                            // bits a sample
  for (char c : std::string_view("data")) data.push_back(static_cast<unsigned char>(c));
  put32(data, bytes);
  for (std::size_t i = 0; i < count; ++i) {
    const std::int32_t v = std::clamp<std::int32_t>(at(i), -32768, 32767);
    put16(data, static_cast<std::uint16_t>(static_cast<std::int16_t>(v)));
  }
  if (std::fwrite(data.data(), 1, data.size(), out) != data.size() || std::fflush(out) != 0) {
    if (error) *error = std::strerror(errno);
    return false;
  }
  return true;
}

}  // namespace improv::speech
