// 64-byte aligned storage for float buffers whose address can change floating-point results.
//
// Eigen's vectorised kernels treat the unaligned head of a mapped buffer apart from its aligned
// body (reductions such as row sums, packet versus scalar exp/tanh, the peeled coefficients of a
// += into a mapped vector), so the rounding of a result can depend on a buffer's address modulo
// the SIMD width. std::allocator only promises 16 bytes, and where a block lands modulo 64
// depends on the heap's history (e.g. how many threads loaded the training data). Buffers that
// the network, the loss and the trainer own are therefore AlignedVector: their address modulo 64
// is 0 in every process, on every machine up to AVX-512, so the results are bit-reproducible
// (bit-identical resumes) whatever happened on the heap before.
#pragma once

#include <cstddef>
#include <new>
#include <vector>

namespace motron {

inline constexpr std::size_t kBufferAlignment = 64;

template <typename T, std::size_t Align = kBufferAlignment>
struct AlignedAllocator {
  static_assert(Align >= alignof(T) && (Align & (Align - 1)) == 0, "bad alignment");
  using value_type = T;
  template <typename U>
  struct rebind {
    using other = AlignedAllocator<U, Align>;
  };

  AlignedAllocator() noexcept = default;
  template <typename U>
  AlignedAllocator(const AlignedAllocator<U, Align>&) noexcept {}

  T* allocate(std::size_t n) {
    if (n > std::size_t(-1) / sizeof(T)) throw std::bad_array_new_length();
    return static_cast<T*>(::operator new(n * sizeof(T), std::align_val_t(Align)));
  }
  void deallocate(T* p, std::size_t) noexcept { ::operator delete(p, std::align_val_t(Align)); }

  template <typename U>
  bool operator==(const AlignedAllocator<U, Align>&) const noexcept {
    return true;
  }
  template <typename U>
  bool operator!=(const AlignedAllocator<U, Align>&) const noexcept {
    return false;
  }
};

// A std::vector whose data() is kBufferAlignment-aligned (when it has storage).
template <typename T>
using AlignedVector = std::vector<T, AlignedAllocator<T>>;

}  // namespace motron
