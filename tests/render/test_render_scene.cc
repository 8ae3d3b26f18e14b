// Off-screen rendering of the stick humanoid with forecast ghosts (OSMesa, llvmpipe).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "motron/error.h"
#include "motron/kinematics.h"
#include "motron/render/renderer.h"
#include "motron/sim/mujoco_util.h"
#include "render_test_env.h"
#include "render_test_util.h"

namespace motron::render {
namespace {

using test::stick_pose;

struct Scene {
  sim::ModelPtr model;
  sim::DataPtr data;
  std::unique_ptr<HumanoidBinding> binding;
  Scene() {
    model = sim::load_model_file(test::stick_model_path());
    data.reset(mj_makeData(model.get()));
    binding = std::make_unique<HumanoidBinding>(model.get(), test::stick_skeleton());
    binding->apply(stick_pose(), data.get());
  }
};

RenderOptions fixed_camera_options(Preset preset, bool overlay = false) {
  RenderOptions o;
  o.preset = preset;
  o.overlay = overlay;
  o.camera.kind = CameraSpec::Kind::kFixed;
  o.camera.lookat = Vec3d(0.3, 0.6, 0.8);
  o.camera.distance = 5.0;
  o.camera.azimuth = 150;
  o.camera.elevation = -12;
  return o;
}

// Where the images of the last run are kept for a person to look at.
std::string keep(const Image& img, const std::string& name) {
  const std::string dir = std::string(MOTRON_BINARY_DIR) + "/test_scratch/render_images";
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/" + name + ".png";
  write_png(path, img);
  return path;
}

ForecastFrame three_mode_forecast() {
  ForecastFrame f;
  f.time_s = 1.25;
  f.frame = 50;
  f.label = "test forecast";
  HorizonGhosts h;
  h.horizon_s = 0.5;
  const double probs[3] = {0.6, 0.3, 0.1};
  for (int k = 0; k < 3; ++k) {
    ModeGhost g;
    g.pose = stick_pose(1.0 + k, Vec3d(0.4, 0.5 + 0.55 * k, 0.95));
    g.probability = probs[k];
    h.modes.push_back(g);
  }
  f.horizons.push_back(h);
  f.occluded_joints = {4};  // l_elbow
  return f;
}

// Golden images: llvmpipe is deterministic on one machine (same Mesa, same CPU features), so
// the reference matches byte for byte here. The tolerance allows another Mesa/LLVM build or
// CPU vector width to round colours and rasterise edges slightly differently: mean absolute
// difference <= 1.0 level (of 255) and at most 1% of pixels differing by more than 24 levels,
// while a missing limb, ghost or a wrong colour changes several percent of the pixels.
void expect_matches_golden(const Image& img, const std::string& name) {
  const std::string golden = test::source_path("tests/data/render/" + name + ".png");
  const std::string kept = keep(img, name);
  if (std::getenv("MOTRON_UPDATE_GOLDEN")) {
    write_png(golden, img);
    // Rewriting is no test: under CI this fails, so a stray variable cannot turn it green.
    MOTRON_SKIP_OR_FAIL("golden image rewritten (MOTRON_UPDATE_GOLDEN): " << golden);
  }
  const Image ref = read_png(golden);
  const ImageDiff d = compare_images(img, ref, 24);
  EXPECT_LE(d.mean_abs_diff, 1.0) << kept << " vs " << golden;
  EXPECT_LE(d.fraction_differing, 0.01) << kept << " vs " << golden;
}

// A skip or failure inside the helper returns from the helper only: end the test there too, so
// that nothing after it runs against a golden image the helper has just rewritten.
#define EXPECT_MATCHES_GOLDEN(img, name)                                            \
  do {                                                                              \
    expect_matches_golden(img, name);                                               \
    if (::testing::Test::IsSkipped() || ::testing::Test::HasFatalFailure()) return; \
  } while (0)

// Pixels whose colour differs from `base` by more than `threshold` in any channel.
int differing_pixels(const Image& a, const Image& base, int threshold,
                     std::vector<bool>* mask = nullptr) {
  int n = 0;
  if (mask) mask->assign(size_t(a.width) * a.height, false);
  for (int y = 0; y < a.height; ++y) {
    for (int x = 0; x < a.width; ++x) {
      const uint8_t *p = a.pixel(x, y), *q = base.pixel(x, y);
      bool diff = false;
      for (int c = 0; c < 3; ++c) diff |= std::abs(int(p[c]) - int(q[c])) > threshold;
      if (diff) {
        ++n;
        if (mask) (*mask)[size_t(y) * a.width + x] = true;
      }
    }
  }
  return n;
}

TEST(RenderScene, GoldenReplayQuality) {
  Scene s;
  ForecastRenderer r(s.model.get(), *s.binding, fixed_camera_options(Preset::kQuality));
  const Image img = r.render(s.data.get());
  ASSERT_EQ(img.width, 640);
  ASSERT_EQ(img.height, 480);
  EXPECT_MATCHES_GOLDEN(img, "golden_replay_quality");
}

TEST(RenderScene, GoldenGhostsFastWithOverlay) {
  Scene s;
  ForecastRenderer r(s.model.get(), *s.binding, fixed_camera_options(Preset::kFast, true));
  const ForecastFrame f = three_mode_forecast();
  const Image img = r.render(s.data.get(), &f);
  EXPECT_GT(r.last_ghost_geoms(), 0);
  EXPECT_MATCHES_GOLDEN(img, "golden_ghosts_fast");

  // The golden came from this code and its tolerance would let the p = 0.1 ghost vanish, so
  // check every ghost on its own. The same frame with every probability 0 (no ghost geoms; the
  // overlay still lists the modes) is the background.
  ForecastFrame none = f;
  for (ModeGhost& g : none.horizons[0].modes) g.probability = 0;
  const Image background = r.render(s.data.get(), &none);
  // Where the overlay text can differ (p=0.60 vs p=0.00): what changes when it is switched off.
  ForecastRenderer bare(s.model.get(), *s.binding, fixed_camera_options(Preset::kFast, false));
  bare.render(s.data.get(), &none);  // the sanitizer build's first frame differs: discard it
  std::vector<bool> text;
  differing_pixels(background, bare.render(s.data.get(), &none), 0, &text);
  // Ghost k's own mask: the pixels it changes when it is drawn alone (the others at p = 0), in
  // its own colour at the full opacity of the likeliest mode (0.8, relative mapping).
  const size_t P = size_t(img.width) * img.height;
  std::vector<std::vector<bool>> masks(3);
  std::vector<Image> alone(3);
  const Image bare_background = bare.render(s.data.get(), &none);
  for (int k = 0; k < 3; ++k) {
    ForecastFrame one = none;
    one.horizons[0].modes[k].probability = f.horizons[0].modes[k].probability;
    alone[k] = bare.render(s.data.get(), &one);
    differing_pixels(alone[k], bare_background, 10, &masks[k]);
  }
  auto change = [](const Image& a, const Image& b, size_t i) {
    int d = 0;
    for (int c = 0; c < 3; ++c) d += std::abs(int(a.rgb[3 * i + c]) - int(b.rgb[3 * i + c]));
    return d;
  };
  for (int k = 0; k < 3; ++k) {
    const double p = f.horizons[0].modes[k].probability;
    // Pixels of this ghost alone: not another ghost's, not near the overlay text.
    int own = 0, changed = 0;
    double in_image = 0, in_alone = 0;
    for (size_t i = 0; i < P; ++i) {
      if (!masks[k][i] || text[i] || masks[(k + 1) % 3][i] || masks[(k + 2) % 3][i]) continue;
      ++own;
      const int d = change(img, background, i);
      changed += d > 6;
      in_image += d;
      in_alone += change(alone[k], bare_background, i);
    }
    ASSERT_GT(own, 300) << "ghost " << k << " covers too few pixels of its own";
    // Every ghost shows in the golden-test image, the p = 0.1 one too ...
    EXPECT_GT(changed, 0.8 * own) << "ghost " << k << " (p = " << p << "): only " << changed
                                  << " of its " << own << " pixels changed";
    // ... with the weight of its probability: opacity 0.8 p / max p against 0.8 alone (the
    // blend is linear in opacity; a ghost's overlapping capsules blend twice, hence 0.1).
    EXPECT_NEAR(in_image / in_alone, p / 0.6, 0.1) << "ghost " << k << " (p = " << p << ")";
  }
}

TEST(RenderScene, HumanIsDrawnInTheMiddle) {
  Scene s;
  RenderOptions o = fixed_camera_options(Preset::kFast);
  o.camera.lookat = Vec3d(0, 0, 0.9);
  ForecastRenderer r(s.model.get(), *s.binding, o);
  const Image with = r.render(s.data.get());
  // Move the human far away: what changes is the human.
  s.binding->apply(stick_pose(0, Vec3d(50, 50, 0.95)), s.data.get());
  const Image without = r.render(s.data.get());
  std::vector<bool> mask;
  const int n = differing_pixels(with, without, 30, &mask);
  EXPECT_GT(n, 640 * 480 / 100);  // a person 1.8 m tall at 5 m covers several % of the frame
  // ... and it is around the image centre, upright (taller than wide).
  int xmin = 640, xmax = 0, ymin = 480, ymax = 0;
  for (int y = 0; y < 480; ++y) {
    for (int x = 0; x < 640; ++x) {
      if (!mask[size_t(y) * 640 + x]) continue;
      xmin = std::min(xmin, x), xmax = std::max(xmax, x);
      ymin = std::min(ymin, y), ymax = std::max(ymax, y);
    }
  }
  EXPECT_LT(xmin, 320);
  EXPECT_GT(xmax, 320);
  EXPECT_GT(ymax - ymin, xmax - xmin);
}

TEST(RenderScene, ZeroProbabilityGhostLeavesImageUnchanged) {
  Scene s;
  ForecastRenderer r(s.model.get(), *s.binding, fixed_camera_options(Preset::kFast));
  // In the sanitizer build the very first frame of a context differs from later identical
  // frames in a few dozen pixels (Mesa's first draw); compare steady-state frames only.
  r.render(s.data.get());
  const Image plain = r.render(s.data.get());
  ForecastFrame f;
  HorizonGhosts h;
  h.horizon_s = 1.0;
  h.modes.push_back({stick_pose(2.0, Vec3d(0.5, 0.8, 0.95)), 0.0});
  f.horizons.push_back(h);
  const Image ghosted = r.render(s.data.get(), &f);
  EXPECT_EQ(r.last_ghost_geoms(), 0);
  EXPECT_TRUE(plain.rgb == ghosted.rgb)  // byte-equal
      << differing_pixels(ghosted, plain, 0) << " pixels differ; see "
      << keep(plain, "zero_p_plain") << " and " << keep(ghosted, "zero_p_ghosted");
  // The same ghost with a small probability does show.
  f.horizons[0].modes[0].probability = 0.05;
  RenderOptions abs = fixed_camera_options(Preset::kFast);
  abs.opacity_mapping = OpacityMapping::kAbsolute;
  ForecastRenderer r2(s.model.get(), *s.binding, abs);
  EXPECT_GT(differing_pixels(r2.render(s.data.get(), &f), plain, 3), 200);
  EXPECT_GT(r2.last_ghost_geoms(), 0);
}

TEST(RenderScene, VisibleOpacityGrowsWithProbability) {
  Scene s;
  RenderOptions o = fixed_camera_options(Preset::kFast);
  o.opacity_mapping = OpacityMapping::kAbsolute;
  o.max_opacity = 0.95;
  ForecastRenderer r(s.model.get(), *s.binding, o);
  const Image plain = r.render(s.data.get());
  ForecastFrame f;
  f.horizons.resize(1);
  f.horizons[0].modes.push_back({stick_pose(0.7, Vec3d(0.3, 1.3, 0.95)), 0.0});
  // The ghost's pixels: those that change at full opacity.
  f.horizons[0].modes[0].probability = 1.0;
  std::vector<bool> mask;
  const Image full = r.render(s.data.get(), &f);
  ASSERT_GT(differing_pixels(full, plain, 10, &mask), 500);
  auto mean_change = [&](const Image& img) {
    double sum = 0;
    int n = 0;
    for (size_t i = 0; i < mask.size(); ++i) {
      if (!mask[i]) continue;
      for (int c = 0; c < 3; ++c)
        sum += std::abs(int(img.rgb[i * 3 + c]) - int(plain.rgb[i * 3 + c]));
      ++n;
    }
    return sum / n;
  };
  const double at_full = mean_change(full);  // opacity 0.95
  double previous = 0;
  for (double p : {0.1, 0.25, 0.5, 0.75}) {
    f.horizons[0].modes[0].probability = p;
    const double change = mean_change(r.render(s.data.get(), &f));
    EXPECT_GT(change, previous + 1.0) << "p = " << p;
    // The blend is linear in the visible opacity o = 0.95 p: a pixel covered once changes by
    // o / 0.95 = p of its full-opacity change. Where two of the ghost's own capsules overlap it
    // blends twice: (1 - (1 - o)^2) / (1 - 0.05^2) of it, more than p. So the ratio lies between p
    // (no overlap) and that double-blend value, and measured builds differ in how much of the
    // ghost overlaps (p = 0.1: 0.110 in Release, 0.131 under the sanitizers, i.e. 12 % and 38 %
    // of the way). Bound: at most halfway to the double blend, at least p less 0.02 for edges. An
    // invisible ghost (0), one at full opacity (1) or an opacity floor of 0.15 (0.179 at p = 0.1;
    // the bound is 0.141) fails.
    const double twice = (1 - std::pow(1 - 0.95 * p, 2)) / (1 - 0.05 * 0.05);
    const double ratio = change / at_full;
    std::printf("p = %.2f: change %.2f of %.2f, ratio %.3f (double blend %.3f)\n", p, change,
                at_full, ratio, twice);
    EXPECT_GE(ratio, p - 0.02) << "p = " << p;
    EXPECT_LE(ratio, p + 0.5 * (twice - p)) << "p = " << p;
    previous = change;
  }
  EXPECT_GT(at_full, previous);
}

TEST(RenderScene, GhostsCastNoShadow) {
  Scene s;
  // A ghost floating 0.8 m above the floor, to the side: its shadow would fall on open floor.
  ForecastFrame f;
  f.horizons.resize(1);
  f.horizons[0].modes.push_back({stick_pose(0.3, Vec3d(0.3, 1.2, 1.75)), 1.0});
  ForecastRenderer fast(s.model.get(), *s.binding, fixed_camera_options(Preset::kFast));
  std::vector<bool> ghost_mask;
  ASSERT_GT(
      differing_pixels(fast.render(s.data.get(), &f), fast.render(s.data.get()), 2, &ghost_mask),
      500);
  ForecastRenderer quality(s.model.get(), *s.binding, fixed_camera_options(Preset::kQuality));
  const Image plain = quality.render(s.data.get());
  const Image ghosted = quality.render(s.data.get(), &f);
  keep(ghosted, "ghost_no_shadow_quality");
  // Outside the ghost's own silhouette (grown by 3 pixels for multisampled edges) no pixel may
  // darken: no shadow on the floor. (The floor's reflection of the ghost brightens pixels there,
  // which is allowed.)
  int outside = 0;
  for (int y = 0; y < 480; ++y) {
    for (int x = 0; x < 640; ++x) {
      const uint8_t *p = ghosted.pixel(x, y), *q = plain.pixel(x, y);
      const int darker = (int(q[0]) + q[1] + q[2]) - (int(p[0]) + p[1] + p[2]);
      if (darker <= 15) continue;
      bool near_ghost = false;
      for (int dy = -3; dy <= 3 && !near_ghost; ++dy) {
        for (int dx = -3; dx <= 3 && !near_ghost; ++dx) {
          const int xx = std::clamp(x + dx, 0, 639), yy = std::clamp(y + dy, 0, 479);
          near_ghost = ghost_mask[size_t(yy) * 640 + xx];
        }
      }
      outside += !near_ghost;
    }
  }
  EXPECT_LT(outside, 20);
}

// The quality preset drew the same frame differently from run to run: the human's recolouring
// read mjvGeom::transparent, which MuJoCo 2.2.2's mjv_updateScene never writes (only mjr_render
// does), so on a renderer's first frame it was whatever the scene's malloc'd geom array held,
// and some human geoms kept the model's colour under the ghost. Here a ghost sits on the human
// itself; the frame is drawn by a renderer built on a heap left full of non-zero garbage (as a
// motron-sim render process's heap was), again by the same renderer (the field written by its
// first mjr_render by then) and by a fresh renderer: all three must be the same image. The
// human's colour is set apart from the stick model's, so that a geom left in the model's colour
// shows (the model's default is the renderer's default human colour).
TEST(RenderScene, QualityFrameIsTheSameEveryTime) {
  Scene s;
  ForecastFrame f;
  f.horizons.resize(1);
  f.horizons[0].modes.push_back({stick_pose(), 0.7});                           // on the human
  f.horizons[0].modes.push_back({stick_pose(0.5, Vec3d(0.05, 0, 0.95)), 0.3});  // nearly so
  auto make_renderer = [&](bool dirty_heap) {
    if (dirty_heap) {
      // Blocks freed back to malloc with non-zero contents, so that the scene's geom array
      // (mjv_makeScene mallocs, never clears) is carved out of them. Freeing an mmap-sized
      // block first raises glibc's mmap threshold, so the following blocks come from the heap.
      std::free(std::memset(std::malloc(8 << 20), 0x5a, 8 << 20));
      std::vector<void*> blocks;
      for (int i = 0; i < 16; ++i)
        blocks.push_back(std::memset(std::malloc(1 << 20), 0x5a, 1 << 20));
      for (void* b : blocks) std::free(b);
    }
    RenderOptions o = fixed_camera_options(Preset::kQuality);
    o.human_rgba = {0.45f, 0.55f, 0.45f, 1.0f};
    return std::make_unique<ForecastRenderer>(s.model.get(), *s.binding, o);
  };
  auto dirty = make_renderer(true);
  const Image first = dirty->render(s.data.get(), &f);
  const Image again = dirty->render(s.data.get(), &f);
  dirty.reset();
  const Image fresh = make_renderer(false)->render(s.data.get(), &f);
  keep(first, "quality_same_every_time_first");
  keep(again, "quality_same_every_time_again");
  EXPECT_EQ(differing_pixels(first, again, 0), 0) << "the first frame differs from the second";
  EXPECT_EQ(differing_pixels(first, fresh, 0), 0) << "another renderer drew another image";
  EXPECT_TRUE(first.rgb == again.rgb && first.rgb == fresh.rgb);
}

TEST(RenderScene, OcclusionMarkerIsRed) {
  Scene s;
  ForecastRenderer r(s.model.get(), *s.binding, fixed_camera_options(Preset::kFast));
  const Image plain = r.render(s.data.get());
  ForecastFrame f;
  f.occluded_joints = {2};  // head
  const Image marked = r.render(s.data.get(), &f);
  int red = 0;
  for (int y = 0; y < 480; ++y) {
    for (int x = 0; x < 640; ++x) {
      const uint8_t* p = marked.pixel(x, y);
      if (p[0] > 180 && p[1] < 80 && p[2] < 80 && plain.pixel(x, y)[0] < 180) ++red;
    }
  }
  EXPECT_GT(red, 50);
  f.occluded_joints = {99};
  EXPECT_THROW(r.render(s.data.get(), &f), Error);
}

TEST(RenderScene, HighDefinitionFrame) {
  Scene s;
  RenderOptions o = fixed_camera_options(Preset::kFast, true);
  o.width = 1280;
  o.height = 720;
  ForecastRenderer r(s.model.get(), *s.binding, o);
  const ForecastFrame f = three_mode_forecast();
  const Image img = r.render(s.data.get(), &f);
  ASSERT_EQ(img.width, 1280);
  ASSERT_EQ(img.height, 720);
  keep(img, "hd_1280x720");
  // Not a blank frame: many distinct colours and the human's skin tone near the centre column.
  int skin = 0;
  for (int y = 0; y < 720; ++y) {
    for (int x = 440; x < 840; ++x) {
      const uint8_t* p = img.pixel(x, y);
      if (p[0] > 150 && p[0] > p[2] + 15 && p[1] > 120) ++skin;
    }
  }
  EXPECT_GT(skin, 2000);
}

TEST(RenderScene, CameraPresets) {
  Scene s;
  RenderOptions o = fixed_camera_options(Preset::kFast);
  o.camera = parse_camera("side");
  ForecastRenderer named(s.model.get(), *s.binding, o);
  const Image a = named.render(s.data.get());
  o.camera = parse_camera("tracking");
  ForecastRenderer track(s.model.get(), *s.binding, o);
  const Image b = track.render(s.data.get());
  // The tracking camera keeps the human in view when he walks 3 m away.
  s.binding->apply(stick_pose(0, Vec3d(3, -2, 0.95)), s.data.get());
  const Image c = track.render(s.data.get());
  EXPECT_GT(differing_pixels(a, b, 30), 10000);  // different viewpoints
  // Same pose, same relative view: the human's pixels mostly coincide (the floor moves).
  int human_b = 0, human_c = 0;
  for (size_t i = 0; i < b.rgb.size(); i += 3) {
    human_b += b.rgb[i] > 180 && b.rgb[i + 1] > 160;
    human_c += c.rgb[i] > 180 && c.rgb[i + 1] > 160;
  }
  EXPECT_GT(human_b, 1000);
  EXPECT_NEAR(double(human_c) / human_b, 1.0, 0.15);
  o.camera = parse_camera("no_such_camera");
  ForecastRenderer bad(s.model.get(), *s.binding, o);
  EXPECT_THROW(bad.render(s.data.get()), Error);
}

// ---------------------------------------------------------------- the interaction camera

// Human at the origin, robot 2 m along +x, seen side on (azimuth 90: the camera looks along +y)
// and level: the view is centred between them, and the outermost corner of the robot's column
// (x = 2.5, 0.5 m nearer the camera) sets the distance: 1.5 m across at tan_x, plus 0.5 m.
TEST(InteractionCamera, LooksBetweenAndFitsTheWidestCorner) {
  InteractionFraming f;
  const InteractionView v = interaction_view({Vec3d(0, 0, 0.95), Vec3d(2, 0, 0.3)}, 0.9, 90, 0, f);
  EXPECT_NEAR(v.lookat.x(), 1.0, 1e-12);
  EXPECT_NEAR(v.lookat.y(), 0.0, 1e-12);
  EXPECT_NEAR(v.lookat.z(), 0.9, 1e-12);
  const double tan_x = std::tan(22.5 * M_PI / 180) * 4 / 3;
  EXPECT_NEAR(v.distance, 1.5 / tan_x + 0.5, 1e-9);
  // Close together, the person's height decides (1.0 m above the lookat), never below the
  // minimum; far apart the maximum holds.
  const InteractionView close = interaction_view({Vec3d(0, 0, 1), Vec3d(0.1, 0, 1)}, 0.9, 90, 0, f);
  EXPECT_NEAR(close.distance, std::max(f.min_distance, 1.0 / std::tan(22.5 * M_PI / 180) + 0.5),
              1e-9);
  EXPECT_EQ(interaction_view({Vec3d(0, 0, 1), Vec3d(40, 0, 1)}, 0.9, 90, 0, f).distance,
            f.max_distance);
}

// Seen from above at -25 degrees, a separation along the view needs more distance than the same
// separation across it: the nearer body drops towards the bottom edge.
TEST(InteractionCamera, DepthSeparationNeedsMoreRoomThanAFlatBoxWould) {
  InteractionFraming f;
  const double across =
      interaction_view({Vec3d(0, 0, 1), Vec3d(5, 0, 1)}, 0.9, 90, -25, f).distance;
  const double along = interaction_view({Vec3d(0, 0, 1), Vec3d(0, 5, 1)}, 0.9, 90, -25, f).distance;
  EXPECT_GT(along, across);
  EXPECT_GT(across, 5 / 2 / (std::tan(22.5 * M_PI / 180) * 4 / 3));
}

TEST(InteractionCamera, SmootherLagsByItsTimeConstantAndResetsOnARewind) {
  InteractionSmoother s(0.5);
  InteractionView a, b;
  a.distance = 2;
  b.lookat = Vec3d(1, 0, 0);
  b.distance = 4;
  EXPECT_EQ(s.update(a, 0.0).distance, 2);     // the first frame takes the target
  const InteractionView v = s.update(b, 0.5);  // one time constant later: 63 % of the way
  EXPECT_NEAR(v.distance, 2 + 2 * (1 - std::exp(-1.0)), 1e-12);
  EXPECT_NEAR(v.lookat.x(), 1 - std::exp(-1.0), 1e-12);
  EXPECT_EQ(s.update(a, 0.1).distance, 2);  // time went back: a new run
}

// In a rendered frame the camera looks between the human (pelvis at the origin) and the
// obstacle body (1.2, 0.9), and both appear inside the image.
TEST(InteractionCamera, RenderedFrameShowsHumanAndPartner) {
  Scene s;
  RenderOptions o = fixed_camera_options(Preset::kFast);
  o.camera = parse_camera("interaction");
  ASSERT_EQ(o.camera.kind, CameraSpec::Kind::kInteraction);
  const int obstacle = mj_name2id(s.model.get(), mjOBJ_BODY, "obstacle");
  ASSERT_GE(obstacle, 0);
  o.camera.frame_bodies = {obstacle};
  o.camera.lookat = Vec3d(0, 0, 0.9);
  ForecastRenderer r(s.model.get(), *s.binding, o);
  const Image img = r.render(s.data.get());
  keep(img, "interaction_camera");
  const InteractionView& v = r.last_interaction_view();
  EXPECT_NEAR(v.lookat.x(), 0.6, 1e-9);
  EXPECT_NEAR(v.lookat.y(), 0.45, 1e-9);
  EXPECT_NEAR(r.camera().distance, v.distance, 1e-12);
  EXPECT_LT(v.distance, 5.0);  // closer than the fixed test camera
  for (const Vec3d& p : {Vec3d(0, 0, 0.95), Vec3d(1.2, 0.9, 0.3), Vec3d(0, 0, 1.6)}) {
    double x = -1, y = -1;
    ASSERT_TRUE(r.project(p, &x, &y));
    EXPECT_GT(x, 0);
    EXPECT_LT(x, img.width);
    EXPECT_GT(y, 0);
    EXPECT_LT(y, img.height);
  }
}

// A marker is drawn where project() says: red at the projected centre of a red sphere on the
// empty floor, which was not red before; a segment likewise at its projected midpoint.
TEST(RenderScene, MarkerAndSegmentAppearAtTheirProjectedPoints) {
  Scene s;
  ForecastRenderer r(s.model.get(), *s.binding, fixed_camera_options(Preset::kFast));
  const Image plain = r.render(s.data.get());
  ForecastFrame f;
  Marker m;
  m.position = Vec3d(-0.8, 1.2, 0.4);
  m.radius = 0.12;
  m.rgba = {0.95f, 0.0f, 0.0f, 1.0f};
  f.markers.push_back(m);
  Segment seg;
  seg.from = Vec3d(-1.5, -1.0, 0.3);
  seg.to = Vec3d(-1.5, 1.0, 0.3);
  seg.radius = 0.02;
  seg.rgba = {0.1f, 0.85f, 0.25f, 1.0f};
  f.segments.push_back(seg);
  const Image marked = r.render(s.data.get(), &f);
  keep(marked, "marker_and_segment");
  double x = 0, y = 0;
  ASSERT_TRUE(r.project(m.position, &x, &y));
  const uint8_t* p = marked.pixel(int(x), int(y));
  EXPECT_GT(p[0], 180);
  EXPECT_LT(p[1], 70);
  EXPECT_LT(p[2], 70);
  EXPECT_LT(plain.pixel(int(x), int(y))[0], 180);
  ASSERT_TRUE(r.project(0.5 * (seg.from + seg.to), &x, &y));
  const uint8_t* q = marked.pixel(int(x), int(y));
  EXPECT_GT(q[1], 150);
  EXPECT_LT(q[0], 120);
  EXPECT_LT(q[2], 150);
}

TEST(RenderScene, BindingMatchesSkeletonKinematics) {
  Scene s;
  const Pose p = stick_pose(0.4, Vec3d(0.2, -0.1, 0.9));
  s.binding->apply(p, s.data.get());
  mj_kinematics(s.model.get(), s.data.get());
  const Skeleton sk = test::stick_skeleton();
  std::vector<Vec3d> pos(sk.joints.size());
  std::vector<Quatd> rot(sk.joints.size());
  forward_kinematics<double>(sk, p.local.data(), p.root_translation, true, pos.data(), rot.data());
  for (int j = 0; j < sk.num_joints(); ++j) {
    const mjtNum* x = s.data->xpos + 3 * s.binding->body_of_joint(j);
    EXPECT_NEAR((Vec3d(x[0], x[1], x[2]) - pos[j]).norm(), 0, 1e-9) << sk.joints[j];
  }
  Pose bad = p;
  bad.local.pop_back();
  EXPECT_THROW(s.binding->apply(bad, s.data.get()), Error);
}

TEST(RenderScene, OnlyOsMesaIsLoaded) {
  Scene s;
  ForecastRenderer r(s.model.get(), *s.binding, fixed_camera_options(Preset::kFast));
  r.render(s.data.get());
  std::ifstream maps("/proc/self/maps");
  std::stringstream ss;
  ss << maps.rdbuf();
  const std::string m = ss.str();
  EXPECT_NE(m.find("libOSMesa"), std::string::npos);
  EXPECT_EQ(m.find("libEGL"), std::string::npos);
  EXPECT_EQ(m.find("libGLX"), std::string::npos);
}

}  // namespace
}  // namespace motron::render
