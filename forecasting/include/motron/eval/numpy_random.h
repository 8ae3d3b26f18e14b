// A bit-exact re-implementation of the parts of numpy's legacy RandomState that the H3.6M test
// protocol uses (spec 8 and 12.6), so that the published test windows are reproduced without
// Python.
//
// numpy's RandomState(seed) for an integer seed is MT19937 initialised with init_genrand(seed),
// which is what std::mt19937(seed) does. RandomState.randint(low, high) (scalar, int64) with a
// range r = high - low - 1 below 2^32 draws 32-bit outputs, ANDs each with the smallest all-ones
// mask covering r, rejects values above r, and returns low + value; r = 0 consumes no output.
#pragma once

#include <cstdint>
#include <random>

namespace motron {

class NumpyLegacyRandom {
 public:
  explicit NumpyLegacyRandom(uint32_t seed) : mt_(seed) {}

  // One raw 32-bit MT19937 output (numpy's next_uint32).
  uint32_t next_uint32() { return static_cast<uint32_t>(mt_()); }

  // numpy.random.RandomState.randint(low, high): uniform on {low, ..., high - 1}. Throws
  // motron::Error if low >= high (numpy's ValueError) or the range needs more than 32 bits.
  int64_t randint(int64_t low, int64_t high);

 private:
  std::mt19937 mt_;
};

// The smallest value 2^k - 1 that is >= r (numpy's gen_mask).
uint32_t numpy_mask(uint32_t r);

}  // namespace motron
