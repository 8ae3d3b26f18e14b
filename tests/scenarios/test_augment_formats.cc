// `motron-sim augment --format mclip|npz|bvh` (motron/scenarios/augment/augment.h,
// docs/augmentation.md): the same spec gives the same clips and masks in every format (.npz
// bit-exact with its mask inside, .bvh to 1e-6 with mask CSVs beside it), the manifest names the
// format and the files, and an .npz set is byte-identical for a seed.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "motron/clip_io.h"
#include "motron/error.h"
#include "motron/scenarios/augment/augment.h"
#include "motron/sim/clip_npz.h"
#include "motron/sim/mocap_import.h"
#include "motron/visibility_mask.h"
#include "scenarios/scenario_test_util.h"

namespace motron::scenarios {
namespace {

namespace fs = std::filesystem;

std::string tree_bytes(const std::string& dir) {
  std::vector<std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) files.push_back(fs::relative(e.path(), dir).string());
  std::sort(files.begin(), files.end());
  std::string all;
  for (const std::string& f : files) all += f + "\n" + test::read_file(dir + "/" + f);
  return all;
}

AugmentSpec spec_in(const std::string& dir, AugmentFormat format) {
  AugmentSpec s = load_augment_spec(test::write_text(
      dir + "/spec.yaml",
      "sources: [" + test::source_path("assets/mocap/dataset-1_bow_normal_001.bvh.gz") +
          "]\nseed: 5\ncopies: 2\nmirror: true\nyaw_deg: [-180, 180]\ntime_scale: [0.8, 1.25]\n"
          "occlusion:\n  - type: random_dropout\n    rate: 0.2\n    max_ms: 600\n"));
  s.format = format;
  return s;
}

double rotation_diff(const Quatd& a, const Quatd& b) {
  return std::min((a - b).cwiseAbs().maxCoeff(), (a + b).cwiseAbs().maxCoeff());
}

TEST(AugmentFormats, EveryFormatHoldsTheSameClipsAndMasks) {
  const std::string dir = test::scratch_dir("augment_formats");
  const AugmentResult r = write_augmented_set(spec_in(dir, AugmentFormat::kMclip), dir + "/mclip");
  write_augmented_set(spec_in(dir, AugmentFormat::kNpz), dir + "/npz");
  write_augmented_set(spec_in(dir, AugmentFormat::kBvh), dir + "/bvh");
  ASSERT_EQ(r.items.size(), 4u);
  EXPECT_FALSE(fs::exists(dir + "/npz/masks"));  // the mask is inside each .npz
  for (const AugmentItem& it : r.items) {
    const Clip clip = load_clip(dir + "/mclip/clips/" + it.id + ".mclip");
    const std::string csv = dir + "/mclip/masks/" + it.id + ".mask.csv";
    const VisibilityMask mask = load_mask_csv(csv, clip.num_joints(), clip.num_frames());

    VisibilityMask npz_mask;
    bool has_mask = false;
    const Clip npz = sim::load_clip_npz(dir + "/npz/clips/" + it.id + ".npz", &npz_mask, &has_mask);
    EXPECT_TRUE(has_mask);
    EXPECT_EQ(npz_mask.visible, mask.visible);
    EXPECT_EQ(npz.skeleton.signature(), clip.skeleton.signature());
    EXPECT_EQ(npz.fps, clip.fps);
    EXPECT_EQ(npz.rotations, clip.rotations);
    EXPECT_EQ(npz.root_translation, clip.root_translation);

    const Clip bvh = sim::import_clip(dir + "/bvh/clips/" + it.id + ".bvh");
    EXPECT_EQ(test::read_file(dir + "/bvh/masks/" + it.id + ".mask.csv"), test::read_file(csv));
    EXPECT_EQ(bvh.skeleton.signature(), clip.skeleton.signature());
    ASSERT_EQ(bvh.num_frames(), clip.num_frames());
    double rot = 0, pos = 0;
    for (int f = 0; f < clip.num_frames(); ++f) {
      pos = std::max(pos, (bvh.root_translation[f] - clip.root_translation[f]).norm());
      for (int j = 0; j < clip.num_joints(); ++j)
        rot = std::max(rot, rotation_diff(bvh.rotation(f, j), clip.rotation(f, j)));
    }
    EXPECT_LT(rot, 1e-6) << it.id;
    EXPECT_LT(pos, 1e-6) << it.id;
  }
  // The manifest names the format and every item's files.
  const std::string m_npz = test::read_file(dir + "/npz/augment.yaml");
  EXPECT_NE(m_npz.find("format: motron-augment\nversion: 1\nclip_format: npz\n"),
            std::string::npos);
  EXPECT_NE(m_npz.find("    clip: clips/00003.npz\n    mask: clips/00003.npz\n"),
            std::string::npos);
  const std::string m_bvh = test::read_file(dir + "/bvh/augment.yaml");
  EXPECT_NE(m_bvh.find("clip_format: bvh\n"), std::string::npos);
  EXPECT_NE(m_bvh.find("    clip: clips/00003.bvh\n    mask: masks/00003.mask.csv\n"),
            std::string::npos);
  EXPECT_NE(test::read_file(dir + "/mclip/augment.yaml").find("clip_format: mclip\n"),
            std::string::npos);
  // Same seed, same bytes (the zip entries carry a fixed time).
  write_augmented_set(spec_in(dir, AugmentFormat::kNpz), dir + "/npz2");
  EXPECT_EQ(tree_bytes(dir + "/npz"), tree_bytes(dir + "/npz2"));
  // No temporary file left anywhere.
  for (const auto& e : fs::recursive_directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
}

TEST(AugmentFormats, WithoutOcclusionAnNpzSaysItHasNoMask) {
  const std::string dir = test::scratch_dir("augment_formats_nomask");
  AugmentSpec s = spec_in(dir, AugmentFormat::kNpz);
  s.occlusion.clear();
  write_augmented_set(s, dir + "/set");
  VisibilityMask m;
  bool has_mask = true;
  sim::load_clip_npz(dir + "/set/clips/00000.npz", &m, &has_mask);
  EXPECT_FALSE(has_mask);
  EXPECT_EQ(std::count(m.visible.begin(), m.visible.end(), 0), 0);
  EXPECT_NE(test::read_file(dir + "/set/augment.yaml").find("    mask: null\n"), std::string::npos);
}

TEST(AugmentFormats, UnknownFormatIsRefused) {
  EXPECT_EQ(parse_augment_format("npz"), AugmentFormat::kNpz);
  EXPECT_EQ(parse_augment_format("bvh"), AugmentFormat::kBvh);
  EXPECT_EQ(parse_augment_format("mclip"), AugmentFormat::kMclip);
  EXPECT_THROW(parse_augment_format("csv"), Error);
}

}  // namespace
}  // namespace motron::scenarios
