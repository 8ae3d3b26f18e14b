// The BVH writer (sim/bvh_export.h): re-imported through the project's importer
// (import_clip), the file gives back the clip to 1e-6 (rotations as rotations, sign-insensitive;
// root translation in metres), on a Bandai clip, on transformed (mirrored, rotated, time-scaled)
// clips, and on random rotations of the H3.6M skeleton; the ZXY Euler angles; refusals.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "../test_util.h"
#include "motron/clip_ops.h"
#include "motron/error.h"
#include "motron/sim/bvh_export.h"
#include "motron/sim/mocap_import.h"

namespace motron::sim {
namespace {

const std::string kWalk = "assets/mocap/dataset-2_walk_normal_001.bvh.gz";
const std::string kBow = "assets/mocap/dataset-1_bow_normal_001.bvh.gz";

// Largest component difference of two rotations, sign-insensitive (q and -q are one rotation).
double rotation_diff(const Quatd& a, const Quatd& b) {
  return std::min((a - b).cwiseAbs().maxCoeff(), (a + b).cwiseAbs().maxCoeff());
}

Clip reimport(const Clip& clip, const std::string& name) {
  const std::string path = test::scratch_dir("export_bvh_" + name) + "/" + name + ".bvh";
  save_bvh(clip, path);
  return import_clip(path);
}

// Every joint of `a` whose name `b` has (b's end sites may be renamed or dropped).
void expect_same_motion(const Clip& a, const Clip& b, bool same_joints) {
  ASSERT_EQ(a.num_frames(), b.num_frames());
  EXPECT_NEAR(a.fps, b.fps, 1e-6 * a.fps);
  if (same_joints) {
    EXPECT_EQ(b.skeleton.joints, a.skeleton.joints);
    EXPECT_EQ(b.skeleton.parents, a.skeleton.parents);
    EXPECT_EQ(b.skeleton.is_static, a.skeleton.is_static);
    EXPECT_EQ(b.skeleton.mirror, a.skeleton.mirror);
  }
  double rot = 0, pos = 0, off = 0;
  int compared = 0;
  for (int j = 0; j < a.num_joints(); ++j) {
    const int k = b.skeleton.index_of(a.skeleton.joints[j]);
    if (k < 0) continue;
    ++compared;
    if (j > 0) off = std::max(off, (a.skeleton.offsets[j] - b.skeleton.offsets[k]).norm());
    for (int f = 0; f < a.num_frames(); ++f)
      rot = std::max(rot, rotation_diff(a.rotation(f, j), b.rotation(f, k)));
  }
  for (int f = 0; f < a.num_frames(); ++f)
    pos = std::max(pos, (a.root_translation[f] - b.root_translation[f]).cwiseAbs().maxCoeff());
  std::printf("%d joints compared: rotations within %.2g, root within %.2g m, offsets %.2g m\n",
              compared, rot, pos, off);
  EXPECT_GT(compared, a.num_joints() / 2);
  EXPECT_LT(rot, 1e-6);
  EXPECT_LT(pos, 1e-6);
  EXPECT_LT(off, 1e-6);
}

TEST(BvhExport, ReimportedBandaiClipEqualsTheClip) {
  for (const std::string& src : {kWalk, kBow}) {
    const Clip clip = import_clip(test::source_path(src));
    const Clip back = reimport(clip, "bandai");
    EXPECT_EQ(back.skeleton.name, "bandai");  // written under joint_Root, as Bandai's files are
    EXPECT_EQ(back.skeleton.signature(), clip.skeleton.signature());
    expect_same_motion(clip, back, true);
  }
}

TEST(BvhExport, ReimportedTransformedClipsEqualTheClip) {
  const Clip clip = import_clip(test::source_path(kWalk));
  const Clip mirrored = mirror_clip(clip);
  const Clip slower = time_scale(mirrored, 1.0 / 1.2);
  const Clip turned = rotate_about_vertical(slower, 2.5, Vec3d(1, -2, 0));
  expect_same_motion(turned, reimport(turned, "transformed"), true);
}

// Random rotations everywhere (some at the ZXY gimbal lock, x = +-90 deg) on the H3.6M
// skeleton: its "Site" end sites come back as EndSite_<parent> (or not at all, with a zero
// offset), and the static joints with children come back dynamic; every other joint matches.
TEST(BvhExport, RandomRotationsOnTheH36mSkeleton) {
  Clip clip;
  clip.skeleton = h36m_skeleton();
  clip.fps = 50;
  clip.source = "random";
  clip.resize(40);
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0, 1);
  for (int f = 0; f < clip.num_frames(); ++f) {
    clip.root_translation[f] = Vec3d(3 * n(rng), 3 * n(rng), 1 + 0.1 * n(rng));
    for (int j = 0; j < clip.num_joints(); ++j) {
      Quatd q(n(rng), n(rng), n(rng), n(rng));
      if (f % 10 == 3) {  // Rx(+-90 deg) between random Rz and Ry: gimbal lock
        q = quat_mul(
            quat_mul(quat_axis_angle<double>(Vec3d::UnitZ(), n(rng)),
                     quat_axis_angle<double>(Vec3d::UnitX(), j % 2 ? M_PI / 2 : -M_PI / 2)),
            quat_axis_angle<double>(Vec3d::UnitY(), n(rng)));
      }
      clip.rotation(f, j) = quat_normalized(q);
    }
  }
  const Clip back = reimport(clip, "h36m");
  EXPECT_EQ(back.skeleton.name, "bvh");
  EXPECT_EQ(back.skeleton.index_of("Site"), -1);
  EXPECT_GE(back.skeleton.index_of("EndSite_Head"), 0);
  expect_same_motion(clip, back, false);
}

TEST(BvhExport, EulerZxyRecomposesTheRotation) {
  std::mt19937 rng(2);
  std::normal_distribution<double> n(0, 1);
  for (int i = 0; i < 2000; ++i) {
    Quatd q = quat_normalized(Quatd(n(rng), n(rng), n(rng), n(rng)));
    if (i % 7 == 0)
      q = quat_mul(quat_mul(quat_axis_angle<double>(Vec3d::UnitZ(), n(rng)),
                            quat_axis_angle<double>(Vec3d::UnitX(), i % 2 ? M_PI / 2 : -M_PI / 2)),
                   quat_axis_angle<double>(Vec3d::UnitY(), n(rng)));
    const Vec3d e = quat_to_euler_zxy(q);  // (z, x, y)
    EXPECT_LE(std::abs(e[1]), M_PI / 2 + 1e-12);
    const Quatd r = quat_mul(quat_mul(quat_axis_angle<double>(Vec3d::UnitZ(), e[0]),
                                      quat_axis_angle<double>(Vec3d::UnitX(), e[1])),
                             quat_axis_angle<double>(Vec3d::UnitY(), e[2]));
    ASSERT_LT(rotation_diff(q, r), 1e-7) << i;
  }
}

TEST(BvhExport, RefusesWhatBvhCannotHold) {
  Clip clip = import_clip(test::source_path(kWalk));
  Clip spaced = clip;
  spaced.skeleton.joints[3] = "Left Arm";
  try {
    format_bvh(spaced);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("joint name 'Left Arm' cannot be written to BVH"),
              std::string::npos)
        << e.what();
  }
  Clip twice = clip;
  twice.skeleton.joints[2] = twice.skeleton.joints[1];
  EXPECT_THROW(format_bvh(twice), Error);
}

}  // namespace
}  // namespace motron::sim
