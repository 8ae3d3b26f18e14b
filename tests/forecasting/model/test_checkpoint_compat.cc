// Checkpoint format versions: the top-level iteration (version 2) and loading version-1 files,
// a committed pair written by the version-1 code (tests/data/legacy/, made by generate_v1.cc
// there) and the shipped models/*.ckpt.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include "../../test_util.h"
#include "motron/error.h"
#include "motron/model/checkpoint.h"

namespace motron {
namespace {

// Exactly what tests/data/legacy/checkpoint_v1_training.ckpt holds (the generator's code).
Checkpoint legacy_checkpoint() {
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
  c.params[0].data[5] = std::numeric_limits<float>::denorm_min();
  c.has_training_state = true;
  const size_t n = static_cast<size_t>(c.num_parameters());
  c.training.iteration = 123;
  c.training.epoch = 2;
  c.training.cursor = 17;
  c.training.num_windows = 999;
  c.training.best_val_loss = 0.75;
  c.training.best_iteration = 100;
  c.training.elapsed_seconds = 4.5;
  c.training.optimizer.step = 123;
  for (size_t i = 0; i < n; ++i) {
    c.training.optimizer.m.push_back(0.25f - 0.0078125f * i);
    c.training.optimizer.v.push_back(1e-7f * (i + 1));
    c.training.optimizer.v_max.push_back(2e-7f * (i + 1));
  }
  c.training.rng_state = "1 2 3 4 rng text";
  return c;
}

template <typename V>
bool same_bits(const V& a, const V& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(a[0])) == 0;
}

void expect_same_model(const Checkpoint& d, const Checkpoint& c) {
  EXPECT_EQ(d.model.history, c.model.history);
  EXPECT_EQ(d.model.horizon, c.model.horizon);
  EXPECT_EQ(d.model.fps, c.model.fps);
  EXPECT_EQ(d.model.position, c.model.position);
  EXPECT_EQ(d.model.skeleton, c.model.skeleton);
  EXPECT_EQ(d.train.train_data, c.train.train_data);
  EXPECT_EQ(d.train.seed, c.train.seed);
  EXPECT_EQ(d.train.batch_size, c.train.batch_size);
  EXPECT_EQ(d.skeleton.signature(), c.skeleton.signature());
  EXPECT_EQ(d.skeleton.joints, c.skeleton.joints);
  EXPECT_EQ(d.skeleton.offsets, c.skeleton.offsets);
  ASSERT_EQ(d.params.size(), c.params.size());
  for (size_t b = 0; b < c.params.size(); ++b) {
    EXPECT_EQ(d.params[b].name, c.params[b].name);
    EXPECT_EQ(d.params[b].shape, c.params[b].shape);
    EXPECT_TRUE(same_bits(d.params[b].data, c.params[b].data)) << c.params[b].name;
  }
}

std::string legacy(const std::string& name) {
  return test::source_path("tests/data/legacy/" + name);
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

// Rewrites the trailing CRC-32 after a deliberate edit, so that the edit itself is what fails.
void reseal(std::vector<uint8_t>& b) {
  const uint32_t crc = crc32(b.data(), b.size() - 4);
  for (int i = 0; i < 4; ++i) b[b.size() - 4 + i] = static_cast<uint8_t>(crc >> (8 * i));
}

TEST(CheckpointCompat, Version1TrainingStateLoadsBitIdentically) {
  const Checkpoint c = legacy_checkpoint();
  const Checkpoint d = load_checkpoint(legacy("checkpoint_v1_training.ckpt"));
  EXPECT_EQ(d.format_version, 1u);
  expect_same_model(d, c);
  ASSERT_TRUE(d.has_training_state);
  EXPECT_EQ(d.iteration, 123);  // version 1 has no top-level iteration: the training state's
  EXPECT_EQ(d.training.iteration, 123);
  EXPECT_EQ(d.training.epoch, 2);
  EXPECT_EQ(d.training.cursor, 17);
  EXPECT_EQ(d.training.num_windows, 999);
  EXPECT_EQ(d.training.best_val_loss, 0.75);
  EXPECT_EQ(d.training.best_iteration, 100);
  EXPECT_EQ(d.training.elapsed_seconds, 4.5);
  EXPECT_EQ(d.training.optimizer.step, 123);
  EXPECT_TRUE(same_bits(d.training.optimizer.m, c.training.optimizer.m));
  EXPECT_TRUE(same_bits(d.training.optimizer.v, c.training.optimizer.v));
  EXPECT_TRUE(same_bits(d.training.optimizer.v_max, c.training.optimizer.v_max));
  EXPECT_EQ(d.training.rng_state, c.training.rng_state);
}

TEST(CheckpointCompat, Version1InferenceOnlyHasUnknownIteration) {
  const Checkpoint d = load_checkpoint(legacy("checkpoint_v1_inference.ckpt"));
  EXPECT_EQ(d.format_version, 1u);
  EXPECT_FALSE(d.has_training_state);
  EXPECT_EQ(d.iteration, -1);
  expect_same_model(d, legacy_checkpoint());
}

TEST(CheckpointCompat, Version1ResavesAsCurrentVersionWithTheSameContent) {
  const std::string p = test::scratch_dir("checkpoint_compat_resave") + "/c.bin";
  const Checkpoint d = load_checkpoint(legacy("checkpoint_v1_training.ckpt"));
  save_checkpoint(p, d);
  const std::vector<uint8_t> b = read_bytes(p);
  ASSERT_GE(b.size(), 12u);
  EXPECT_EQ(b[8], kCheckpointVersionIdentityStart);
  const Checkpoint e = load_checkpoint(p);
  EXPECT_EQ(e.format_version, kCheckpointVersionIdentityStart);
  EXPECT_EQ(e.iteration, 123);
  expect_same_model(e, d);
  EXPECT_TRUE(same_bits(e.training.optimizer.m, d.training.optimizer.m));
  EXPECT_EQ(e.training.rng_state, d.training.rng_state);
}

TEST(CheckpointCompat, InferenceOnlyExportKeepsItsIteration) {
  const std::string dir = test::scratch_dir("checkpoint_compat_iteration");
  Checkpoint c = legacy_checkpoint();
  c.has_training_state = false;
  c.training = TrainingState{};
  for (int64_t it : {int64_t(16000), int64_t(0), int64_t(-1)}) {
    c.iteration = it;
    save_checkpoint(dir + "/e.bin", c);
    const Checkpoint d = load_checkpoint(dir + "/e.bin");
    EXPECT_FALSE(d.has_training_state);
    EXPECT_EQ(d.iteration, it);
    EXPECT_EQ(d.format_version, kCheckpointVersionIdentityStart);
  }
  c.iteration = -2;
  EXPECT_THROW(save_checkpoint(dir + "/e.bin", c), Error);
}

TEST(CheckpointCompat, TrainingStateIterationIsTheTopLevelIteration) {
  const std::string p = test::scratch_dir("checkpoint_compat_state") + "/c.bin";
  Checkpoint c = legacy_checkpoint();
  c.iteration = -1;  // not set by the writer: the training state's is recorded
  save_checkpoint(p, c);
  EXPECT_EQ(load_checkpoint(p).iteration, 123);
  // A file whose two iterations disagree is corrupt (byte 24: the top-level iteration).
  std::vector<uint8_t> b = read_bytes(p);
  b[24] = 124;
  reseal(b);
  write_bytes(p, b);
  try {
    load_checkpoint(p);
    FAIL() << "no error";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(p), std::string::npos) << msg;
    EXPECT_NE(msg.find("iteration 124 differs from the training state's 123"), std::string::npos)
        << msg;
  }
}

TEST(CheckpointCompat, ShippedModelsStillLoad) {
  for (const char* name : {"models/motron_h36m.ckpt", "models/motron_sim_bandai.ckpt"}) {
    const std::string p = test::source_path(name);
    const Checkpoint c = load_checkpoint(p);
    EXPECT_FALSE(c.has_training_state) << name;
    EXPECT_GT(c.num_parameters(), 1000000) << name;
    EXPECT_GE(c.format_version, 1u) << name;
    EXPECT_GT(c.skeleton.num_joints(), 0) << name;
    // The H3.6M benchmark model keeps the paper's identity start (written before
    // model.occluded_start existed); the simulator model starts an occluded joint at its last
    // visible value, with the training set's mean rotations stored (issue 17).
    const bool sim = std::string(name) == "models/motron_sim_bandai.ckpt";
    EXPECT_EQ(c.model.occluded_start, sim ? "last-visible" : "identity") << name;
    EXPECT_EQ(c.model.occluded_start_mean.empty(), !sim) << name;
  }
}

TEST(CheckpointCompat, Version1FilesStartOccludedJointsAtTheIdentity) {
  for (const char* f : {"checkpoint_v1_training.ckpt", "checkpoint_v1_inference.ckpt"}) {
    const Checkpoint d = load_checkpoint(legacy(f));
    EXPECT_EQ(d.model.occluded_start, "identity") << f;
    EXPECT_FALSE(d.model.last_visible_start()) << f;
    EXPECT_TRUE(d.model.occluded_start_mean.empty()) << f;
  }
}

}  // namespace
}  // namespace motron
