// PNG, contact sheets, the video pipe and the opacity mapping (no OpenGL needed).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "motron/error.h"
#include "motron/render/forecast_adapter.h"
#include "motron/render/forecast_frame.h"
#include "motron/render/image.h"
#include "motron/render/video_writer.h"
#include "render_test_env.h"
#include "test_util.h"

namespace motron::render {
namespace {

namespace fs = std::filesystem;

Image gradient(int w, int h) {
  Image img(w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      uint8_t* p = img.pixel(x, y);
      p[0] = uint8_t(x * 255 / std::max(1, w - 1));
      p[1] = uint8_t(y * 255 / std::max(1, h - 1));
      p[2] = uint8_t((x + y) & 255);
    }
  }
  return img;
}

TEST(RenderIo, PngRoundTripIsExactAndAtomic) {
  const std::string dir = test::scratch_dir("render_png");
  const Image img = gradient(37, 21);
  write_png(dir + "/a.png", img);
  const Image back = read_png(dir + "/a.png");
  EXPECT_EQ(back.width, 37);
  EXPECT_EQ(back.height, 21);
  EXPECT_EQ(back.rgb, img.rgb);
  // Only the final file is left: the temporary was renamed.
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 1);
  EXPECT_THROW(read_png(dir + "/missing.png"), Error);
  EXPECT_THROW(write_png(dir + "/no/such/dir/a.png", img), Error);
}

TEST(RenderIo, CompareImages) {
  Image a = gradient(10, 10), b = a;
  ImageDiff d = compare_images(a, b, 0);
  EXPECT_EQ(d.mean_abs_diff, 0);
  EXPECT_EQ(d.fraction_differing, 0);
  b.pixel(3, 4)[1] = uint8_t(b.pixel(3, 4)[1] + 30);
  d = compare_images(a, b, 10);
  EXPECT_NEAR(d.mean_abs_diff, 30.0 / 300, 1e-12);
  EXPECT_NEAR(d.fraction_differing, 0.01, 1e-12);
  EXPECT_EQ(d.max_abs_diff, 30);
  EXPECT_EQ(compare_images(a, b, 30).fraction_differing, 0);
  EXPECT_THROW(compare_images(a, gradient(10, 11), 0), Error);
}

TEST(RenderIo, ContactSheetLayout) {
  std::vector<Image> frames;
  for (int i = 0; i < 5; ++i) frames.emplace_back(8, 6, uint8_t(40 * i));
  const Image sheet = contact_sheet(frames, 3, 2, 1, 255);
  // 3 columns of 4 px + 4 gaps; 2 rows of 3 px + 3 gaps.
  EXPECT_EQ(sheet.width, 3 * 4 + 4);
  EXPECT_EQ(sheet.height, 2 * 3 + 3);
  EXPECT_EQ(sheet.pixel(0, 0)[0], 255);              // gap
  EXPECT_EQ(sheet.pixel(1, 1)[0], 0);                // frame 0
  EXPECT_EQ(sheet.pixel(1 + 2 * 5, 1)[0], 80);       // frame 2, top right
  EXPECT_EQ(sheet.pixel(1 + 5, 1 + 4)[0], 160);      // frame 4, second row
  EXPECT_EQ(sheet.pixel(1 + 2 * 5, 1 + 4)[0], 255);  // empty cell stays background
  // Box filter: a 2x2 checker averages to mid grey.
  Image checker(2, 2);
  checker.pixel(0, 0)[0] = checker.pixel(1, 1)[0] = 200;
  EXPECT_EQ(contact_sheet({checker}, 1, 2, 0).pixel(0, 0)[0], 100);
  EXPECT_THROW(contact_sheet({}, 2), Error);
  EXPECT_THROW(contact_sheet({Image(4, 4), Image(4, 2)}, 2), Error);
}

TEST(RenderIo, OpacityMapping) {
  // Relative to the likeliest mode, capped.
  EXPECT_DOUBLE_EQ(visible_opacity(0.6, 0.1, 0.6, OpacityMapping::kRelativeToMax, 0.8), 0.8);
  EXPECT_DOUBLE_EQ(visible_opacity(0.3, 0.1, 0.6, OpacityMapping::kRelativeToMax, 0.8), 0.4);
  EXPECT_DOUBLE_EQ(visible_opacity(0.3, 0.1, 0.6, OpacityMapping::kAbsolute, 0.8), 0.24);
  // Spec 5.6: min -> floor 0.15, max -> 1 (times the cap).
  EXPECT_DOUBLE_EQ(visible_opacity(0.1, 0.1, 0.6, OpacityMapping::kSpecFigure, 1.0), 0.15 * 0.95);
  EXPECT_DOUBLE_EQ(visible_opacity(0.6, 0.1, 0.6, OpacityMapping::kSpecFigure, 0.9), 0.9);
  for (auto m :
       {OpacityMapping::kRelativeToMax, OpacityMapping::kAbsolute, OpacityMapping::kSpecFigure}) {
    EXPECT_EQ(visible_opacity(0.0, 0.0, 0.6, m, 0.8), 0.0);   // probability 0 is invisible
    EXPECT_LE(visible_opacity(1.0, 0.0, 1.0, m, 5.0), 0.95);  // never opaque
  }
  // Drawn twice by MuJoCo 2.2.2: 1 - (1 - a)^2 must give back the opacity, below 0.995 alpha.
  for (double o : {0.05, 0.3, 0.5, 0.8, 0.95}) {
    const double a = geom_alpha_for_opacity(o);
    EXPECT_NEAR(1 - (1 - a) * (1 - a), o, 1e-12);
    EXPECT_LT(a, 0.995);
  }
  EXPECT_NE(mode_colour(0), mode_colour(1));
  EXPECT_EQ(mode_colour(0), mode_colour(10));
}

TEST(RenderIo, VideoWriterMakesMp4) {
  MOTRON_REQUIRE(!find_ffmpeg().empty(), "ffmpeg (on PATH or $MOTRON_FFMPEG)");
  const std::string dir = test::scratch_dir("render_video");
  const std::string path = dir + "/v.mp4";
  {
    VideoWriter v(path, 64, 48, 25);
    for (int i = 0; i < 10; ++i) {
      Image f = gradient(64, 48);
      f.pixel(i, i)[0] = 255;
      v.write(f);
    }
    EXPECT_FALSE(fs::exists(path));  // appears only when complete
    v.close();
    EXPECT_EQ(v.frames_written(), 10);
  }
  ASSERT_TRUE(fs::exists(path));
  std::ifstream in(path, std::ios::binary);
  char head[12] = {0};
  in.read(head, 12);
  EXPECT_EQ(std::string(head + 4, 4), "ftyp");  // an MP4 container
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 1);  // no temporary or log left behind
  EXPECT_THROW(VideoWriter(dir + "/odd.mp4", 63, 48, 25), Error);
  VideoWriter v2(dir + "/w.mp4", 64, 48, 25);
  EXPECT_THROW(v2.write(Image(32, 32)), Error);
}

TEST(RenderIo, MissingFfmpegIsAClearError) {
  const char* old = std::getenv("MOTRON_FFMPEG");
  const std::string saved = old ? old : "";
  setenv("MOTRON_FFMPEG", "/nonexistent/ffmpeg", 1);
  try {
    VideoWriter v(test::scratch_dir("render_noffmpeg") + "/x.mp4", 64, 48, 25);
    ADD_FAILURE() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("ffmpeg"), std::string::npos) << e.what();
  }
  if (old) {
    setenv("MOTRON_FFMPEG", saved.c_str(), 1);
  } else {
    unsetenv("MOTRON_FFMPEG");
  }
}

}  // namespace
}  // namespace motron::render

namespace motron::render {
namespace {

Clip line_clip() {
  // Two joints; the root walks along +x at 1 m/s and the child turns about z at 1 rad/s.
  Clip c;
  c.skeleton.name = "line";
  c.skeleton.joints = {"root", "tip"};
  c.skeleton.parents = {-1, 0};
  c.skeleton.offsets = {Vec3d::Zero(), Vec3d(0, 0, 0.5)};
  c.skeleton.is_static = {false, false};
  c.skeleton.mirror = {0, 1};
  c.fps = 50;
  c.source = "line";
  c.resize(101);
  for (int f = 0; f <= 100; ++f) {
    c.root_translation[f] = Vec3d(f / 50.0, 0, 1);
    c.rotation(f, 1) = quat_axis_angle<double>(Vec3d(0, 0, 1), f / 50.0);
  }
  return c;
}

TEST(RenderForecastAdapter, ClipPoseInterpolates) {
  const Clip c = line_clip();
  const Pose p = clip_pose_at(c, 0.51);  // between frames 25 and 26
  EXPECT_NEAR(p.root_translation.x(), 0.51, 1e-12);
  EXPECT_NEAR(quat_log(p.local[1]).z(), 0.51, 1e-9);
  EXPECT_NEAR(clip_pose_at(c, 99).root_translation.x(), 2.0, 1e-12);  // clamped to the end
  const PoseSequence h = history_at(c, 1.0, 3, 25);
  ASSERT_EQ(h.frames(), 3);
  EXPECT_NEAR(h.root_translation[0].x(), 0.92, 1e-12);
  EXPECT_NEAR(h.root_translation[2].x(), 1.0, 1e-12);
}

TEST(RenderForecastAdapter, BaselineModesAtEachHorizon) {
  const Clip c = line_clip();
  const StandInMixtureForecaster fc;
  ForecastRequest req;
  req.horizons_s = {0.5, 0.3};
  req.model_fps = 25;
  const ForecastFrame f = forecast_frame(fc, c, 1.0, req);
  EXPECT_EQ(f.frame, 50);
  ASSERT_EQ(f.horizons.size(), 2u);
  EXPECT_NEAR(f.horizons[0].horizon_s, 0.52, 1e-12);  // 12.5 steps round to 13
  EXPECT_NEAR(f.horizons[1].horizon_s, 0.32, 1e-12);  // 7.5 -> 8
  const HorizonGhosts& h = f.horizons[0];
  ASSERT_EQ(h.modes.size(), 2u);
  EXPECT_DOUBLE_EQ(h.modes[0].probability, 0.6);
  EXPECT_DOUBLE_EQ(h.modes[1].probability, 0.4);
  // Constant velocity: 1 m/s and 1 rad/s carried on for 0.52 s; half velocity: half of it.
  EXPECT_NEAR(h.modes[0].pose.root_translation.x(), 1.52, 1e-9);
  EXPECT_NEAR(quat_log(h.modes[0].pose.local[1]).z(), 1.52, 1e-6);
  EXPECT_NEAR(h.modes[1].pose.root_translation.x(), 1.26, 1e-9);
  EXPECT_NEAR(quat_log(h.modes[1].pose.local[1]).z(), 1.26, 1e-6);
  EXPECT_TRUE(h.samples.empty());  // no distribution to sample from
}

}  // namespace
}  // namespace motron::render
