// Augmented sets whose random sensors must see the person (augment.h, max_occluded_fraction):
// a draw that hides too much is drawn again, one that can never pass is refused with the item
// named; and `exclude` keeps held-out clips out of a set built from a training folder.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "motron/error.h"
#include "motron/scenarios/augment/augment.h"
#include "motron/sim/mocap_import.h"
#include "motron/sim/training_data.h"
#include "motron/visibility_mask.h"
#include "scenarios/scenario_test_util.h"

namespace motron::scenarios {
namespace {

namespace fs = std::filesystem;

// One random sensor 3 m from the person with one box between them whose size decides how much
// it hides: [w, h] half extents; the box stands at 30 to 70 % of the way.
std::string sensor_spec(const std::string& half_width, const std::string& half_height,
                        const std::string& extra) {
  return "sources: [" + test::walk_clip() + "]\n" + extra +
         "occlusion:\n  - type: line_of_sight\n    sensors: random\n    count: 1\n"
         "    distance_m: 3\n    height_m: 1.2\n    fov_deg: 120\n"
         "    obstacles: {count: [0, 1], lateral_m: 0, half_width_m: " +
         half_width + ", half_height_m: " + half_height + "}\n";
}

TEST(AugmentRedraw, AMaskThatHidesTooMuchIsDrawnAgainUntilItPasses) {
  const std::string dir = test::scratch_dir("augment_redraw");
  // A wall 3 m wide and 2.4 m tall, present in about half the draws: those hide everything.
  const std::string spec_text = sensor_spec("1.5", "1.2", "max_occluded_fraction: 0.5\n");
  const AugmentSpec spec = parse_augment_spec(spec_text, dir + "/spec.yaml");
  EXPECT_EQ(spec.max_occluded_fraction, 0.5);
  const Clip clip = sim::import_clip(test::walk_clip());
  // The same spec without the limit: some seeds give a fully hidden person.
  const AugmentSpec unlimited =
      parse_augment_spec(sensor_spec("1.5", "1.2", "max_occluded_fraction: 1\n"), dir + "/u.yaml");
  int hidden_seeds = 0, redrawn = 0;
  for (uint64_t seed = 1; seed <= 12; ++seed) {
    AugmentItem free_item;
    const VisibilityMask raw = augment_mask(unlimited, clip, seed, &free_item);
    EXPECT_EQ(free_item.redraws, 0);
    const double raw_hidden = mask_occluded_fraction(raw, clip.skeleton);
    AugmentItem item;
    const VisibilityMask m = augment_mask(spec, clip, seed, &item);
    const double hidden = mask_occluded_fraction(m, clip.skeleton);
    EXPECT_LE(hidden, 0.5) << "seed " << seed;
    if (raw_hidden > 0.5) {
      ++hidden_seeds;
      EXPECT_GT(item.redraws, 0) << "seed " << seed;
      redrawn += item.redraws > 0;
    } else {
      // A first draw that passes is kept as it was: sets within the limit do not change.
      EXPECT_EQ(item.redraws, 0) << "seed " << seed;
      EXPECT_EQ(m.visible, raw.visible) << "seed " << seed;
    }
    // Deterministic, redraws included.
    AugmentItem again;
    EXPECT_EQ(augment_mask(spec, clip, seed, &again).visible, m.visible);
    EXPECT_EQ(again.redraws, item.redraws);
  }
  EXPECT_GE(hidden_seeds, 2);  // the case the limit exists for does occur
  EXPECT_EQ(redrawn, hidden_seeds);
}

TEST(AugmentRedraw, ASensorThatCanNeverSeeThePersonIsRefusedWithTheItemNamed) {
  const std::string dir = test::scratch_dir("augment_refused");
  // The wall is always there (count 1) and hides the whole person.
  std::string text = sensor_spec("1.5", "1.2", "max_occluded_fraction: 0.5\n");
  text.replace(text.find("count: [0, 1]"), 13, "count: 1");
  const AugmentSpec spec = parse_augment_spec(text, dir + "/spec.yaml");
  const Clip clip = sim::import_clip(test::walk_clip());
  AugmentItem item;
  item.id = "00007";
  item.source = "walk.bvh";
  try {
    augment_mask(spec, clip, 3, &item);
    FAIL() << "a sensor behind a full wall was accepted";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("spec.yaml"), std::string::npos) << m;
    EXPECT_NE(m.find("item 00007 (walk.bvh)"), std::string::npos) << m;
    EXPECT_NE(m.find("max_occluded_fraction"), std::string::npos) << m;
  }
}

TEST(AugmentRedraw, TheLimitIsAFractionInTheUnitInterval) {
  const std::string dir = test::scratch_dir("augment_limit_field");
  for (const char* bad : {"max_occluded_fraction: 1.5\n", "max_occluded_fraction: -0.1\n",
                          "max_occluded_fraction: all\n"}) {
    try {
      parse_augment_spec(sensor_spec("0.2", "0.5", bad), dir + "/spec.yaml");
      ADD_FAILURE() << "accepted " << bad;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("max_occluded_fraction"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(
      parse_augment_spec(sensor_spec("0.2", "0.5", ""), dir + "/spec.yaml").max_occluded_fraction,
      0.9);
}

TEST(AugmentExclude, HeldOutClipsStayOutOfTheSet) {
  const std::string dir = test::scratch_dir("augment_exclude");
  fs::remove_all(dir + "/set");
  const std::string a = test::source_path("assets/mocap/dataset-1_bow_normal_001.bvh.gz");
  const std::string b = test::source_path("assets/mocap/dataset-1_bye_normal_001.bvh.gz");
  const std::string text = "sources: [" + a + ", " + b + "]\nexclude: [" + b + "]\n";
  const AugmentSpec spec = parse_augment_spec(text, dir + "/spec.yaml");
  ASSERT_EQ(spec.exclude.size(), 1u);
  const AugmentResult r = write_augmented_set(spec, dir + "/set");
  ASSERT_EQ(r.items.size(), 1u);
  EXPECT_EQ(fs::path(r.items[0].source).filename(), fs::path(a).filename());
  // Excluding every source leaves nothing to write: an error, not an empty set.
  const AugmentSpec none =
      parse_augment_spec("sources: [" + a + "]\nexclude: [" + a + "]\n", dir + "/none.yaml");
  EXPECT_THROW(write_augmented_set(none, dir + "/empty"), Error);
  EXPECT_FALSE(fs::exists(dir + "/empty"));
  // A path that does not exist is named.
  try {
    parse_augment_spec("sources: [" + a + "]\nexclude: [no_such_clip.bvh]\n", dir + "/bad.yaml");
    FAIL() << "accepted a missing exclude path";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("exclude.0"), std::string::npos) << e.what();
  }
}

// A BVH set's masks (augment --format bvh: clips/ID.bvh beside masks/ID.mask.csv) are found for
// training as an .mclip set's are, and fit the re-imported clip.
TEST(AugmentExclude, ABvhSetsMasksAreFoundForTraining) {
  const std::string dir = test::scratch_dir("augment_bvh_masks");
  fs::remove_all(dir + "/set");
  AugmentSpec spec = parse_augment_spec(
      "sources: [" + test::source_path("assets/mocap/dataset-1_bow_normal_001.bvh.gz") +
          "]\nocclusion:\n  - type: random_dropout\n    rate: 0.5\n",
      dir + "/spec.yaml");
  spec.format = AugmentFormat::kBvh;
  write_augmented_set(spec, dir + "/set");
  const std::string clip = dir + "/set/clips/00000.bvh";
  ASSERT_TRUE(fs::exists(clip));
  const std::string mask = sim::augmented_clip_mask_path(clip);
  EXPECT_EQ(mask, dir + "/set/masks/00000.mask.csv");
  const Clip c = sim::import_clip(clip);
  const VisibilityMask m = load_mask_csv(mask, c.num_joints(), c.num_frames());
  EXPECT_GT(m.occluded_fraction(), 0.0);
  // A .bvh outside an augmented set has none.
  EXPECT_EQ(sim::augmented_clip_mask_path(
                test::source_path("assets/mocap/dataset-1_bow_normal_001.bvh.gz")),
            "");
}

}  // namespace
}  // namespace motron::scenarios
