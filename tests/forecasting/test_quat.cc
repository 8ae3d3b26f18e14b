#include <gtest/gtest.h>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <random>

#include "motron/quat.h"

namespace motron {
namespace {

Quatd random_unit(std::mt19937& rng) {
  std::normal_distribution<double> n;
  Quatd q(n(rng), n(rng), n(rng), n(rng));
  return q / q.norm();
}

Vec3d random_vec(std::mt19937& rng, double scale) {
  std::normal_distribution<double> n;
  return Vec3d(n(rng), n(rng), n(rng)) * scale;
}

TEST(Quat, ProductMatchesLeftAndRightMatrices) {
  std::mt19937 rng(1);
  for (int i = 0; i < 50; ++i) {
    const Quatd p = random_unit(rng), q = random_unit(rng);
    EXPECT_LT((quat_mul(p, q) - quat_left_matrix(p) * q).norm(), 1e-14);
    EXPECT_LT((quat_mul(p, q) - quat_right_matrix(q) * p).norm(), 1e-14);
  }
}

TEST(Quat, HamiltonBasis) {
  const Quatd i(0, 1, 0, 0), j(0, 0, 1, 0), k(0, 0, 0, 1);
  EXPECT_LT((quat_mul(i, j) - k).norm(), 1e-15);
  EXPECT_LT((quat_mul(j, k) - i).norm(), 1e-15);
  EXPECT_LT((quat_mul(k, i) - j).norm(), 1e-15);
  EXPECT_LT((quat_mul(i, i) + quat_identity<double>()).norm(), 1e-15);
}

TEST(Quat, AssociativityAndConjugate) {
  std::mt19937 rng(2);
  for (int i = 0; i < 50; ++i) {
    const Quatd a = random_unit(rng) * 1.3, b = random_unit(rng), c = random_unit(rng);
    EXPECT_LT((quat_mul(quat_mul(a, b), c) - quat_mul(a, quat_mul(b, c))).norm(), 1e-13);
    const Quatd n = quat_mul(a, quat_conj(a));
    EXPECT_NEAR(n[0], a.squaredNorm(), 1e-13);
    EXPECT_LT(n.tail<3>().norm(), 1e-13);
  }
}

TEST(Quat, RotationMatrixIsOrthonormalAndMultiplicative) {
  std::mt19937 rng(3);
  for (int i = 0; i < 50; ++i) {
    const Quatd p = random_unit(rng), q = random_unit(rng);
    const Mat3d R = quat_to_matrix(p);
    EXPECT_LT((R * R.transpose() - Mat3d::Identity()).norm(), 1e-13);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-13);
    EXPECT_LT((quat_to_matrix(quat_mul(p, q)) - R * quat_to_matrix(q)).norm(), 1e-13);
    // Active rotation: q (x) (0, v) (x) q* equals R(q) v.
    const Vec3d v = random_vec(rng, 1.0);
    const Quatd pv = quat_mul(quat_mul(p, Quatd(0, v[0], v[1], v[2])), quat_conj(p));
    EXPECT_LT((pv.tail<3>() - quat_rotate(p, v)).norm(), 1e-13);
    // Matrix -> quaternion round trip (up to sign).
    const Quatd back = quat_from_matrix(R);
    EXPECT_NEAR(std::abs(back.dot(p)), 1.0, 1e-12);
  }
}

TEST(Quat, ExpLogRoundTripAndAntipodalInvariance) {
  std::mt19937 rng(4);
  for (int i = 0; i < 200; ++i) {
    Vec3d v = random_vec(rng, 1.0);
    if (v.norm() >= M_PI - 1e-3) v *= 2.0 / v.norm();
    const Quatd q = quat_exp(v);
    EXPECT_NEAR(q.norm(), 1.0, 1e-14);
    EXPECT_LT((quat_log(q) - v).norm(), 1e-12);
    EXPECT_LT((quat_log(Quatd(-q)) - v).norm(), 1e-12);
  }
  // Rotation angle is |v| itself.
  const Quatd q = quat_exp(Vec3d(0, 0, M_PI / 2));
  EXPECT_LT((quat_rotate(q, Vec3d(1, 0, 0)) - Vec3d(0, 1, 0)).norm(), 1e-14);
}

TEST(Quat, ExpSmallAngleIsContinuous) {
  for (double t : {0.0, 1e-12, 1e-9, 1e-6, 1e-5, 1e-4 * 1.0001}) {
    const Vec3d v(t, -0.5 * t, 0.25 * t);
    const double th = v.norm();
    const Quatd q = quat_exp(v);
    const double k = th > 0 ? std::sin(th / 2) / th : 0.5;
    EXPECT_NEAR(q[0], std::cos(th / 2), 1e-15);
    EXPECT_NEAR(q[1], k * v[0], 1e-18 + 1e-15 * std::abs(v[0]));
  }
  EXPECT_LT(quat_log(quat_identity<double>()).norm(), 1e-300);
}

TEST(Quat, ExpConjugation) {
  std::mt19937 rng(5);
  for (int i = 0; i < 50; ++i) {
    const Quatd q = random_unit(rng);
    const Vec3d v = random_vec(rng, 0.7);
    const Quatd lhs = quat_exp(Vec3d(quat_rotate(q, v)));
    const Quatd rhs = quat_mul(quat_mul(q, quat_exp(v)), quat_conj(q));
    EXPECT_LT((lhs - rhs).norm(), 1e-13);
  }
}

// Spec 1.2: dq = q_t (x) q_{t-1}^* is the left (parent-frame) increment. Its rotation angle is
// the geodesic distance between the two orientations, computed here from the rotation matrices
// (angle of R_b R_a^T), whichever sign the inputs are stored with.
TEST(Quat, DifferentialIncrementAngleIsTheGeodesicDistance) {
  std::mt19937 rng(6);
  for (int i = 0; i < 50; ++i) {
    const Quatd a = random_unit(rng);
    const Quatd b = quat_mul(quat_exp(random_vec(rng, 0.8)), a);
    const Mat3d Rrel = quat_to_matrix(b) * quat_to_matrix(a).transpose();
    const double geodesic = std::acos(std::clamp((Rrel.trace() - 1) / 2, -1.0, 1.0));
    for (const Quatd& as : {a, Quatd(-a)}) {
      const Quatd dq = quat_mul(b, quat_conj(as));
      EXPECT_NEAR(quat_log(dq).norm(), geodesic, 1e-9);
      // Left increment: R(dq) = R(b) R(a)^T (not R(a)^T R(b), the right one).
      EXPECT_LT((quat_to_matrix(dq) - Rrel).norm(), 1e-12);
    }
  }
}

TEST(Quat, WrapIsFlooredModulo) {
  EXPECT_NEAR(wrap_angle(M_PI), -M_PI, 1e-15);
  EXPECT_NEAR(wrap_angle(-M_PI), -M_PI, 1e-15);
  EXPECT_NEAR(wrap_angle(3 * M_PI + 0.1), -M_PI + 0.1, 1e-12);
  EXPECT_NEAR(wrap_angle(-3 * M_PI - 0.1), M_PI - 0.1, 1e-12);
  EXPECT_NEAR(wrap_angle(0.5), 0.5, 1e-15);
}

TEST(Quat, EulerZyxMatchesComposedAxisRotations) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.4, 1.4);
  for (int i = 0; i < 50; ++i) {
    const double x = u(rng), y = u(rng), z = u(rng);
    // ZYX: R = Rz(z) Ry(y) Rx(x).
    const Quatd q = quat_mul(quat_mul(quat_exp(Vec3d(0, 0, z)), quat_exp(Vec3d(0, y, 0))),
                             quat_exp(Vec3d(x, 0, 0)));
    const Vec3d e = quat_to_euler_zyx(q);
    EXPECT_NEAR(e[0], x, 1e-12);
    EXPECT_NEAR(e[1], y, 1e-12);
    EXPECT_NEAR(e[2], z, 1e-12);
  }
}

TEST(Quat, MirrorRuleIsReflection) {
  // (w, x, -y, -z) gives M R M with M = diag(-1, 1, 1) (spec 6.5).
  std::mt19937 rng(8);
  const Mat3d M = Vec3d(-1, 1, 1).asDiagonal();
  for (int i = 0; i < 20; ++i) {
    const Quatd q = random_unit(rng);
    const Quatd m(q[0], q[1], -q[2], -q[3]);
    EXPECT_LT((quat_to_matrix(m) - M * quat_to_matrix(q) * M).norm(), 1e-13);
  }
}

TEST(Quat, SlerpEndpointsAndMidpoint) {
  const Quatd a = quat_identity<double>();
  const Quatd b = quat_exp(Vec3d(0, 0, 1.0));
  EXPECT_LT((quat_slerp(a, b, 0.0) - a).norm(), 1e-14);
  EXPECT_LT((quat_slerp(a, b, 1.0) - b).norm(), 1e-14);
  EXPECT_LT((quat_slerp(a, b, 0.5) - quat_exp(Vec3d(0, 0, 0.5))).norm(), 1e-14);
  // Takes the short way round when b is given with the other sign.
  EXPECT_LT((quat_slerp(a, Quatd(-b), 0.5) - quat_exp(Vec3d(0, 0, 0.5))).norm(), 1e-14);
}

}  // namespace
}  // namespace motron
