// The skeleton of tests/data/render/stick_humanoid.xml and fixed poses for the render tests.
#pragma once

#include <cmath>
#include <string>

#include "motron/render/forecast_frame.h"
#include "motron/skeleton.h"
#include "test_util.h"

namespace motron::test {

inline std::string stick_model_path() {
  return source_path("tests/data/render/stick_humanoid.xml");
}

inline Skeleton stick_skeleton() {
  Skeleton s;
  s.name = "stick";
  s.joints = {"pelvis",  "spine", "head",   "l_shoulder", "l_elbow", "r_shoulder",
              "r_elbow", "l_hip", "l_knee", "r_hip",      "r_knee"};
  s.parents = {-1, 0, 1, 1, 3, 1, 5, 0, 7, 0, 9};
  s.offsets = {Vec3d(0, 0, 0),     Vec3d(0, 0, 0.1),      Vec3d(0, 0, 0.5),   Vec3d(0, 0.2, 0.4),
               Vec3d(0, 0, -0.28), Vec3d(0, -0.2, 0.4),   Vec3d(0, 0, -0.28), Vec3d(0, 0.1, -0.05),
               Vec3d(0, 0, -0.42), Vec3d(0, -0.1, -0.05), Vec3d(0, 0, -0.42)};
  s.is_static.assign(s.joints.size(), false);
  s.infer_mirror_from_names();
  return s;
}

// A walking-like pose: left leg forward, right arm forward, a slight lean, facing +x.
inline render::Pose stick_pose(double phase = 0.0, Vec3d root = Vec3d(0, 0, 0.95)) {
  const Skeleton s = stick_skeleton();
  render::Pose p;
  p.root_translation = root;
  p.local.assign(s.joints.size(), quat_identity<double>());
  const Vec3d y(0, 1, 0), x(1, 0, 0);
  const double a = 0.5 * std::cos(phase);
  p.local[1] = quat_axis_angle<double>(y, 0.1);
  p.local[3] = quat_axis_angle<double>(y, a);                           // l_shoulder
  p.local[4] = quat_axis_angle<double>(y, -0.3);                        // l_elbow
  p.local[5] = quat_axis_angle<double>(y, -a);                          // r_shoulder
  p.local[6] = quat_axis_angle<double>(y, -0.5);                        // r_elbow
  p.local[7] = quat_axis_angle<double>(y, -a);                          // l_hip
  p.local[8] = quat_axis_angle<double>(y, 0.4);                         // l_knee
  p.local[9] = quat_axis_angle<double>(y, a);                           // r_hip
  p.local[10] = quat_axis_angle<double>(y, 0.1);                        // r_knee
  p.local[3] = quat_mul(quat_axis_angle<double>(x, 0.15), p.local[3]);  // arms slightly out
  p.local[5] = quat_mul(quat_axis_angle<double>(x, -0.15), p.local[5]);
  return p;
}

}  // namespace motron::test
