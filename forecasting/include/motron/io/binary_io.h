// The little-endian binary layer shared by the checkpoint and .mclip formats: a writer into a
// byte buffer, a bounds-checked reader whose every failure is a motron::Error naming the file,
// the field and the byte offset, the skeleton record both formats store, and their checksum.
//
// The checksum is CRC-32 (IEEE 802.3, as zlib's crc32), written by hand because the forecasting
// layer stays Eigen + std only (embeddable on a robot); tests/forecasting/io/test_binary_io.cc
// checks it against zlib. Layouts: docs/checkpoint_format.md, docs/clip_format.md.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "motron/skeleton.h"

namespace motron {

// CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320, init and final xor 0xFFFFFFFF): the value
// of zlib's crc32(crc, data, size). `crc` chains calls (start with 0).
uint32_t crc32(const void* data, size_t size, uint32_t crc = 0);

// FNV-1a 64-bit as the first .mclip writer had it: the checksum of version-1 .mclip files (read
// only), also a handy test hash. Its offset basis is 1469598103934665603, one digit short of the
// standard 14695981039346656037, so it is not interchangeable with other FNV-1a-64 code.
uint64_t fnv1a64(const char* data, size_t size);

// Appends values in little-endian order (IEEE-754 bit patterns for floats).
class BinaryWriter {
 public:
  void u8(uint8_t v) { out_.push_back(static_cast<char>(v)); }
  void u32(uint32_t v);
  void u64(uint64_t v);
  void i32(int32_t v) { u32(static_cast<uint32_t>(v)); }
  void i64(int64_t v) { u64(static_cast<uint64_t>(v)); }
  void f64(double v);
  void f32s(const float* v, size_t n);
  void str(const std::string& s);  // u32 byte count, then the bytes
  void raw(const char* p, size_t n) { out_.append(p, n); }
  // Overwrites 8 bytes at `offset` (a length field written as a placeholder).
  void patch_u64(size_t offset, uint64_t v);
  // Appends the CRC-32 of everything written so far.
  void crc32_trailer() { u32(crc32(out_.data(), out_.size())); }

  size_t size() const { return out_.size(); }
  const std::string& bytes() const { return out_; }
  std::string take() { return std::move(out_); }

 private:
  std::string out_;
};

// Reads little-endian values from [data, data + size) without copying; the bytes must outlive
// the reader. `file` names the file in messages, `kind` what it should be ("checkpoint",
// ".mclip file"): a read past the end throws "FILE: truncated KIND: field 'F' needs N bytes at
// byte P, M left".
class BinaryReader {
 public:
  BinaryReader(const char* data, size_t size, std::string file, std::string kind);

  uint8_t u8(const char* field);
  uint32_t u32(const char* field);
  uint64_t u64(const char* field);
  int32_t i32(const char* field) { return static_cast<int32_t>(u32(field)); }
  int64_t i64(const char* field) { return static_cast<int64_t>(u64(field)); }
  double f64(const char* field);
  std::string str(const char* field);  // at most kMaxString bytes
  // `n` floats into out (std::vector<float> or AlignedVector<float>); `n` is checked against the
  // bytes left before anything is allocated.
  template <typename FloatVector>
  void f32s(FloatVector& out, uint64_t n, const char* field) {
    if (n > remaining() / 4)
      corrupt(std::string("field '") + field + "' claims " + std::to_string(n) + " floats, only " +
              std::to_string(remaining()) + " bytes left");
    out.resize(n);
    read_f32s(out.data(), n);
  }
  // A u32 element count, refused ("implausible") above `max` or when `min_bytes_each` bytes per
  // element cannot fit in what is left: a damaged count never causes a huge allocation.
  uint32_t count(const char* field, uint32_t max, size_t min_bytes_each);

  // "FILE: corrupted KIND: WHAT (at byte P)".
  [[noreturn]] void corrupt(const std::string& what) const;

  size_t pos() const { return pos_; }
  size_t remaining() const { return end_ - pos_; }
  void seek(size_t pos);  // within [0, end]
  // Stops reading at `end` (<= size), e.g. before a trailing checksum.
  void set_end(size_t end);
  const std::string& file() const { return file_; }

  static constexpr uint32_t kMaxString = 1u << 20;

 private:
  void need(size_t n, const char* field);
  void read_f32s(float* out, uint64_t n);

  const char* data_;
  size_t size_;
  size_t end_;
  size_t pos_ = 0;
  std::string file_;
  std::string kind_;
};

// Joints a file may declare (also bounds the allocation before the records are read).
constexpr uint32_t kMaxSkeletonJoints = 4096;

// The skeleton record of both formats: str name, u32 J, J joint records {str name, i32 parent,
// 3 x f64 offset, u8 static, i32 mirror}, u64 Skeleton::signature(). The reader validates the
// skeleton and compares the signature.
void write_skeleton_record(BinaryWriter& w, const Skeleton& s);
Skeleton read_skeleton_record(BinaryReader& r);

// Only the joint table (u32 J and the joint records) into `s`, not validated: the part of the
// record that version-1 .mclip files store, with other fields between the name and the joints.
void write_joint_table(BinaryWriter& w, const Skeleton& s);
void read_joint_table(BinaryReader& r, Skeleton* s);

}  // namespace motron
