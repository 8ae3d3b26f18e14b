#include "motron/eval/numpy_random.h"

#include "motron/error.h"

namespace motron {

uint32_t numpy_mask(uint32_t r) {
  uint32_t m = r;
  m |= m >> 1;
  m |= m >> 2;
  m |= m >> 4;
  m |= m >> 8;
  m |= m >> 16;
  return m;
}

int64_t NumpyLegacyRandom::randint(int64_t low, int64_t high) {
  if (low >= high)
    throw Error("randint: low >= high (" + std::to_string(low) + " >= " + std::to_string(high) +
                ")");
  const uint64_t r = static_cast<uint64_t>(high - low - 1);
  if (r > 0xFFFFFFFFull) throw Error("randint: range wider than 32 bits is not supported");
  if (r == 0) return low;  // numpy returns low without consuming an output
  if (r == 0xFFFFFFFFull) return low + int64_t(next_uint32());
  const uint32_t mask = numpy_mask(uint32_t(r));
  uint32_t v;
  do {
    v = next_uint32() & mask;
  } while (v > r);
  return low + int64_t(v);
}

}  // namespace motron
