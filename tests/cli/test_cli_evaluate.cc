// The evaluate and forecast verbs, run as the user would run them.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "../test_util.h"
#include "motron/clip_io.h"
#include "motron/model/checkpoint.h"
#include "motron/model/model_setup.h"
#include "motron/model/network.h"

namespace motron::test {
namespace {

// The value of the metrics.csv row that starts with `prefix` ("method,action,ms,metric,").
double csv_value(const std::string& csv, const std::string& prefix) {
  const size_t at = csv.find("\n" + prefix);
  if (at == std::string::npos) return -1e9;
  return std::stod(csv.substr(at + 1 + prefix.size()));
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

TEST(CliEvaluate, BaselinesOnAWindowsCsv) {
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

TEST(CliEvaluate, MalformedCsvNamesFileAndLine) {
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
  for (const char* row : {"wmean,spin,40,mae_l2,", "mlmode,spin,200,mpjpe_mm,",
                          "bo3,spin,80,mae_l2,", "bo5,average,200,mae_l2,", "motron,spin,40,nll,",
                          "motron,spin,200,kde_nll,", "motron,spin,120,apd,", "motron,spin,40,ade,",
                          "motron,spin,200,fde,", "zero_velocity,spin,40,mae_l2,"})
    EXPECT_GT(csv_value(csv, row), -1e8) << row;
  // 60 frames, windows of 6 + 5 at starts 0, 10, ..., 40: five windows.
  EXPECT_NE(csv.find("wmean,average,40,mae_l2,"), std::string::npos);
  EXPECT_NE(csv.find(",5\n"), std::string::npos);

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

TEST(CliEvaluate, H36mEightWindowsOnS6) {
  MOTRON_REQUIRE_SHARED(s6, "h36m/S6");
  const std::string dir = scratch_dir("cli_evaluate_s6");
  const CliRun r =
      run_cli("evaluate --baselines-only --data " + s6 + " --protocol h36m-8 --out " + dir);
  ASSERT_EQ(r.status, 0) << r.out;
  const std::string csv = read_file(dir + "/metrics.csv");
  // 15 actions x 8 windows; values measured with this code (S6 stands in for S5, absent here).
  EXPECT_NE(csv.find("zero_velocity,average,80,mae_l2,0.345424139,120\n"), std::string::npos);
  EXPECT_NEAR(csv_value(csv, "zero_velocity,walking,400,mae_l2,"), 1.37921704, 1e-6);
  EXPECT_NEAR(csv_value(csv, "constant_velocity,average,1000,mpjpe_mm,"), 253.491298, 1e-4);
}

}  // namespace
}  // namespace motron::test
