// The humanoid, replay and demo verbs, run as the user would run them.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <filesystem>

#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "../test_util.h"
#include "render/cli_frames.h"

namespace motron::test {
namespace {

// The number after `key` on its line of the summary.
double field(const std::string& out, const std::string& key) {
  const size_t at = out.find(key);
  if (at == std::string::npos) return -1.0;
  return std::stod(out.substr(at + key.size()));
}

// The verb writes the committed models (reviewed files: bandai.xml is checked against its BVH
// file's offsets by HumanoidModels.CommittedBandaiModelHasTheBvhOffsets), for a named skeleton
// and for a clip's.
TEST(CliHumanoid, WritesTheGeneratedModel) {
  MOTRON_REQUIRE_CLI();
  const std::string dir = scratch_dir("cli_humanoid");
  CliRun r = run_cli("humanoid h36m --out " + dir + "/h36m.xml");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("nq 95"), std::string::npos) << r.out;  // 7 + 4 x 22
  EXPECT_TRUE(read_file(dir + "/h36m.xml") == read_file(source_path("humanoid_models/h36m.xml")));
  r = run_cli("humanoid " + source_path("assets/mocap/dataset-2_walk_normal_001.bvh.gz") +
              " --out " + dir + "/bandai.xml");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("nq 87"), std::string::npos) << r.out;  // 7 + 4 x 20
  EXPECT_TRUE(read_file(dir + "/bandai.xml") ==
              read_file(source_path("humanoid_models/bandai.xml")));
}

TEST(CliReplay, ReplaysAShippedClipOnTheCommittedHumanoid) {
  MOTRON_REQUIRE_CLI();
  const CliRun r =
      run_cli("replay " + source_path("assets/mocap/dataset-2_walk_normal_001.bvh.gz"));
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("humanoid_models/bandai.xml"), std::string::npos) << r.out;
  EXPECT_EQ(field(r.out, "frames:"), 273) << r.out;
  EXPECT_EQ(field(r.out, "fps:"), 30) << r.out;
  EXPECT_NEAR(field(r.out, "duration:"), 9.1, 1e-9) << r.out;
  EXPECT_NEAR(field(r.out, "total mass:"), 61.38, 0.01) << r.out;
  EXPECT_LT(field(r.out, "max FK-vs-MuJoCo deviation:"), 1e-5) << r.out;
  // The real-time factor is the frame period over the replay time per frame (both printed,
  // rounded to 0 and 2 decimals).
  const double us_per_frame = field(r.out, "replay time:");
  ASSERT_GT(us_per_frame, 0.0) << r.out;
  const double rtf = field(r.out, "real-time factor:");
  EXPECT_NEAR(rtf, 1e6 / 30 / us_per_frame, 0.5 + 0.01 * rtf) << r.out;
}

TEST(CliReplay, ExplicitHumanoidOfAnotherSkeletonIsAnError) {
  MOTRON_REQUIRE_CLI();
  const CliRun r =
      run_cli("replay " + source_path("assets/mocap/dataset-2_walk_normal_001.bvh.gz") +
              " --humanoid " + source_path("humanoid_models/h36m.xml"));
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("has no body"), std::string::npos) << r.out;
  EXPECT_EQ(run_cli("replay /no/such/clip.bvh").status, 2);
}

TEST(CliDemo, ReplaysEveryShippedClipAndRendersTheForecast) {
  MOTRON_REQUIRE_CLI();
  MOTRON_REQUIRE(!render::find_ffmpeg().empty(), "ffmpeg (the demo writes an MP4)");
  const std::string out = scratch_dir("cli_demo");
  // A two-run study instead of the default 192 runs (the same code path, minutes less under the
  // sanitizers).
  const CliRun r =
      run_cli("demo --out " + out + " --study " + source_path("tests/data/study_tiny.yaml"));
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("demo: 2 scenario runs"), std::string::npos) << r.out;
  ASSERT_TRUE(std::filesystem::exists(out + "/report.html")) << r.out;
  EXPECT_EQ(read_file(out + "/runs.csv"),
            "run,status,exit,detail,forecaster.type,seed\n"
            "r0000-zero-velocity_1,done,0,,zero-velocity,1\n"
            "r0001-oracle_1,done,0,,oracle,1\n");
  const std::string page = read_file(out + "/report.html");
  EXPECT_NE(page.find("<p>2 of 2 runs finished, 0 failed, 0 missing."), std::string::npos);
  // results.csv: the oracle forecasts the true future, so its error is 0 at every horizon; zero
  // velocity's is not. The page's error table shows each run's 80 ms value (one seed: n = 1).
  std::istringstream results(read_file(out + "/results.csv"));
  std::string line;
  int oracle_rows = 0;
  std::map<std::string, std::string> at_80;
  while (std::getline(results, line)) {
    std::vector<std::string> c;
    std::istringstream l(line);
    for (std::string cell; std::getline(l, cell, ',');) c.push_back(cell);
    if (c.size() != 7 || c[3] != "mae_l2" || c[5] != "all") continue;
    if (c[1] == "oracle") {
      ++oracle_rows;
      EXPECT_EQ(c[6], "0") << line;
    }
    if (c[4] == "80") at_80[c[1]] = c[6];
  }
  EXPECT_GE(oracle_rows, 5);
  ASSERT_EQ(at_80.size(), 2u);
  EXPECT_GT(std::stod(at_80["zero-velocity"]), 0.05);
  for (const auto& [type, label] : std::map<std::string, std::string>{
           {"zero-velocity", "zero velocity"}, {"oracle", "oracle (true future)"}}) {
    char cell[64];
    std::snprintf(cell, sizeof(cell), "%g", std::stod(at_80[type]));
    const std::string want = "<tr><td>" + label + "</td><td>80</td><td>1</td><td>" + cell + "</td>";
    EXPECT_NE(page.find(want), std::string::npos) << want;
  }
  // The forecast stage renders the clip the shipped model was trained for (the set-2 walk) and
  // skips the two 26-joint set-1 clips.
  EXPECT_NE(r.out.find("forecast video (3 clips)"), std::string::npos) << r.out;
  const std::string video = out + "/dataset-2_walk_normal_001/forecast.mp4";
  const std::string sheet = out + "/dataset-2_walk_normal_001/contact_sheet.png";
  ASSERT_TRUE(std::filesystem::exists(video)) << r.out;
  ASSERT_TRUE(std::filesystem::exists(sheet)) << r.out;
  EXPECT_EQ(r.out.find("skip dataset-2_walk"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("kinematic replay (3 clips)"), std::string::npos) << r.out;
  size_t clips = 0;
  for (size_t at = r.out.find("clip:"); at != std::string::npos; at = r.out.find("clip:", at + 1))
    ++clips;
  EXPECT_EQ(clips, 3u) << r.out;
  EXPECT_NE(r.out.find("humanoid_models/bandai_end_sites.xml"), std::string::npos) << r.out;

  // Frame 100 of the video (4 s at 25 fps) against the same instant rendered without a
  // forecast: the same scene and human (most pixels agree up to the codec's error), plus the
  // model's ghosts (many pixels outside the overlay text change).
  const render::Image frame = decode_video_frame(video, 100, out + "/frame100.png");
  ASSERT_EQ(frame.width, 640);
  ASSERT_EQ(frame.height, 480);
  const CliRun plain =
      run_cli("render --clip " + source_path("assets/mocap/dataset-2_walk_normal_001.bvh.gz") +
              " --out " + out + "/plain --from-ms 4000 --to-ms 4000");
  ASSERT_EQ(plain.status, 0) << plain.out;
  const render::Image ref = render::read_png(out + "/plain/frame_00000.png");
  // 2 horizons x 5 modes listed in the overlay.
  const GhostedVsPlain c = compare_ghosted_with_plain(frame, ref, 10, 40, 60);
  std::printf("demo frame 100 vs plain: %ld of %ld pixels agree, %ld changed\n", c.same, c.compared,
              c.changed);
  EXPECT_GT(c.same, 0.75 * c.compared);
  EXPECT_GT(c.changed, 3000);
  // The contact sheet holds 12 half-size frames (4 columns, 3 rows, 4-pixel gaps).
  const render::Image s = render::read_png(sheet);
  EXPECT_EQ(s.width, 4 * 320 + 5 * 4);
  EXPECT_EQ(s.height, 3 * 240 + 4 * 4);
}

}  // namespace
}  // namespace motron::test
