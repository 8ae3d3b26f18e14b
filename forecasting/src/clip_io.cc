#include "motron/clip_io.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "motron/error.h"

namespace motron {

namespace {

// Bounds that reject a corrupted header before it can ask for absurd allocations.
constexpr uint32_t kMaxJoints = 4096;
constexpr uint32_t kMaxString = 1 << 20;

class Writer {
 public:
  void u8(uint8_t v) { out_.push_back(static_cast<char>(v)); }
  void u32(uint32_t v) {
    for (int i = 0; i < 4; ++i) u8(static_cast<uint8_t>(v >> (8 * i)));
  }
  void u64(uint64_t v) {
    for (int i = 0; i < 8; ++i) u8(static_cast<uint8_t>(v >> (8 * i)));
  }
  void i32(int32_t v) { u32(static_cast<uint32_t>(v)); }
  void f64(double v) {
    uint64_t b;
    std::memcpy(&b, &v, 8);
    u64(b);
  }
  void str(const std::string& s) {
    u32(static_cast<uint32_t>(s.size()));
    out_ += s;
  }
  void raw(const char* p, size_t n) { out_.append(p, n); }
  std::string& bytes() { return out_; }

 private:
  std::string out_;
};

class Reader {
 public:
  Reader(const std::string& b, const std::string& name) : b_(b), name_(name) {}
  void need(size_t n, const char* field) {
    if (pos_ + n > end_)
      throw file_error(name_, 0,
                       std::string("truncated .mclip file: ends inside field '") + field +
                           "' at byte " + std::to_string(pos_));
  }
  uint8_t u8(const char* field) {
    need(1, field);
    return static_cast<uint8_t>(b_[pos_++]);
  }
  uint32_t u32(const char* field) {
    need(4, field);
    uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= uint32_t(static_cast<uint8_t>(b_[pos_ + i])) << (8 * i);
    pos_ += 4;
    return v;
  }
  uint64_t u64(const char* field) {
    need(8, field);
    uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= uint64_t(static_cast<uint8_t>(b_[pos_ + i])) << (8 * i);
    pos_ += 8;
    return v;
  }
  int32_t i32(const char* field) { return static_cast<int32_t>(u32(field)); }
  double f64(const char* field) {
    const uint64_t b = u64(field);
    double v;
    std::memcpy(&v, &b, 8);
    return v;
  }
  std::string str(const char* field) {
    const uint32_t n = u32(field);
    if (n > kMaxString)
      throw file_error(name_, 0,
                       std::string("corrupted .mclip file: field '") + field +
                           "' claims a string of " + std::to_string(n) + " bytes");
    need(n, field);
    std::string s = b_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  size_t pos() const { return pos_; }
  size_t remaining() const { return end_ - pos_; }
  void set_end(size_t e) { end_ = e; }

 private:
  const std::string& b_;
  const std::string& name_;
  size_t pos_ = 0;
  size_t end_ = b_.size();
};

}  // namespace

uint64_t fnv1a64(const char* data, size_t size) {
  uint64_t h = 1469598103934665603ull;
  for (size_t i = 0; i < size; ++i) {
    h ^= static_cast<unsigned char>(data[i]);
    h *= 1099511628211ull;
  }
  return h;
}

std::string encode_clip(const Clip& clip) {
  clip.validate();
  const Skeleton& s = clip.skeleton;
  Writer w;
  w.raw(kClipMagic, 8);
  w.u32(kClipFormatVersion);
  w.u32(0);  // flags, reserved
  w.str(s.name);
  w.str(clip.source);
  w.f64(clip.fps);
  w.u32(static_cast<uint32_t>(s.num_joints()));
  for (int j = 0; j < s.num_joints(); ++j) {
    w.str(s.joints[j]);
    w.i32(s.parents[j]);
    for (int a = 0; a < 3; ++a) w.f64(s.offsets[j][a]);
    w.u8(s.is_static[j] ? 1 : 0);
    w.i32(s.mirror[j]);
  }
  w.u32(static_cast<uint32_t>(clip.num_frames()));
  for (const Vec3d& t : clip.root_translation)
    for (int a = 0; a < 3; ++a) w.f64(t[a]);
  for (const Quatd& q : clip.rotations)
    for (int a = 0; a < 4; ++a) w.f64(q[a]);
  const uint64_t sum = fnv1a64(w.bytes().data(), w.bytes().size());
  w.u64(sum);
  return std::move(w.bytes());
}

Clip decode_clip(const std::string& bytes, const std::string& name) {
  if (bytes.empty()) throw file_error(name, 0, "file is empty");
  if (bytes.size() < 8 ||
      std::memcmp(bytes.data(), kClipMagic, std::min<size_t>(8, bytes.size())) != 0)
    throw file_error(name, 0,
                     bytes.size() < 8 && std::memcmp(bytes.data(), kClipMagic, bytes.size()) == 0
                         ? "truncated .mclip file: ends inside the magic bytes"
                         : "not a .mclip file (bad magic bytes)");
  Reader r(bytes, name);
  for (int i = 0; i < 8; ++i) r.u8("magic");
  const uint32_t version = r.u32("format_version");
  if (version != kClipFormatVersion)
    throw file_error(name, 0,
                     "unsupported .mclip format version " + std::to_string(version) +
                         " (this build reads version " + std::to_string(kClipFormatVersion) + ")");
  // The checksum is the last 8 bytes; parse everything before it.
  if (bytes.size() < 12 + 8) throw file_error(name, 0, "truncated .mclip file: no checksum");
  r.set_end(bytes.size() - 8);
  const uint32_t flags = r.u32("flags");
  if (flags != 0) throw file_error(name, 0, "unknown .mclip flags " + std::to_string(flags));
  Clip clip;
  Skeleton& s = clip.skeleton;
  s.name = r.str("skeleton_name");
  clip.source = r.str("source");
  clip.fps = r.f64("fps");
  const uint32_t J = r.u32("num_joints");
  if (J == 0 || J > kMaxJoints)
    throw file_error(name, 0, "corrupted .mclip file: num_joints = " + std::to_string(J));
  for (uint32_t j = 0; j < J; ++j) {
    s.joints.push_back(r.str("joint_name"));
    s.parents.push_back(r.i32("joint_parent"));
    Vec3d o;
    for (int a = 0; a < 3; ++a) o[a] = r.f64("joint_offset");
    s.offsets.push_back(o);
    s.is_static.push_back(r.u8("joint_static") != 0);
    s.mirror.push_back(r.i32("joint_mirror"));
  }
  const uint32_t F = r.u32("num_frames");
  const uint64_t data_bytes = uint64_t(F) * (3 * 8) + uint64_t(F) * J * (4 * 8);
  if (data_bytes != r.remaining()) {
    if (data_bytes > r.remaining())
      throw file_error(name, 0,
                       "truncated .mclip file: " + std::to_string(F) + " frames need " +
                           std::to_string(data_bytes) + " bytes of data, found " +
                           std::to_string(r.remaining()));
    throw file_error(name, 0,
                     "corrupted .mclip file: " + std::to_string(r.remaining() - data_bytes) +
                         " unexpected bytes after the frame data");
  }
  const uint64_t stored = [&] {
    uint64_t v = 0;
    for (int i = 0; i < 8; ++i)
      v |= uint64_t(static_cast<uint8_t>(bytes[bytes.size() - 8 + i])) << (8 * i);
    return v;
  }();
  if (fnv1a64(bytes.data(), bytes.size() - 8) != stored)
    throw file_error(name, 0, "corrupted .mclip file: checksum mismatch");
  clip.root_translation.resize(F);
  clip.rotations.resize(size_t(F) * J);
  for (uint32_t f = 0; f < F; ++f)
    for (int a = 0; a < 3; ++a) clip.root_translation[f][a] = r.f64("root_translation");
  for (Quatd& q : clip.rotations)
    for (int a = 0; a < 4; ++a) q[a] = r.f64("rotation");
  if (clip.source.empty()) clip.source = name;
  try {
    clip.validate();
  } catch (const Error& e) {
    throw file_error(name, 0, std::string("invalid clip data: ") + e.what());
  }
  return clip;
}

void save_clip(const Clip& clip, const std::string& path) {
  write_file_atomically(path, encode_clip(clip));
}

Clip load_clip(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) throw file_error(path, 0, "cannot open file: no such file");
  if (fs::is_directory(path, ec)) throw file_error(path, 0, "is a directory, expected a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw file_error(path, 0, "cannot open file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return decode_clip(ss.str(), path);
}

}  // namespace motron
