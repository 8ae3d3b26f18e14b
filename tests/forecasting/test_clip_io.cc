// The .mclip binary format: round trip, atomic write, and clear errors on bad files.
#include <gtest/gtest.h>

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
  // Layout: magic, version 1, little-endian.
  const std::string b = read_bytes(dir + "/a.mclip");
  EXPECT_EQ(b.substr(0, 8), "MOTRCLIP");
  EXPECT_EQ(b[8], 1);
  EXPECT_EQ(b[9], 0);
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
  // Wrong version.
  std::string v2 = good;
  v2[8] = 2;
  write_bytes(dir + "/v2.mclip", v2);
  EXPECT_NE(load_error(dir + "/v2.mclip").find("unsupported .mclip format version 2"),
            std::string::npos);
  // Not an mclip at all.
  write_bytes(dir + "/text.mclip", "HIERARCHY\nROOT Hips\n");
  EXPECT_NE(load_error(dir + "/text.mclip").find("bad magic"), std::string::npos);
  // Trailing bytes (checksum recomputed so only the size check can catch it).
  std::string longer = good.substr(0, good.size() - 8) + std::string(16, '\0');
  const uint64_t sum = fnv1a64(longer.data(), longer.size());
  for (int i = 0; i < 8; ++i) longer.push_back(static_cast<char>(sum >> (8 * i)));
  write_bytes(dir + "/longer.mclip", longer);
  EXPECT_NE(load_error(dir + "/longer.mclip").find("unexpected bytes"), std::string::npos);
  // Missing file and directory.
  EXPECT_NE(load_error(dir + "/missing.mclip").find("no such file"), std::string::npos);
  EXPECT_NE(load_error(dir).find("directory"), std::string::npos);
  // Saving into a missing folder fails cleanly.
  EXPECT_THROW(save_clip(sample_clip(), dir + "/no/such/dir/x.mclip"), Error);
}

}  // namespace
}  // namespace motron
