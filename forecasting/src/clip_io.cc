#include "motron/clip_io.h"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "motron/error.h"
#include "motron/io/binary_io.h"

namespace motron {

namespace {

constexpr uint32_t kLegacyFnvVersion = 1;  // FNV-1a-64 trailer, skeleton fields interleaved

// The frame data: F x 3 f64 root translations then F x J x 4 f64 rotations, exactly filling what
// is left before the checksum. Structure is read before the checksum is compared, so that a cut
// file says where it ends rather than only that its checksum differs.
void read_frames(BinaryReader& r, Clip* clip) {
  const uint32_t F = r.u32("num_frames");
  const uint64_t J = clip->skeleton.joints.size();
  const uint64_t data_bytes = uint64_t(F) * (3 * 8) + uint64_t(F) * J * (4 * 8);
  if (data_bytes != r.remaining()) {
    if (data_bytes > r.remaining())
      throw file_error(r.file(), 0,
                       "truncated .mclip file: " + std::to_string(F) + " frames need " +
                           std::to_string(data_bytes) + " bytes of data, found " +
                           std::to_string(r.remaining()));
    throw file_error(r.file(), 0,
                     "corrupted .mclip file: " + std::to_string(r.remaining() - data_bytes) +
                         " unexpected bytes after the frame data");
  }
  clip->root_translation.resize(F);
  clip->rotations.resize(size_t(F) * J);
  for (uint32_t f = 0; f < F; ++f)
    for (int a = 0; a < 3; ++a) clip->root_translation[f][a] = r.f64("root_translation");
  for (Quatd& q : clip->rotations)
    for (int a = 0; a < 4; ++a) q[a] = r.f64("rotation");
}

// Version 1 (FNV-1a-64 trailer): name, source, fps, then the joint table without a signature.
void decode_v1(BinaryReader& r, const std::string& bytes, Clip* clip) {
  if (bytes.size() < 16 + 8) throw file_error(r.file(), 0, "truncated .mclip file: no checksum");
  r.set_end(bytes.size() - 8);
  clip->skeleton.name = r.str("skeleton_name");
  clip->source = r.str("source");
  clip->fps = r.f64("fps");
  read_joint_table(r, &clip->skeleton);  // validated with the clip
  read_frames(r, clip);
  uint64_t stored = 0;
  for (int i = 0; i < 8; ++i)
    stored |= uint64_t(static_cast<uint8_t>(bytes[bytes.size() - 8 + i])) << (8 * i);
  if (fnv1a64(bytes.data(), bytes.size() - 8) != stored)
    throw file_error(r.file(), 0, "corrupted .mclip file: checksum mismatch (FNV-1a-64)");
}

// Version 2 (CRC-32 trailer): the shared skeleton record (with its signature), source, fps.
void decode_v2(BinaryReader& r, const std::string& bytes, Clip* clip) {
  if (bytes.size() < 16 + 4) throw file_error(r.file(), 0, "truncated .mclip file: no checksum");
  r.set_end(bytes.size() - 4);
  clip->skeleton = read_skeleton_record(r);
  clip->source = r.str("source");
  clip->fps = r.f64("fps");
  read_frames(r, clip);
  uint32_t stored = 0;
  for (int i = 0; i < 4; ++i)
    stored |= uint32_t(static_cast<uint8_t>(bytes[bytes.size() - 4 + i])) << (8 * i);
  if (crc32(bytes.data(), bytes.size() - 4) != stored)
    throw file_error(r.file(), 0, "corrupted .mclip file: checksum mismatch (CRC-32)");
}

}  // namespace

std::string encode_clip(const Clip& clip) {
  clip.validate();
  BinaryWriter w;
  w.raw(kClipMagic, 8);
  w.u32(kClipFormatVersion);
  w.u32(0);  // flags, reserved
  write_skeleton_record(w, clip.skeleton);
  w.str(clip.source);
  w.f64(clip.fps);
  w.u32(static_cast<uint32_t>(clip.num_frames()));
  for (const Vec3d& t : clip.root_translation)
    for (int a = 0; a < 3; ++a) w.f64(t[a]);
  for (const Quatd& q : clip.rotations)
    for (int a = 0; a < 4; ++a) w.f64(q[a]);
  w.crc32_trailer();
  return w.take();
}

Clip decode_clip(const std::string& bytes, const std::string& name) {
  if (bytes.empty()) throw file_error(name, 0, "file is empty");
  if (bytes.size() < 8 ||
      std::memcmp(bytes.data(), kClipMagic, std::min<size_t>(8, bytes.size())) != 0)
    throw file_error(name, 0,
                     bytes.size() < 8 && std::memcmp(bytes.data(), kClipMagic, bytes.size()) == 0
                         ? "truncated .mclip file: ends inside the magic bytes"
                         : "not a .mclip file (bad magic bytes)");
  BinaryReader r(bytes.data(), bytes.size(), name, ".mclip file");
  r.seek(8);
  const uint32_t version = r.u32("format_version");
  if (version != kClipFormatVersion && version != kLegacyFnvVersion)
    throw file_error(name, 0,
                     "unsupported .mclip format version " + std::to_string(version) +
                         " (this build reads versions 1 and " + std::to_string(kClipFormatVersion) +
                         ")");
  const uint32_t flags = r.u32("flags");
  if (flags != 0) throw file_error(name, 0, "unknown .mclip flags " + std::to_string(flags));
  Clip clip;
  if (version == kLegacyFnvVersion)
    decode_v1(r, bytes, &clip);
  else
    decode_v2(r, bytes, &clip);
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
