// The training RNG: xoshiro256** seeded through SplitMix64, with its own uniform distributions
// (the standard library's distributions differ between implementations). Its whole state is four
// 64-bit words, saved in checkpoints as text, so a resumed run draws exactly the same numbers.
#pragma once

#include <cstdint>
#include <string>

namespace motron {

class TrainRng {
 public:
  explicit TrainRng(uint64_t seed = 0) { reseed(seed); }
  void reseed(uint64_t seed);

  uint64_t next_u64();
  // Uniform in [0, 1) with 53 random bits.
  double uniform01();
  // Uniform integer in [0, n), n >= 1 (rejection, no modulo bias).
  uint64_t uniform_int(uint64_t n);

  // "s0 s1 s2 s3" in decimal; from_text throws motron::Error on malformed text.
  std::string to_text() const;
  void from_text(const std::string& text);

  bool operator==(const TrainRng& o) const;

 private:
  uint64_t s_[4];
};

}  // namespace motron
