// The shared binary layer: CRC-32 against zlib (the forecasting layer has its own copy so that it
// stays Eigen + std only), the little-endian writer's bytes, the reader's bounds checks and their
// messages, and the skeleton record.
#include <gtest/gtest.h>
#include <zlib.h>

#include <cstring>
#include <functional>
#include <random>
#include <vector>

#include "motron/error.h"
#include "motron/io/binary_io.h"

namespace motron {
namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(BinaryIo, Crc32EqualsZlib) {
  std::mt19937 rng(7);
  for (size_t n :
       {size_t(0), size_t(1), size_t(3), size_t(255), size_t(256), size_t(4097), size_t(100000)}) {
    std::vector<unsigned char> b(n);
    for (unsigned char& c : b) c = static_cast<unsigned char>(rng());
    const uint32_t z = static_cast<uint32_t>(::crc32(0L, b.data(), static_cast<uInt>(n)));
    EXPECT_EQ(motron::crc32(b.data(), n), z) << n << " bytes";
    // Chaining in two pieces gives the same value, as zlib's does.
    const size_t half = n / 3;
    EXPECT_EQ(motron::crc32(b.data() + half, n - half, motron::crc32(b.data(), half)), z);
  }
  EXPECT_EQ(motron::crc32("123456789", 9), 0xCBF43926u);  // the standard check value
}

// The version-1 .mclip checksum starts from 1469598103934665603, one digit short of FNV's
// offset basis 14695981039346656037: a slip in the first writer, kept because version-1 files and
// recorded test hashes depend on it.
TEST(BinaryIo, Fnv1a64IsTheVersion1Variant) {
  EXPECT_EQ(fnv1a64("", 0), 1469598103934665603ull);
  EXPECT_EQ(fnv1a64("a", 1), (1469598103934665603ull ^ 0x61u) * 1099511628211ull);
  EXPECT_NE(fnv1a64("a", 1), 0xaf63dc4c8601ec8cull);  // the standard FNV-1a-64 of "a"
}

TEST(BinaryIo, WriterIsLittleEndian) {
  BinaryWriter w;
  w.u8(0xAB);
  w.u32(0x01020304u);
  w.i32(-2);
  w.u64(0x1122334455667788ull);
  w.f64(1.0);  // 0x3FF0000000000000
  const float f[2] = {1.0f, -0.0f};
  w.f32s(f, 2);
  w.str("hi");
  const std::string expected(
      "\xAB"
      "\x04\x03\x02\x01"
      "\xFE\xFF\xFF\xFF"
      "\x88\x77\x66\x55\x44\x33\x22\x11"
      "\x00\x00\x00\x00\x00\x00\xF0\x3F"
      "\x00\x00\x80\x3F"
      "\x00\x00\x00\x80"
      "\x02\x00\x00\x00"
      "hi",
      1 + 4 + 4 + 8 + 8 + 8 + 4 + 2);
  EXPECT_EQ(w.bytes(), expected);
  w.patch_u64(1, 0x0A0B0C0D0E0F1011ull);
  EXPECT_EQ(static_cast<uint8_t>(w.bytes()[1]), 0x11);
  EXPECT_EQ(static_cast<uint8_t>(w.bytes()[8]), 0x0A);
  EXPECT_THROW(w.patch_u64(w.size() - 4, 0), std::out_of_range);
  const size_t before = w.size();
  w.crc32_trailer();
  ASSERT_EQ(w.size(), before + 4);
  const uint32_t crc = motron::crc32(w.bytes().data(), before);
  EXPECT_EQ(static_cast<uint8_t>(w.bytes()[before]), crc & 0xFF);
  EXPECT_EQ(static_cast<uint8_t>(w.bytes()[before + 3]), crc >> 24);
}

TEST(BinaryIo, ReaderRoundTrip) {
  BinaryWriter w;
  w.u8(7);
  w.u32(0xDEADBEEFu);
  w.i32(-5);
  w.i64(-1234567890123ll);
  w.u64(~0ull);
  w.f64(-0.1);
  const float f[3] = {0.5f, -2.25f, 1e-40f};
  w.u64(3);
  w.f32s(f, 3);
  w.str(std::string("a\0b", 3));
  const std::string b = w.take();
  BinaryReader r(b.data(), b.size(), "x.bin", "test file");
  EXPECT_EQ(r.u8("a"), 7);
  EXPECT_EQ(r.u32("b"), 0xDEADBEEFu);
  EXPECT_EQ(r.i32("c"), -5);
  EXPECT_EQ(r.i64("d"), -1234567890123ll);
  EXPECT_EQ(r.u64("e"), ~0ull);
  EXPECT_EQ(r.f64("f"), -0.1);
  std::vector<float> v;
  r.f32s(v, r.u64("n"), "floats");
  ASSERT_EQ(v.size(), 3u);
  EXPECT_EQ(std::memcmp(v.data(), f, sizeof f), 0);  // bit-exact, the denormal too
  EXPECT_EQ(r.str("s"), std::string("a\0b", 3));
  EXPECT_EQ(r.remaining(), 0u);
  EXPECT_EQ(r.pos(), b.size());
}

TEST(BinaryIo, ReadingPastTheEndNamesFileFieldAndByte) {
  const std::string b("\x01\x02\x03\x04\x05\x06", 6);
  BinaryReader r(b.data(), b.size(), "data/x.mclip", ".mclip file");
  r.u32("first");
  const std::string e = error_of([&] { r.u32("num_frames"); });
  EXPECT_EQ(e,
            "data/x.mclip: truncated .mclip file: field 'num_frames' needs 4 bytes at byte 4, 2 "
            "left");
  EXPECT_EQ(r.pos(), 4u);  // a failed read consumes nothing
  r.set_end(5);
  EXPECT_NE(error_of([&] { r.u8("a"), r.u8("b"); }).find("field 'b' needs 1 bytes at byte 5"),
            std::string::npos);
  EXPECT_NE(error_of([&] { r.set_end(7); }).find("corrupted"), std::string::npos);
  EXPECT_NE(error_of([&] { r.seek(6); }).find("past the end"), std::string::npos);
}

TEST(BinaryIo, ImplausibleLengthsAreRefusedBeforeAllocating) {
  BinaryWriter w;
  w.u32(0xFFFFFFF0u);  // string length
  w.u32(10);           // a count of 10, 9 bytes behind it
  w.raw("123456789", 9);
  const std::string b = w.take();
  BinaryReader r(b.data(), b.size(), "c.bin", "checkpoint");
  std::string e = error_of([&] { r.str("skeleton_name"); });
  EXPECT_NE(e.find("c.bin: corrupted checkpoint: field 'skeleton_name' claims a string of"),
            std::string::npos)
      << e;
  r.seek(4);
  e = error_of([&] { r.count("num_joints", 4096, 1); });
  EXPECT_NE(e.find("implausible num_joints 10 (9 bytes left)"), std::string::npos) << e;
  r.seek(4);
  EXPECT_EQ(r.count("num_joints", 4096, 0), 10u);  // no per-element bound: only the maximum
  r.seek(4);
  EXPECT_NE(error_of([&] { r.count("num_joints", 9, 0); }).find("implausible"), std::string::npos);
  r.seek(8);
  std::vector<float> v;
  e = error_of([&] { r.f32s(v, uint64_t(1) << 60, "adam_m"); });
  EXPECT_NE(e.find("field 'adam_m' claims 1152921504606846976 floats"), std::string::npos) << e;
  EXPECT_TRUE(v.empty());
}

TEST(BinaryIo, SkeletonRecordRoundTripAndChecks) {
  const Skeleton s = h36m_skeleton(false);
  BinaryWriter w;
  write_skeleton_record(w, s);
  const std::string b = w.take();
  {
    BinaryReader r(b.data(), b.size(), "f", "checkpoint");
    const Skeleton d = read_skeleton_record(r);
    EXPECT_EQ(r.remaining(), 0u);
    EXPECT_EQ(d.name, s.name);
    EXPECT_EQ(d.joints, s.joints);
    EXPECT_EQ(d.parents, s.parents);
    EXPECT_EQ(d.offsets, s.offsets);
    EXPECT_EQ(d.is_static, s.is_static);
    EXPECT_EQ(d.mirror, s.mirror);
    EXPECT_EQ(d.signature(), s.signature());
  }
  // Byte offsets into the record: name, J, joint 0, then joint 1's name, parent and offset.
  const size_t joint1_at = 4 + s.name.size() + 4 + (4 + s.joints[0].size() + 4 + 24 + 1 + 4);
  const size_t parent_at = joint1_at + 4 + s.joints[1].size();
  // A changed offset no longer matches the stored signature.
  std::string moved = b;
  const double half = 0.5;  // no h36m offset is 0.5 m
  std::memcpy(&moved[parent_at + 4], &half, 8);
  BinaryReader r1(moved.data(), moved.size(), "f", "checkpoint");
  EXPECT_NE(error_of([&] { read_skeleton_record(r1); }).find("skeleton signature"),
            std::string::npos);
  // A parent that does not precede its joint is an invalid skeleton.
  std::string parent = b;
  ASSERT_EQ(parent[parent_at], 0);  // joint 1's parent is the root
  parent[parent_at] = 5;
  BinaryReader r2(parent.data(), parent.size(), "f", "checkpoint");
  EXPECT_NE(error_of([&] { read_skeleton_record(r2); }).find("invalid skeleton"),
            std::string::npos);
  // Zero joints.
  BinaryWriter z;
  z.str("empty");
  z.u32(0);
  z.u64(0);
  const std::string zb = z.take();
  BinaryReader r3(zb.data(), zb.size(), "f", "checkpoint");
  EXPECT_NE(error_of([&] { read_skeleton_record(r3); }).find("no joints"), std::string::npos);
  // Writing validates first.
  Skeleton bad = s;
  bad.parents[0] = 3;
  BinaryWriter wb;
  EXPECT_THROW(write_skeleton_record(wb, bad), Error);
}

}  // namespace
}  // namespace motron
