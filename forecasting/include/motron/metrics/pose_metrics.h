// Point-prediction metrics of spec section 8: MAE-L2 on ZYX Euler angles and MPJPE through forward
// kinematics. A pose is one local quaternion per skeleton joint (joint 0 = root orientation), as
// in Clip; rotations must be unit (or at least non-zero) quaternions. Double precision throughout.
#pragma once

#include <vector>

#include "motron/quat.h"
#include "motron/skeleton.h"

namespace motron {

// Sets every static joint of the skeleton to the identity. The forecaster never predicts static
// joints, and spec 8 fills them with the identity before any metric; the evaluator applies this
// to every method's prediction alike (never to the ground truth).
void set_static_joints_identity(const Skeleton& skel, Quatd* pose);

// MAE-L2 of one (window, step), spec 8: joint 0 is dropped; for every other joint the ZYX Euler
// angles of prediction and truth are differenced, each difference is wrapped to [-pi, pi) with a
// floored modulo, and the Euclidean norm is taken over all 3(J-1) numbers. Radians.
double mae_l2(const Quatd* pred, const Quatd* truth, int joints);

// MPJPE of one (window, step), spec 7.3/8: forward kinematics with the root rotation ignored and
// the root at the origin, then the Euclidean joint distance averaged over ALL joints (root and
// static joints included). In the skeleton's units (metres); multiply by 1000 for mm.
double mpjpe(const Skeleton& skel, const Quatd* pred, const Quatd* truth);

// Geodesic angle between two rotations in radians, in [0, pi]; q and -q are the same rotation.
double rotation_angle_between(const Quatd& a, const Quatd& b);

// World positions of one pose with the root rotation ignored and the root at the origin (the FK
// of spec 7.3), in the skeleton's units.
std::vector<Vec3d> root_relative_positions(const Skeleton& skel, const Quatd* pose);

// Joints whose root-relative position can move: every joint except those pinned by the root
// (joint 0 itself, its children, and descendants reached only through static joints from there).
// For H3.6M this is all joints except 0, 1, 6 and 11, the 28-joint set of spec 8's S5 KDE
// ablation. Sample metrics use it by default: a pinned joint has a singular KDE.
std::vector<int> movable_joints(const Skeleton& skel);

}  // namespace motron
