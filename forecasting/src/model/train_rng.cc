#include "motron/model/train_rng.h"

#include <sstream>

#include "motron/error.h"

namespace motron {

namespace {
inline uint64_t rotl(uint64_t x, int k) {
  return (x << k) | (x >> (64 - k));
}
inline uint64_t splitmix64(uint64_t& x) {
  uint64_t z = (x += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}
}  // namespace

void TrainRng::reseed(uint64_t seed) {
  uint64_t x = seed;
  for (uint64_t& s : s_) s = splitmix64(x);
}

uint64_t TrainRng::next_u64() {
  const uint64_t result = rotl(s_[1] * 5, 7) * 9;
  const uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = rotl(s_[3], 45);
  return result;
}

double TrainRng::uniform01() {
  return static_cast<double>(next_u64() >> 11) * 0x1.0p-53;
}

uint64_t TrainRng::uniform_int(uint64_t n) {
  if (n <= 1) return 0;
  // Largest multiple of n that fits; values above it are rejected.
  const uint64_t limit = UINT64_MAX - (UINT64_MAX % n);
  uint64_t x;
  do {
    x = next_u64();
  } while (x >= limit);
  return x % n;
}

std::string TrainRng::to_text() const {
  std::ostringstream os;
  os << s_[0] << ' ' << s_[1] << ' ' << s_[2] << ' ' << s_[3];
  return os.str();
}

void TrainRng::from_text(const std::string& text) {
  std::istringstream is(text);
  uint64_t s[4];
  for (uint64_t& v : s)
    if (!(is >> v)) throw Error("malformed training RNG state '" + text + "'");
  if ((s[0] | s[1] | s[2] | s[3]) == 0) throw Error("training RNG state is all zero");
  for (int i = 0; i < 4; ++i) s_[i] = s[i];
}

bool TrainRng::operator==(const TrainRng& o) const {
  for (int i = 0; i < 4; ++i)
    if (s_[i] != o.s_[i]) return false;
  return true;
}

}  // namespace motron
