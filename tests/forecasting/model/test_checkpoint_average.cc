// Weighted parameter averages of checkpoints (checkpoint_average.h): the values element by
// element, what the result keeps from its parts, and every refusal.
#include <gtest/gtest.h>

#include <cmath>

#include "motron/error.h"
#include "motron/model/checkpoint_average.h"

namespace motron {
namespace {

Checkpoint part(float offset, int64_t iteration) {
  Checkpoint c;
  c.iteration = iteration;
  c.model.history = 7;
  c.model.horizon = 3;
  c.skeleton = h36m_skeleton(false);
  c.params.push_back({"enc0.W", {2, 3}, {}});
  c.params.push_back({"enc0.G", {4}, {}});
  for (TensorBlock& b : c.params)
    for (int64_t i = 0; i < (b.shape.size() == 2 ? 6 : 4); ++i)
      b.data.push_back(offset + 0.5f * static_cast<float>(i));
  c.has_training_state = true;
  c.training.iteration = iteration;
  c.training.optimizer.m.assign(10, 1.0f);
  return c;
}

TEST(CheckpointAverage, WeightsEachElementAndKeepsTheFirstConfiguration) {
  Checkpoint a = part(1.0f, 100), b = part(-3.0f, 250);
  b.train.seed = 99;  // train sections may differ: the first one's is kept
  const Checkpoint avg = average_checkpoints({a, b}, {0.25, 0.75}, {"a", "b"});
  ASSERT_EQ(avg.params.size(), 2u);
  for (size_t blk = 0; blk < 2; ++blk)
    for (size_t k = 0; k < avg.params[blk].data.size(); ++k) {
      // 0.25 (1 + k/2) + 0.75 (-3 + k/2) = -2 + k/2, exact in float
      EXPECT_EQ(avg.params[blk].data[k], -2.0f + 0.5f * static_cast<float>(k)) << blk << "," << k;
    }
  EXPECT_EQ(avg.iteration, 250);
  EXPECT_FALSE(avg.has_training_state);
  EXPECT_TRUE(avg.training.optimizer.m.empty());
  EXPECT_EQ(avg.train.seed, a.train.seed);
  EXPECT_EQ(avg.model.history, 7);
}

TEST(CheckpointAverage, OnePartWithWeightOneIsItself) {
  const Checkpoint a = part(0.3f, 5);
  const Checkpoint avg = average_checkpoints({a}, {1.0}, {"a"});
  for (size_t blk = 0; blk < 2; ++blk) EXPECT_EQ(avg.params[blk].data, a.params[blk].data);
}

void expect_refused(const std::vector<Checkpoint>& parts, const std::vector<double>& w,
                    const std::string& needle) {
  try {
    std::vector<std::string> names;
    for (size_t i = 0; i < parts.size(); ++i) names.push_back("part" + std::to_string(i) + ".bin");
    average_checkpoints(parts, w, names);
    ADD_FAILURE() << "accepted; expected an error containing '" << needle << "'";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(CheckpointAverage, RefusesMismatchesAndBadWeights) {
  const Checkpoint a = part(1.0f, 1);
  Checkpoint other_shape = part(1.0f, 1);
  other_shape.params[1].shape = {2, 2};
  expect_refused({a, other_shape}, {0.5, 0.5}, "part1.bin: parameter block 1 (enc0.G)");
  Checkpoint other_horizon = part(1.0f, 1);
  other_horizon.model.horizon = 4;
  expect_refused({a, other_horizon}, {0.5, 0.5}, "part1.bin: model.horizon differs");
  Checkpoint other_fps = part(1.0f, 1);
  other_fps.model.fps += 1e-9;  // compared as a value, not as its 6-digit text
  expect_refused({a, other_fps}, {0.5, 0.5}, "part1.bin: model.fps differs");
  Checkpoint other_start = part(1.0f, 1);
  other_start.model.occluded_start = "last-visible";
  expect_refused({a, other_start}, {0.5, 0.5}, "part1.bin: model.occluded_start differs");
  Checkpoint calibrated = part(1.0f, 1);
  calibrated.model.rotation_noise_scale = {1.1, 1.2, 1.3};
  expect_refused({a, calibrated}, {0.5, 0.5}, "calibration");
  Checkpoint other_skeleton = part(1.0f, 1);
  other_skeleton.skeleton = h36m_skeleton(true);
  expect_refused({a, other_skeleton}, {0.5, 0.5}, "part1.bin: another skeleton");
  expect_refused({a, a}, {0.5, 0.6}, "sum to");
  expect_refused({a, a}, {1.5, -0.5}, "not a finite number");
  expect_refused({a, a}, {1.0}, "1 weights for 2 checkpoints");
  expect_refused({a, a}, {NAN, 1.0}, "not a finite number");
  expect_refused({}, {}, "no checkpoints");
}

}  // namespace
}  // namespace motron
