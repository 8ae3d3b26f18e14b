// Clip sequences: cuts, root alignment (heading and horizontal position) and the cross-fade.
#include <gtest/gtest.h>

#include <cmath>

#include "motron/clip_ops.h"
#include "motron/clip_sequence.h"
#include "motron/error.h"

namespace motron {
namespace {

// A root with a mirrored pair of hips (0.1 m either side along the root's y axis) and a knee
// below the left hip. The root heads along yaw (radians about +z) and moves at `speed` along
// its own x axis; the knee turns about y at 1 rad/s, so the cross-fade has a known answer.
Clip walker(double fps, int frames, double yaw, double speed, Vec3d start, double knee0 = 0) {
  Clip c;
  c.skeleton.name = "walker";
  c.skeleton.joints = {"root", "hip_l", "hip_r", "knee_l"};
  c.skeleton.parents = {-1, 0, 0, 1};
  c.skeleton.offsets = {Vec3d::Zero(), Vec3d(0, 0.1, 0), Vec3d(0, -0.1, 0), Vec3d(0, 0, -0.4)};
  c.skeleton.is_static = {false, false, false, false};
  c.skeleton.mirror = {0, 2, 1, 3};
  c.fps = fps;
  c.resize(frames);
  const Vec3d dir(std::cos(yaw), std::sin(yaw), 0);
  for (int f = 0; f < frames; ++f) {
    const double t = f / fps;
    c.root_translation[size_t(f)] = start + speed * t * dir;
    c.rotation(f, 0) = quat_axis_angle<double>(Vec3d::UnitZ(), yaw);
    c.rotation(f, 3) = quat_axis_angle<double>(Vec3d::UnitY(), knee0 + t);
  }
  c.source = "walker.bvh";
  return c;
}

double angle_between(const Quatd& a, const Quatd& b) {
  const Quatd d = quat_mul(quat_conj(a), b);
  return 2 * std::atan2(d.tail<3>().norm(), std::abs(d[0]));
}

TEST(ClipSequence, HeadingFollowsTheHipsNotTheRestFrame) {
  // From the lower-index hip (left, +y) to its partner: -y for a root heading along +x.
  EXPECT_NEAR(clip_heading(walker(30, 10, 0.0, 1, Vec3d::Zero()), 5), -M_PI / 2, 1e-9);
  EXPECT_NEAR(clip_heading(walker(30, 10, 0.7, 1, Vec3d::Zero()), 5), 0.7 - M_PI / 2, 1e-9);
}

TEST(ClipSequence, OneSegmentIsItsCut) {
  const Clip a = walker(30, 91, 0.2, 1.0, Vec3d(1, 2, 0.9));
  const Clip s = blend_sequence({{a, 1.0, 2.0}}, 0.5);
  ASSERT_EQ(s.num_frames(), 31);
  EXPECT_EQ(s.root_translation[0], a.root_translation[30]);
  EXPECT_EQ(s.rotation(30, 3), a.rotation(60, 3));
  // to_s < 0: to the clip's end.
  EXPECT_EQ(blend_sequence({{a, 2.0, -1}}, 0).num_frames(), 31);
}

TEST(ClipSequence, AlignsTheNextSegmentAtTheBlendStartAndCrossFades) {
  const double fps = 30, blend_s = 0.5;
  // A walks along +x at 1 m/s for 2 s; B stands still elsewhere, turned by 1 rad, 0.8 m high.
  const Clip a = walker(fps, 61, 0.0, 1.0, Vec3d(0, 0, 0.9));
  const Clip b = walker(fps, 61, 1.0, 0.0, Vec3d(5, -3, 0.8), 0.5);
  const Clip s = blend_sequence({{a}, {b}}, blend_s);
  const int blend = 15, start = 60 - blend;
  ASSERT_EQ(s.num_frames(), start + 61);
  EXPECT_NEAR(s.duration(), (61 + 61) / fps - blend / fps - 1 / fps, 1e-9);
  // Before the blend: A unchanged.
  EXPECT_EQ(s.root_translation[10], a.root_translation[10]);
  // B was moved so that its root starts where A's is at the blend start (height its own) and
  // turned so that its heading is A's.
  const Vec3d at_start = a.root_translation[size_t(start)];
  const Vec3d end = s.root_translation.back();
  EXPECT_NEAR(end.x(), at_start.x(), 1e-9);
  EXPECT_NEAR(end.y(), at_start.y(), 1e-9);
  EXPECT_NEAR(end.z(), 0.8, 1e-9);
  EXPECT_NEAR(angle_between(s.rotation(s.num_frames() - 1, 0), a.rotation(0, 0)), 0, 1e-9);
  // Inside the blend: the smoothstep weight of u = 7 / 15.
  const int mid = start + 7;  // u = 7 / 15
  const double u = 7.0 / 15, w = u * u * (3 - 2 * u);
  EXPECT_NEAR(s.root_translation[size_t(mid)].x(),
              (1 - w) * a.root_translation[size_t(mid)].x() + w * at_start.x(), 1e-9);
  EXPECT_NEAR(s.root_translation[size_t(mid)].z(), (1 - w) * 0.9 + w * 0.8, 1e-9);
  const Quatd knee = quat_slerp(a.rotation(mid, 3), b.rotation(7, 3), w);
  EXPECT_NEAR(angle_between(s.rotation(mid, 3), knee), 0, 1e-9);
  // No jump anywhere: the root never moves more than the walk's 1 m/s allows per frame.
  for (int f = 1; f < s.num_frames(); ++f)
    EXPECT_LE((s.root_translation[size_t(f)] - s.root_translation[size_t(f - 1)]).norm(),
              1.0 / fps + 0.11 / fps + 1e-9)
        << "frame " << f;
}

TEST(ClipSequence, ResamplesToTheFirstSegmentsRate) {
  const Clip a = walker(30, 61, 0.0, 1.0, Vec3d(0, 0, 0.9));
  const Clip b = walker(60, 121, 0.0, 1.0, Vec3d(0, 0, 0.9));
  const Clip s = blend_sequence({{a}, {b}}, 0);
  EXPECT_EQ(s.fps, 30);
  EXPECT_EQ(s.num_frames(), 60 + 61);
  // Blend 0: B starts at A's last frame, so the walk goes on at 1 m/s to 4 m.
  EXPECT_NEAR(s.root_translation.back().x(), 4.0, 1e-9);
}

TEST(ClipSequence, RefusesBadSegments) {
  const Clip a = walker(30, 61, 0.0, 1.0, Vec3d(0, 0, 0.9));
  Clip other = a;
  other.skeleton.joints[3] = "ankle_l";
  other.source = "other.bvh";
  EXPECT_THROW(blend_sequence({}, 0.5), Error);
  try {
    blend_sequence({{a, 0, 3.0}}, 0.5);
    FAIL() << "a cut past the clip's end must throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("walker.bvh"), std::string::npos) << e.what();
  }
  EXPECT_THROW(blend_sequence({{a, 1.5, 1.0}}, 0.5), Error);
  EXPECT_THROW(blend_sequence({{a}, {a, 0, 0.3}}, 0.5), Error);  // shorter than the blend
  try {
    blend_sequence({{a}, {other}}, 0.5);
    FAIL() << "a different skeleton must throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("other.bvh"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace motron
