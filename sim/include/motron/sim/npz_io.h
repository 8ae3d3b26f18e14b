// NumPy arrays on disk: `.npy` (one array) written and read by hand to NumPy's format
// specification (numpy.lib.format: magic "\x93NUMPY", version 1.0, a Python-dict header with
// 'descr', 'fortran_order' and 'shape', padded with spaces to a multiple of 64 bytes and ended
// by '\n', then the data in C order), and `.npz` (a zip of NAME.npy entries, as numpy.savez
// writes it) through libzip. This is the one place of the project that links libzip, which is
// why it lives in sim/ and not in the Eigen-only forecasting core. Used by clip_npz.h (augmented
// sets and `convert` to .npz for Python training code).
//
// Written dtypes: '<f8', '<f4', '<i4', '|u1', '|b1' and '<Un' (fixed-width UTF-32LE strings).
// The reader also takes '<i8', '<u4' and versions 2.0/3.0 headers (4-byte header length);
// big-endian data and fortran_order True are refused. Archives are deflate-compressed with a
// fixed entry time (1980-01-01 00:00), so the same arrays always give the same bytes.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace motron::sim {

struct NpyArray {
  std::string descr;           // NumPy dtype string: "<f8", "|u1", "<U12", ...
  std::vector<int64_t> shape;  // empty: a 0-d array (a scalar)
  std::string data;            // count() * item_size() bytes, little-endian, C order

  int64_t count() const;     // product of shape (1 for a scalar)
  size_t item_size() const;  // bytes per element of descr (a "<Un" element is 4n bytes)
};

// Builders (C order; `shape` must multiply to the number of values).
NpyArray npy_f64(const std::vector<double>& values, std::vector<int64_t> shape);
NpyArray npy_f32(const std::vector<float>& values, std::vector<int64_t> shape);
NpyArray npy_i32(const std::vector<int32_t>& values, std::vector<int64_t> shape);
NpyArray npy_u8(const std::vector<uint8_t>& values, std::vector<int64_t> shape);
NpyArray npy_bool(const std::vector<uint8_t>& values, std::vector<int64_t> shape);
// '<Un' with n the longest string in code points (at least 1). UTF-8 in, UTF-32LE on disk.
NpyArray npy_strings(const std::vector<std::string>& values, std::vector<int64_t> shape);
NpyArray npy_f64_scalar(double v);
NpyArray npy_i32_scalar(int32_t v);
NpyArray npy_string_scalar(const std::string& v);

// Typed views. `what` names the array in messages ("FILE: array 'fps' ..."). Throw
// motron::Error when the dtype cannot be read as the requested type.
std::vector<double> npy_as_f64(const NpyArray& a, const std::string& what);   // f8, f4
std::vector<int64_t> npy_as_i64(const NpyArray& a, const std::string& what);  // i4, i8, u4, u1, b1
std::vector<std::string> npy_as_strings(const NpyArray& a, const std::string& what);  // Un

// One .npy file's bytes, and back. `name` is used in messages; decode throws motron::Error
// "NAME: ..." for a bad magic, an unknown version, a malformed header, an unsupported dtype or
// a data size other than the shape's.
std::string encode_npy(const NpyArray& a);
NpyArray decode_npy(const std::string& bytes, const std::string& name);

// An .npz: arrays in entry order, keyed by name without ".npy".
using NpzArchive = std::vector<std::pair<std::string, NpyArray>>;

std::string encode_npz(const NpzArchive& arrays, const std::string& name);
// Throws motron::Error "NAME: ..." for anything that is not a readable zip of .npy entries
// (truncated, bad magic, CRC mismatch, a malformed entry: "NAME: entry 'x.npy': ...").
NpzArchive decode_npz(const std::string& bytes, const std::string& name);

// Atomic (a temporary file in the same folder, then rename; motron/atomic_file.h).
void save_npz(const NpzArchive& arrays, const std::string& path);
NpzArchive load_npz(const std::string& path);

// The array named `key`; throws motron::Error "NAME: no array 'key'" if absent.
const NpyArray& npz_get(const NpzArchive& arrays, const std::string& key, const std::string& name);
bool npz_has(const NpzArchive& arrays, const std::string& key);

}  // namespace motron::sim
