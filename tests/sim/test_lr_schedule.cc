// The learning-rate schedule (warm-up after a fresh optimiser, halving decay) and
// `train --init-from`: the rate each step uses, and that a warm start continues the iteration
// count with a fresh optimiser whose first step is scaled down by the warm-up.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "../test_util.h"
#include "motron/error.h"
#include "motron/model/checkpoint.h"
#include "motron/model/trainer.h"
#include "motron/sim/training_run.h"

namespace motron {
namespace {

TEST(LrSchedule, WithoutScheduleTheRateIsExactlyTheConfigured) {
  TrainConfig c;
  c.learning_rate = 1e-3;
  for (int64_t it : {0, 1, 999, 123456})
    EXPECT_EQ(scheduled_learning_rate(c, it, it), 1e-3);  // bit-identical to runs before schedules
}

TEST(LrSchedule, WarmupIsLinearInOptimiserSteps) {
  TrainConfig c;
  c.learning_rate = 2e-3;
  c.lr_warmup = 4;
  // Keyed on the optimiser's step, not the iteration: a warm start at iteration 5000 warms up.
  EXPECT_DOUBLE_EQ(scheduled_learning_rate(c, 5000, 0), 0.5e-3);
  EXPECT_DOUBLE_EQ(scheduled_learning_rate(c, 5001, 1), 1.0e-3);
  EXPECT_DOUBLE_EQ(scheduled_learning_rate(c, 5002, 2), 1.5e-3);
  EXPECT_EQ(scheduled_learning_rate(c, 5003, 3), 2e-3);
  EXPECT_EQ(scheduled_learning_rate(c, 5004, 4), 2e-3);
}

TEST(LrSchedule, DecayHalvesEveryHalfLifeAfterItsStart) {
  TrainConfig c;
  c.learning_rate = 1e-3;
  c.lr_decay_start = 100;
  c.lr_half_life = 50;
  EXPECT_EQ(scheduled_learning_rate(c, 100, 1000), 1e-3);
  EXPECT_DOUBLE_EQ(scheduled_learning_rate(c, 150, 1000), 0.5e-3);
  EXPECT_DOUBLE_EQ(scheduled_learning_rate(c, 200, 1000), 0.25e-3);
  EXPECT_DOUBLE_EQ(scheduled_learning_rate(c, 125, 1000), 1e-3 / std::sqrt(2.0));
  c.lr_warmup = 10;  // both: the factors multiply
  EXPECT_DOUBLE_EQ(scheduled_learning_rate(c, 150, 4), 0.5e-3 * 0.5);
}

}  // namespace

namespace sim {
namespace {

const std::string kTiny = test::source_path("configs/tiny.yaml");

TrainRunResult train(const std::string& out, long iterations, const std::string& init_from = "",
                     long warmup = -1, long init_iteration = -1) {
  TrainRunOptions o;
  o.config_path = kTiny;
  o.out_dir = out;
  o.iterations = iterations;
  o.init_from = init_from;
  o.warmup = warmup;
  o.init_iteration = init_iteration;
  return run_training(o);
}

// Largest absolute parameter change between two checkpoints.
double max_change(const Checkpoint& a, const Checkpoint& b) {
  double m = 0;
  for (size_t i = 0; i < a.params.size(); ++i)
    for (size_t k = 0; k < a.params[i].data.size(); ++k)
      m = std::max(m, std::abs(double(a.params[i].data[k]) - double(b.params[i].data[k])));
  return m;
}

TEST(TrainInitFrom, ContinuesTheIterationCountWithAFreshOptimiser) {
  const std::string base = test::scratch_dir("init_from_base");
  train(base, 4);
  const std::string dir = test::scratch_dir("init_from_run");
  const TrainRunResult r = train(dir, 7, base + "/ckpt_last.bin", /*warmup=*/2);
  EXPECT_EQ(r.start_iteration, 4);
  EXPECT_EQ(r.end_iteration, 7);
  EXPECT_EQ(r.losses.size(), 3u);
  const Checkpoint c = load_checkpoint(dir + "/ckpt_last.bin");
  EXPECT_EQ(c.training.iteration, 7);
  EXPECT_EQ(c.training.optimizer.step, 3);  // fresh optimiser: 3 steps, not 7
  EXPECT_EQ(c.train.lr_warmup, 2);          // recorded, so a resume keeps the same warm-up
  // An inference-only export records its iteration too.
  Checkpoint exported = load_checkpoint(base + "/ckpt_last.bin");
  exported.has_training_state = false;
  exported.training = TrainingState();
  save_checkpoint(base + "/export.ckpt", exported);
  const std::string dir3 = test::scratch_dir("init_from_export");
  EXPECT_EQ(train(dir3, 6, base + "/export.ckpt", 2).start_iteration, 4);
  // --init-iteration overrides what the file says.
  const std::string dir2 = test::scratch_dir("init_from_iteration");
  EXPECT_EQ(train(dir2, 12, base + "/ckpt_last.bin", 2, 10).start_iteration, 10);
}

TEST(TrainInitFrom, WarmupScalesTheFirstUpdate) {
  // Same weights, same fresh data order, so the same first gradient: AdamW's first update is
  // proportional to the rate (decoupled decay included), and warm-up over 100 steps uses 1/100.
  const std::string base = test::scratch_dir("init_warm_base");
  train(base, 3);
  const Checkpoint start = load_checkpoint(base + "/ckpt_last.bin");
  const std::string a = test::scratch_dir("init_warm_a"), b = test::scratch_dir("init_warm_b");
  train(a, 4, base + "/ckpt_last.bin", /*warmup=*/0);
  train(b, 4, base + "/ckpt_last.bin", /*warmup=*/100);
  const double full = max_change(start, load_checkpoint(a + "/ckpt_last.bin"));
  const double warm = max_change(start, load_checkpoint(b + "/ckpt_last.bin"));
  ASSERT_GT(full, 0);
  EXPECT_NEAR(warm / full, 0.01, 1e-4);
}

TEST(TrainInitFrom, ExcludesResume) {
  const std::string base = test::scratch_dir("init_excl");
  train(base, 1);
  TrainRunOptions o;
  o.config_path = kTiny;
  o.out_dir = base;
  o.iterations = 2;
  o.resume = o.init_from = base + "/ckpt_last.bin";
  EXPECT_THROW(run_training(o), Error);
}

}  // namespace
}  // namespace sim
}  // namespace motron
