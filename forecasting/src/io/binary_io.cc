#include "motron/io/binary_io.h"

#include <array>
#include <cstdio>
#include <cstring>
#include <utility>

#include "motron/error.h"

namespace motron {

namespace {

std::string hex64(uint64_t v) {
  char b[20];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(v));
  return b;
}

// Bytes of the smallest joint record (empty name): the count check's lower bound.
constexpr size_t kMinJointRecord = 4 + 4 + 3 * 8 + 1 + 4;

}  // namespace

uint32_t crc32(const void* data, size_t size, uint32_t crc) {
  static const std::array<uint32_t, 256> table = [] {
    std::array<uint32_t, 256> t{};
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  const uint8_t* p = static_cast<const uint8_t*>(data);
  crc = ~crc;
  for (size_t i = 0; i < size; ++i) crc = table[(crc ^ p[i]) & 0xFFu] ^ (crc >> 8);
  return ~crc;
}

uint64_t fnv1a64(const char* data, size_t size) {
  uint64_t h = 1469598103934665603ull;
  for (size_t i = 0; i < size; ++i) {
    h ^= static_cast<unsigned char>(data[i]);
    h *= 1099511628211ull;
  }
  return h;
}

// ---- writer ----

void BinaryWriter::u32(uint32_t v) {
  for (int i = 0; i < 4; ++i) u8(static_cast<uint8_t>(v >> (8 * i)));
}

void BinaryWriter::u64(uint64_t v) {
  for (int i = 0; i < 8; ++i) u8(static_cast<uint8_t>(v >> (8 * i)));
}

void BinaryWriter::f64(double v) {
  uint64_t b;
  std::memcpy(&b, &v, 8);
  u64(b);
}

void BinaryWriter::f32s(const float* v, size_t n) {
  out_.reserve(out_.size() + 4 * n);
  for (size_t i = 0; i < n; ++i) {
    uint32_t b;
    std::memcpy(&b, &v[i], 4);
    u32(b);
  }
}

void BinaryWriter::str(const std::string& s) {
  u32(static_cast<uint32_t>(s.size()));
  out_ += s;
}

void BinaryWriter::patch_u64(size_t offset, uint64_t v) {
  for (int i = 0; i < 8; ++i) out_.at(offset + i) = static_cast<char>(v >> (8 * i));
}

// ---- reader ----

BinaryReader::BinaryReader(const char* data, size_t size, std::string file, std::string kind)
    : data_(data), size_(size), end_(size), file_(std::move(file)), kind_(std::move(kind)) {}

void BinaryReader::need(size_t n, const char* field) {
  if (n > end_ - pos_)
    throw file_error(file_, 0,
                     "truncated " + kind_ + ": field '" + field + "' needs " + std::to_string(n) +
                         " bytes at byte " + std::to_string(pos_) + ", " +
                         std::to_string(end_ - pos_) + " left");
}

void BinaryReader::corrupt(const std::string& what) const {
  throw file_error(file_, 0,
                   "corrupted " + kind_ + ": " + what + " (at byte " + std::to_string(pos_) + ")");
}

void BinaryReader::seek(size_t pos) {
  if (pos > end_) corrupt("seek to byte " + std::to_string(pos) + " past the end");
  pos_ = pos;
}

void BinaryReader::set_end(size_t end) {
  if (end > size_ || end < pos_) corrupt("bad end " + std::to_string(end));
  end_ = end;
}

uint8_t BinaryReader::u8(const char* field) {
  need(1, field);
  return static_cast<uint8_t>(data_[pos_++]);
}

uint32_t BinaryReader::u32(const char* field) {
  need(4, field);
  uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= uint32_t(static_cast<uint8_t>(data_[pos_ + i])) << (8 * i);
  pos_ += 4;
  return v;
}

uint64_t BinaryReader::u64(const char* field) {
  need(8, field);
  uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= uint64_t(static_cast<uint8_t>(data_[pos_ + i])) << (8 * i);
  pos_ += 8;
  return v;
}

double BinaryReader::f64(const char* field) {
  const uint64_t b = u64(field);
  double v;
  std::memcpy(&v, &b, 8);
  return v;
}

std::string BinaryReader::str(const char* field) {
  const uint32_t n = u32(field);
  if (n > kMaxString)
    corrupt(std::string("field '") + field + "' claims a string of " + std::to_string(n) +
            " bytes");
  need(n, field);
  std::string s(data_ + pos_, n);
  pos_ += n;
  return s;
}

void BinaryReader::read_f32s(float* out, uint64_t n) {
  for (uint64_t i = 0; i < n; ++i) {
    const uint32_t b = u32("float array");
    std::memcpy(&out[i], &b, 4);
  }
}

uint32_t BinaryReader::count(const char* field, uint32_t max, size_t min_bytes_each) {
  const uint32_t n = u32(field);
  if (n > max || (min_bytes_each > 0 && n > remaining() / min_bytes_each))
    corrupt(std::string("implausible ") + field + " " + std::to_string(n) + " (" +
            std::to_string(remaining()) + " bytes left)");
  return n;
}

// ---- skeleton record ----

void write_joint_table(BinaryWriter& w, const Skeleton& s) {
  w.u32(static_cast<uint32_t>(s.num_joints()));
  for (int j = 0; j < s.num_joints(); ++j) {
    w.str(s.joints[j]);
    w.i32(s.parents[j]);
    for (int a = 0; a < 3; ++a) w.f64(s.offsets[j][a]);
    w.u8(s.is_static[j] ? 1 : 0);
    w.i32(s.mirror[j]);
  }
}

void read_joint_table(BinaryReader& r, Skeleton* s) {
  const uint32_t J = r.count("num_joints", kMaxSkeletonJoints, kMinJointRecord);
  if (J == 0) r.corrupt("the skeleton has no joints");
  s->joints.clear();
  s->parents.clear();
  s->offsets.clear();
  s->is_static.clear();
  s->mirror.clear();
  for (uint32_t j = 0; j < J; ++j) {
    s->joints.push_back(r.str("joint_name"));
    s->parents.push_back(r.i32("joint_parent"));
    Vec3d o;
    for (int a = 0; a < 3; ++a) o[a] = r.f64("joint_offset");
    s->offsets.push_back(o);
    s->is_static.push_back(r.u8("joint_static") != 0);
    s->mirror.push_back(r.i32("joint_mirror"));
  }
}

void write_skeleton_record(BinaryWriter& w, const Skeleton& s) {
  s.validate();
  w.str(s.name);
  write_joint_table(w, s);
  w.u64(s.signature());
}

Skeleton read_skeleton_record(BinaryReader& r) {
  Skeleton s;
  s.name = r.str("skeleton_name");
  read_joint_table(r, &s);
  const uint64_t sig = r.u64("skeleton_signature");
  try {
    s.validate();
  } catch (const Error& e) {
    r.corrupt(std::string("invalid skeleton: ") + e.what());
  }
  if (sig != s.signature())
    r.corrupt("skeleton signature " + hex64(sig) + " does not match its joints (" +
              hex64(s.signature()) + ")");
  return s;
}

}  // namespace motron
