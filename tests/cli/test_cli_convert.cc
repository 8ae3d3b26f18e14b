// `motron-sim convert` to .npz and .bvh (by the output's extension, with --mask or an .npz's
// mask, resampled and mirrored with the clip), and
// `motron-sim augment --format npz` read by examples/python/read_augmented_npz.py, run as a
// user would run them.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "../test_util.h"
#include "motron/sim/clip_npz.h"
#include "motron/sim/mocap_import.h"
#include "motron/visibility_mask.h"

namespace motron {
namespace {

using test::CliRun;
using test::run_cli;
using test::scratch_dir;
using test::source_path;

const std::string kWalk = "assets/mocap/dataset-2_walk_normal_001.bvh.gz";

void write_text(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

TEST(CliConvert, WritesNpzAndBvhByExtension) {
  MOTRON_REQUIRE_CLI();
  const std::string dir = scratch_dir("cli_convert_formats");
  const Clip clip = sim::import_clip(source_path(kWalk));
  CliRun r = run_cli("convert " + source_path(kWalk) + " " + dir + "/walk.npz");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("wrote " + dir + "/walk.npz: bandai, 21 joints, 273 frames at 30 Hz"),
            std::string::npos)
      << r.out;
  const Clip npz = sim::load_clip_npz(dir + "/walk.npz");
  EXPECT_EQ(npz.rotations, clip.rotations);
  EXPECT_EQ(npz.root_translation, clip.root_translation);

  r = run_cli("convert " + source_path(kWalk) + " " + dir + "/walk.bvh");
  ASSERT_EQ(r.status, 0) << r.out;
  const Clip bvh = sim::import_clip(dir + "/walk.bvh");
  EXPECT_EQ(bvh.skeleton.signature(), clip.skeleton.signature());
  ASSERT_EQ(bvh.num_frames(), clip.num_frames());
  for (int f = 0; f < clip.num_frames(); ++f) {
    EXPECT_LT((bvh.root_translation[f] - clip.root_translation[f]).norm(), 1e-6);
    for (int j = 0; j < clip.num_joints(); ++j)
      ASSERT_LT(std::min((bvh.rotation(f, j) - clip.rotation(f, j)).norm(),
                         (bvh.rotation(f, j) + clip.rotation(f, j)).norm()),
                1e-6);
  }

  // A mask goes into the .npz, or beside the .bvh.
  VisibilityMask mask;
  mask.reset(clip.num_frames(), clip.num_joints());
  for (size_t i = 0; i < mask.visible.size(); i += 7) mask.visible[i] = 0;
  const std::string csv = dir + "/walk.mask.in.csv";
  write_text(csv, format_mask_csv(mask, clip.fps));
  r = run_cli("convert " + source_path(kWalk) + " " + dir + "/masked.npz --mask " + csv);
  ASSERT_EQ(r.status, 0) << r.out;
  VisibilityMask back;
  bool has_mask = false;
  sim::load_clip_npz(dir + "/masked.npz", &back, &has_mask);
  EXPECT_TRUE(has_mask);
  EXPECT_EQ(back.visible, mask.visible);
  r = run_cli("convert " + source_path(kWalk) + " " + dir + "/masked.bvh --mask " + csv);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(test::read_file(dir + "/masked.mask.csv"), test::read_file(csv));

  // An .npz input brings its mask, resampled and mirrored with the clip; .mclip drops it.
  r = run_cli("convert " + dir + "/masked.npz " + dir + "/m25.bvh --fps 25 --mirror");
  ASSERT_EQ(r.status, 0) << r.out;
  const Clip m25 = sim::import_clip(dir + "/m25.bvh");
  const VisibilityMask want =
      mirror_mask(resample_mask(mask, 0, 30.0 / 25.0, m25.num_frames()), clip.skeleton);
  EXPECT_EQ(test::read_file(dir + "/m25.mask.csv"), format_mask_csv(want, 25));
  r = run_cli("convert " + dir + "/masked.npz " + dir + "/back.mclip");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("its visibility mask is not written"), std::string::npos) << r.out;

  // Refusals.
  r = run_cli("convert " + source_path(kWalk) + " " + dir + "/walk.csv");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find(dir + "/walk.csv: output file name must end in .mclip, .npz or .bvh"),
            std::string::npos)
      << r.out;
  r = run_cli("convert " + source_path(kWalk) + " " + dir + "/x.mclip --mask " + csv);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("--mask is for an .npz or .bvh output"), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::exists(dir + "/walk.csv"));
}

// An .npz set from the command line, read as a training dataset by the Python example.
TEST(CliConvert, AugmentNpzSetReadsInThePythonExample) {
  MOTRON_REQUIRE_CLI();
  const std::string dir = scratch_dir("cli_augment_npz");
  write_text(dir + "/spec.yaml", "sources: [" + source_path(kWalk) +
                                     "]\nseed: 2\ncopies: 2\nmirror: true\nyaw_deg: [-90, 90]\n"
                                     "occlusion:\n  - type: random_dropout\n    rate: 0.2\n");
  CliRun r = run_cli("augment " + dir + "/spec.yaml --out " + dir + "/set --format npz");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("augment: 4 clips (npz), "), std::string::npos) << r.out;
  EXPECT_TRUE(std::filesystem::exists(dir + "/set/clips/00003.npz"));
  r = run_cli("augment " + dir + "/spec.yaml --out " + dir + "/set2 --format csv");
  EXPECT_NE(r.status, 0) << r.out;
  EXPECT_FALSE(std::filesystem::exists(dir + "/set2"));

  const bool numpy = std::system("/usr/bin/python3 -c 'import numpy' >/dev/null 2>&1") == 0;
  MOTRON_REQUIRE(numpy, "/usr/bin/python3 with NumPy (Debian python3-numpy)");
  const std::string cmd = "/usr/bin/python3 " +
                          source_path("examples/python/read_augmented_npz.py") + " " + dir +
                          "/set --history 25 --future 25 --stride 10 > " + dir + "/py.txt 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << test::read_file(dir + "/py.txt");
  const std::string out = test::read_file(dir + "/py.txt");
  // 273 frames per clip: (273 - 50) / 10 + 1 = 23 windows each.
  EXPECT_NE(out.find("4 clips at 30 Hz, 21 dynamic joints, 92 windows of 25 + 25 frames"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("batch: history (32, 25, 21, 4) float64, future (32, 25, 21, 4), "
                     "mask (32, 25, 21) bool"),
            std::string::npos)
      << out;
}

}  // namespace
}  // namespace motron
