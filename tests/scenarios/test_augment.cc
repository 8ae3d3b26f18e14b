// `motron-sim augment` (motron/scenarios/augment/augment.h, docs/augmentation.md): the spec's
// strict parsing, the transforms, byte-identical output for a seed, line-of-sight masks behind an
// obstacle, the atomic folder, and a short training run from an augmented set.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "motron/clip_io.h"
#include "motron/clip_ops.h"
#include "motron/error.h"
#include "motron/scenarios/augment/augment.h"
#include "motron/sim/mocap_import.h"
#include "motron/sim/training_run.h"
#include "motron/visibility_mask.h"
#include "scenarios/scenario_test_util.h"

namespace motron::scenarios {
namespace {

namespace fs = std::filesystem;

std::string error_of(const std::string& yaml) {
  try {
    parse_augment_spec(yaml, test::source_path("configs/spec.yaml"));
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

const char* kSource = "sources: [../assets/mocap/dataset-2_walk_normal_001.bvh.gz]\n";

TEST(AugmentSpec, ReadsFieldsAndRanges) {
  const AugmentSpec s = parse_augment_spec(
      std::string(kSource) +
          "seed: 9\ncopies: 3\nmirror: true\nyaw_deg: [-90, 90]\ntime_scale: 1.2\n"
          "occlusion:\n  - type: random_dropout\n    rate: 0.3\n"
          "  - type: line_of_sight\n    sensors: random\n    count: 2\n    distance_m: [3, 4]\n"
          "    obstacles: {count: [1, 2], half_height_m: 0.5}\n",
      test::source_path("configs/spec.yaml"));
  ASSERT_EQ(s.sources.size(), 1u);
  EXPECT_TRUE(fs::exists(s.sources[0]));
  EXPECT_EQ(s.seed, 9u);
  EXPECT_EQ(s.copies, 3);
  EXPECT_TRUE(s.mirror);
  EXPECT_EQ(s.yaw_deg.lo, -90);
  EXPECT_EQ(s.yaw_deg.hi, 90);
  EXPECT_EQ(s.time_scale.lo, 1.2);
  EXPECT_EQ(s.time_scale.hi, 1.2);
  ASSERT_EQ(s.occlusion.size(), 2u);
  EXPECT_EQ(s.occlusion[0].model.dropout.rate, 0.3);
  EXPECT_TRUE(s.occlusion[1].random_sensors);
  EXPECT_EQ(s.occlusion[1].sensors.count, 2);
  EXPECT_EQ(s.occlusion[1].sensors.distance_m.lo, 3);
  EXPECT_EQ(s.occlusion[1].sensors.obstacles_max, 2);
  EXPECT_EQ(s.occlusion[1].sensors.half_height_m.hi, 0.5);
}

TEST(AugmentSpec, MalformedInputNamesFileLineAndField) {
  EXPECT_NE(error_of("seed: 1\n").find("spec.yaml:1: sources is required"), std::string::npos);
  EXPECT_NE(error_of("sources: [nowhere.bvh]\n").find("spec.yaml:1: sources.0 names a path"),
            std::string::npos);
  EXPECT_NE(error_of(std::string(kSource) + "copies: 0\n").find("spec.yaml:2: copies must be"),
            std::string::npos);
  EXPECT_NE(error_of(std::string(kSource) + "colour: red\n")
                .find("spec.yaml:2: colour is not a known field"),
            std::string::npos);
  EXPECT_NE(error_of(std::string(kSource) + "yaw_deg: [10, -10]\n").find("spec.yaml:2: yaw_deg"),
            std::string::npos);
  EXPECT_NE(error_of(std::string(kSource) + "time_scale: [0.5, 1, 2]\n").find("time_scale"),
            std::string::npos);
  EXPECT_NE(error_of(std::string(kSource) + "occlusion:\n  - type: rotation_noise\n"
                                            "    sigma_deg: 3\n")
                .find("spec.yaml:3: occlusion.0.type 'rotation_noise' is not a visibility model"),
            std::string::npos);
  EXPECT_NE(error_of(std::string(kSource) + "occlusion:\n  - type: random_dropout\n"
                                            "    rate: 2\n")
                .find("spec.yaml:4: occlusion.0.rate must be in"),
            std::string::npos);
  EXPECT_NE(error_of(std::string(kSource) + "occlusion:\n  - type: line_of_sight\n"
                                            "    sensors: random\n    height: 2\n")
                .find("spec.yaml:5: occlusion.0.height is not a known field"),
            std::string::npos);
  EXPECT_NE(error_of(std::string(kSource) + "occlusion:\n  - type: line_of_sight\n"
                                            "    sensors: random\n    obstacles: {count: 1.5}\n")
                .find("occlusion.0.obstacles.count must be whole numbers"),
            std::string::npos);
  EXPECT_NE(error_of(std::string(kSource) + "occlusion:\n  - type: line_of_sight\n"
                                            "    mount_body: base\n")
                .find("mount_body is not available here"),
            std::string::npos);
  EXPECT_NE(error_of(std::string(kSource) + "seed: [1\n").find("spec.yaml:"), std::string::npos);
}

TEST(AugmentTransform, YawTimeScaleAndMirror) {
  const Clip clip = sim::import_clip(test::walk_clip());
  const double yaw = 0.7;
  const Clip r = augment_transform(clip, false, 1.0, yaw);
  ASSERT_EQ(r.num_frames(), clip.num_frames());
  for (int f : {0, 100, clip.num_frames() - 1}) {
    const Vec3d& p = clip.root_translation[size_t(f)];
    const Vec3d& q = r.root_translation[size_t(f)];
    EXPECT_NEAR(std::atan2(q.y(), q.x()) - std::atan2(p.y(), p.x()), yaw, 1e-9);
    EXPECT_NEAR(q.head<2>().norm(), p.head<2>().norm(), 1e-9);
    EXPECT_NEAR(q.z(), p.z(), 1e-12);
    // Heading: the root orientation is the original one turned by yaw about +z.
    const Quatd d = quat_mul<double>(r.rotation(f, 0), quat_conj<double>(clip.rotation(f, 0)));
    const Vec3d w = quat_log<double>(d[0] < 0 ? Quatd(-d) : d);
    EXPECT_NEAR(w.z(), yaw, 1e-6);
    EXPECT_NEAR(w.head<2>().norm(), 0, 1e-6);
    for (int j = 1; j < clip.num_joints(); ++j)
      EXPECT_NEAR(std::abs(r.rotation(f, j).dot(clip.rotation(f, j))), 1.0, 1e-12);
  }
  // Time scale 1.25: 25 % longer at the same frame rate, same start and end pose.
  const Clip slow = augment_transform(clip, false, 1.25, 0);
  EXPECT_EQ(slow.fps, clip.fps);
  EXPECT_NEAR(double(slow.num_frames() - 1) / (clip.num_frames() - 1), 1.25,
              1.0 / clip.num_frames());
  EXPECT_NEAR((slow.root_translation.front() - clip.root_translation.front()).norm(), 0, 1e-9);
  // The distance walked is the same, over a longer time.
  const double walked = (clip.root_translation.back() - clip.root_translation.front()).norm();
  EXPECT_NEAR((slow.root_translation.back() - slow.root_translation.front()).norm(), walked, 0.02);
  // Mirror: the one of clip_ops (left and right swapped), sagittal plane at frame 0.
  const Clip m = augment_transform(clip, true, 1.0, 0);
  const Clip ref = mirror_clip(clip);
  ASSERT_EQ(m.rotations.size(), ref.rotations.size());
  for (size_t i = 0; i < m.rotations.size(); ++i) ASSERT_EQ(m.rotations[i], ref.rotations[i]);
}

// A standing person at the origin (the walk's first pose), a sensor 3 m away along +x at 1.2 m.
AugmentSpec sight_spec(const std::string& dir, const std::string& obstacles) {
  const std::string clip = test::standing_clip(dir, 1.0);
  return parse_augment_spec("sources: [" + clip + "]\n" +
                                "occlusion:\n  - type: line_of_sight\n    position: [3, 0, 1.2]\n"
                                "    look_at: [0, 0, 1.0]\n    fov_deg: 360\n" +
                                obstacles,
                            dir + "/spec.yaml");
}

TEST(AugmentMask, LineOfSightBehindAnObstacleIsMasked) {
  const std::string dir = test::scratch_dir("augment_sight");
  Clip clip = sim::import_clip(test::standing_clip(dir, 1.0));
  // Centre the person at the origin so that the wall below is between them and the sensor.
  const Vec3d r0 = clip.root_translation[0];
  for (Vec3d& p : clip.root_translation) p -= Vec3d(r0.x(), r0.y(), 0);
  // Clear view.
  AugmentItem clear;
  const VisibilityMask open = augment_mask(sight_spec(dir, ""), clip, 1, &clear);
  EXPECT_EQ(open.occluded_fraction(), 0.0);
  // A wall at x = 1.5 from the floor to 2 m, 3 m wide: every joint is behind it.
  AugmentItem walled;
  const VisibilityMask hidden = augment_mask(
      sight_spec(dir, "obstacles:\n  - {position: [1.5, 0, 1.0], size: [0.05, 1.5, 1.0]}\n"), clip,
      1, &walled);
  EXPECT_EQ(hidden.occluded_fraction(), 1.0);
  ASSERT_EQ(walled.obstacles.size(), 1u);
  // A low wall (0.8 m): the feet hidden, the head seen.
  AugmentItem low;
  const VisibilityMask half = augment_mask(
      sight_spec(dir, "obstacles:\n  - {position: [1.5, 0, 0.4], size: [0.05, 1.5, 0.4]}\n"), clip,
      1, &low);
  int head = -1, toe = -1;
  for (int j = 0; j < clip.num_joints(); ++j) {
    if (clip.skeleton.joints[j] == "Head") head = j;
    if (clip.skeleton.joints[j] == "Toes_L") toe = j;
  }
  ASSERT_GE(head, 0);
  ASSERT_GE(toe, 0);
  for (int f = 0; f < half.frames; ++f) {
    EXPECT_EQ(half.at(f, head), 1);
    EXPECT_EQ(half.at(f, toe), 0);
  }
}

TEST(AugmentMask, RandomSensorsAreDrawnAroundTheHuman) {
  const std::string dir = test::scratch_dir("augment_random_sensors");
  const AugmentSpec spec = parse_augment_spec(
      "sources: [" + test::walk_clip() + "]\n" +
          "occlusion:\n  - type: line_of_sight\n    sensors: random\n    count: 3\n"
          "    distance_m: [3, 4]\n    height_m: [1, 1.5]\n"
          "    obstacles: {count: 1, half_height_m: [0.5, 0.6]}\n",
      dir + "/spec.yaml");
  const Clip clip = sim::import_clip(test::walk_clip());
  AugmentItem a, b;
  const VisibilityMask ma = augment_mask(spec, clip, 5, &a);
  const VisibilityMask mb = augment_mask(spec, clip, 5, &b);
  EXPECT_EQ(ma.visible, mb.visible);  // same seed, same mask
  ASSERT_EQ(a.sensors.size(), 3u);
  ASSERT_EQ(a.obstacles.size(), 3u);
  Vec3d centre = Vec3d::Zero();
  for (const Vec3d& p : clip.root_translation) centre += p;
  centre /= clip.num_frames();
  for (const SensorPlacement& s : a.sensors) {
    const double d = (s.position - centre).head<2>().norm();
    EXPECT_GE(d, 3 - 1e-9);
    EXPECT_LE(d, 4 + 1e-9);
    EXPECT_GE(s.position.z(), 1);
    EXPECT_LE(s.position.z(), 1.5);
  }
  for (const ObstacleSpec& o : a.obstacles) EXPECT_DOUBLE_EQ(o.position.z(), o.size.z());
  AugmentItem c;
  augment_mask(spec, clip, 6, &c);
  EXPECT_NE(c.sensors[0].position, a.sensors[0].position);
}

std::string tree_bytes(const std::string& dir) {
  std::vector<std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) files.push_back(fs::relative(e.path(), dir).string());
  std::sort(files.begin(), files.end());
  std::string all;
  for (const std::string& f : files) all += f + "\n" + test::read_file(dir + "/" + f);
  return all;
}

std::string spec_file(const std::string& dir) {
  return test::write_text(
      dir + "/spec.yaml",
      "sources: [" + test::source_path("assets/mocap/dataset-1_bow_normal_001.bvh.gz") + ", " +
          test::source_path("assets/mocap/dataset-1_bye_normal_001.bvh.gz") +
          "]\nseed: 3\ncopies: 2\nmirror: true\nyaw_deg: [-180, 180]\ntime_scale: [0.8, 1.25]\n"
          "occlusion:\n  - type: random_dropout\n    rate: 0.2\n    max_ms: 600\n"
          "  - type: line_of_sight\n    sensors: random\n    distance_m: [2.5, 4]\n"
          "    obstacles: {count: [0, 2]}\n");
}

TEST(AugmentSet, SameSeedGivesByteIdenticalOutput) {
  const std::string dir = test::scratch_dir("augment_determinism");
  const AugmentSpec spec = load_augment_spec(spec_file(dir));
  const AugmentResult r = write_augmented_set(spec, dir + "/a");
  write_augmented_set(spec, dir + "/b");
  ASSERT_EQ(r.items.size(), 8u);  // 2 sources x 2 copies x (plain, mirrored)
  EXPECT_EQ(tree_bytes(dir + "/a"), tree_bytes(dir + "/b"));
  EXPECT_TRUE(fs::exists(dir + "/a/clips/00007.mclip"));
  EXPECT_TRUE(fs::exists(dir + "/a/masks/00007.mask.csv"));
  EXPECT_GT(r.occluded_fraction, 0.05);
  EXPECT_LT(r.occluded_fraction, 0.9);
  // The mirrored item shares its copy's draws.
  EXPECT_FALSE(r.items[0].mirrored);
  EXPECT_TRUE(r.items[1].mirrored);
  EXPECT_EQ(r.items[0].yaw_deg, r.items[1].yaw_deg);
  EXPECT_NE(r.items[0].yaw_deg, r.items[2].yaw_deg);
  EXPECT_GE(r.items[2].time_scale, 0.8);
  EXPECT_LE(r.items[2].time_scale, 1.25);
  // Clip and mask agree in frames, and the mask file is the clip's (loadable, same width).
  const Clip c = load_clip(dir + "/a/clips/00002.mclip");
  EXPECT_EQ(c.num_frames(), r.items[2].frames);
  EXPECT_NO_THROW(load_mask_csv(dir + "/a/masks/00002.mask.csv", c.num_joints(), c.num_frames()));
  const std::string manifest = test::read_file(dir + "/a/augment.yaml");
  EXPECT_NE(manifest.find("format: motron-augment\nversion: 1\n"), std::string::npos);
  EXPECT_NE(manifest.find("items_count: 8\n"), std::string::npos);
  // Another seed, another set.
  write_augmented_set(load_augment_spec(spec_file(dir), {"seed=4"}), dir + "/c");
  EXPECT_NE(tree_bytes(dir + "/a"), tree_bytes(dir + "/c"));
}

TEST(AugmentSet, TrailingSeparatorNamesTheSameFolder) {
  // "DIR/" (as shell completion writes it) is DIR, written and replaced like it; no temporary
  // folder is left inside or beside it.
  const std::string dir = test::scratch_dir("augment_slash");
  const AugmentSpec spec = load_augment_spec(spec_file(dir));
  write_augmented_set(spec, dir + "/a");
  write_augmented_set(spec, dir + "/b/");
  EXPECT_EQ(tree_bytes(dir + "/a"), tree_bytes(dir + "/b"));
  write_augmented_set(spec, dir + "/b/");  // replaces the set it wrote
  EXPECT_EQ(tree_bytes(dir + "/a"), tree_bytes(dir + "/b"));
  for (const std::string& d : {dir, dir + "/b"})
    for (const auto& e : fs::directory_iterator(d)) {
      const std::string n = e.path().filename().string();
      EXPECT_EQ(n.find(".partial"), std::string::npos) << n;
      EXPECT_EQ(n.find(".old"), std::string::npos) << n;
    }
}

TEST(AugmentSet, FailuresLeaveTheFolderAsItWas) {
  const std::string dir = test::scratch_dir("augment_atomic");
  const AugmentSpec spec = load_augment_spec(spec_file(dir));
  // A folder that is not an augmented set is not replaced.
  fs::create_directories(dir + "/other");
  test::write_text(dir + "/other/keep.txt", "mine");
  EXPECT_THROW(write_augmented_set(spec, dir + "/other"), Error);
  EXPECT_EQ(test::read_file(dir + "/other/keep.txt"), "mine");
  // A sensor that falls inside a listed obstacle fails the set; the old set stays complete.
  write_augmented_set(spec, dir + "/set");
  const std::string before = tree_bytes(dir + "/set");
  AugmentSpec bad = spec;
  bad.occlusion[1].random_sensors = false;
  bad.occlusion[1].model.line_of_sight.position = Vec3d(50, 50, 1);
  ObstacleSpec o;
  o.name = "around_sensor";
  o.position = Vec3d(50, 50, 1);
  o.size = Vec3d(1, 1, 1);
  bad.obstacles.push_back(o);
  EXPECT_THROW(write_augmented_set(bad, dir + "/set"), Error);
  EXPECT_EQ(tree_bytes(dir + "/set"), before);
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".partial"), std::string::npos);
}

// The "short test run": train reads the augmented set with its masks.
TEST(AugmentSet, TrainsFromAnAugmentedSet) {
  const std::string dir = test::scratch_dir("augment_train");
  write_augmented_set(load_augment_spec(spec_file(dir)), dir + "/set");
  const std::string tiny = test::read_file(test::source_path("configs/tiny.yaml"));
  std::string cfg = tiny.substr(0, tiny.find("train:")) + "train:\n  train_data: [" + dir +
                    "/set]\n  val_data: [" +
                    test::source_path("assets/mocap/dataset-1_bye_normal_001.bvh.gz") +
                    "]\n  batch_size: 8\n  iterations: 6\n  mirror: false\n  node_dropout: 0.1\n"
                    "  stored_masks: add\n  threads: 1\n  validate_every: 3\n  val_batches: 1\n"
                    "  checkpoint_every: 6\n  log_every: 3\n";
  cfg.replace(cfg.find("skeleton: from-data"), 19,
              "skeleton: " + test::source_path("assets/mocap/dataset-1_bow_normal_001.bvh.gz"));
  sim::TrainRunOptions o;
  o.config_path = test::write_text(dir + "/train.yaml", cfg);
  o.out_dir = dir + "/run";
  std::ostringstream log;
  o.log = &log;
  const sim::TrainRunResult r = sim::run_training(o);
  ASSERT_EQ(r.losses.size(), 6u);
  for (double l : r.losses) EXPECT_TRUE(std::isfinite(l));
  EXPECT_EQ(r.val_losses.size(), 2u);
  EXPECT_NE(log.str().find("train: 8 files"), std::string::npos) << log.str();
  EXPECT_TRUE(fs::exists(dir + "/run/ckpt_last.bin"));
}

// The spec's obstacles are read by the scenario's reader (read_obstacles); unnamed ones are
// "listed" + their index, which the manifest tells apart from the drawn ones (b0s1o2).
TEST(AugmentSpec, UnnamedListedObstaclesAreNumberedFromListed) {
  const AugmentSpec s =
      parse_augment_spec(std::string(kSource) +
                             "obstacles:\n  - {position: [1, 2], size: [0.2, 0.3, 1]}\n"
                             "  - {name: wall, position: [3, 0], size: [0.1, 2, 1], yaw_deg: 90}\n",
                         test::source_path("configs/spec.yaml"));
  ASSERT_EQ(s.obstacles.size(), 2u);
  EXPECT_EQ(s.obstacles[0].name, "listed0");
  EXPECT_EQ(s.obstacles[0].shape, "box");
  EXPECT_EQ(s.obstacles[1].name, "wall");
  EXPECT_NEAR(s.obstacles[1].yaw, M_PI / 2, 1e-12);
  EXPECT_NE(error_of(std::string(kSource) + "obstacles:\n  - {size: [1, 1, 1]}\n"), "no error");
}

}  // namespace
}  // namespace motron::scenarios
