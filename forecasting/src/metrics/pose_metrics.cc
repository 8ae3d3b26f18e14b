#include "motron/metrics/pose_metrics.h"

#include <algorithm>
#include <cmath>

#include "motron/kinematics.h"

namespace motron {

void set_static_joints_identity(const Skeleton& skel, Quatd* pose) {
  for (int j = 0; j < skel.num_joints(); ++j)
    if (skel.is_static[j]) pose[j] = quat_identity<double>();
}

double mae_l2(const Quatd* pred, const Quatd* truth, int joints) {
  double sum_sq = 0.0;
  for (int j = 1; j < joints; ++j) {
    const Vec3d a = quat_to_euler_zyx<double>(pred[j]);
    const Vec3d b = quat_to_euler_zyx<double>(truth[j]);
    for (int k = 0; k < 3; ++k) {
      const double d = wrap_angle<double>(a[k] - b[k]);
      sum_sq += d * d;
    }
  }
  return std::sqrt(sum_sq);
}

std::vector<Vec3d> root_relative_positions(const Skeleton& skel, const Quatd* pose) {
  const int J = skel.num_joints();
  std::vector<Vec3d> pos(J);
  std::vector<Quatd> rot(J);
  forward_kinematics<double>(skel, pose, Vec3d::Zero(), false, pos.data(), rot.data());
  return pos;
}

double mpjpe(const Skeleton& skel, const Quatd* pred, const Quatd* truth) {
  const std::vector<Vec3d> a = root_relative_positions(skel, pred);
  const std::vector<Vec3d> b = root_relative_positions(skel, truth);
  double sum = 0.0;
  for (size_t j = 0; j < a.size(); ++j) sum += (a[j] - b[j]).norm();
  return a.empty() ? 0.0 : sum / double(a.size());
}

std::vector<int> movable_joints(const Skeleton& skel) {
  const int J = skel.num_joints();
  // fixed_rot[j]: the world rotation of joint j is constant; fixed_pos[j]: so is its position.
  std::vector<bool> fixed_rot(J, false), fixed_pos(J, false);
  std::vector<int> out;
  for (int j = 0; j < J; ++j) {
    const int p = skel.parents[j];
    if (p < 0) {
      fixed_rot[j] = true;  // the root rotation is ignored
      fixed_pos[j] = true;
    } else {
      fixed_pos[j] = fixed_pos[p] && fixed_rot[p];
      fixed_rot[j] = fixed_rot[p] && skel.is_static[j];
    }
    if (!fixed_pos[j]) out.push_back(j);
  }
  return out;
}

double rotation_angle_between(const Quatd& a, const Quatd& b) {
  const double d = std::min(1.0, std::fabs(a.dot(b)) / (a.norm() * b.norm()));
  return 2 * std::acos(d);
}

}  // namespace motron
