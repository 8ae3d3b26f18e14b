// Quaternion and SO(3) maths shared by the whole project.
//
// Quaternions are plain Eigen 4-vectors laid out (w, x, y, z), scalar first, Hamilton product.
// We deliberately do not use Eigen::Quaternion: it stores (x, y, z, w) and its coefficient order
// is a classic source of silent bugs when data is copied to and from flat arrays.
// Everything is templated on the scalar so the forecaster runs in float while gradient checks
// run in double (spec section 12.7).
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace motron {

template <typename S>
using Quat = Eigen::Matrix<S, 4, 1>;
template <typename S>
using Vec3 = Eigen::Matrix<S, 3, 1>;
template <typename S>
using Mat3 = Eigen::Matrix<S, 3, 3>;
template <typename S>
using Mat4 = Eigen::Matrix<S, 4, 4>;

using Quatd = Quat<double>;
using Quatf = Quat<float>;
using Vec3d = Vec3<double>;
using Mat3d = Mat3<double>;

template <typename S>
inline Quat<S> quat_identity() {
  return Quat<S>(S(1), S(0), S(0), S(0));
}

template <typename S>
inline Quat<S> quat_conj(const Quat<S>& q) {
  return Quat<S>(q[0], -q[1], -q[2], -q[3]);
}

// Left-multiplication matrix: p (x) q = quat_left_matrix(p) * q.
template <typename S>
inline Mat4<S> quat_left_matrix(const Quat<S>& p) {
  Mat4<S> L;
  L << p[0], -p[1], -p[2], -p[3],  //
      p[1], p[0], -p[3], p[2],     //
      p[2], p[3], p[0], -p[1],     //
      p[3], -p[2], p[1], p[0];
  return L;
}

// Right-multiplication matrix: p (x) q = quat_right_matrix(q) * p.
template <typename S>
inline Mat4<S> quat_right_matrix(const Quat<S>& q) {
  Mat4<S> R;
  R << q[0], -q[1], -q[2], -q[3],  //
      q[1], q[0], q[3], -q[2],     //
      q[2], -q[3], q[0], q[1],     //
      q[3], q[2], -q[1], q[0];
  return R;
}

template <typename S>
inline Quat<S> quat_mul(const Quat<S>& p, const Quat<S>& q) {
  return Quat<S>(p[0] * q[0] - p[1] * q[1] - p[2] * q[2] - p[3] * q[3],
                 p[0] * q[1] + p[1] * q[0] + p[2] * q[3] - p[3] * q[2],
                 p[0] * q[2] - p[1] * q[3] + p[2] * q[0] + p[3] * q[1],
                 p[0] * q[3] + p[1] * q[2] - p[2] * q[1] + p[3] * q[0]);
}

// Rotation matrix of q in its homogeneous form (spec 1.1). For a non-unit q this is |q|^2 times
// a rotation, which is what the model's un-renormalised quaternions require.
template <typename S>
inline Mat3<S> quat_to_matrix(const Quat<S>& q) {
  const S w = q[0], x = q[1], y = q[2], z = q[3];
  Mat3<S> R;
  R << w * w + x * x - y * y - z * z, S(2) * (x * y - w * z), S(2) * (x * z + w * y),  //
      S(2) * (x * y + w * z), w * w - x * x + y * y - z * z, S(2) * (y * z - w * x),   //
      S(2) * (x * z - w * y), S(2) * (y * z + w * x), w * w - x * x - y * y + z * z;
  return R;
}

template <typename S>
inline Vec3<S> quat_rotate(const Quat<S>& q, const Vec3<S>& v) {
  return quat_to_matrix(q) * v;
}

// Shepperd's method; returns w >= 0.
template <typename S>
inline Quat<S> quat_from_matrix(const Mat3<S>& R) {
  Quat<S> q;
  const S tr = R.trace();
  if (tr > R(0, 0) && tr > R(1, 1) && tr > R(2, 2)) {
    const S s = std::sqrt(tr + S(1)) * S(2);
    q << S(0.25) * s, (R(2, 1) - R(1, 2)) / s, (R(0, 2) - R(2, 0)) / s, (R(1, 0) - R(0, 1)) / s;
  } else if (R(0, 0) > R(1, 1) && R(0, 0) > R(2, 2)) {
    const S s = std::sqrt(S(1) + R(0, 0) - R(1, 1) - R(2, 2)) * S(2);
    q << (R(2, 1) - R(1, 2)) / s, S(0.25) * s, (R(0, 1) + R(1, 0)) / s, (R(0, 2) + R(2, 0)) / s;
  } else if (R(1, 1) > R(2, 2)) {
    const S s = std::sqrt(S(1) + R(1, 1) - R(0, 0) - R(2, 2)) * S(2);
    q << (R(0, 2) - R(2, 0)) / s, (R(0, 1) + R(1, 0)) / s, S(0.25) * s, (R(1, 2) + R(2, 1)) / s;
  } else {
    const S s = std::sqrt(S(1) + R(2, 2) - R(0, 0) - R(1, 1)) * S(2);
    q << (R(1, 0) - R(0, 1)) / s, (R(0, 2) + R(2, 0)) / s, (R(1, 2) + R(2, 1)) / s, S(0.25) * s;
  }
  if (q[0] < S(0)) q = -q;
  return q / q.norm();
}

// Exp map (spec 1.1): rotation vector v -> (cos(|v|/2), sin(|v|/2) v/|v|). The small-angle
// branch uses the series of sin(t/2)/t so that values and derivatives stay finite at 0.
template <typename S>
inline Quat<S> quat_exp(const Vec3<S>& v) {
  const S th2 = v.squaredNorm();
  S c, k;  // cos(th/2), sin(th/2)/th
  if (th2 < S(1e-8)) {
    c = S(1) - th2 / S(8) + th2 * th2 / S(384);
    k = S(0.5) - th2 / S(48) + th2 * th2 / S(3840);
  } else {
    const S th = std::sqrt(th2);
    c = std::cos(th / S(2));
    k = std::sin(th / S(2)) / th;
  }
  return Quat<S>(c, k * v[0], k * v[1], k * v[2]);
}

// Floored modulo wrap to [-pi, pi) (spec 1.1). std::fmod keeps the sign of x, so it is not used
// directly.
template <typename S>
inline S wrap_angle(S a) {
  const S two_pi = S(2 * M_PI);
  S r = std::fmod(a + S(M_PI), two_pi);
  if (r < S(0)) r += two_pi;
  return r - S(M_PI);
}

// Log map (spec 1.1): minimal-angle rotation vector, antipodally invariant (Log(-q) = Log(q)).
template <typename S>
inline Vec3<S> quat_log(const Quat<S>& q) {
  const Vec3<S> u = q.template tail<3>();
  const S s = u.norm();
  if (s <= S(1e-12)) {
    // 2 atan2(s, w)/s -> 2/w; with w < 0 the wrapped angle flips sign, which 2/w captures.
    return q[0] == S(0) ? Vec3<S>::Zero() : Vec3<S>(u * (S(2) / q[0]));
  }
  const S phi = wrap_angle(S(2) * std::atan2(s, q[0]));
  return u * (phi / s);
}

template <typename S>
inline Quat<S> quat_normalized(const Quat<S>& q) {
  return q / q.norm();
}

// Spherical linear interpolation along the shorter arc.
template <typename S>
inline Quat<S> quat_slerp(const Quat<S>& a, const Quat<S>& b_in, S t) {
  Quat<S> b = b_in;
  S d = a.dot(b);
  if (d < S(0)) {
    b = -b;
    d = -d;
  }
  if (d > S(0.9995)) return quat_normalized<S>(a + t * (b - a));
  const S th = std::acos(std::min(d, S(1)));
  const S s = std::sin(th);
  return (std::sin((S(1) - t) * th) / s) * a + (std::sin(t * th) / s) * b;
}

// Rotation about a unit axis by angle (radians).
template <typename S>
inline Quat<S> quat_axis_angle(const Vec3<S>& axis, S angle) {
  return quat_exp<S>(axis.normalized() * angle);
}

// ZYX Euler angles as used by the H3.6M MAE-L2 metric (spec 8): (phi_x, theta_y, psi_z).
template <typename S>
inline Vec3<S> quat_to_euler_zyx(const Quat<S>& q) {
  const S w = q[0], x = q[1], y = q[2], z = q[3];
  const S sy = std::min(S(1), std::max(S(-1), S(2) * (w * y - x * z)));
  return Vec3<S>(std::atan2(S(2) * (w * x + y * z), S(1) - S(2) * (x * x + y * y)), std::asin(sy),
                 std::atan2(S(2) * (w * z + x * y), S(1) - S(2) * (y * y + z * z)));
}

}  // namespace motron
