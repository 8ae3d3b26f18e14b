// The humanoid, replay and demo verbs, run as the user would run them.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <filesystem>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "../test_util.h"
#include "motron/sim/mjcf_humanoid.h"
#include "render/cli_frames.h"

namespace motron::test {
namespace {

// The number after `key` on its line of the summary.
double field(const std::string& out, const std::string& key) {
  const size_t at = out.find(key);
  if (at == std::string::npos) return -1.0;
  return std::stod(out.substr(at + key.size()));
}

// The verb writes the generator's model of the named skeleton (whether the committed file is
// up to date is HumanoidModels.CommittedH36mModelIsUpToDate's business).
TEST(CliHumanoid, WritesTheGeneratedModel) {
  MOTRON_REQUIRE_CLI();
  const std::string path = scratch_dir("cli_humanoid") + "/h36m.xml";
  const CliRun r = run_cli("humanoid h36m --out " + path);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("nq 95"), std::string::npos) << r.out;
  EXPECT_EQ(read_file(path), sim::humanoid_mjcf(h36m_skeleton()));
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
  EXPECT_TRUE(std::filesystem::exists(out + "/report.html")) << r.out;
  EXPECT_NE(read_file(out + "/results.csv").find(",oracle,1,mae_l2,80,all,"), std::string::npos);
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
