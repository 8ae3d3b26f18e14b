// `motron-sim render` end to end on a shipped demo clip: PNG frames, contact sheet and MP4.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "cli_frames.h"
#include "motron/render/image.h"
#include "motron/render/video_writer.h"
#include "render_test_env.h"
#include "test_util.h"

namespace motron::render {
namespace {

namespace fs = std::filesystem;

int run(const std::string& args) {
  const std::string cmd = test::cli_path() + " render " + args + " > /dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string frame_name(int i) {
  char name[32];
  std::snprintf(name, sizeof(name), "/frame_%05d.png", i);
  return name;
}

TEST(RenderCli, BaselineGhostsToPngVideoAndSheet) {
  MOTRON_REQUIRE_CLI();
  const std::string dir = test::scratch_dir("render_cli");
  const std::string clip = test::source_path("assets/mocap/dataset-2_walk_normal_001.bvh.gz");
  const bool video = !find_ffmpeg().empty();
  const std::string range = " --from-ms 500 --to-ms 900 --width 640 --height 480";
  ASSERT_EQ(run("--clip " + clip + " --baseline --out " + dir + range + " --horizons-ms 400" +
                (video ? " --video " + dir + "/walk.mp4" : std::string())),
            0);
  // The same frames without a forecast.
  ASSERT_EQ(run("--clip " + clip + " --out " + dir + "/plain" + range), 0);
  // 500..900 ms at 25 fps: 11 frames.
  std::vector<Image> frames;
  for (int i = 0; i < 11; ++i) {
    frames.push_back(read_png(dir + frame_name(i)));
    EXPECT_EQ(frames.back().width, 640);
    EXPECT_EQ(frames.back().height, 480);
  }
  EXPECT_FALSE(fs::exists(dir + "/frame_00011.png"));
  // Each frame is the plain replay of the same instant plus the two baseline ghosts: outside
  // the overlay text (2 mode lines) the images agree except where the ghosts are.
  for (int i : {0, 5, 10}) {
    const test::GhostedVsPlain c = test::compare_ghosted_with_plain(
        frames[i], read_png(dir + "/plain" + frame_name(i)), 2, 0, 30);
    std::printf("frame %d vs plain: %ld of %ld pixels equal, %ld changed\n", i, c.same, c.compared,
                c.changed);
    EXPECT_GT(c.same, 0.8 * c.compared) << "frame " << i;
    EXPECT_GT(c.changed, 2000) << "frame " << i;
  }
  const Image sheet = read_png(dir + "/contact_sheet.png");
  EXPECT_EQ(sheet.width, 4 * 320 + 5 * 4);   // 4 columns of half-size frames
  EXPECT_EQ(sheet.height, 3 * 240 + 4 * 4);  // 11 frames: 3 rows
  // Its first cell is frame 0 shrunk by 2 (box filter), after the 4-pixel border.
  double cell_diff = 0;
  for (int y = 0; y < 240; ++y)
    for (int x = 0; x < 320; ++x)
      for (int c = 0; c < 3; ++c) {
        int sum = 0;
        for (int dy = 0; dy < 2; ++dy)
          for (int dx = 0; dx < 2; ++dx) sum += frames[0].pixel(2 * x + dx, 2 * y + dy)[c];
        cell_diff += std::abs(sheet.pixel(4 + x, 4 + y)[c] - sum / 4.0);
      }
  EXPECT_LT(cell_diff / (320 * 240 * 3), 1.0);

  MOTRON_REQUIRE(video, "ffmpeg (on PATH or $MOTRON_FFMPEG) for --video");
  // The video's frame 5 is PNG frame 5 up to the H.264 error.
  const Image decoded = test::decode_video_frame(dir + "/walk.mp4", 5, dir + "/decoded5.png");
  ASSERT_EQ(decoded.width, 640);
  ASSERT_EQ(decoded.height, 480);
  const ImageDiff d = compare_images(decoded, frames[5], 40);
  std::printf("video frame 5 vs PNG: mean difference %.2f, %.4f of pixels off by > 40\n",
              d.mean_abs_diff, d.fraction_differing);
  EXPECT_LT(d.mean_abs_diff, 3.0);
  EXPECT_LT(d.fraction_differing, 0.03);  // edges (measured: 1.5 levels, 0.9 %)
}

TEST(RenderCli, BadArgumentsExitWithTwo) {
  MOTRON_REQUIRE_CLI();
  const std::string dir = test::scratch_dir("render_cli_bad");
  const std::string clip = test::source_path("assets/mocap/dataset-2_walk_normal_001.bvh.gz");
  // Each refusal names what is wrong, and nothing is rendered.
  const std::pair<std::string, std::string> cases[] = {
      {"--clip " + dir + "/missing.bvh --out " + dir,
       "error: " + dir + "/missing.bvh: cannot open file"},
      {"--clip " + clip + " --out " + dir + " --camera nowhere --to-ms 40",
       "error: the model has no camera named 'nowhere'"},
      {"--clip " + clip + " --out " + dir + " --video " + dir + "/x.mp4 --width 321",
       "video frame size must be positive and even (yuv420p), got 321x480"}};
  for (const auto& [args, message] : cases) {
    const test::CliRun r = test::run_cli("render " + args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.out;
    EXPECT_NE(r.out.find(message), std::string::npos) << args << "\n" << r.out;
  }
  EXPECT_FALSE(std::filesystem::exists(dir + frame_name(0)));
  EXPECT_FALSE(std::filesystem::exists(dir + "/x.mp4"));
}

// Pixels below the overlay's top block (whose label line may run past in_overlay's left
// block) and outside the legend, where `a` and `b` differ by more than 30 in a channel.
std::vector<bool> differing_pixels(const Image& a, const Image& b) {
  std::vector<bool> d(size_t(a.width) * a.height, false);
  for (int y = 120; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      if (test::in_overlay(x, y, a.width, a.height, 1)) continue;
      int m = 0;
      for (int c = 0; c < 3; ++c) m = std::max(m, std::abs(a.pixel(x, y)[c] - b.pixel(x, y)[c]));
      d[size_t(y) * a.width + x] = m > 30;
    }
  return d;
}

long count(const std::vector<bool>& v) {
  return long(std::count(v.begin(), v.end(), true));
}

// --occlude-joints: the left leg hidden over the whole 2 s history of the shipped model. Fed
// the identity or the value last seen, Motron forecasts other poses (the red markers on the
// human are the same in both, so what differs is the forecast), and the sampled poses are the
// occluded forecast's: the dots (a render with --samples against one without) move too.
TEST(RenderCli, OccludedJointsChangeTheForecastAndItsSamples) {
  MOTRON_REQUIRE_CLI();
  const std::string dir = test::scratch_dir("render_cli_occluded");
  const std::string common =
      " --clip " + test::source_path("assets/mocap/dataset-2_walk_normal_001.bvh.gz") +
      " --checkpoint " + test::source_path("models/motron_sim_bandai.ckpt") +
      " --from-ms 3000 --to-ms 3000 --width 640 --height 480 --horizons-ms 400 --seed 1";
  const std::string leg = " --occlude-joints UpperLeg_L,LowerLeg_L";
  auto render = [&](const std::string& name, const std::string& extra) {
    EXPECT_EQ(run(common + extra + " --out " + dir + "/" + name), 0) << name;
    return read_png(dir + "/" + name + frame_name(0));
  };
  const Image seen = render("seen", " --samples 30");
  const Image identity = render("identity", leg + " --samples 30");
  const Image identity_plain = render("identity_plain", leg);
  const Image last_seen = render("last_seen", leg + " --occluded-input last-seen --samples 30");
  const Image last_seen_plain = render("last_seen_plain", leg + " --occluded-input last-seen");
  ASSERT_EQ(identity.width, 640);
  const long occluded_vs_seen = count(differing_pixels(identity, seen));
  const long identity_vs_last_seen = count(differing_pixels(identity, last_seen));
  const std::vector<bool> dots_identity = differing_pixels(identity, identity_plain);
  const std::vector<bool> dots_last_seen = differing_pixels(last_seen, last_seen_plain);
  long dots_moved = 0;
  for (size_t i = 0; i < dots_identity.size(); ++i)
    dots_moved += dots_identity[i] != dots_last_seen[i];
  std::printf(
      "changed pixels: occluded vs seen %ld, identity vs last-seen input %ld; sample dots "
      "%ld and %ld, %ld of them in one picture only\n",
      occluded_vs_seen, identity_vs_last_seen, count(dots_identity), count(dots_last_seen),
      dots_moved);
  EXPECT_GT(occluded_vs_seen, 500);
  EXPECT_GT(identity_vs_last_seen, 500);
  EXPECT_GT(count(dots_identity), 100);
  EXPECT_GT(dots_moved, 100);
}

TEST(RenderCli, UnknownOccludedJointIsNamed) {
  MOTRON_REQUIRE_CLI();
  const std::string dir = test::scratch_dir("render_cli_bad_joint");
  const test::CliRun r = test::run_cli(
      "render --clip " + test::source_path("assets/mocap/dataset-2_walk_normal_001.bvh.gz") +
      " --baseline --to-ms 40 --occlude-joints UpperLeg_L,Knee_X --out " + dir);
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("render: --occlude-joints: 'Knee_X' is not a dynamic joint of skeleton "
                       "'bandai'"),
            std::string::npos)
      << r.out;
  EXPECT_FALSE(fs::exists(dir + frame_name(0)));
}

}  // namespace
}  // namespace motron::render
