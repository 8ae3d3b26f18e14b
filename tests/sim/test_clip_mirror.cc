// World-space left/right mirroring on real skeletons: Bandai (demo assets, whose left and right
// chains have different local axes) and H3.6M (shared data, where the spec's (w, x, -y, -z) rule
// holds).
#include <gtest/gtest.h>

#include "../test_util.h"
#include "motron/clip_ops.h"
#include "motron/kinematics.h"
#include "motron/sim/mocap_import.h"

namespace motron::sim {
namespace {

const char* kAssets[] = {"assets/mocap/dataset-2_walk_normal_001.bvh.gz",
                         "assets/mocap/dataset-1_bow_normal_001.bvh.gz",
                         "assets/mocap/dataset-1_bye_normal_001.bvh.gz"};

double quat_distance(const Quatd& a, const Quatd& b) {
  return std::min((a - b).norm(), (a + b).norm());
}

// Joints whose rest offset is mirror-symmetric (to 1 mm) under the estimated frames, with all
// their ancestors: only for those can mirrored positions match reflected ones exactly.
std::vector<bool> symmetric_joints(const Skeleton& s, const MirrorFrames& mf) {
  std::vector<bool> ok(s.num_joints(), true);
  for (int j = 1; j < s.num_joints(); ++j) {
    const int p = s.parents[j];
    const bool sym = (mf.reflection[p] * s.offsets[s.mirror[j]] - s.offsets[j]).norm() < 1e-3;
    ok[j] = ok[p] && sym;
  }
  return ok;
}

// Largest |P'_{mirror(j)} - reflect(P_j)| over frames and (symmetric) joints.
double max_reflection_error(const Clip& c, const Clip& m, const MirrorPlane& plane,
                            const std::vector<bool>& use) {
  const Vec3d n = plane.normal;
  const Mat3d M = Mat3d::Identity() - 2 * n * n.transpose();
  double worst = 0;
  for (int f = 0; f < c.num_frames(); f += 7) {
    const std::vector<Vec3d> p = clip_frame_positions(c, f), q = clip_frame_positions(m, f);
    for (int j = 0; j < c.num_joints(); ++j)
      if (use[j] && use[c.skeleton.mirror[j]])
        worst = std::max(
            worst, (q[c.skeleton.mirror[j]] - (plane.point + M * (p[j] - plane.point))).norm());
  }
  return worst;
}

void expect_identical(const Clip& a, const Clip& b, double tol) {
  ASSERT_EQ(a.num_frames(), b.num_frames());
  double worst_q = 0, worst_t = 0;
  for (int f = 0; f < a.num_frames(); ++f) {
    worst_t = std::max(worst_t, (a.root_translation[f] - b.root_translation[f]).norm());
    for (int j = 0; j < a.num_joints(); ++j)
      worst_q = std::max(worst_q, quat_distance(a.rotation(f, j), b.rotation(f, j)));
  }
  EXPECT_LT(worst_q, tol);
  EXPECT_LT(worst_t, tol);
}

TEST(ClipMirror, BandaiWorldSpaceMirror) {
  std::vector<MirrorFrames> frames;
  for (const char* rel : kAssets) {
    SCOPED_TRACE(rel);
    const Clip c = import_clip(test::source_path(rel));
    const MirrorFrames mf = estimate_mirror_frames(c);
    EXPECT_FALSE(mf.from_rest_pose);
    const MirrorPlane plane = sagittal_plane(c, mf);
    const Clip m = mirror_clip(c, mf, plane);
    // Mirroring twice is the identity, with the same frames and plane or re-estimated ones.
    expect_identical(mirror_clip(m, mf, plane), c, 1e-9);
    expect_identical(mirror_clip(mirror_clip(c)), c, 1e-9);
    // Mirrored world joints are the reflections of their partners.
    const std::vector<bool> use = symmetric_joints(c.skeleton, mf);
    int used = 0;
    for (bool u : use) used += u;
    EXPECT_GE(used, c.num_joints() - 2);
    EXPECT_LT(max_reflection_error(c, m, plane, use), 2e-3);
    // The plane is vertical and passes through the root at frame 0.
    EXPECT_LT(std::abs(plane.normal.z()), 1e-12);
    // The spec's H3.6M rule (w, x, -y, -z) does NOT mirror Bandai: its left and right chains
    // have different local axes. Applying it gives a visibly different (wrong) pose.
    Clip naive = c;
    for (int f = 0; f < c.num_frames(); ++f)
      for (int j = 1; j < c.num_joints(); ++j) {
        const Quatd& q = c.rotation(f, j);
        naive.rotation(f, c.skeleton.mirror[j]) = Quatd(q[0], q[1], -q[2], -q[3]);
      }
    double naive_err = 0;
    for (int f = 0; f < c.num_frames(); f += 7) {
      const std::vector<Vec3d> a = clip_frame_positions(naive, f), b = clip_frame_positions(m, f);
      for (int j = 0; j < c.num_joints(); ++j)
        naive_err = std::max(naive_err, ((a[j] - a[0]) - (b[j] - b[0])).norm());
    }
    EXPECT_GT(naive_err, 0.2);
    frames.push_back(mf);
  }
  // The estimated frames are a property of the skeleton: the same for different motions
  // (bow and a one-handed wave share the set-1 skeleton), and the set-2 skeleton agrees on the
  // common joints (its first 21 joints come in the same order).
  for (size_t j = 0; j < frames[1].reflection.size(); ++j)
    EXPECT_EQ(frames[1].reflection[j], frames[2].reflection[j]) << j;
  const Clip walk = import_clip(test::source_path(kAssets[0]));
  const Clip bow = import_clip(test::source_path(kAssets[1]));
  for (int j = 0; j < walk.num_joints(); ++j) {
    const int k = bow.skeleton.index_of(walk.skeleton.joints[j]);
    ASSERT_GE(k, 0);
    EXPECT_EQ(frames[0].reflection[j], frames[1].reflection[k]) << walk.skeleton.joints[j];
  }
  // Left and right chains differ: not every S is the same matrix.
  bool all_same = true;
  for (const Mat3d& S : frames[0].reflection) all_same = all_same && S == frames[0].reflection[0];
  EXPECT_FALSE(all_same);
}

TEST(ClipMirror, H36mMatchesTheSpecRule) {
  for (const char* rel : {"h36m/S1/walking_1.txt.gz", "h36m/S1/phoning_1.txt.gz"}) {
    MOTRON_REQUIRE_SHARED(path, rel);
    SCOPED_TRACE(rel);
    const Clip c = subclip(import_clip(path), 0, 600);
    const MirrorFrames mf = estimate_mirror_frames(c);
    const Mat3d D = Eigen::Vector3d(-1, 1, 1).asDiagonal();
    EXPECT_TRUE(mf.from_rest_pose);
    for (int j = 0; j < c.num_joints(); ++j) EXPECT_EQ(mf.reflection[j], D) << j;
    const MirrorPlane plane = sagittal_plane(c, mf);
    const Clip m = mirror_clip(c, mf, plane);
    // Local rotations: q'_{mirror(j)} = (w, x, -y, -z) of q_j for every non-root joint.
    double worst = 0;
    for (int f = 0; f < c.num_frames(); ++f)
      for (int j = 1; j < c.num_joints(); ++j) {
        const Quatd& q = c.rotation(f, j);
        worst = std::max(worst, quat_distance(m.rotation(f, c.skeleton.mirror[j]),
                                              Quatd(q[0], q[1], -q[2], -q[3])));
      }
    EXPECT_LT(worst, 1e-9);
    expect_identical(mirror_clip(m, mf, plane), c, 1e-9);
    // Positions: H3.6M's wrist-end sites are not symmetric (137.5 vs 100 mm), skip those.
    const std::vector<bool> use = symmetric_joints(c.skeleton, mf);
    EXPECT_FALSE(use[c.skeleton.index_of("RightWristEnd")]);
    EXPECT_LT(max_reflection_error(c, m, plane, use), 1e-3);
  }
}

}  // namespace
}  // namespace motron::sim
