// The evaluate and forecast verbs, run as the user would run them.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>

#include "../test_util.h"
#include "motron/clip_io.h"
#include "motron/eval/motron_forecaster.h"
#include "motron/model/checkpoint.h"
#include "motron/model/model_setup.h"
#include "motron/model/network.h"
#include "motron/sim/mocap_import.h"
#include "motron/visibility_mask.h"

namespace motron::test {
namespace {

// The value of the metrics.csv row that starts with `prefix` ("method,action,ms,metric,").
double csv_value(const std::string& csv, const std::string& prefix) {
  const size_t at = csv.find("\n" + prefix);
  if (at == std::string::npos) return -1e9;
  return std::stod(csv.substr(at + 1 + prefix.size()));
}

// The windows column of that row, or -1.
long csv_windows(const std::string& csv, const std::string& prefix) {
  const size_t at = csv.find("\n" + prefix);
  if (at == std::string::npos) return -1;
  const size_t comma = csv.find(',', at + 1 + prefix.size());
  const size_t eol = csv.find('\n', at + 1);
  if (comma == std::string::npos || comma > eol) return -1;
  return std::stol(csv.substr(comma + 1, eol - comma - 1));
}

// An H3.6M-skeleton clip at 25 Hz in which only RightUpLeg turns, 0.1 rad per frame about z.
std::string write_spin_clip(const std::string& dir) {
  Clip c;
  c.skeleton = h36m_skeleton();
  c.fps = 25;
  c.resize(60);
  for (int f = 0; f < 60; ++f) c.rotation(f, 1) = quat_axis_angle<double>(Vec3d::UnitZ(), 0.1 * f);
  const std::string path = dir + "/spin_1.mclip";
  save_clip(c, path);
  return path;
}

// The same skeleton walking: the root moves 0.05 m per frame ((0.03, 0.04, 0) m) while
// RightUpLeg turns as in the spin clip.
std::string write_walk_clip(const std::string& dir) {
  Clip c;
  c.skeleton = h36m_skeleton();
  c.fps = 25;
  c.resize(60);
  for (int f = 0; f < 60; ++f) {
    c.rotation(f, 1) = quat_axis_angle<double>(Vec3d::UnitZ(), 0.1 * f);
    c.root_translation[f] = Vec3d(0.03 * f, 0.04 * f, 0.9);
  }
  const std::string path = dir + "/walk_1.mclip";
  save_clip(c, path);
  return path;
}

// Best-of-n keeps, per window, the mode of the n likeliest with the lowest error averaged over
// the horizon; the likeliest mode is among them: so, averaged over the horizon (and the
// windows), bo5 <= bo3 <= mlmode.
void expect_best_of_order(const std::string& csv, const std::string& action,
                          const std::string& metric, int horizon) {
  std::map<std::string, double> mean;
  for (const char* method : {"mlmode", "bo3", "bo5"}) {
    for (int t = 1; t <= horizon; ++t)
      mean[method] += csv_value(csv, std::string(method) + "," + action + "," +
                                         std::to_string(40 * t) + "," + metric + ",") /
                      horizon;
    EXPECT_GE(mean[method], 0.0) << method << " " << metric;
  }
  const double tol = 1e-8 * (1 + mean["mlmode"]);  // the CSV's 9 significant digits
  EXPECT_LE(mean["bo5"], mean["bo3"] + tol) << metric;
  EXPECT_LE(mean["bo3"], mean["mlmode"] + tol) << metric;
}

// A tiny randomly initialised H3.6M-skeleton model with the position branch (history 6, hidden
// sizes 8), saved to `path`.
void write_tiny_position_model(const std::string& path, int horizon, uint64_t seed) {
  ModelConfig cfg;
  cfg.history = 6;
  cfg.horizon = horizon;
  cfg.latent = 5;
  cfg.position = true;
  cfg.encoder_hidden = cfg.bottleneck = cfg.decoder_hidden = cfg.output_size = 8;
  Model<float> model(net_shape(cfg, h36m_skeleton()));
  init_model(model, seed);
  Checkpoint ck;
  ck.model = cfg;
  ck.skeleton = h36m_skeleton();
  ck.params = params_to_blocks(model);
  save_checkpoint(path, ck);
}

TEST(CliEvaluate, BaselinesOnAWindowsCsv) {
  MOTRON_REQUIRE_CLI();
  const std::string dir = scratch_dir("cli_evaluate_csv");
  write_spin_clip(dir);
  std::ofstream(dir + "/W.csv") << "clip,start_frame\nspin_1.mclip,0\nspin_1.mclip,30\n";
  const CliRun r = run_cli("evaluate --baselines-only --data " + dir + " --protocol " + dir +
                           "/W.csv --history 10 --horizon-ms 200 --out " + dir + "/out");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("MAE-L2"), std::string::npos) << r.out;
  const std::string csv = read_file(dir + "/out/metrics.csv");
  ASSERT_EQ(csv.rfind("method,action,horizon_ms,metric,value,windows\n", 0), 0u) << csv;
  // Zero velocity lags 0.1 rad per step about z; constant velocity is exact.
  EXPECT_NEAR(csv_value(csv, "zero_velocity,spin,80,mae_l2,"), 0.2, 1e-6);
  EXPECT_NEAR(csv_value(csv, "zero_velocity,average,200,mae_l2,"), 0.5, 1e-6);
  EXPECT_NEAR(csv_value(csv, "constant_velocity,spin,200,mae_l2,"), 0.0, 1e-6);
  EXPECT_NE(csv.find("zero_velocity,average,200,mae_l2,0.5,2\n"), std::string::npos) << csv;
  const std::string json = read_file(dir + "/out/metrics.json");
  EXPECT_NE(json.find("\"method\": \"constant_velocity\", \"action\": \"spin\""),
            std::string::npos);
}

// --occlusion on the baselines: with P = 1 every dynamic joint is occluded over the last k >= 1
// frames, so zero velocity holds RightUpLeg from k frames before the present and lags 0.1 rad
// per frame more than without occlusion; the draws follow --seed.
TEST(CliEvaluate, OcclusionDelaysTheBaselinesLastSeenPose) {
  MOTRON_REQUIRE_CLI();
  const std::string dir = scratch_dir("cli_evaluate_occlusion");
  write_spin_clip(dir);
  const std::string base = "evaluate --baselines-only --data " + dir +
                           " --protocol stride:7 --history 10 --horizon-ms 200 ";
  const CliRun clean = run_cli(base + "--out " + dir + "/clean");
  const CliRun occ = run_cli(base + "--occlusion 1 --seed 3 --out " + dir + "/occ");
  const CliRun again = run_cli(base + "--occlusion 1 --seed 3 --out " + dir + "/again");
  const CliRun other = run_cli(base + "--occlusion 1 --seed 4 --out " + dir + "/other");
  ASSERT_EQ(clean.status, 0) << clean.out;
  ASSERT_EQ(occ.status, 0) << occ.out;
  const std::string c = read_file(dir + "/clean/metrics.csv");
  const std::string o = read_file(dir + "/occ/metrics.csv");
  const std::string key = "zero_velocity,average,80,mae_l2,";
  EXPECT_NEAR(csv_value(c, key), 0.2, 1e-6);
  // k in 1..10 (or the identity when the stretch reaches the clip's first frame): at least one
  // more frame of lag in every window, at most the whole history.
  EXPECT_GE(csv_value(o, key), 0.3 - 1e-6);
  EXPECT_LE(csv_value(o, key), 0.1 * (2 + 10) + 1e-6);
  EXPECT_EQ(read_file(dir + "/again/metrics.csv"), o);
  EXPECT_NE(read_file(dir + "/other/metrics.csv"), o);
  EXPECT_NE(read_file(dir + "/occ/metrics.json").find("\"occlusion_rate\": \"1\""),
            std::string::npos);
  const CliRun bad = run_cli(base + "--occlusion 1.5 --out " + dir + "/bad");
  EXPECT_NE(bad.status, 0);
  EXPECT_NE(bad.out.find("--occlusion must be in [0, 1]"), std::string::npos) << bad.out;
  EXPECT_FALSE(std::filesystem::exists(dir + "/bad/metrics.csv"));
}

// --stored-masks: an augmented set's masks occlude the windows' histories. RightUpLeg is hidden
// over frames 20..29 only, so the window with present frame 29 (history 20..29) holds it at
// frame 19 (10 frames of lag more), and the window with present frame 9 is not occluded.
TEST(CliEvaluate, StoredMasksOccludeTheWindowsTheyCover) {
  MOTRON_REQUIRE_CLI();
  const std::string dir = scratch_dir("cli_evaluate_stored_masks");
  const std::string set = dir + "/set";
  std::filesystem::create_directories(set + "/clips");
  std::filesystem::create_directories(set + "/masks");
  std::filesystem::rename(write_spin_clip(dir), set + "/clips/00000.mclip");
  VisibilityMask m;
  m.reset(60, h36m_skeleton().num_joints());
  for (int f = 20; f < 30; ++f) m.at(f, 1) = 0;
  std::ofstream(set + "/masks/00000.mask.csv") << format_mask_csv(m, 25);
  std::ofstream(set + "/augment.yaml") << "format: motron-augment\nversion: 1\n";
  std::ofstream(dir + "/W.csv") << "clip,start_frame\nclips/00000.mclip,0\nclips/00000.mclip,20\n";
  const std::string base = "evaluate --baselines-only --data " + set + " --protocol " + dir +
                           "/W.csv --history 10 --horizon-ms 200 ";
  const CliRun r = run_cli(base + "--stored-masks --out " + dir + "/out");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("stored masks of 1 of 1 clips"), std::string::npos) << r.out;
  const std::string csv = read_file(dir + "/out/metrics.csv");
  // Occluded group: the second window only, RightUpLeg 0.1 rad per frame behind for 10 + t.
  EXPECT_NEAR(csv_value(csv, "zero_velocity,average,80,angle_error_rad_occluded,"), 1.2, 1e-6);
  EXPECT_EQ(csv_windows(csv, "zero_velocity,average,80,angle_error_rad_occluded,"), 1);
  EXPECT_NEAR(csv_value(csv, "zero_velocity,average,80,mae_l2,"), (0.2 + 1.2) / 2, 1e-6);
  EXPECT_NE(read_file(dir + "/out/metrics.json").find("\"occlusion\": \"stored masks\""),
            std::string::npos);
  // Without a mask there is nothing to follow; and one occlusion source at a time.
  const std::string plain = dir + "/plain";
  std::filesystem::create_directories(plain);
  write_spin_clip(plain);
  const CliRun none = run_cli("evaluate --baselines-only --data " + plain +
                              " --protocol stride:7 --history 10 --horizon-ms 200 --stored-masks "
                              "--out " +
                              dir + "/none");
  EXPECT_NE(none.status, 0);
  EXPECT_NE(none.out.find("has a stored mask"), std::string::npos) << none.out;
  const CliRun both = run_cli(base + "--stored-masks --occlusion 0.2 --out " + dir + "/both");
  EXPECT_NE(both.status, 0);
  EXPECT_NE(both.out.find("one of --occlusion, --occlude-joints and --stored-masks"),
            std::string::npos)
      << both.out;
  EXPECT_FALSE(std::filesystem::exists(dir + "/both/metrics.csv"));
}

// --occluded-input reaches Motron: under full occlusion the identity and the last value seen
// give different forecasts of the occluded joints (and both a predicted std); without
// occlusion the setting changes nothing and is recorded as n/a.
TEST(CliEvaluate, OccludedInputChangesWhatMotronSees) {
  MOTRON_REQUIRE_CLI();
  const std::string dir = scratch_dir("cli_evaluate_occluded_input");
  write_walk_clip(dir);
  write_tiny_position_model(dir + "/p.ckpt", 5, 3);
  const std::string base =
      "evaluate --checkpoint " + dir + "/p.ckpt --data " + dir + " --protocol stride:10 --seed 2 ";
  auto run = [&](const std::string& opts, const std::string& out) {
    const CliRun r = run_cli(base + opts + " --out " + dir + "/" + out);
    EXPECT_EQ(r.status, 0) << r.out;
    return read_file(dir + "/" + out + "/metrics.csv");
  };
  const std::string id = run("--occlusion 1 --occluded-input identity", "id");
  const std::string seen = run("--occlusion 1 --occluded-input last-seen", "seen");
  const std::string key = "wmean,average,200,angle_error_rad_occluded,";
  ASSERT_GT(csv_value(id, key), -1e8) << id;
  ASSERT_GT(csv_value(seen, key), -1e8) << seen;
  EXPECT_GT(std::abs(csv_value(id, key) - csv_value(seen, key)), 1e-6);
  EXPECT_GT(csv_value(id, "motron,average,200,rotation_std_rad_occluded,"), 0);
  // Zero velocity holds the last value seen either way.
  EXPECT_EQ(csv_value(id, "zero_velocity,average,200,angle_error_rad_occluded,"),
            csv_value(seen, "zero_velocity,average,200,angle_error_rad_occluded,"));
  EXPECT_EQ(run("--occluded-input identity", "clean_id"),
            run("--occluded-input last-seen", "clean_seen"));
  EXPECT_NE(read_file(dir + "/clean_seen/metrics.json").find("\"occluded_input\": \"n/a\""),
            std::string::npos);
}

TEST(CliEvaluate, MalformedCsvNamesFileAndLine) {
  MOTRON_REQUIRE_CLI();
  const std::string dir = scratch_dir("cli_evaluate_bad_csv");
  write_spin_clip(dir);
  std::ofstream(dir + "/W.csv") << "clip,start_frame\nspin_1.mclip,50\n";
  const CliRun r = run_cli("evaluate --baselines-only --data " + dir + " --protocol " + dir +
                           "/W.csv --out " + dir + "/out");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("W.csv:2: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("passes the end"), std::string::npos) << r.out;
}

TEST(CliEvaluate, MotronCheckpointAndForecast) {
  MOTRON_REQUIRE_CLI();
  const std::string dir = scratch_dir("cli_evaluate_motron");
  const std::string clip = write_spin_clip(dir);
  ModelConfig cfg;
  cfg.history = 6;
  cfg.horizon = 5;
  cfg.latent = 5;
  cfg.encoder_hidden = cfg.bottleneck = cfg.decoder_hidden = cfg.output_size = 8;
  Model<float> model(net_shape(cfg, h36m_skeleton()));
  init_model(model, 4);
  Checkpoint ck;
  ck.model = cfg;
  ck.skeleton = h36m_skeleton();
  ck.params = params_to_blocks(model);
  const std::string ckpt = dir + "/tiny.ckpt";
  save_checkpoint(ckpt, ck);

  const CliRun r = run_cli("evaluate --checkpoint " + ckpt + " --data " + dir +
                           " --protocol stride:10 --samples 4 --seed 3 --out " + dir + "/out");
  ASSERT_EQ(r.status, 0) << r.out;
  const std::string csv = read_file(dir + "/out/metrics.csv");
  // 60 frames, windows of 6 + 5 whose history starts at 0, 10, ..., 40: five windows in every
  // row, for every method and metric.
  for (const char* row :
       {"wmean,spin,40,mae_l2,", "wmean,average,40,mae_l2,", "mlmode,spin,200,mpjpe_mm,",
        "bo3,spin,80,mae_l2,", "bo5,average,200,mae_l2,", "motron,spin,40,nll,",
        "motron,spin,200,kde_nll,", "motron,spin,120,apd,", "motron,spin,40,ade,",
        "motron,spin,200,fde,", "motron,spin,40,coverage_50,", "motron,average,200,coverage_99,",
        "motron,spin,120,coverage_radius_90_mm,", "zero_velocity,spin,40,mae_l2,"}) {
    EXPECT_TRUE(std::isfinite(csv_value(csv, row))) << row;
    EXPECT_GT(csv_value(csv, row), -1e8) << row;  // present
    EXPECT_EQ(csv_windows(csv, row), 5) << row;
  }
  // Zero velocity lags the spin by 0.1 rad per 40 ms step.
  EXPECT_NEAR(csv_value(csv, "zero_velocity,spin,40,mae_l2,"), 0.1, 1e-6);
  expect_best_of_order(csv, "spin", "mae_l2", cfg.horizon);
  expect_best_of_order(csv, "spin", "mpjpe_mm", cfg.horizon);
  for (int t = 1; t <= cfg.horizon; ++t) {
    const std::string ms = std::to_string(40 * t);
    for (const char* m : {"mae_l2,", "mpjpe_mm,"})
      for (const char* method : {"wmean", "mlmode", "bo3", "bo5"})
        EXPECT_GE(csv_value(csv, std::string(method) + ",spin," + ms + "," + m), 0.0) << method;
    for (const char* m : {"apd,", "ade,", "fde,", "coverage_radius_90_mm,"})
      EXPECT_GE(csv_value(csv, "motron,spin," + ms + "," + m), 0.0) << m << ms;
    // The 50 % region lies inside the 99 % one: it cannot cover more often.
    const double c50 = csv_value(csv, "motron,spin," + ms + ",coverage_50,");
    const double c99 = csv_value(csv, "motron,spin," + ms + ",coverage_99,");
    EXPECT_GE(c50, 0.0) << ms;
    EXPECT_LE(c50, c99) << ms;
    EXPECT_LE(c99, 1.0) << ms;
  }
  // The NLL per step is the library's: minus the forecast distribution's log-likelihood of
  // the true future, averaged over the five windows (the CSV keeps 9 significant digits).
  const Clip back = load_clip(clip);
  const MotronPoseForecaster motron(model, back.skeleton, cfg.history, cfg.horizon);
  std::vector<double> nll(cfg.horizon, 0.0);
  for (int start = 0; start <= 40; start += 10) {
    const Forecast fc = motron.predict(slice_clip(back, start, cfg.history), cfg.horizon);
    ASSERT_TRUE(fc.distribution);
    const std::vector<double> ll = fc.distribution->log_likelihood_per_step(
        slice_clip(back, start + cfg.history, cfg.horizon));
    ASSERT_EQ(ll.size(), size_t(cfg.horizon));
    for (int t = 0; t < cfg.horizon; ++t) nll[t] -= ll[t] / 5;
  }
  for (int t = 0; t < cfg.horizon; ++t) {
    const std::string row = "motron,spin," + std::to_string(40 * (t + 1)) + ",nll,";
    EXPECT_NEAR(csv_value(csv, row), nll[t], 1e-7 * std::abs(nll[t]) + 1e-7) << row;
  }

  // A model without the position branch holds the root: no root position rows at all.
  EXPECT_EQ(csv.find(",root_error_m,"), std::string::npos) << csv;

  const CliRun f = run_cli("forecast --checkpoint " + ckpt + " --clip " + clip +
                           " --frame 10 --out " + dir + "/f.json");
  ASSERT_EQ(f.status, 0) << f.out;
  const std::string json = read_file(dir + "/f.json");
  EXPECT_NE(json.find("\"pi\": ["), std::string::npos);
  EXPECT_NE(json.find("\"step\": 5,"), std::string::npos);
  EXPECT_EQ(json.find("\"step\": 6,"), std::string::npos);
  EXPECT_NE(json.find("{\"joint\": \"RightUpLeg\", \"index\": 1}"), std::string::npos);
  const CliRun bad = run_cli("forecast --checkpoint " + ckpt + " --clip " + clip + " --frame 2");
  EXPECT_EQ(bad.status, 2) << bad.out;
  EXPECT_NE(bad.out.find("--frame 2"), std::string::npos) << bad.out;
}

TEST(CliEvaluate, RootPositionErrorOfTheBaselines) {
  MOTRON_REQUIRE_CLI();
  const std::string dir = scratch_dir("cli_evaluate_root_baselines");
  write_walk_clip(dir);
  const CliRun r =
      run_cli("evaluate --baselines-only --data " + dir +
              " --protocol stride:20 --history 10 --horizon-ms 200 --out " + dir + "/out");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("Root position error (m"), std::string::npos) << r.out;
  const std::string csv = read_file(dir + "/out/metrics.csv");
  // Windows at 0, 20, 40 (10 + 5 frames each fit into 60). Hold still falls 0.05 m behind per
  // step; the last velocity is the true one.
  for (int t = 1; t <= 5; ++t) {
    const std::string ms = std::to_string(40 * t);
    EXPECT_NEAR(csv_value(csv, "zero_velocity,walk," + ms + ",root_error_m,"), 0.05 * t, 1e-9)
        << ms;
    EXPECT_NEAR(csv_value(csv, "constant_velocity,average," + ms + ",root_error_m,"), 0.0, 1e-9)
        << ms;
    EXPECT_EQ(csv_windows(csv, "zero_velocity,average," + ms + ",root_error_m,"), 3) << ms;
  }
}

TEST(CliEvaluate, PositionModelReportsTheRootError) {
  MOTRON_REQUIRE_CLI();
  const std::string dir = scratch_dir("cli_evaluate_root_motron");
  const std::string clip = write_walk_clip(dir);
  const std::string ckpt = dir + "/tiny_position.ckpt";
  write_tiny_position_model(ckpt, 5, 8);
  const Checkpoint ck = load_checkpoint(ckpt);
  const ModelConfig& cfg = ck.model;
  const Model<float> model = model_from_checkpoint(ck, ckpt);
  const CliRun r = run_cli("evaluate --checkpoint " + ckpt + " --data " + dir +
                           " --protocol stride:10 --out " + dir + "/out");
  ASSERT_EQ(r.status, 0) << r.out;
  const std::string csv = read_file(dir + "/out/metrics.csv");
  for (const char* row :
       {"wmean,walk,40,root_error_m,", "mlmode,walk,200,root_error_m,",
        "bo3,average,80,root_error_m,", "bo5,walk,120,root_error_m,",
        "zero_velocity,walk,40,root_error_m,", "constant_velocity,walk,200,root_error_m,"}) {
    EXPECT_GE(csv_value(csv, row), 0.0) << row;  // present (absent rows read -1e9), a distance
    EXPECT_EQ(csv_windows(csv, row), 5) << row;
  }
  expect_best_of_order(csv, "walk", "root_error_m", cfg.horizon);
  EXPECT_NEAR(csv_value(csv, "zero_velocity,walk,40,root_error_m,"), 0.05, 1e-9);
  EXPECT_NEAR(csv_value(csv, "zero_velocity,walk,200,root_error_m,"), 0.25, 1e-9);
  EXPECT_NEAR(csv_value(csv, "constant_velocity,walk,200,root_error_m,"), 0.0, 1e-9);
  // W-Mean: the distance of the forecast's probability-weighted root from the truth, averaged
  // over the five windows, as the library's forecast gives it.
  const Clip back = load_clip(clip);
  const MotronPoseForecaster motron(model, back.skeleton, cfg.history, cfg.horizon);
  std::vector<double> expect(cfg.horizon, 0.0);
  for (int start = 0; start <= 40; start += 10) {
    const Forecast fc = motron.predict(slice_clip(back, start, cfg.history), cfg.horizon);
    const PoseSequence truth = slice_clip(back, start + cfg.history, cfg.horizon);
    for (int t = 0; t < cfg.horizon; ++t) {
      Vec3d mean = Vec3d::Zero();
      for (size_t k = 0; k < fc.modes.size(); ++k)
        mean += fc.mode_weights[k] * fc.modes[k].root_translation[t];
      expect[t] += (mean - truth.root_translation[t]).norm() / 5;
    }
  }
  for (int t = 0; t < cfg.horizon; ++t) {
    const std::string row = "wmean,walk," + std::to_string(40 * (t + 1)) + ",root_error_m,";
    EXPECT_NEAR(csv_value(csv, row), expect[t], 1e-7 * expect[t] + 1e-9) << row;
  }
}

// A shell command's exit code and output (stderr folded in).
CliRun run_shell(const std::string& cmd) {
  CliRun r;
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return r;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof(buf), p)) > 0) r.out.append(buf, n);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

// scripts/results.sh's simulator-model steps: the validation clips from a config's
// train.val_data (files and folders, relative to the config; with PyYAML and with the built-in
// parser), then evaluate and make_results.py's root position table.
TEST(CliEvaluate, ResultsScriptsTakeTheConfigsValidationClipsAndWriteRootTables) {
  MOTRON_REQUIRE_CLI();
  MOTRON_REQUIRE(run_shell("python3 -c pass").status == 0, "python3");
  const std::string dir = scratch_dir("cli_results_scripts");
  std::filesystem::create_directories(dir + "/a");
  std::filesystem::create_directories(dir + "/b/sub");
  std::filesystem::create_directories(dir + "/cfg");
  write_walk_clip(dir + "/a");
  std::ofstream(dir + "/b/sub/y_2.bvh.gz") << "x";
  std::ofstream(dir + "/b/x_1.bvh") << "x";
  std::ofstream(dir + "/b/readme.md") << "not a clip";
  std::ofstream(dir + "/cfg/c.yaml")
      << "model:\n  val_data: [wrong.bvh]  # not the train section\ntrain:\n  train_data:\n"
         "    - ../b\n  val_data:\n    - ../a/walk_1.mclip   # a file\n    - \"../b\"\n"
         "  seed: 3\n";
  const std::string script = source_path("scripts/val_clips.py");
  const std::string expect =
      dir + "/a/walk_1.mclip\n" + dir + "/b/sub/y_2.bvh.gz\n" + dir + "/b/x_1.bvh\n";
  const CliRun with_yaml = run_shell("python3 " + script + " " + dir + "/cfg/c.yaml");
  EXPECT_EQ(with_yaml.status, 0) << with_yaml.out;
  EXPECT_EQ(with_yaml.out, expect);
  const CliRun plain =
      run_shell("python3 -c \"import runpy, sys; sys.modules['yaml'] = None; sys.argv = ['v', '" +
                dir + "/cfg/c.yaml']; runpy.run_path('" + script + "', run_name='__main__')\"");
  EXPECT_EQ(plain.status, 0) << plain.out;
  EXPECT_EQ(plain.out, expect);
  // A missing entry names the config and the entry.
  std::ofstream(dir + "/cfg/bad.yaml") << "train:\n  val_data: [../a/missing.bvh]\n";
  const CliRun bad = run_shell("python3 " + script + " " + dir + "/cfg/bad.yaml");
  EXPECT_EQ(bad.status, 1) << bad.out;
  EXPECT_NE(bad.out.find("bad.yaml: train.val_data: ../a/missing.bvh: no such file"),
            std::string::npos)
      << bad.out;

  // A position model with the full 1 s horizon on the walk clip (0.05 m per frame).
  write_tiny_position_model(dir + "/p.ckpt", 25, 12);
  const CliRun ev = run_cli("evaluate --checkpoint " + dir + "/p.ckpt --data " + dir +
                            "/a --protocol stride:10 --out " + dir + "/out");
  ASSERT_EQ(ev.status, 0) << ev.out;
  std::ofstream(dir + "/clips.txt") << with_yaml.out;
  const CliRun mr = run_shell("python3 " + source_path("scripts/make_results.py") + " --h36m-256 " +
                              dir + "/out --bandai " + dir + "/out --bandai-clips " + dir +
                              "/clips.txt --out " + dir + "/R.md");
  ASSERT_EQ(mr.status, 0) << mr.out;
  const std::string md = read_file(dir + "/R.md");
  EXPECT_NE(md.find("### Root position error (m), average"), std::string::npos) << md;
  EXPECT_NE(md.find("on the 3 clips of `train.val_data`"), std::string::npos) << md;
  // Steps 2, 4, 8, 10, 14, 18, 22, 25 at 25 Hz: holding still is 0.05 m behind per step.
  EXPECT_NE(md.find("| hold still (zero velocity's root) | 0.100 | 0.200 | 0.400 | 0.500 | 0.700 | "
                    "0.900 | 1.100 | 1.250 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| constant velocity (the last observed root velocity) | 0.000 | 0.000 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| W-Mean / constant velocity | - | - |"), std::string::npos) << md;
  EXPECT_NE(md.find("| Motron W-Mean (pi-weighted mean of the modes' roots) | "), std::string::npos)
      << md;
  EXPECT_NE(md.find("| best of 5 modes | "), std::string::npos) << md;
}

// scripts/occlusion_validation.sh on a tiny position model and the walk clip: one row per model,
// rate and occluded input, zero velocity once per rate, with the values evaluate wrote.
TEST(CliEvaluate, OcclusionValidationScriptTabulatesEveryCase) {
  MOTRON_REQUIRE_CLI();
  MOTRON_REQUIRE(run_shell("python3 -c pass").status == 0, "python3");
  const std::string dir = scratch_dir("cli_occlusion_validation");
  std::filesystem::create_directories(dir + "/a");
  std::filesystem::create_directories(dir + "/cfg");
  write_walk_clip(dir + "/a");
  std::ofstream(dir + "/cfg/c.yaml") << "train:\n  val_data:\n    - ../a/walk_1.mclip\n";
  write_tiny_position_model(dir + "/p.ckpt", 25, 5);
  const CliRun r =
      run_shell("MOTRON_SIM=" + cli_path() + " CONFIG=" + dir + "/cfg/c.yaml RATES='0 0.5' bash " +
                source_path("scripts/occlusion_validation.sh") + " " + dir + "/out one=" + dir +
                "/p.ckpt two=" + dir + "/p.ckpt");
  ASSERT_EQ(r.status, 0) << r.out;
  auto count = [&](const std::string& s) {
    size_t n = 0;
    for (size_t at = r.out.find(s); at != std::string::npos; at = r.out.find(s, at + 1)) ++n;
    return n;
  };
  EXPECT_EQ(count("\n| one | "), 3u) << r.out;  // rate 0 identity, 0.5 identity and last-seen
  EXPECT_EQ(count("\n| two | 0.5 | last-seen | "), 1u) << r.out;
  EXPECT_EQ(count("\n| zero velocity | "), 2u) << r.out;
  // Zero velocity lags RightUpLeg's 0.1 rad per frame: 1.0 rad at 400 ms, 2.5 at 1000 ms.
  EXPECT_NE(r.out.find("| zero velocity | 0 | last-seen | 1.000 / 2.500 |"), std::string::npos)
      << r.out;
  const std::string csv = read_file(dir + "/out/one_r0.5_last-seen/metrics.csv");
  EXPECT_NE(csv.find("wmean,average,400,angle_error_rad_occluded,"), std::string::npos);
  EXPECT_NE(read_file(dir + "/out/one_r0.5_last-seen/metrics.json")
                .find("\"occluded_input\": \"last-seen\""),
            std::string::npos);
  const CliRun usage = run_shell("bash " + source_path("scripts/occlusion_validation.sh"));
  EXPECT_EQ(usage.status, 2) << usage.out;
}

// scripts/occlusion_horizons.py on hand-made metrics: the difference to zero velocity, its
// bootstrap interval (two clips with the same difference: a point interval), the two ratios, and
// a clear refusal of a missing rate.
TEST(CliEvaluate, OcclusionHorizonsTabulatesDifferencesAndRatios) {
  MOTRON_REQUIRE(run_shell("python3 -c pass").status == 0, "python3");
  const std::string dir = scratch_dir("cli_occlusion_horizons");
  std::filesystem::create_directories(dir + "/m_r0.2_identity");
  std::ofstream csv(dir + "/m_r0.2_identity/metrics.csv");
  csv << "method,action,horizon_ms,metric,value,windows\n";
  for (int h : {40, 80, 160, 320, 400, 560, 720, 1000}) {
    const std::string hs = std::to_string(h);
    for (const char* clip : {"average", "c1", "c2"}) {
      csv << "wmean," << clip << "," << hs << ",angle_error_rad_occluded,0.2," << 3 << "\n";
      csv << "wmean," << clip << "," << hs << ",angle_error_rad_visible,0.05,3\n";
      csv << "zero_velocity," << clip << "," << hs << ",angle_error_rad_occluded,0.25,3\n";
      csv << "motron," << clip << "," << hs << ",rotation_std_rad_occluded,0.09,3\n";
      csv << "motron," << clip << "," << hs << ",rotation_std_rad_visible,0.03,3\n";
    }
  }
  csv.close();
  const std::string script = source_path("scripts/occlusion_horizons.py");
  const CliRun r = run_shell("python3 " + script + " " + dir + " m 0.2");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("| 0.2 | Motron minus zero velocity (rad) | -0.050 | -0.050 |"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("| 0.2 | its 95 % interval over clips | [-0.050, -0.050] |"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("| 0.2 | error ratio, occluded / visible | 4.00 |"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("| 0.2 | std ratio, occluded / visible | 3.00 |"), std::string::npos)
      << r.out;
  const CliRun missing = run_shell("python3 " + script + " " + dir + " m 0.4");
  EXPECT_NE(missing.status, 0);
  EXPECT_NE(missing.out.find("m_r0.4_identity"), std::string::npos) << missing.out;
  EXPECT_EQ(missing.out.find("| rate |"), std::string::npos) << missing.out;  // no partial table
  // A metric missing from the last rate: an error naming it, and still no partial table.
  std::filesystem::create_directories(dir + "/m_r0.4_identity");
  std::ofstream(dir + "/m_r0.4_identity/metrics.csv")
      << "method,action,horizon_ms,metric,value,windows\n"
         "wmean,average,40,angle_error_rad_occluded,0.2,3\n";
  const CliRun partial = run_shell("python3 " + script + " " + dir + " m 0.2 0.4");
  EXPECT_NE(partial.status, 0);
  EXPECT_NE(partial.out.find("has no wmean angle_error_rad_occluded at 80 ms"),
            std::string::npos)
      << partial.out;
  EXPECT_EQ(partial.out.find("| rate |"), std::string::npos) << partial.out;
}

// scripts/occluded_input_table.py: run means per (rate, forecaster), "-" where a metric is absent,
// and a clear refusal of a results.csv from another study.
TEST(CliEvaluate, OccludedInputTableAveragesRuns) {
  MOTRON_REQUIRE(run_shell("python3 -c pass").status == 0, "python3");
  const std::string dir = scratch_dir("cli_occluded_input_table");
  std::ofstream(dir + "/results.csv")
      << "run,occlusion.0.rate,forecaster.type,forecaster.occluded_input,metric,horizon_ms,"
         "joint_group,value\n"
         "a,0.5,motron,last-seen,simulated_s,,run,6\n"
         "a,0.5,motron,last-seen,mae_l2,400,all,1\n"
         "b,0.5,motron,last-seen,simulated_s,,run,6\n"
         "b,0.5,motron,last-seen,mae_l2,400,all,3\n"
         "b,0.5,motron,last-seen,joint_angle_error_rad,1000,occluded,0.25\n"
         "c,0.5,zero-velocity,last-seen,simulated_s,,run,6\n"
         "c,0.5,zero-velocity,last-seen,mae_l2,400,all,1.5\n";
  const std::string script = source_path("scripts/occluded_input_table.py");
  const CliRun r = run_shell("python3 " + script + " " + dir);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("| 0.5 | motron (last seen) | 2 | 2.000 / - | - / - | - / - | - / 0.250 |"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("| 0.5 | zero-velocity | 1 | 1.500 / - |"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("| 0.5 | motron (identity) | 0 | - / - |"), std::string::npos) << r.out;
  std::filesystem::create_directories(dir + "/other");
  std::ofstream(dir + "/other/results.csv") << "run,metric,value\nx,y,1\n";
  const CliRun bad = run_shell("python3 " + script + " " + dir + "/other");
  EXPECT_NE(bad.status, 0);
  EXPECT_NE(bad.out.find("not the results of study_occluded_input.yaml"), std::string::npos)
      << bad.out;
}

// scripts/calibration_table.py on hand-written coverage rows: the table's values and calibrated
// references k / (N + 1), the occluded group's rows, the reading's numbers, the reliability-plot
// data, and a refusal of output without samples.
TEST(CliEvaluate, ResultsScriptsCalibrationTableReadsTheCoverageRows) {
  MOTRON_REQUIRE(run_shell("python3 -c pass").status == 0, "python3");
  const std::string dir = scratch_dir("cli_calibration_table");
  const std::vector<int> hs = {80, 160, 320, 400, 560, 720, 880, 1000};
  auto write_run = [&](const std::string& d, bool occluded) {
    std::filesystem::create_directories(d);
    std::ofstream m(d + "/metrics.csv");
    m << "method,action,horizon_ms,metric,value,windows\n";
    for (int h : hs) {
      for (const std::string& g : occluded ? std::vector<std::string>{"_visible", "_occluded"}
                                           : std::vector<std::string>{""}) {
        const double off = g == "_occluded" ? -0.1 : 0.0;
        m << "motron,average," << h << ",coverage_50" << g << "," << 0.6 + off << ",40\n"
          << "motron,average," << h << ",coverage_90" << g << "," << 0.85 + off << ",40\n"
          << "motron,average," << h << ",coverage_99" << g << "," << 0.99 + off << ",40\n"
          << "motron,average," << h << ",coverage_radius_90_mm" << g << "," << h / 10.0 << ",40\n";
      }
      m << "motron,average," << h << ",root_coverage_90,0.5,40\n";
      m << "wmean,average," << h << ",mae_l2,1,40\n";
    }
    std::ofstream(d + "/metrics.json")
        << "{\"protocol\": \"stride:5\", \"samples\": \"100\", \"windows\": \"40\", "
           "\"occlusion_rate\": \""
        << (occluded ? "0.2" : "0") << "\", \"occluded_start\": \"last-visible\", \"rows\": []}";
  };
  write_run(dir + "/clean", false);
  write_run(dir + "/occ", true);
  const std::string script = "python3 " + source_path("scripts/calibration_table.py");
  const CliRun r = run_shell(script + " --sim " + dir + "/clean --sim-occluded " + dir +
                             "/occ --dat " + dir + "/plot");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("| simulator, validation stride:5 (40 windows) | none | movable joints | "
                       "90 % ball (calibrated: 0.891) | 0.850 | 0.850 |"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("| 0.2, identity input | occluded joints | 50 % ball (calibrated: 0.495) | "
                       "0.500 |"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("| root position | 90 % ball (calibrated: 0.891) | 0.500 |"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("| mean 90 % radius (mm) | 8 | 16 | 32 | 40 |"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("the 90 % ball holds 0.750 for the occluded joints against 0.850 for the "
                       "visible ones"),
            std::string::npos)
      << r.out;
  // sqrt(0.891 (1 - 0.891) / 40) = 0.049.
  EXPECT_NE(r.out.find("with 40 windows, about 0.079, 0.049, 0.022"), std::string::npos) << r.out;
  EXPECT_EQ(read_file(dir + "/plot/reliability_sim_occ_occluded.dat"),
            "# level reference 80ms 400ms 1000ms\n0.5 0.495050 0.500000 0.500000 0.500000\n"
            "0.9 0.891089 0.750000 0.750000 0.750000\n0.99 0.980198 0.890000 0.890000 0.890000\n");
  // Output of evaluate without --samples has no coverage rows.
  std::filesystem::create_directories(dir + "/none");
  std::ofstream(dir + "/none/metrics.csv") << "method,action,horizon_ms,metric,value,windows\n"
                                              "wmean,average,80,mae_l2,1,4\n";
  const CliRun bad = run_shell(script + " --h36m " + dir + "/none");
  EXPECT_NE(bad.status, 0);
  EXPECT_NE(bad.out.find("no coverage_90 rows"), std::string::npos) << bad.out;
  EXPECT_EQ(bad.out.find("Traceback"), std::string::npos) << bad.out;
}

// make_results.py's training curve over a run's logs: a resume from an older checkpoint replaces
// the later points, and wall time adds iterations x batch / samples-per-second per line.
TEST(CliEvaluate, TrainingCurveJoinsResumedLogsWithWallTime) {
  MOTRON_REQUIRE(run_shell("python3 -c pass").status == 0, "python3");
  const std::string dir = scratch_dir("cli_training_curve");
  std::ofstream(dir + "/a.log")
      << "train: header\n"
         "iter 50/300  loss 1.5  val -  T' 3  |g| 1  lr 0.001  16.0 samples/s  left 1m\n"
         "iter 100/300  loss 1.0  val -2.0  T' 3  |g| 1  lr 0.001  32.0 samples/s  left 1m\n"
         "iter 150/300  loss 0.5  val -2.0  T' 3  |g| 1  lr 0.001  32.0 samples/s  left 1m\n";
  std::ofstream(dir + "/b.log")
      << "train: header\nresumed x/ckpt_000100.bin at iteration 100\n"
         "iter 150/300  loss 0.25  val -3.0  T' 3  |g| 1  lr 0.001  8.0 samples/s  left 1m\n";
  std::filesystem::create_directories(dir + "/ev");
  const std::string header = "method,action,horizon_ms,metric,value,windows\n";
  std::ofstream(dir + "/ev/metrics.csv") << header;
  const std::string make_results = "python3 " + source_path("scripts/make_results.py");
  // Evaluation output without the averages is refused with a message, not a traceback.
  const CliRun empty =
      run_shell(make_results + " --h36m-256 " + dir + "/ev --out " + dir + "/E.md");
  EXPECT_NE(empty.status, 0);
  EXPECT_NE(empty.out.find("no average W-Mean and zero-velocity MAE-L2"), std::string::npos)
      << empty.out;
  EXPECT_EQ(empty.out.find("Traceback"), std::string::npos) << empty.out;
  {
    std::ofstream m(dir + "/ev/metrics.csv");
    m << header;
    for (int h : {80, 160, 320, 400, 560, 720, 880, 1000})
      m << "wmean,average," << h << ",mae_l2,0.5,8\nzero_velocity,average," << h
        << ",mae_l2,1.0,8\n";
  }
  const CliRun r =
      run_shell("python3 " + source_path("scripts/make_results.py") + " --h36m-256 " + dir +
                "/ev --train-log " + dir + "/a.log " + dir + "/b.log --batch-size 32 --curve-csv " +
                dir + "/c.csv --out " + dir + "/R.md");
  ASSERT_EQ(r.status, 0) << r.out;
  // 50 x 32 / 16 = 100 s, then 50 x 32 / 32 = 50 s; the resumed line adds 50 x 32 / 8 = 200 s.
  EXPECT_EQ(read_file(dir + "/c.csv"),
            "iteration,loss,val_loss,wall_h\n50,1.5,,0.0278\n100,1.0,-2.0,0.0417\n"
            "150,0.25,-3.0,0.0972\n");
  EXPECT_NE(read_file(dir + "/R.md").find("3 points, iteration 50 to 150, 0.1 h of training"),
            std::string::npos)
      << read_file(dir + "/R.md");
}

// numpy's legacy RandomState(seed).randint(low, high) (spec 8 and 12.6), written out here
// independently of motron/eval/windows.h.
struct LegacyRandint {
  std::mt19937 mt;
  explicit LegacyRandint(uint32_t seed) : mt(seed) {}
  int operator()(int low, int high) {
    const uint32_t range = uint32_t(high - low - 1);
    uint32_t mask = range;
    for (int sh = 1; sh < 32; sh <<= 1) mask |= mask >> sh;
    for (;;) {
      const uint32_t v = uint32_t(mt()) & mask;
      if (v <= range) return low + int(v);
    }
  }
};

// MAE-L2 (spec 8) of zero velocity at steps 1..T, summed over windows, from the definition:
// the prediction is the present frame's pose with static joints at the identity, ZYX Euler
// angles, differences wrapped to [-pi, pi), L2 over all 3 x 31 numbers of joints 1..31.
void add_zero_velocity_mae(const Clip& c, int present, int T, std::vector<double>* sum) {
  auto euler = [](const Quatd& q) {
    const double w = q[0], x = q[1], y = q[2], z = q[3];
    return Vec3d(std::atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y)),
                 std::asin(std::clamp(2 * (w * y - x * z), -1.0, 1.0)),
                 std::atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z)));
  };
  auto wrap = [](double a) { return a - 2 * M_PI * std::floor((a + M_PI) / (2 * M_PI)); };
  for (int t = 1; t <= T; ++t) {
    double sq = 0;
    for (int j = 1; j < c.num_joints(); ++j) {
      const Quatd pred = c.skeleton.is_static[j] ? Quatd(1, 0, 0, 0) : c.rotation(present, j);
      const Vec3d d = euler(pred) - euler(c.rotation(present + t, j));
      for (int k = 0; k < 3; ++k) sq += wrap(d[k]) * wrap(d[k]);
    }
    (*sum)[t - 1] += std::sqrt(sq);
  }
}

TEST(CliEvaluate, H36mEightWindowsOnS6) {
  MOTRON_REQUIRE_CLI();
  MOTRON_REQUIRE_SHARED(s6, "h36m/S6");
  const std::string dir = scratch_dir("cli_evaluate_s6");
  const CliRun r =
      run_cli("evaluate --baselines-only --data " + s6 + " --protocol h36m-8 --out " + dir);
  ASSERT_EQ(r.status, 0) << r.out;
  const std::string csv = read_file(dir + "/metrics.csv");
  // 15 actions x 8 windows (S6 stands in for S5, absent here).
  EXPECT_EQ(csv_windows(csv, "zero_velocity,average,80,mae_l2,"), 120) << csv;
  EXPECT_EQ(csv_windows(csv, "zero_velocity,walking,400,mae_l2,"), 8) << csv;

  // Walking recomputed here: its 8 windows drawn as numpy does, on the 25 Hz "_d0" sequences
  // (every other 50 Hz frame from the first), and zero velocity's MAE-L2 from the definition.
  MOTRON_REQUIRE_SHARED(walk1, "h36m/S6/walking_1.txt.gz");
  MOTRON_REQUIRE_SHARED(walk2, "h36m/S6/walking_2.txt.gz");
  std::vector<Clip> d0;
  for (const std::string& path : {walk1, walk2}) {
    const Clip c50 = sim::import_clip(path);
    ASSERT_EQ(c50.fps, 50.0);
    Clip c = c50;
    c.fps = 25;
    c.resize((c50.num_frames() + 1) / 2);
    for (int f = 0; f < c.num_frames(); ++f) {
      c.root_translation[f] = c50.root_translation[2 * f];
      for (int j = 0; j < c.num_joints(); ++j) c.rotation(f, j) = c50.rotation(2 * f, j);
    }
    d0.push_back(c);
  }
  const int T = 25;
  std::vector<double> mae(T, 0.0);
  LegacyRandint randint(1234567890);
  for (int i = 0; i < 4; ++i) {
    for (const Clip& c : d0) {
      const int rr = randint(16, c.num_frames() - 150);
      add_zero_velocity_mae(c, rr + 49, T, &mae);  // the last observed frame is r + 49
    }
  }
  for (int step : {2, 10, 25}) {
    const std::string row = "zero_velocity,walking," + std::to_string(40 * step) + ",mae_l2,";
    EXPECT_NEAR(csv_value(csv, row), mae[step - 1] / 8, 1e-7 * mae[step - 1] / 8) << row;
  }
}

}  // namespace
}  // namespace motron::test
