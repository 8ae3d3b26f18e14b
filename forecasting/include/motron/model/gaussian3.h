// Fixed-size primitives of Motron's output distribution (spec 4.1, 4.2, 13.3) with their
// derivatives: the covariance head's Cholesky factor, the closed-form 3x3 Cholesky solve of a
// covariance, the Gaussian log density, the Log map's Jacobian and the gradient of the
// homogeneous rotation matrix R(q). Header-only so the finite-difference tests can reach each
// piece; everything is fixed-size Eigen and allocation-free.
#pragma once

#include <Eigen/Core>
#include <cmath>

#include "motron/quat.h"

namespace motron {

template <typename S>
using Mat34 = Eigen::Matrix<S, 3, 4>;

// Correlation factor of the covariance head (spec 4.1) and what its backward needs.
// With a = rho~12, b = rho~13, c = rho~23 and the partial-correlation reparameterisation
// rho23 = ab + c sqrt((1-a^2)(1-b^2)), the spec's Cholesky factor of C simplifies exactly to
//   Lc = [[1, 0, 0], [a, sqrt(1-a^2), 0], [b, c sqrt(1-b^2), sqrt((1-b^2)(1-c^2))]],
// which is always a valid factor since |a|, |b|, |c| <= 0.99.
template <typename S>
struct CovHead {
  S sigma[3];    // per-axis std: exp(raw[i]) * scale
  S a, b, c;     // rho~12, rho~13, rho~23
  S sa, sb, sc;  // sqrt(1 - a^2), ...
  Mat3<S> L;     // diag(sigma) Lc (lower triangular)
};

// From the activations: ex[i] = exp(raw[i]) and th[i] = tanh(raw[3 + i]), i = 0..2, so callers
// can evaluate the transcendentals for a whole batch at once with SIMD.
template <typename S>
inline void cov_head_from_activations(const S* ex, const S* th, S scale, CovHead<S>& h) {
  for (int i = 0; i < 3; ++i) h.sigma[i] = ex[i] * scale;
  h.a = S(0.99) * th[0];
  h.b = S(0.99) * th[1];
  h.c = S(0.99) * th[2];
  h.sa = std::sqrt(S(1) - h.a * h.a);
  h.sb = std::sqrt(S(1) - h.b * h.b);
  h.sc = std::sqrt(S(1) - h.c * h.c);
  const S s0 = h.sigma[0], s1 = h.sigma[1], s2 = h.sigma[2];
  h.L << s0, S(0), S(0),          //
      s1 * h.a, s1 * h.sa, S(0),  //
      s2 * h.b, s2 * h.c * h.sb, s2 * h.sb * h.sc;
}

// raw = 6 head outputs: sigma = exp(raw[0:3]) * scale, rho~ = 0.99 tanh(raw[3:6]).
template <typename S>
inline void cov_head_forward(const S* raw, S scale, CovHead<S>& h) {
  const S ex[3] = {std::exp(raw[0]), std::exp(raw[1]), std::exp(raw[2])};
  const S th[3] = {std::tanh(raw[3]), std::tanh(raw[4]), std::tanh(raw[5])};
  cov_head_from_activations(ex, th, scale, h);
}

// Given G = dF/dL (only the lower triangle is read), writes dF/draw[0:6].
template <typename S>
inline void cov_head_backward(const CovHead<S>& h, const Mat3<S>& G, S* d_raw) {
  const S s1 = h.sigma[1], s2 = h.sigma[2];
  d_raw[0] = G(0, 0) * h.sigma[0];
  d_raw[1] = (G(1, 0) * h.a + G(1, 1) * h.sa) * s1;
  d_raw[2] = (G(2, 0) * h.b + G(2, 1) * h.c * h.sb + G(2, 2) * h.sb * h.sc) * s2;
  const S da = s1 * (G(1, 0) - G(1, 1) * h.a / h.sa);
  const S db = s2 * (G(2, 0) - (G(2, 1) * h.c + G(2, 2) * h.sc) * h.b / h.sb);
  const S dc = s2 * h.sb * (G(2, 1) - G(2, 2) * h.c / h.sc);
  // d(0.99 tanh x)/dx = 0.99 (1 - tanh^2) = 0.99 - rho~^2 / 0.99.
  d_raw[3] = da * (S(0.99) - h.a * h.a / S(0.99));
  d_raw[4] = db * (S(0.99) - h.b * h.b / S(0.99));
  d_raw[5] = dc * (S(0.99) - h.c * h.c / S(0.99));
}

// L L^T without the zero products.
template <typename S>
inline Mat3<S> lower_outer(const Mat3<S>& L) {
  Mat3<S> D;
  D(0, 0) = L(0, 0) * L(0, 0);
  D(1, 0) = L(1, 0) * L(0, 0);
  D(2, 0) = L(2, 0) * L(0, 0);
  D(1, 1) = L(1, 0) * L(1, 0) + L(1, 1) * L(1, 1);
  D(2, 1) = L(2, 0) * L(1, 0) + L(2, 1) * L(1, 1);
  D(2, 2) = L(2, 0) * L(2, 0) + L(2, 1) * L(2, 1) + L(2, 2) * L(2, 2);
  D(0, 1) = D(1, 0);
  D(0, 2) = D(2, 0);
  D(1, 2) = D(2, 1);
  return D;
}

// Closed-form Cholesky of a symmetric positive definite 3x3 Sigma: returns the inverse of its
// factor, Li = chol(Sigma)^-1 (lower triangular), and log det Sigma. Sigma^-1 = Li^T Li.
template <typename S>
inline void spd3_inverse_factor(const Mat3<S>& Sg, Mat3<S>& Li, S& logdet) {
  const S l00 = std::sqrt(Sg(0, 0));
  const S i00 = S(1) / l00;
  const S l10 = Sg(1, 0) * i00, l20 = Sg(2, 0) * i00;
  const S l11 = std::sqrt(Sg(1, 1) - l10 * l10);
  const S i11 = S(1) / l11;
  const S l21 = (Sg(2, 1) - l20 * l10) * i11;
  const S l22 = std::sqrt(Sg(2, 2) - l20 * l20 - l21 * l21);
  const S i22 = S(1) / l22;
  logdet = S(2) * std::log(l00 * l11 * l22);
  // Inverse of a lower-triangular 3x3.
  Li.setZero();
  Li(0, 0) = i00;
  Li(1, 1) = i11;
  Li(2, 2) = i22;
  Li(1, 0) = -l10 * i00 * i11;
  Li(2, 1) = -l21 * i11 * i22;
  Li(2, 0) = (l10 * l21 - l11 * l20) * i00 * i11 * i22;
}

// Sigma^-1 = Li^T Li for lower-triangular Li.
template <typename S>
inline Mat3<S> inverse_from_factor(const Mat3<S>& Li) {
  Mat3<S> P;
  P(0, 0) = Li(0, 0) * Li(0, 0) + Li(1, 0) * Li(1, 0) + Li(2, 0) * Li(2, 0);
  P(1, 1) = Li(1, 1) * Li(1, 1) + Li(2, 1) * Li(2, 1);
  P(2, 2) = Li(2, 2) * Li(2, 2);
  P(1, 0) = P(0, 1) = Li(1, 1) * Li(1, 0) + Li(2, 1) * Li(2, 0);
  P(2, 0) = P(0, 2) = Li(2, 2) * Li(2, 0);
  P(2, 1) = P(1, 2) = Li(2, 2) * Li(2, 1);
  return P;
}

// R S R^T for symmetric S (only the 6 distinct entries are computed).
template <typename S>
inline Mat3<S> sandwich(const Mat3<S>& R, const Mat3<S>& Sg) {
  S M[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      M[i][j] = R(i, 0) * Sg(0, j) + R(i, 1) * Sg(1, j) + R(i, 2) * Sg(2, j);
  Mat3<S> out;
  for (int i = 0; i < 3; ++i)
    for (int j = i; j < 3; ++j)
      out(i, j) = out(j, i) = M[i][0] * R(j, 0) + M[i][1] * R(j, 1) + M[i][2] * R(j, 2);
  return out;
}

// General 3x3 product without Eigen's expression machinery (which GCC does not always inline).
template <typename S>
inline Mat3<S> mul3(const Mat3<S>& X, const Mat3<S>& Y) {
  Mat3<S> out;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      out(i, j) = X(i, 0) * Y(0, j) + X(i, 1) * Y(1, j) + X(i, 2) * Y(2, j);
  return out;
}

constexpr double kLog2Pi = 1.8378770664093454836;

// log N(e; 0, Sigma) from Sigma^-1 and log det Sigma. Also returns u = Sigma^-1 e, from which
// d/de = -u and d/dSigma = (u u^T - Sigma^-1) / 2.
template <typename S>
inline S gaussian3_logprob(const Vec3<S>& e, const Mat3<S>& Sinv, S logdet, Vec3<S>& u) {
  u = Sinv * e;
  return S(-0.5) * (e.dot(u) + logdet + S(3 * kLog2Pi));
}

// Log map (spec 1.1) with its 3x4 Jacobian de/dq, for any (not necessarily unit) q.
// With s = |u| (u the vector part), e = f(s, w) u, f = phi/s, phi = wrap(2 atan2(s, w)); the wrap
// only shifts phi by a constant, so phi = 2 atan(s/w) for w != 0 and
//   de/du = f I + g u u^T with g = (df/ds)/s,   de/dw = -2 u / (w^2 + s^2).
// For s << |w| f and g use their series in (s/w)^2, avoiding the cancellation in g.
template <typename S>
inline Vec3<S> quat_log_jacobian(const Quat<S>& q, Mat34<S>& J) {
  const S w = q[0];
  const Vec3<S> u = q.template tail<3>();
  const S s2 = u.squaredNorm();
  const S n2 = s2 + w * w;
  if (n2 == S(0)) {
    J.setZero();
    return Vec3<S>::Zero();
  }
  S f, g;
  const S x2 = w != S(0) ? s2 / (w * w) : S(1);
  if (x2 < S(1e-4)) {
    const S iw = S(1) / w;
    f = S(2) * iw * (S(1) - x2 / S(3) + x2 * x2 / S(5) - x2 * x2 * x2 / S(7));
    g = iw * iw * iw * (S(-4) / S(3) + S(8) / S(5) * x2 - S(12) / S(7) * x2 * x2);
  } else {
    const S s = std::sqrt(s2);
    // 2 atan2(s, w) lies in [0, 2 pi], where wrap_angle reduces to one subtraction.
    S phi = S(2) * std::atan2(s, w);
    if (phi >= S(M_PI)) phi -= S(2 * M_PI);
    f = phi / s;
    g = (S(2) * w / n2 - f) / s2;
  }
  J.col(0) = u * (S(-2) / n2);
  J.template rightCols<3>() = g * (u * u.transpose());
  J(0, 1) += f;
  J(1, 2) += f;
  J(2, 3) += f;
  return f * u;
}

// Gradient with respect to q of sum_ij G_ij R(q)_ij, R the homogeneous rotation matrix
// (quat_to_matrix).
template <typename S>
inline Quat<S> quat_matrix_grad(const Quat<S>& q, const Mat3<S>& G) {
  const S w = q[0], x = q[1], y = q[2], z = q[3];
  const S d = G(0, 0) + G(1, 1) + G(2, 2);
  const S a = G(0, 0) - G(1, 1) - G(2, 2);  // coefficient pattern of x^2 on the diagonal
  const S b = -G(0, 0) + G(1, 1) - G(2, 2);
  const S c = -G(0, 0) - G(1, 1) + G(2, 2);
  const S s01 = G(0, 1) + G(1, 0), s02 = G(0, 2) + G(2, 0), s12 = G(1, 2) + G(2, 1);
  const S k01 = G(1, 0) - G(0, 1), k02 = G(0, 2) - G(2, 0), k12 = G(2, 1) - G(1, 2);
  return Quat<S>(
      S(2) * (w * d + x * k12 + y * k02 + z * k01), S(2) * (x * a + y * s01 + z * s02 + w * k12),
      S(2) * (y * b + x * s01 + z * s12 + w * k02), S(2) * (z * c + x * s02 + y * s12 + w * k01));
}

}  // namespace motron
