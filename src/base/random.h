#pragma once
// Seeded random numbers that are the same on every machine and compiler, so that the same scene,
// seed and directives give a byte-identical trace. (std::uniform_real_distribution is not
// specified bit for bit; this is.)

#include <cstdint>
#include <string_view>

namespace improv {

// A stable 64-bit hash of a name (FNV-1a), for seeding per actor.
std::uint64_t hash_name(std::string_view name);

// SplitMix64 mixing: spreads a seed's bits so that nearby seeds give unrelated streams.
std::uint64_t mix_seed(std::uint64_t seed);

// xoshiro256** (Blackman and Vigna, 2018): small, fast, and good enough for choices.
class Random {
 public:
  explicit Random(std::uint64_t seed = 0);
  std::uint64_t next();
  // Uniform in [0, 1), with 53 random bits.
  double uniform();
  // Uniform in [low, high].
  double between(double low, double high);

 private:
  std::uint64_t s_[4];
};

}  // namespace improv
