// Clip operations on synthetic clips: subclip, resampling, time scaling, vertical rotation.
#include <gtest/gtest.h>

#include <cmath>

#include "motron/clip_ops.h"
#include "motron/error.h"
#include "motron/kinematics.h"

namespace motron {
namespace {

// A 3-joint chain whose joint 1 turns about x at a constant rate w (rad/s) and whose root moves
// at constant velocity v, so interpolation has exact answers.
Clip spinning_clip(double fps, int frames, double w = 1.0, Vec3d v = Vec3d(0.5, 0.0, 0.0)) {
  Clip c;
  c.skeleton.name = "chain";
  c.skeleton.joints = {"root", "a", "b"};
  c.skeleton.parents = {-1, 0, 1};
  c.skeleton.offsets = {Vec3d::Zero(), Vec3d(0, 0, 0.5), Vec3d(0, 0, 0.4)};
  c.skeleton.is_static = {false, false, true};
  c.skeleton.mirror = {0, 1, 2};
  c.fps = fps;
  c.resize(frames);
  for (int f = 0; f < frames; ++f) {
    const double t = f / fps;
    c.root_translation[f] = v * t + Vec3d(0, 0, 1);
    c.rotation(f, 0) = quat_axis_angle<double>(Vec3d::UnitZ(), 0.3 * t);
    c.rotation(f, 1) = quat_axis_angle<double>(Vec3d::UnitX(), w * t);
  }
  return c;
}

// Rotation angle between two unit quaternions (atan2 form: accurate near zero).
double angle_between(const Quatd& a, const Quatd& b) {
  const Quatd d = quat_mul(quat_conj(a), b);
  return 2 * std::atan2(d.tail<3>().norm(), std::abs(d[0]));
}

// quat_slerp switches to normalised lerp for steps below ~3.6 degrees; its error there is
// below 1e-6 rad for the steps used here.
constexpr double kSlerpTol = 1e-6;

TEST(ClipOps, SubclipCopiesTheRange) {
  const Clip c = spinning_clip(50, 100);
  const Clip s = subclip(c, 10, 30);
  EXPECT_EQ(s.num_frames(), 20);
  EXPECT_EQ(s.root_translation[0], c.root_translation[10]);
  EXPECT_EQ(s.rotation(19, 1), c.rotation(29, 1));
  EXPECT_THROW(subclip(c, 30, 30), Error);
  EXPECT_THROW(subclip(c, -1, 5), Error);
  EXPECT_THROW(subclip(c, 90, 101), Error);
}

TEST(ClipOps, IntegralRatioIsExactDecimationWithPhase) {
  const Clip c = spinning_clip(50, 101);
  const Clip d0 = resample(c, 25, 0), d1 = resample(c, 25, 1);
  EXPECT_EQ(d0.fps, 25.0);
  EXPECT_EQ(d0.num_frames(), 51);
  EXPECT_EQ(d1.num_frames(), 50);
  for (int f = 0; f < d1.num_frames(); ++f) {
    EXPECT_EQ(d0.rotation(f, 1), c.rotation(2 * f, 1));
    EXPECT_EQ(d1.rotation(f, 1), c.rotation(2 * f + 1, 1));
    EXPECT_EQ(d1.root_translation[f], c.root_translation[2 * f + 1]);
  }
  EXPECT_THROW(resample(c, 25, 2), Error);  // phase must be below the factor
  const Clip same = resample(c, 50);
  EXPECT_EQ(same.rotations, c.rotations);
}

// One predicate for "integer ratio": the loader enumerates phases by it and resample decimates by
// it (they used to differ, 1e-6 against 1e-9 k, so a 50.00001 Hz clip fell between them).
TEST(ClipOps, IntegerFrameRatio) {
  EXPECT_EQ(integer_frame_ratio(50, 25), 2);
  EXPECT_EQ(integer_frame_ratio(25, 25), 1);
  EXPECT_EQ(integer_frame_ratio(120, 30), 4);
  EXPECT_EQ(integer_frame_ratio(30, 25), 0);
  EXPECT_EQ(integer_frame_ratio(25, 50), 0);
  EXPECT_EQ(integer_frame_ratio(50.00001, 25), 0);
  EXPECT_EQ(integer_frame_ratio(50 * (1 + 1e-12), 25), 2);
  EXPECT_EQ(integer_frame_ratio(1e300, 1e-300), 0);
}

TEST(ClipOps, NonIntegralRatioInterpolates) {
  // 30 -> 25 Hz: constant-rate rotation and translation are reproduced exactly by slerp/lerp.
  const Clip c = spinning_clip(30, 91);  // 3 s
  const Clip r = resample(c, 25);
  EXPECT_EQ(r.fps, 25.0);
  EXPECT_EQ(r.num_frames(), 76);  // 0 .. 3 s inclusive
  const Clip truth = spinning_clip(25, 76);
  for (int f = 0; f < r.num_frames(); ++f) {
    EXPECT_LT(angle_between(r.rotation(f, 1), truth.rotation(f, 1)), kSlerpTol) << f;
    EXPECT_LT(angle_between(r.rotation(f, 0), truth.rotation(f, 0)), kSlerpTol) << f;
    EXPECT_LT((r.root_translation[f] - truth.root_translation[f]).norm(), 1e-12) << f;
  }
  EXPECT_THROW(resample(c, 0), Error);
}

TEST(ClipOps, TimeScaling) {
  const Clip c = spinning_clip(50, 101);
  const Clip fast = time_scale(c, 2.0);  // twice as fast = every other frame at the same rate
  EXPECT_EQ(fast.fps, 50.0);
  EXPECT_EQ(fast.num_frames(), 51);
  for (int f = 0; f < fast.num_frames(); ++f)
    EXPECT_LT(angle_between(fast.rotation(f, 1), c.rotation(2 * f, 1)), kSlerpTol);
  const Clip slow = time_scale(c, 0.5);
  EXPECT_EQ(slow.num_frames(), 201);
  const Clip truth = spinning_clip(50, 201, 0.5, Vec3d(0.25, 0, 0));
  for (int f = 0; f < slow.num_frames(); ++f) {
    EXPECT_LT(angle_between(slow.rotation(f, 1), truth.rotation(f, 1)), kSlerpTol);
    EXPECT_LT((slow.root_translation[f] - truth.root_translation[f]).norm(), 1e-12);
  }
  EXPECT_THROW(time_scale(c, -1), Error);
}

TEST(ClipOps, RotationAboutVerticalAxis) {
  const Clip c = spinning_clip(50, 20);
  const Vec3d pivot(1, 2, 0);
  const Clip r = rotate_about_vertical(c, M_PI / 2, pivot);
  const Mat3d Rz = quat_to_matrix(quat_axis_angle<double>(Vec3d::UnitZ(), M_PI / 2));
  for (int f = 0; f < c.num_frames(); ++f) {
    const std::vector<Vec3d> p = clip_frame_positions(c, f), q = clip_frame_positions(r, f);
    for (int j = 0; j < 3; ++j) EXPECT_LT((q[j] - (pivot + Rz * (p[j] - pivot))).norm(), 1e-12);
    EXPECT_EQ(r.rotation(f, 1), c.rotation(f, 1));  // local rotations unchanged
  }
}

TEST(ClipOps, SignContinuityAfterOperations) {
  Clip c = spinning_clip(50, 400, 3.0);  // > 2 pi turns: raw quaternions would flip
  const Clip r = resample(c, 30);
  for (int f = 1; f < r.num_frames(); ++f) EXPECT_GE(r.rotation(f, 1).dot(r.rotation(f - 1, 1)), 0);
}

}  // namespace
}  // namespace motron
