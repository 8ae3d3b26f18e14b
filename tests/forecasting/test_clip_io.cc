// The .mclip binary format: round trip, atomic write, and clear errors on bad files.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "../test_util.h"
#include "motron/clip_io.h"
#include "motron/error.h"

namespace motron {
namespace {

Clip sample_clip() {
  Clip c;
  c.skeleton = h36m_skeleton(true);
  c.fps = 25;
  c.source = "synthetic";
  c.resize(7);
  for (int f = 0; f < c.num_frames(); ++f) {
    c.root_translation[f] = Vec3d(0.1 * f, -0.2, 0.9 + 1e-17 * f);
    for (int j = 0; j < c.num_joints(); ++j)
      c.rotation(f, j) = quat_exp<double>(Vec3d(0.01 * j, -0.02 * f, 0.3 + 0.001 * j * f));
  }
  return c;
}

std::string read_bytes(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void write_bytes(const std::string& p, const std::string& b) {
  std::ofstream(p, std::ios::binary).write(b.data(), b.size());
}

std::string load_error(const std::string& path) {
  try {
    load_clip(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(ClipIo, RoundTripIsExact) {
  const std::string dir = test::scratch_dir("clip_io_roundtrip");
  const Clip c = sample_clip();
  save_clip(c, dir + "/a.mclip");
  const Clip d = load_clip(dir + "/a.mclip");
  EXPECT_EQ(d.skeleton.name, c.skeleton.name);
  EXPECT_EQ(d.skeleton.joints, c.skeleton.joints);
  EXPECT_EQ(d.skeleton.parents, c.skeleton.parents);
  EXPECT_EQ(d.skeleton.offsets, c.skeleton.offsets);
  EXPECT_EQ(d.skeleton.is_static, c.skeleton.is_static);
  EXPECT_EQ(d.skeleton.mirror, c.skeleton.mirror);
  EXPECT_EQ(d.skeleton.signature(), c.skeleton.signature());
  EXPECT_EQ(d.fps, c.fps);
  EXPECT_EQ(d.source, c.source);
  EXPECT_EQ(d.root_translation, c.root_translation);  // bit-exact float64
  EXPECT_EQ(d.rotations, c.rotations);
  // Layout: magic, version 2, little-endian, CRC-32 of everything before it as the last 4 bytes.
  const std::string b = read_bytes(dir + "/a.mclip");
  EXPECT_EQ(b.substr(0, 8), "MOTRCLIP");
  EXPECT_EQ(b[8], 2);
  EXPECT_EQ(b[9], 0);
  const uint32_t crc = crc32(b.data(), b.size() - 4);
  for (int i = 0; i < 4; ++i)
    EXPECT_EQ(static_cast<uint8_t>(b[b.size() - 4 + i]), static_cast<uint8_t>(crc >> (8 * i)));
  // Only the file itself is left (the temporary file was renamed).
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) n += e.is_regular_file();
  EXPECT_EQ(n, 1);
  // Overwriting works and replaces the content.
  Clip c2 = c;
  c2.fps = 50;
  save_clip(c2, dir + "/a.mclip");
  EXPECT_EQ(load_clip(dir + "/a.mclip").fps, 50.0);
}

TEST(ClipIo, BadFilesGiveClearErrors) {
  const std::string dir = test::scratch_dir("clip_io_bad");
  const std::string good = encode_clip(sample_clip());

  // Truncated at many points: always an error naming the file, never a crash.
  for (size_t cut : {size_t(0), size_t(3), size_t(8), size_t(11), size_t(20), size_t(60),
                     good.size() / 2, good.size() - 9, good.size() - 1}) {
    const std::string p = dir + "/cut" + std::to_string(cut) + ".mclip";
    write_bytes(p, good.substr(0, cut));
    const std::string msg = load_error(p);
    EXPECT_NE(msg.find(p), std::string::npos) << cut << ": " << msg;
    EXPECT_TRUE(
        msg.find("truncated") != std::string::npos || msg.find("empty") != std::string::npos ||
        msg.find("checksum") != std::string::npos || msg.find("corrupted") != std::string::npos)
        << cut << ": " << msg;
  }
  // A flipped bit in the frame data: checksum mismatch.
  std::string flipped = good;
  flipped[good.size() - 100] ^= 0x10;
  write_bytes(dir + "/flipped.mclip", flipped);
  EXPECT_NE(load_error(dir + "/flipped.mclip").find("checksum mismatch"), std::string::npos);
  // A corrupted string length in the header: rejected before allocating.
  std::string header = good;
  header[16] = '\xff';
  header[17] = '\xff';
  header[18] = '\xff';
  write_bytes(dir + "/header.mclip", header);
  EXPECT_NE(load_error(dir + "/header.mclip").find("corrupted"), std::string::npos)
      << load_error(dir + "/header.mclip");
  // Unknown versions.
  for (char v : {'\x00', '\x03'}) {
    std::string other = good;
    other[8] = v;
    write_bytes(dir + "/v.mclip", other);
    EXPECT_NE(load_error(dir + "/v.mclip")
                  .find("unsupported .mclip format version " + std::to_string(int(v)) +
                        " (this build reads versions 1 and 2)"),
              std::string::npos)
        << load_error(dir + "/v.mclip");
  }
  // Not an mclip at all.
  write_bytes(dir + "/text.mclip", "HIERARCHY\nROOT Hips\n");
  EXPECT_NE(load_error(dir + "/text.mclip").find("bad magic"), std::string::npos);
  // Trailing bytes (checksum recomputed so only the size check can catch it).
  std::string longer = good.substr(0, good.size() - 4) + std::string(16, '\0');
  const uint32_t sum = crc32(longer.data(), longer.size());
  for (int i = 0; i < 4; ++i) longer.push_back(static_cast<char>(sum >> (8 * i)));
  write_bytes(dir + "/longer.mclip", longer);
  EXPECT_NE(load_error(dir + "/longer.mclip").find("unexpected bytes"), std::string::npos);
  // Missing file and directory.
  EXPECT_NE(load_error(dir + "/missing.mclip").find("no such file"), std::string::npos);
  EXPECT_NE(load_error(dir).find("directory"), std::string::npos);
  // Saving into a missing folder fails cleanly.
  EXPECT_THROW(save_clip(sample_clip(), dir + "/no/such/dir/x.mclip"), Error);
}

// Exactly what tests/data/legacy/clip_v1.mclip holds (tests/data/legacy/generate_v1.cc).
Clip legacy_clip() {
  Clip c;
  c.skeleton = h36m_skeleton(true);
  c.fps = 25;
  c.source = "synthetic";
  c.resize(4);
  static const double q[4][4] = {
      {1, 0, 0, 0}, {0.5, 0.5, -0.5, 0.5}, {0.6, 0, 0.8, 0}, {0, -0.28, 0, 0.96}};
  for (int f = 0; f < c.num_frames(); ++f) {
    c.root_translation[f] = Vec3d(0.125 * f, -0.25, 0.875 + 0.0625 * f);
    for (int j = 0; j < c.num_joints(); ++j) {
      const double* r = q[(f + j) % 4];
      c.rotation(f, j) = Quatd(r[0], r[1], r[2], r[3]);
    }
  }
  return c;
}

void expect_same_clip(const Clip& d, const Clip& c) {
  EXPECT_EQ(d.skeleton.name, c.skeleton.name);
  EXPECT_EQ(d.skeleton.joints, c.skeleton.joints);
  EXPECT_EQ(d.skeleton.parents, c.skeleton.parents);
  EXPECT_EQ(d.skeleton.offsets, c.skeleton.offsets);
  EXPECT_EQ(d.skeleton.is_static, c.skeleton.is_static);
  EXPECT_EQ(d.skeleton.mirror, c.skeleton.mirror);
  EXPECT_EQ(d.fps, c.fps);
  EXPECT_EQ(d.source, c.source);
  EXPECT_EQ(d.root_translation, c.root_translation);  // bit-exact float64
  EXPECT_EQ(d.rotations, c.rotations);
}

TEST(ClipIo, Version1FileLoadsBitIdentically) {
  const std::string p = test::source_path("tests/data/legacy/clip_v1.mclip");
  const std::string b = read_bytes(p);
  ASSERT_GT(b.size(), 12u);
  EXPECT_EQ(b[8], 1);  // really the old format
  const Clip d = load_clip(p);
  expect_same_clip(d, legacy_clip());
  // Saved again it is a version-2 file with the same content, 4 bytes shorter (CRC-32 for
  // FNV-1a-64) and 8 longer (the skeleton signature).
  const std::string dir = test::scratch_dir("clip_io_v1");
  save_clip(d, dir + "/v2.mclip");
  const std::string b2 = read_bytes(dir + "/v2.mclip");
  EXPECT_EQ(b2[8], 2);
  EXPECT_EQ(b2.size(), b.size() - 4 + 8);
  expect_same_clip(load_clip(dir + "/v2.mclip"), d);
}

TEST(ClipIo, Version1KeepsItsFnvChecksum) {
  const std::string dir = test::scratch_dir("clip_io_v1_bad");
  std::string b = read_bytes(test::source_path("tests/data/legacy/clip_v1.mclip"));
  b[b.size() - 100] ^= 0x10;  // inside the frame data
  write_bytes(dir + "/flipped.mclip", b);
  const std::string e = load_error(dir + "/flipped.mclip");
  EXPECT_NE(e.find(dir + "/flipped.mclip: corrupted .mclip file: checksum mismatch (FNV-1a-64)"),
            std::string::npos)
      << e;
  // Resealed with FNV-1a an edit loads (the checksum, not the structure, caught it): the lowest
  // byte of fps, behind magic, version, flags, skeleton name and source.
  b = read_bytes(test::source_path("tests/data/legacy/clip_v1.mclip"));
  const size_t fps_at = 16 + 4 + std::string("h36m-dynamic-root").size() + 4 + 9;
  b[fps_at] ^= 0x01;
  write_bytes(dir + "/fps.mclip", b);
  EXPECT_NE(load_error(dir + "/fps.mclip").find("checksum mismatch"), std::string::npos);
  const uint64_t sum = fnv1a64(b.data(), b.size() - 8);
  for (int i = 0; i < 8; ++i) b[b.size() - 8 + i] = static_cast<char>(sum >> (8 * i));
  const Clip d = decode_clip(b, "resealed");
  EXPECT_NE(d.fps, 25.0);
  EXPECT_NEAR(d.fps, 25.0, 1e-13);
  // Cut inside the frame data: says how much is missing.
  const std::string whole = read_bytes(test::source_path("tests/data/legacy/clip_v1.mclip"));
  write_bytes(dir + "/cut.mclip", whole.substr(0, whole.size() - 200));
  EXPECT_NE(load_error(dir + "/cut.mclip").find("truncated .mclip file: 4 frames need 4192 bytes"),
            std::string::npos)
      << load_error(dir + "/cut.mclip");
}

TEST(ClipIo, Version2ChecksTheSkeletonSignature) {
  const Clip c = sample_clip();
  std::string b = encode_clip(c);
  // Joint 1's x offset, behind magic 8, version 4, flags 4, name, J and joint 0's record.
  const Skeleton& s = c.skeleton;
  const size_t at = 16 + 4 + s.name.size() + 4 + (4 + s.joints[0].size() + 4 + 24 + 1 + 4) + 4 +
                    s.joints[1].size() + 4;
  const double half = 0.5;
  std::memcpy(&b[at], &half, 8);
  const uint32_t crc = crc32(b.data(), b.size() - 4);  // reseal: only the signature can catch it
  for (int i = 0; i < 4; ++i) b[b.size() - 4 + i] = static_cast<char>(crc >> (8 * i));
  try {
    decode_clip(b, "moved.mclip");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("moved.mclip: corrupted .mclip file: skeleton signature"),
              std::string::npos)
        << e.what();
  }
  // Without resealing the CRC-32 catches a flipped frame byte.
  std::string flipped = encode_clip(c);
  flipped[flipped.size() - 50] ^= 0x01;
  try {
    decode_clip(flipped, "f.mclip");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("checksum mismatch (CRC-32)"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace motron
