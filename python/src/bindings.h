// Shared pieces of the motron_sim Python module (module.cc): path arguments, numpy arrays of the
// project's Eigen types, and the registration functions of each part.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "motron/clip.h"
#include "motron/quat.h"

namespace motron::python {

namespace py = pybind11;

// str or os.PathLike -> std::string.
std::string fspath(const py::handle& path);

// A new C-contiguous float64 array of the given shape (filled by the caller).
inline py::array_t<double> new_array(std::vector<py::ssize_t> shape) {
  return py::array_t<double>(shape);
}

// Quaternions (w, x, y, z) and 3-vectors: Eigen fixed-size vectors, contiguous doubles.
static_assert(sizeof(Quatd) == 4 * sizeof(double), "Quatd must be 4 packed doubles");
static_assert(sizeof(Vec3d) == 3 * sizeof(double), "Vec3d must be 3 packed doubles");

inline void put(double* dst, const Quatd& q) {
  for (int c = 0; c < 4; ++c) dst[c] = q[c];
}
inline void put(double* dst, const Vec3d& v) {
  for (int c = 0; c < 3; ++c) dst[c] = v[c];
}
inline void put(double* dst, const Mat3d& m) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) dst[3 * r + c] = m(r, c);
}

// Heap allocations by the module's C++ code so far (alloc_count.cc).
extern std::atomic<long> g_allocations;
inline long allocations() {
  return g_allocations.load(std::memory_order_relaxed);
}

void init_clip(py::module_& m);
void init_forecaster(py::module_& m);
void init_scenario(py::module_& m);

}  // namespace motron::python
