// Replaces the global operator new so that every heap block is 64-byte aligned.
//
// Why: Eigen's vectorised kernels (matrix-vector products, row sums, ...) treat the unaligned
// head of a mapped buffer separately, so the rounding of a reduction depends on the buffer's
// address modulo the SIMD width. With malloc's 16-byte alignment that address varies with the
// heap's history (e.g. how many threads loaded the data), which made training results differ
// between processes and broke bit-identical resumes. With every block 64-byte aligned, a
// buffer's alignment (and a block at a fixed offset inside it) is the same in every run.
// Linked into motron-sim and the training tests only; the embeddable library is unaffected.
#include <cstdlib>
#include <new>

namespace {
constexpr std::size_t kAlign = 64;

void* allocate(std::size_t n) {
  const std::size_t size = ((n ? n : 1) + kAlign - 1) / kAlign * kAlign;
  return std::aligned_alloc(kAlign, size);
}
}  // namespace

void* operator new(std::size_t n) {
  if (void* p = allocate(n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  if (void* p = allocate(n)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  return allocate(n);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  return allocate(n);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete(void* p, const std::nothrow_t&) noexcept {
  std::free(p);
}
void operator delete[](void* p, const std::nothrow_t&) noexcept {
  std::free(p);
}
