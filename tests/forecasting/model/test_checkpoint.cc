// Checkpoint round trip and every loader failure (truncated, corrupted, version, magic, skeleton).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include "../../test_util.h"
#include "motron/error.h"
#include "motron/model/checkpoint.h"

namespace motron {
namespace {

Checkpoint sample_checkpoint() {
  Checkpoint c;
  c.model.history = 7;
  c.model.horizon = 3;
  c.model.fps = 12.5;
  c.model.position = true;
  c.model.skeleton = "h36m-dynamic-root";
  c.train.train_data = {"a/S1", "b/S7"};
  c.train.seed = 0xFFFFFFFFFFFFull;
  c.train.batch_size = 5;
  c.skeleton = h36m_skeleton(true);
  c.params.push_back({"enc0.W", {2, 3, 4}, {}});
  c.params.push_back({"enc0.G", {3, 3}, {}});
  float x = -1.0f;
  for (TensorBlock& b : c.params) {
    int64_t n = 1;
    for (int64_t d : b.shape) n *= d;
    for (int64_t i = 0; i < n; ++i) b.data.push_back(x += 0.0137f);
  }
  c.params[0].data[5] = std::numeric_limits<float>::denorm_min();  // bits survive exactly
  c.has_training_state = true;
  const size_t n = static_cast<size_t>(c.num_parameters());
  c.training.iteration = 123;
  c.training.epoch = 2;
  c.training.cursor = 17;
  c.training.num_windows = 999;
  c.training.best_val_loss = std::numeric_limits<double>::quiet_NaN();
  c.training.best_iteration = -1;
  c.training.elapsed_seconds = 4.5;
  c.training.optimizer.step = 123;
  c.training.optimizer.m.assign(n, 0.25f);
  c.training.optimizer.v.assign(n, 1e-7f);
  c.training.optimizer.v_max.assign(n, 2e-7f);
  c.training.rng_state = "1 2 3 4 rng text";
  return c;
}

std::vector<uint8_t> read_bytes(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  return std::vector<uint8_t>((std::istreambuf_iterator<char>(in)),
                              std::istreambuf_iterator<char>());
}

void write_bytes(const std::string& p, const std::vector<uint8_t>& b) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

std::string load_error(const std::string& p) {
  try {
    load_checkpoint(p);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(Checkpoint, Crc32MatchesTheStandardCheckValue) {
  EXPECT_EQ(crc32("123456789", 9), 0xCBF43926u);
  EXPECT_EQ(crc32("", 0), 0u);
  EXPECT_EQ(crc32("56789", 5, crc32("1234", 4)), 0xCBF43926u);  // chaining
}

TEST(Checkpoint, RoundTripIsExact) {
  const std::string dir = test::scratch_dir("checkpoint_roundtrip");
  const std::string p = dir + "/c.bin";
  const Checkpoint c = sample_checkpoint();
  save_checkpoint(p, c);
  EXPECT_FALSE(std::filesystem::exists(p + ".tmp"));  // temp file renamed away
  const Checkpoint d = load_checkpoint(p);
  EXPECT_EQ(d.model.history, 7);
  EXPECT_EQ(d.model.horizon, 3);
  EXPECT_EQ(d.model.fps, 12.5);
  EXPECT_TRUE(d.model.position);
  EXPECT_EQ(d.model.skeleton, "h36m-dynamic-root");
  EXPECT_EQ(d.train.train_data, c.train.train_data);
  EXPECT_EQ(d.train.seed, 0xFFFFFFFFFFFFull);
  EXPECT_EQ(d.train.batch_size, 5);
  EXPECT_EQ(d.skeleton.signature(), c.skeleton.signature());
  EXPECT_EQ(d.skeleton.joints, c.skeleton.joints);
  EXPECT_EQ(d.skeleton.mirror, c.skeleton.mirror);
  EXPECT_EQ(d.skeleton.is_static, c.skeleton.is_static);
  for (int j = 0; j < c.skeleton.num_joints(); ++j)
    EXPECT_EQ(d.skeleton.offsets[j], c.skeleton.offsets[j]);
  ASSERT_EQ(d.params.size(), 2u);
  EXPECT_EQ(d.params[0].name, "enc0.W");
  EXPECT_EQ(d.params[0].shape, (std::vector<int64_t>{2, 3, 4}));
  EXPECT_EQ(d.num_parameters(), 24 + 9);
  for (size_t b = 0; b < 2; ++b)
    EXPECT_EQ(
        std::memcmp(d.params[b].data.data(), c.params[b].data.data(), 4 * c.params[b].data.size()),
        0);
  ASSERT_NE(d.find("enc0.G"), nullptr);
  EXPECT_EQ(d.find("nope"), nullptr);
  ASSERT_TRUE(d.has_training_state);
  EXPECT_EQ(d.training.iteration, 123);
  EXPECT_EQ(d.training.epoch, 2);
  EXPECT_EQ(d.training.cursor, 17);
  EXPECT_EQ(d.training.num_windows, 999);
  EXPECT_TRUE(std::isnan(d.training.best_val_loss));
  EXPECT_EQ(d.training.optimizer.step, 123);
  EXPECT_EQ(d.training.optimizer.m, c.training.optimizer.m);
  EXPECT_EQ(d.training.optimizer.v, c.training.optimizer.v);
  EXPECT_EQ(d.training.optimizer.v_max, c.training.optimizer.v_max);
  EXPECT_EQ(d.training.rng_state, c.training.rng_state);
  // Saving what was loaded reproduces the file byte for byte.
  save_checkpoint(dir + "/d.bin", d);
  EXPECT_EQ(read_bytes(p), read_bytes(dir + "/d.bin"));
}

// model.occluded_start and its mean rotations (the version-3 model-arrays record) survive.
TEST(Checkpoint, OccludedStartRoundTrip) {
  const std::string dir = test::scratch_dir("checkpoint_occluded_start");
  Checkpoint c = sample_checkpoint();
  EXPECT_EQ(c.model.occluded_start, "identity");  // the default
  save_checkpoint(dir + "/id.bin", c);
  const Checkpoint i = load_checkpoint(dir + "/id.bin");
  EXPECT_EQ(i.model.occluded_start, "identity");
  EXPECT_TRUE(i.model.occluded_start_mean.empty());
  // The identity start is written as version 2, without the field: older builds read it.
  EXPECT_EQ(i.format_version, kCheckpointVersionIdentityStart);
  EXPECT_EQ(read_bytes(dir + "/id.bin")[8], 2u);
  {
    const std::vector<uint8_t> b = read_bytes(dir + "/id.bin");
    const std::string text(b.begin(), b.end());
    EXPECT_EQ(text.find("occluded_start"), std::string::npos);
  }
  // last-visible without a mean (identity for never-seen joints) is version 3 too.
  Checkpoint nm = c;
  nm.model.occluded_start = "last-visible";
  save_checkpoint(dir + "/nm.bin", nm);
  const Checkpoint n = load_checkpoint(dir + "/nm.bin");
  EXPECT_EQ(n.format_version, kCheckpointVersion);
  EXPECT_EQ(n.model.occluded_start, "last-visible");
  EXPECT_TRUE(n.model.occluded_start_mean.empty());
  c.model.occluded_start = "last-visible";
  c.model.occluded_start_mean = {1, 0, 0, 0, 0.5, 0.5, -0.5, 0.5, 0.1, 0.2, 0.3, 0.9};
  save_checkpoint(dir + "/lv.bin", c);
  const Checkpoint d = load_checkpoint(dir + "/lv.bin");
  EXPECT_EQ(d.format_version, kCheckpointVersion);
  EXPECT_EQ(d.model.occluded_start, "last-visible");
  EXPECT_TRUE(d.model.last_visible_start());
  EXPECT_EQ(d.model.occluded_start_mean, c.model.occluded_start_mean);
  EXPECT_EQ(d.training.rng_state, c.training.rng_state);  // the records after it still line up
  save_checkpoint(dir + "/lv2.bin", d);
  EXPECT_EQ(read_bytes(dir + "/lv.bin"), read_bytes(dir + "/lv2.bin"));
}

// The calibration factors (model arrays rotation_noise_scale / position_noise_scale) survive a
// round trip, make the file version 3, and a wrong length or a factor <= 0 is refused by name.
TEST(Checkpoint, CalibrationFactorsRoundTrip) {
  const std::string dir = test::scratch_dir("checkpoint_calibration");
  Checkpoint c = sample_checkpoint();
  c.has_training_state = false;
  const int T = c.model.horizon;
  for (int t = 0; t < T; ++t) {
    c.model.rotation_noise_scale.push_back(1.0 + 0.1 * t);
    c.model.position_noise_scale.push_back(0.9 - 0.01 * t);
  }
  save_checkpoint(dir + "/cal.bin", c);
  const Checkpoint d = load_checkpoint(dir + "/cal.bin");
  EXPECT_EQ(d.format_version, kCheckpointVersion);
  EXPECT_EQ(d.model.occluded_start, "identity");
  EXPECT_EQ(d.model.rotation_noise_scale, c.model.rotation_noise_scale);
  EXPECT_EQ(d.model.position_noise_scale, c.model.position_noise_scale);
  save_checkpoint(dir + "/cal2.bin", d);
  EXPECT_EQ(read_bytes(dir + "/cal.bin"), read_bytes(dir + "/cal2.bin"));
  // Only the rotation factors (a model without the position branch).
  Checkpoint r = c;
  r.model.position_noise_scale.clear();
  save_checkpoint(dir + "/rot.bin", r);
  EXPECT_TRUE(load_checkpoint(dir + "/rot.bin").model.position_noise_scale.empty());
  // One factor too few, and a zero factor.
  Checkpoint shorter = c;
  shorter.model.rotation_noise_scale.pop_back();
  save_checkpoint(dir + "/short.bin", shorter);
  std::string e = load_error(dir + "/short.bin");
  EXPECT_NE(e.find("calibration"), std::string::npos) << e;
  EXPECT_NE(e.find(dir + "/short.bin"), std::string::npos) << e;
  Checkpoint zero = c;
  zero.model.position_noise_scale[0] = 0;
  save_checkpoint(dir + "/zero.bin", zero);
  e = load_error(dir + "/zero.bin");
  EXPECT_NE(e.find("calibration"), std::string::npos) << e;
}

TEST(Checkpoint, InferenceOnlyCheckpointHasNoTrainingState) {
  const std::string p = test::scratch_dir("checkpoint_infer") + "/c.bin";
  Checkpoint c = sample_checkpoint();
  c.has_training_state = false;
  save_checkpoint(p, c);
  const Checkpoint d = load_checkpoint(p);
  EXPECT_FALSE(d.has_training_state);
  EXPECT_EQ(d.num_parameters(), 33);
}

TEST(Checkpoint, TruncatedFileIsReported) {
  const std::string dir = test::scratch_dir("checkpoint_trunc");
  const std::string p = dir + "/c.bin";
  save_checkpoint(p, sample_checkpoint());
  std::vector<uint8_t> b = read_bytes(p);
  for (size_t keep : {b.size() - 1, b.size() / 2, size_t(20), size_t(0)}) {
    write_bytes(p, std::vector<uint8_t>(b.begin(), b.begin() + keep));
    const std::string e = load_error(p);
    EXPECT_NE(e.find(p), std::string::npos) << e;
    EXPECT_NE(e.find("truncated"), std::string::npos) << keep << ": " << e;
  }
}

TEST(Checkpoint, CorruptedByteFailsTheChecksum) {
  const std::string p = test::scratch_dir("checkpoint_crc") + "/c.bin";
  save_checkpoint(p, sample_checkpoint());
  std::vector<uint8_t> b = read_bytes(p);
  b[b.size() / 2] ^= 0x10;
  write_bytes(p, b);
  const std::string e = load_error(p);
  EXPECT_NE(e.find(p), std::string::npos) << e;
  EXPECT_NE(e.find("corrupted"), std::string::npos) << e;
  EXPECT_NE(e.find("CRC-32"), std::string::npos) << e;
  // Extra bytes after the end are corruption too.
  save_checkpoint(p, sample_checkpoint());
  b = read_bytes(p);
  b.push_back(0);
  write_bytes(p, b);
  EXPECT_NE(load_error(p).find("corrupted"), std::string::npos);
}

// Found while writing fuzz/fuzz_checkpoint (docs/FUZZING.md; the harness aborts on it): two
// dimensions of 2^40 (each within the per-dimension bound) overflowed the int64 value count,
// undefined behaviour, before any check.
TEST(Checkpoint, ShapeWithMoreValuesThanTheFileIsRefused) {
  const std::string p = test::scratch_dir("checkpoint_shape") + "/c.bin";
  save_checkpoint(p, sample_checkpoint());
  std::vector<uint8_t> b = read_bytes(p);
  const std::string name = "enc0.G";  // shape {3, 3}
  const auto at = std::search(b.begin(), b.end(), name.begin(), name.end());
  ASSERT_NE(at, b.end());
  const size_t dims = size_t(at - b.begin()) + name.size() + 4;  // after the name and ndim
  for (size_t d = 0; d < 2; ++d)
    for (int i = 0; i < 8; ++i) b[dims + 8 * d + i] = uint8_t((int64_t(1) << 40) >> (8 * i));
  const uint32_t crc = crc32(b.data(), b.size() - 4);
  for (int i = 0; i < 4; ++i) b[b.size() - 4 + i] = uint8_t(crc >> (8 * i));
  write_bytes(p, b);
  const std::string e = load_error(p);
  EXPECT_NE(e.find(p), std::string::npos) << e;
  EXPECT_NE(e.find("block 'enc0.G' has a shape with more values than the file holds"),
            std::string::npos)
      << e;
}

TEST(Checkpoint, OtherVersionAndOtherMagicAreRefused) {
  const std::string p = test::scratch_dir("checkpoint_version") + "/c.bin";
  save_checkpoint(p, sample_checkpoint());
  std::vector<uint8_t> b = read_bytes(p);
  std::vector<uint8_t> v3 = b;
  v3[8] = kCheckpointVersion + 1;  // version field, little-endian
  write_bytes(p, v3);
  std::string e = load_error(p);
  EXPECT_NE(e.find("version " + std::to_string(kCheckpointVersion + 1)), std::string::npos) << e;
  std::vector<uint8_t> v0 = b;
  v0[8] = 0;
  write_bytes(p, v0);
  EXPECT_NE(load_error(p).find("version 0"), std::string::npos);
  EXPECT_NE(e.find(p), std::string::npos) << e;
  std::vector<uint8_t> m = b;
  m[0] = 'X';
  write_bytes(p, m);
  e = load_error(p);
  EXPECT_NE(e.find("not a motron checkpoint"), std::string::npos) << e;
  write_bytes(p, {'h', 'e', 'l', 'l', 'o', ' ', 'w', 'o', 'r', 'l', 'd', '\n'});
  EXPECT_NE(load_error(p).find("not a motron checkpoint"), std::string::npos);
  EXPECT_NE(load_error(p + ".missing").find("cannot open"), std::string::npos);
}

TEST(Checkpoint, WrongSkeletonIsRefused) {
  const std::string p = test::scratch_dir("checkpoint_skel") + "/c.bin";
  save_checkpoint(p, sample_checkpoint());
  const Checkpoint d = load_checkpoint(p);
  EXPECT_NO_THROW(require_skeleton(d, h36m_skeleton(true), p));
  try {
    require_skeleton(d, h36m_skeleton(false), p);
    FAIL() << "no error";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(p), std::string::npos) << msg;
    EXPECT_NE(msg.find("wrong skeleton"), std::string::npos) << msg;
    EXPECT_NE(msg.find("21 dynamic"), std::string::npos) << msg;
    EXPECT_NE(msg.find("20 dynamic"), std::string::npos) << msg;
  }
}

// ---------------------------------------------------------------- one record at a time
// Each test below damages one record of a valid file and reseals it (length and CRC-32), so
// that the loader gets past the whole-file checks to the record's own reader.

// Rewrites the CRC-32 trailer after a test patched the bytes before it.
void reseal(std::vector<uint8_t>& b) {
  const uint32_t crc = crc32(b.data(), b.size() - 4);
  for (int i = 0; i < 4; ++i) b[b.size() - 4 + i] = uint8_t(crc >> (8 * i));
}

// Where the bytes of the stored string `s` (u32 length, then the bytes) start.
size_t stored_string(const std::vector<uint8_t>& b, const std::string& s) {
  std::string needle(4, '\0');
  for (int i = 0; i < 4; ++i) needle[i] = char(uint32_t(s.size()) >> (8 * i));
  needle += s;
  const auto at = std::search(b.begin(), b.end(), needle.begin(), needle.end());
  EXPECT_NE(at, b.end()) << s;
  return at == b.end() ? 0 : size_t(at - b.begin()) + 4;
}

std::string patched_load_error(const std::string& p, std::vector<uint8_t> b) {
  reseal(b);
  write_bytes(p, b);
  return load_error(p);
}

TEST(Checkpoint, UnknownOrMistypedConfigFieldIsRefusedByName) {
  const std::string p = test::scratch_dir("checkpoint_fields") + "/c.bin";
  save_checkpoint(p, sample_checkpoint());
  const std::vector<uint8_t> b = read_bytes(p);
  const size_t at = stored_string(b, "history");
  std::vector<uint8_t> renamed = b;
  renamed[at + 1] = 'y';
  std::string e = patched_load_error(p, renamed);
  EXPECT_NE(e.find(p), std::string::npos) << e;
  EXPECT_NE(e.find("unknown model field 'hystory'"), std::string::npos) << e;
  std::vector<uint8_t> retyped = b;
  retyped[at + 7] = 0;  // the kind byte after the name: f64 instead of i64
  e = patched_load_error(p, retyped);
  EXPECT_NE(e.find(p), std::string::npos) << e;
  EXPECT_NE(e.find("model field 'history' has the wrong value kind"), std::string::npos) << e;
}

TEST(Checkpoint, UnknownModelArrayIsRefusedByName) {
  const std::string p = test::scratch_dir("checkpoint_arrays") + "/c.bin";
  Checkpoint c = sample_checkpoint();
  c.model.rotation_noise_scale.assign(size_t(c.model.horizon), 1.5);
  save_checkpoint(p, c);
  std::vector<uint8_t> b = read_bytes(p);
  b[stored_string(b, "rotation_noise_scale") + 19] = 'f';
  const std::string e = patched_load_error(p, b);
  EXPECT_NE(e.find(p), std::string::npos) << e;
  EXPECT_NE(e.find("unknown model array 'rotation_noise_scalf'"), std::string::npos) << e;
}

TEST(Checkpoint, BlockOfMoreThanEightDimensionsIsRefused) {
  const std::string p = test::scratch_dir("checkpoint_ndim") + "/c.bin";
  Checkpoint c = sample_checkpoint();
  c.has_training_state = false;
  c.params.push_back({"deep", std::vector<int64_t>(9, 1), {0.5f}});
  save_checkpoint(p, c);
  const std::string e = load_error(p);
  EXPECT_NE(e.find(p), std::string::npos) << e;
  EXPECT_NE(e.find("block 'deep' has 9 dimensions"), std::string::npos) << e;
}

TEST(Checkpoint, OptimiserStateOfAnotherSizeIsRefused) {
  const std::string p = test::scratch_dir("checkpoint_moments") + "/c.bin";
  Checkpoint c = sample_checkpoint();
  c.training.optimizer.v_max.pop_back();
  save_checkpoint(p, c);
  const std::string e = load_error(p);
  EXPECT_NE(e.find(p), std::string::npos) << e;
  EXPECT_NE(e.find("optimiser state does not match the parameter count"), std::string::npos) << e;
}

TEST(Checkpoint, UnknownFlagsAndDataAfterTheLastRecordAreRefused) {
  const std::string p = test::scratch_dir("checkpoint_flags") + "/c.bin";
  save_checkpoint(p, sample_checkpoint());
  const std::vector<uint8_t> b = read_bytes(p);
  std::vector<uint8_t> flags = b;
  flags[12] = 3;  // the flags word: training state and an unknown bit
  std::string e = patched_load_error(p, flags);
  EXPECT_NE(e.find(p), std::string::npos) << e;
  EXPECT_NE(e.find("unknown flags 3"), std::string::npos) << e;
  // Four bytes between the training state and the trailer, the total length patched to match.
  std::vector<uint8_t> longer = b;
  longer.insert(longer.end() - 4, 4, uint8_t(0));
  for (int i = 0; i < 8; ++i) longer[16 + i] = uint8_t(uint64_t(longer.size()) >> (8 * i));
  e = patched_load_error(p, longer);
  EXPECT_NE(e.find(p), std::string::npos) << e;
  EXPECT_NE(e.find("unexpected data after the last record"), std::string::npos) << e;
}

}  // namespace
}  // namespace motron
