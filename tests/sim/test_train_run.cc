// End-to-end training on the shipped demo clips (configs/tiny.yaml): the loss goes down,
// resuming is bit-identical to an uninterrupted run, a stop request leaves a resumable
// checkpoint; and the parameter counts model-info prints for the shipped configs.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "../test_util.h"
#include "motron/error.h"
#include "motron/model/checkpoint.h"
#include "motron/model/model_setup.h"
#include "motron/model/params.h"
#include "motron/config/config_yaml.h"
#include "motron/sim/training_run.h"

namespace motron::sim {
namespace {

const std::string kTiny = test::source_path("configs/tiny.yaml");

TrainRunResult train_tiny(const std::string& out, long iterations, const std::string& resume = "",
                          const std::atomic<bool>* stop = nullptr) {
  TrainRunOptions o;
  o.config_path = kTiny;
  o.out_dir = out;
  o.iterations = iterations;
  o.resume = resume;
  o.stop = stop;
  return run_training(o);
}

TEST(TrainRun, TinyConfigLossIsFiniteAndDecreases) {
  const std::string dir = test::scratch_dir("train_smoke");
  const TrainRunResult r = train_tiny(dir, 30);
  ASSERT_EQ(r.losses.size(), 30u);
  for (double l : r.losses) EXPECT_TRUE(std::isfinite(l));
  // The training loss depends on the random horizon T' (a sum over steps), so compare means;
  // the validation loss (fixed batches, full horizon) must drop clearly.
  double first = 0, last = 0;
  for (int i = 0; i < 5; ++i) first += r.losses[i] / 5, last += r.losses[25 + i] / 5;
  EXPECT_LT(last, first);
  ASSERT_EQ(r.val_losses.size(), 3u);  // iterations 10, 20, 30
  EXPECT_LT(r.val_losses.back(), r.val_losses.front() - 1.0);
  EXPECT_TRUE(std::filesystem::exists(dir + "/ckpt_000010.bin"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/ckpt_000030.bin"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/ckpt_best.bin"));
  const Checkpoint best = load_checkpoint(dir + "/ckpt_best.bin");
  EXPECT_EQ(best.training.best_val_loss, r.best_val_loss);
  const Checkpoint last_ck = load_checkpoint(dir + "/ckpt_last.bin");
  EXPECT_EQ(last_ck.training.iteration, 30);
  EXPECT_EQ(last_ck.training.optimizer.step, 30);
}

TEST(TrainRun, ResumeIsBitIdentical) {
  const std::string a = test::scratch_dir("train_resume_a");
  const std::string b = test::scratch_dir("train_resume_b");
  const TrainRunResult straight = train_tiny(a, 6);
  const TrainRunResult first = train_tiny(b, 3);
  EXPECT_EQ(first.end_iteration, 3);
  std::filesystem::copy_file(b + "/ckpt_last.bin", b + "/at3.bin");
  const TrainRunResult second = train_tiny(b, 6, b + "/at3.bin");
  EXPECT_EQ(second.start_iteration, 3);
  EXPECT_EQ(second.end_iteration, 6);
  ASSERT_EQ(straight.losses.size(), 6u);
  ASSERT_EQ(second.losses.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(straight.losses[i], first.losses[i]);
    EXPECT_EQ(straight.losses[3 + i], second.losses[i]);
  }
  const Checkpoint x = load_checkpoint(a + "/ckpt_last.bin");
  const Checkpoint y = load_checkpoint(b + "/ckpt_last.bin");
  ASSERT_EQ(x.params.size(), y.params.size());
  for (size_t i = 0; i < x.params.size(); ++i) {
    ASSERT_EQ(x.params[i].data.size(), y.params[i].data.size());
    EXPECT_EQ(
        std::memcmp(x.params[i].data.data(), y.params[i].data.data(), 4 * x.params[i].data.size()),
        0)
        << x.params[i].name;
  }
  EXPECT_EQ(x.training.optimizer.v_max, y.training.optimizer.v_max);
  EXPECT_EQ(x.training.rng_state, y.training.rng_state);
  EXPECT_EQ(x.training.cursor, y.training.cursor);
  // And training actually changed the parameters.
  const Checkpoint z = load_checkpoint(b + "/at3.bin");
  EXPECT_EQ(z.training.iteration, 3);
  EXPECT_NE(
      std::memcmp(z.params[0].data.data(), x.params[0].data.data(), 4 * x.params[0].data.size()),
      0);
}

// --seed overrides train.seed: the same seed repeats a run exactly, another seed draws other
// batches (so repeated runs of one configuration need no copies of it).
TEST(TrainRun, SeedOptionRepeatsOrChangesTheRun) {
  auto run = [](const std::string& name, long long seed) {
    TrainRunOptions o;
    o.config_path = kTiny;
    o.out_dir = test::scratch_dir(name);
    o.iterations = 3;
    o.seed = seed;
    return run_training(o);
  };
  const TrainRunResult a = run("train_seed_a", 11), b = run("train_seed_b", 11);
  const TrainRunResult c = run("train_seed_c", 12), d = run("train_seed_d", -1);
  ASSERT_EQ(a.losses.size(), 3u);
  EXPECT_EQ(a.losses, b.losses);
  EXPECT_NE(a.losses, c.losses);
  const TrainRunResult config_seed = train_tiny(test::scratch_dir("train_seed_e"), 3);
  EXPECT_EQ(d.losses, config_seed.losses);  // -1: the configuration's seed
  EXPECT_NE(a.losses, config_seed.losses);
}

// model.occluded_start: last-visible (docs/training.md): the trainer computes the training set's
// mean rotations at start-up and records them with the field (checkpoint version 3); a model of
// the paper's mode can be fine-tuned in it (--init-from), and under node dropout the two modes
// see the same batches but train differently.
TEST(TrainRun, LastVisibleStartIsTrainedAndRecorded) {
  const std::string dir = test::scratch_dir("train_last_visible");
  std::string text;
  {
    std::ifstream in(kTiny);
    std::stringstream ss;
    ss << in.rdbuf();
    text = ss.str();
  }
  // The same config in the scratch folder (data paths made absolute), in both modes, with node
  // dropout.
  auto variant = [&](const std::string& name, bool last_visible) {
    std::string t = text;
    const std::string pos = "  position: true\n";
    const size_t at = t.find(pos);
    EXPECT_NE(at, std::string::npos);
    if (last_visible) t.insert(at + pos.size(), "  occluded_start: last-visible\n");
    const std::string tr = "train:\n";
    t.insert(t.find(tr) + tr.size(), "  node_dropout: 0.5\n");
    for (size_t p = t.find("../assets"); p != std::string::npos; p = t.find("../assets", p))
      t.replace(p, 9, test::source_path("assets"));
    const std::string path = dir + "/" + name + ".yaml";
    std::ofstream(path) << t;
    return path;
  };
  const std::string id_cfg = variant("tiny_identity", false);
  const std::string lv_cfg = variant("tiny_lastvisible", true);
  auto run = [&](const std::string& cfg, const std::string& out, long it, const std::string& init) {
    TrainRunOptions o;
    o.config_path = cfg;
    o.out_dir = out;
    o.iterations = it;
    o.init_from = init;
    return run_training(o);
  };
  const TrainRunResult a = run(id_cfg, dir + "/id", 4, "");
  const TrainRunResult b = run(lv_cfg, dir + "/lv", 4, "");
  ASSERT_EQ(a.losses.size(), 4u);
  ASSERT_EQ(b.losses.size(), 4u);
  for (double l : b.losses) EXPECT_TRUE(std::isfinite(l));
  // The same start and first batch (occlusion included); the losses differ once a joint is
  // occluded at the present frame (with p = 0.5 on 26-joint batches of 8, certainly).
  EXPECT_NE(a.losses[0], b.losses[0]);
  const Checkpoint ci = load_checkpoint(dir + "/id/ckpt_last.bin");
  const Checkpoint cl = load_checkpoint(dir + "/lv/ckpt_last.bin");
  EXPECT_EQ(ci.model.occluded_start, "identity");
  EXPECT_EQ(ci.format_version, kCheckpointVersionIdentityStart);
  EXPECT_TRUE(ci.model.occluded_start_mean.empty());
  EXPECT_EQ(cl.model.occluded_start, "last-visible");
  EXPECT_EQ(cl.format_version, kCheckpointVersion);
  const int N = static_cast<int>(cl.skeleton.dynamic_joints().size());
  ASSERT_EQ(cl.model.occluded_start_mean.size(), size_t(4 * N));
  for (int n = 0; n < N; ++n) {
    const double* q = &cl.model.occluded_start_mean[size_t(4 * n)];
    EXPECT_NEAR(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3], 1.0, 1e-9) << n;
    EXPECT_GE(q[0], 0.0) << n;
  }
  // The paper-mode model fine-tuned in the new mode (only occluded_start differs).
  const TrainRunResult c = run(lv_cfg, dir + "/ft", 6, dir + "/id/ckpt_last.bin");
  EXPECT_EQ(c.start_iteration, 4);
  EXPECT_EQ(load_checkpoint(dir + "/ft/ckpt_last.bin").model.occluded_start_mean,
            cl.model.occluded_start_mean);
}

TEST(TrainRun, StopRequestWritesAResumableCheckpoint) {
  const std::string dir = test::scratch_dir("train_stop");
  std::atomic<bool> stop{true};  // already requested: stop after the first iteration
  const TrainRunResult r = train_tiny(dir, 30, "", &stop);
  EXPECT_TRUE(r.stopped);
  EXPECT_EQ(r.end_iteration, 1);
  EXPECT_TRUE(std::filesystem::exists(dir + "/ckpt_000001.bin"));
  const Checkpoint c = load_checkpoint(dir + "/ckpt_last.bin");
  EXPECT_EQ(c.training.iteration, 1);
  EXPECT_TRUE(c.has_training_state);
}

TEST(TrainRun, ResumeWithAnotherModelIsRefused) {
  const std::string dir = test::scratch_dir("train_wrong");
  train_tiny(dir, 1);
  Checkpoint c = load_checkpoint(dir + "/ckpt_last.bin");
  c.model.history = 9;
  save_checkpoint(dir + "/other.bin", c);
  try {
    train_tiny(dir, 2, dir + "/other.bin");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("model.history"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("other.bin"), std::string::npos) << e.what();
  }
  c = load_checkpoint(dir + "/ckpt_last.bin");
  c.skeleton = h36m_skeleton();
  save_checkpoint(dir + "/skel.bin", c);
  try {
    train_tiny(dir, 2, dir + "/skel.bin");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("wrong skeleton"), std::string::npos) << e.what();
  }
}

TEST(TrainRun, SkippingMostClipsIsAnError) {
  // `from-data` takes the rig of the first clip (the set-2 walk, 21 joints); the two set-1 clips
  // have the 26-joint rig. Skipping them would train on one clip of the three: refused.
  const std::string dir = test::scratch_dir("train_skip_most");
  const std::string cfg = dir + "/cfg.yaml";
  std::string text = test::read_file(kTiny);
  const std::string walk = test::source_path("assets/mocap/dataset-2_walk_normal_001.bvh.gz");
  const size_t at = text.find("  train_data:\n");
  ASSERT_NE(at, std::string::npos);
  text.insert(at + 14, "    - " + walk + "\n");
  text += "  skip_other_skeletons: true\n";
  // No validation clip: it would be held out of train_data and change the count.
  const size_t val = text.find("  val_data:");
  ASSERT_NE(val, std::string::npos);
  text.erase(val, text.find('\n', val) + 1 - val);
  for (const char* rel : {"../assets/mocap/dataset-1_bow_normal_001.bvh.gz",
                          "../assets/mocap/dataset-1_bye_normal_001.bvh.gz"}) {
    const std::string abs = test::source_path(std::string(rel).substr(3));
    for (size_t p; (p = text.find(rel)) != std::string::npos;) text.replace(p, strlen(rel), abs);
  }
  std::ofstream(cfg) << text;
  TrainRunOptions o;
  o.config_path = cfg;
  o.out_dir = dir;
  o.iterations = 1;
  try {
    run_training(o);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("left out 2 of 3 training clips"), std::string::npos)
        << e.what();
  }
}

TEST(TrainRun, SigtermFinishesTheIterationAndWritesACheckpoint) {
  MOTRON_REQUIRE_CLI();
  const std::string exe = test::cli_path();
  const std::string dir = test::scratch_dir("train_sigterm");
  // 10^6 iterations would take hours: only the signal can end this run early. SIGTERM is sent
  // once the log shows a finished iteration (tiny.yaml logs every 5th), so the handler is
  // installed whatever the start-up time (sanitizers); the wait is bounded (10 min), and ends
  // early if the program died.
  const std::string log = dir + "/log.txt";
  const std::string cmd =
      "sh -c '" + exe + " train " + kTiny + " --iterations 1000000 --out " + dir + " > " + log +
      " 2>&1 & pid=$!; n=0;" + " while ! grep -q \"^iter \" " + log + "; do" +
      "   kill -0 $pid 2>/dev/null || break;" +
      "   n=$((n+1)); [ $n -gt 6000 ] && break; sleep 0.1;" + " done; kill -TERM $pid; wait $pid'";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << test::read_file(log);
  const std::string out = test::read_file(log);
  ASSERT_NE(out.find("\niter 5/1000000 "), std::string::npos) << out;
  const Checkpoint c = load_checkpoint(dir + "/ckpt_last.bin");
  EXPECT_GE(c.training.iteration, 5);
  EXPECT_LT(c.training.iteration, 1000000);
  char name[32];
  std::snprintf(name, sizeof name, "/ckpt_%06lld.bin",
                static_cast<long long>(c.training.iteration));
  EXPECT_TRUE(std::filesystem::exists(dir + name)) << name;
  // The program reports the iteration it stopped after, which is the checkpoint's.
  EXPECT_NE(out.find("interrupted at iteration " + std::to_string(c.training.iteration) + ";"),
            std::string::npos)
      << out;
}

size_t config_parameter_count(const std::string& name) {
  const ConfigFile cfg = load_config_yaml(test::source_path("configs/" + name));
  return ParamLayout(net_shape(cfg.model, config_skeleton(cfg))).total;
}

TEST(ModelInfo, ShippedConfigParameterCountsMatchTheSpec) {
  EXPECT_EQ(config_parameter_count("h36m.yaml"), 1651836u);
  EXPECT_EQ(config_parameter_count("h36m_gen.yaml"), 1789558u);
  EXPECT_EQ(config_parameter_count("amass.yaml"), 3192450u);
  EXPECT_EQ(config_parameter_count("sim_h36m.yaml"), 1927298u);  // spec 13.6 table
}

TEST(ModelInfo, ProgramPrintsTheH36mCount) {
  MOTRON_REQUIRE_CLI();
  const std::string exe = test::cli_path();
  const std::string out = test::scratch_dir("model_info") + "/out.txt";
  const std::string cmd =
      exe + " model-info " + test::source_path("configs/h36m.yaml") + " > " + out + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::ifstream in(out);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_NE(ss.str().find("trainable parameters: 1,651,836"), std::string::npos) << ss.str();
  EXPECT_NE(ss.str().find("20 nodes"), std::string::npos);
  EXPECT_NE(ss.str().find("12 types"), std::string::npos);
}

}  // namespace
}  // namespace motron::sim
