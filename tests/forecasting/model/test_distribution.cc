// Inference-side distribution functions: covariance integration (checked by Monte Carlo, spec
// 11), sampling (mode frequencies, start noise, shared mode, reproducibility), ML-mode, W-Mean
// and position point estimates.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include <Eigen/LU>

#include "motron/model/distribution.h"
#include "motron/model/gaussian3.h"
#include "motron/quat.h"

namespace motron {
namespace {

using RowMat3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

Quatd random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> n;
  Quatd q(n(rng), n(rng), n(rng), n(rng));
  return q / q.norm();
}

Vec3d random_vec(std::mt19937_64& rng, double scale) {
  std::normal_distribution<double> n;
  return Vec3d(n(rng), n(rng), n(rng)) * scale;
}

// Decoder-like outputs: mu_t = dq_t (x) mu_{t-1} from q0, as the decoder produces them.
struct Outputs {
  int B, T, N, Z;
  std::vector<double> logits, q0, dq, mu, w, p0, m, wp;
  double f = 25;

  Outputs(int B_, int T_, int N_, int Z_, double sigma, unsigned seed)
      : B(B_), T(T_), N(N_), Z(Z_) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> n;
    const size_t cells = size_t(B) * T * N * Z;
    logits.resize(B * Z);
    for (double& x : logits) x = n(rng);
    q0.resize(4 * B * N);
    dq.resize(4 * cells);
    mu.resize(4 * cells);
    w.resize(6 * cells);
    for (int b = 0; b < B; ++b)
      for (int j = 0; j < N; ++j) {
        const Quatd q = random_unit(rng);
        Eigen::Map<Quatd>{&q0[4 * (b * N + j)]} = q;
        for (int k = 0; k < Z; ++k) {
          Quatd prev = q;
          for (int t = 0; t < T; ++t) {
            const size_t i = ((size_t(b) * T + t) * N + j) * Z + k;
            const Quatd d = quat_exp(random_vec(rng, 0.3));
            prev = quat_mul(d, prev);
            Eigen::Map<Quatd>{&dq[4 * i]} = d;
            Eigen::Map<Quatd>{&mu[4 * i]} = prev;
            for (int c = 0; c < 3; ++c) w[6 * i + c] = std::log(sigma) + 0.3 * n(rng);
            for (int c = 3; c < 6; ++c) w[6 * i + c] = 0.7 * n(rng);
          }
        }
      }
    p0.resize(3 * B);
    for (double& x : p0) x = n(rng);
    m.resize(size_t(B) * T * Z * 3);
    wp.resize(size_t(B) * T * Z * 6);
    for (double& x : m) x = 0.05 * n(rng);
    for (size_t i = 0; i < wp.size(); ++i)
      wp[i] = i % 6 < 3 ? std::log(sigma * f) + 0.3 * n(rng) : 0.7 * n(rng);
  }

  MixtureView<double> view(bool position = true) const {
    MixtureView<double> v;
    v.B = B, v.T = T, v.N = N, v.Z = Z;
    v.logits = logits.data(), v.q0 = q0.data(), v.dq = dq.data(), v.mu = mu.data(), v.w = w.data();
    if (position) v.p0 = p0.data(), v.m = m.data(), v.wp = wp.data(), v.velocity_factor = f;
    return v;
  }
};

Mat3d empirical_cov(const std::vector<Vec3d>& xs, Vec3d* mean_out = nullptr) {
  Vec3d mean = Vec3d::Zero();
  for (const Vec3d& x : xs) mean += x;
  mean /= double(xs.size());
  Mat3d C = Mat3d::Zero();
  for (const Vec3d& x : xs) C += (x - mean) * (x - mean).transpose();
  if (mean_out) *mean_out = mean;
  return C / double(xs.size() - 1);
}

// Spec 11: cov of Log(q (x) (dq (x) mu)*) with q = Exp(eta) dq Exp(eps) mu approaches
// Sigma_dq + R Sigma_prev R^T, with a relative error O(sigma).
TEST(Distribution, CovarianceCompositionMonteCarlo) {
  std::mt19937_64 rng(101);
  std::normal_distribution<double> n;
  for (double sigma : {0.1, 0.02}) {
    const Quatd dq = quat_exp(random_vec(rng, 0.5)), mu = random_unit(rng);
    const double raw_prev[6] = {
        std::log(sigma), std::log(1.5 * sigma), std::log(0.7 * sigma), 0.5, -0.3, 0.8};
    const double raw_dq[6] = {
        std::log(0.8 * sigma), std::log(sigma), std::log(1.2 * sigma), -0.6, 0.2, 0.4};
    CovHead<double> hp, hd;
    cov_head_forward(raw_prev, 1.0, hp);
    cov_head_forward(raw_dq, 1.0, hd);
    const Mat3d R = quat_to_matrix(dq);
    const Mat3d expect = lower_outer(hd.L) + R * lower_outer(hp.L) * R.transpose();
    const Quatd mean = quat_mul(dq, mu);
    std::vector<Vec3d> es;
    const int count = 200000;
    for (int i = 0; i < count; ++i) {
      const Vec3d eps = hp.L * Vec3d(n(rng), n(rng), n(rng));
      const Vec3d eta = hd.L * Vec3d(n(rng), n(rng), n(rng));
      const Quatd q = quat_mul(quat_mul(quat_exp(eta), dq), quat_mul(quat_exp(eps), mu));
      es.push_back(quat_log(quat_mul(q, quat_conj(mean))));
    }
    const double rel = (empirical_cov(es) - expect).norm() / expect.norm();
    // Monte-Carlo noise ~ sqrt(2/count) = 0.3 %; the linearisation error is far below that at
    // these sigmas (measured 0.4 % at 0.1, 0.2 % at 0.02).
    EXPECT_LT(rel, 0.02) << sigma;
  }
}

// Integrated covariances from rotation_covariances match direct recursion and sampled
// trajectories (with pi concentrated on one mode).
TEST(Distribution, SampledTrajectoriesMatchIntegratedCovariances) {
  const int T = 6, N = 2, Z = 2;
  Outputs o(1, T, N, Z, 0.03, 102);
  o.logits = {8.0, -8.0};  // pi_0 = 1 - 1e-7
  const MixtureView<double> v = o.view();
  std::vector<double> Sig(size_t(T) * N * Z * 9), mup(size_t(T) * Z * 3), Sigp(size_t(T) * Z * 9);
  rotation_covariances(v, Sig.data());
  position_components(v, mup.data(), Sigp.data());
  // Direct recursion for one (n, k).
  {
    Mat3d S = 1e-4 * Mat3d::Identity();
    for (int t = 0; t < T; ++t) {
      const size_t i = (size_t(t) * N + 1) * Z + 1;
      CovHead<double> h;
      cov_head_forward(&o.w[6 * i], 1.0, h);
      const Mat3d R = quat_to_matrix(Quatd(Eigen::Map<const Quatd>(&o.dq[4 * i])));
      S = h.L * h.L.transpose() + R * S * R.transpose();
      EXPECT_LT((S - RowMat3(Eigen::Map<const RowMat3>(&Sig[9 * i]))).norm(), 1e-14);
    }
  }
  const int count = 40000;
  std::vector<double> qs(size_t(count) * T * N * 4), ps(size_t(count) * T * 3);
  std::vector<int> ks(count);
  sample_mixture(v, count, 7, qs.data(), ps.data(), ks.data());
  for (int t = 0; t < T; ++t) {
    for (int n = 0; n < N; ++n) {
      const size_t i = (size_t(t) * N + n) * Z + 0;
      const Quatd mean = Eigen::Map<const Quatd>(&o.mu[4 * i]);
      std::vector<Vec3d> es;
      for (int s = 0; s < count; ++s) {
        if (ks[s] != 0) continue;
        const Quatd q = Eigen::Map<const Quatd>(&qs[4 * ((size_t(s) * T + t) * N + n)]);
        es.push_back(quat_log(quat_mul(q, quat_conj(mean))));
      }
      Vec3d emean;
      const Mat3d C = empirical_cov(es, &emean);
      const Mat3d expect = Eigen::Map<const RowMat3>(&Sig[9 * i]);
      EXPECT_LT((C - expect).norm() / expect.norm(), 0.03) << "t=" << t << " n=" << n;
      EXPECT_LT(emean.norm(), 0.1 * std::sqrt(expect.trace()));
    }
    // Position: exact Gaussian sums.
    std::vector<Vec3d> xs;
    for (int s = 0; s < count; ++s)
      if (ks[s] == 0) xs.push_back(Eigen::Map<const Vec3d>(&ps[3 * (size_t(s) * T + t)]));
    Vec3d emean;
    const Mat3d C = empirical_cov(xs, &emean);
    const Mat3d expect = Eigen::Map<const RowMat3>(&Sigp[9 * (size_t(t) * Z)]);
    const Vec3d mexp = Eigen::Map<const Vec3d>(&mup[3 * (size_t(t) * Z)]);
    EXPECT_LT((C - expect).norm() / expect.norm(), 0.03) << t;
    EXPECT_LT((emean - mexp).norm(), 0.05 * std::sqrt(expect.trace())) << t;
  }
}

// Calibration factors (MixtureView::rotation_noise_scale / position_noise_scale): each step's
// integrated covariance is c_t^2 times the uncalibrated one (the recursion itself unscaled), the
// samples follow them, and factors of 1 change no bit of a sample.
TEST(Distribution, CalibrationFactorsScaleTheIncrementNoise) {
  const int T = 5, N = 2, Z = 2;
  Outputs o(1, T, N, Z, 0.03, 104);
  o.logits = {8.0, -8.0};
  const std::vector<double> cr = {2.0, 0.5, 1.5, 1.0, 3.0}, cp = {0.5, 2.5, 1.0, 2.0, 0.7};
  MixtureView<double> v = o.view();
  v.rotation_noise_scale = cr.data();
  v.position_noise_scale = cp.data();
  std::vector<double> Sig(size_t(T) * N * Z * 9), mup(size_t(T) * Z * 3), Sigp(size_t(T) * Z * 9);
  rotation_covariances(v, Sig.data());
  position_components(v, mup.data(), Sigp.data());
  Mat3d S = 1e-4 * Mat3d::Identity(), Sp = 1e-4 * Mat3d::Identity();
  for (int t = 0; t < T; ++t) {
    const size_t i = (size_t(t) * N + 1) * Z + 0;
    CovHead<double> h;
    cov_head_forward(&o.w[6 * i], 1.0, h);
    const Mat3d R = quat_to_matrix(Quatd(Eigen::Map<const Quatd>(&o.dq[4 * i])));
    S = h.L * h.L.transpose() + R * S * R.transpose();
    EXPECT_LT((cr[t] * cr[t] * S - RowMat3(Eigen::Map<const RowMat3>(&Sig[9 * i]))).norm(), 1e-14)
        << t;
    CovHead<double> hp;
    cov_head_forward(&o.wp[6 * (size_t(t) * Z)], 1.0 / o.f, hp);
    Sp += hp.L * hp.L.transpose();
    EXPECT_LT((cp[t] * cp[t] * Sp - RowMat3(Eigen::Map<const RowMat3>(&Sigp[9 * (size_t(t) * Z)])))
                  .norm(),
              1e-14)
        << t;
  }
  const int count = 40000;
  std::vector<double> qs(size_t(count) * T * N * 4), ps(size_t(count) * T * 3);
  std::vector<int> ks(count);
  sample_mixture(v, count, 9, qs.data(), ps.data(), ks.data());
  for (int t = 0; t < T; ++t) {
    const size_t i = (size_t(t) * N + 1) * Z + 0;
    const Quatd mean = Eigen::Map<const Quatd>(&o.mu[4 * i]);
    std::vector<Vec3d> es, xs;
    for (int s = 0; s < count; ++s) {
      if (ks[s] != 0) continue;
      const Quatd q = Eigen::Map<const Quatd>(&qs[4 * ((size_t(s) * T + t) * N + 1)]);
      es.push_back(quat_log(quat_mul(q, quat_conj(mean))));
      xs.push_back(Eigen::Map<const Vec3d>(&ps[3 * (size_t(s) * T + t)]));
    }
    const Mat3d expect = Eigen::Map<const RowMat3>(&Sig[9 * i]);
    EXPECT_LT((empirical_cov(es) - expect).norm() / expect.norm(), 0.04) << t;
    const Mat3d expect_p = Eigen::Map<const RowMat3>(&Sigp[9 * (size_t(t) * Z)]);
    EXPECT_LT((empirical_cov(xs) - expect_p).norm() / expect_p.norm(), 0.04) << t;
  }
  // Factors of 1: the same samples as without any, to the bit.
  const std::vector<double> ones(T, 1.0);
  MixtureView<double> v1 = o.view();
  v1.rotation_noise_scale = ones.data();
  v1.position_noise_scale = ones.data();
  std::vector<double> a(size_t(50) * T * N * 4), b(a.size()), pa(size_t(50) * T * 3), pb(pa.size());
  sample_mixture(o.view(), 50, 3, a.data(), pa.data(), static_cast<int*>(nullptr));
  sample_mixture(v1, 50, 3, b.data(), pb.data(), static_cast<int*>(nullptr));
  EXPECT_EQ(a, b);
  EXPECT_EQ(pa, pb);
}

TEST(Distribution, PositionComponentsAreCumulativeSums) {
  Outputs o(2, 4, 1, 3, 0.05, 103);
  const MixtureView<double> v = o.view();
  std::vector<double> mup(2 * 4 * 3 * 3), Sigp(2 * 4 * 3 * 9);
  position_components(v, mup.data(), Sigp.data());
  for (int b = 0; b < 2; ++b)
    for (int k = 0; k < 3; ++k) {
      Vec3d mp = Eigen::Map<const Vec3d>(&o.p0[3 * b]);
      Mat3d S = 1e-4 * Mat3d::Identity();
      for (int t = 0; t < 4; ++t) {
        const size_t i = (size_t(b) * 4 + t) * 3 + k;
        mp += Eigen::Map<const Vec3d>(&o.m[3 * i]);
        const double* raw = &o.wp[6 * i];
        // sigma^p = exp(wp) / f (decision 13.9.8).
        CovHead<double> h;
        const double shifted[6] = {raw[0] - std::log(o.f),
                                   raw[1] - std::log(o.f),
                                   raw[2] - std::log(o.f),
                                   raw[3],
                                   raw[4],
                                   raw[5]};
        cov_head_forward(shifted, 1.0, h);
        S += h.L * h.L.transpose();
        EXPECT_LT((mp - Vec3d(Eigen::Map<const Vec3d>(&mup[3 * i]))).norm(), 1e-14);
        EXPECT_LT((S - RowMat3(Eigen::Map<const RowMat3>(&Sigp[9 * i]))).norm(), 1e-14);
      }
    }
}

TEST(Distribution, ModeFrequenciesApproachPiAndModeIsShared) {
  Outputs o(2, 3, 2, 4, 1e-5, 104);  // tiny noise: samples sit on their component means
  o.logits = {0.3, -0.5, 1.0, 0.0, -1.0, 0.2, 0.1, 0.4};
  const MixtureView<double> v = o.view();
  std::vector<double> pi(8);
  mixture_weights(o.logits.data(), 2, 4, pi.data());
  const int count = 20000;
  std::vector<double> qs(size_t(count) * 2 * 3 * 2 * 4), ps(size_t(count) * 2 * 3 * 3);
  std::vector<int> ks(size_t(count) * 2);
  sample_mixture(v, count, 11, qs.data(), ps.data(), ks.data());
  std::vector<double> mup(2 * 3 * 4 * 3);
  position_components(v, mup.data(), static_cast<double*>(nullptr));
  for (int b = 0; b < 2; ++b) {
    std::vector<int> freq(4, 0);
    for (int s = 0; s < count; ++s) ++freq[ks[size_t(s) * 2 + b]];
    for (int k = 0; k < 4; ++k) {
      const double p = pi[b * 4 + k];
      EXPECT_NEAR(freq[k] / double(count), p, 4 * std::sqrt(p * (1 - p) / count)) << b << k;
    }
  }
  // Every node and the position follow the drawn mode's mean (noise ~0.01 from the start only).
  for (int s = 0; s < 50; ++s)
    for (int b = 0; b < 2; ++b) {
      const int k = ks[size_t(s) * 2 + b];
      for (int t = 0; t < 3; ++t) {
        for (int n = 0; n < 2; ++n) {
          const Quatd q = Eigen::Map<const Quatd>(&qs[4 * (((size_t(s) * 2 + b) * 3 + t) * 2 + n)]);
          const Quatd mu =
              Eigen::Map<const Quatd>(&o.mu[4 * (((size_t(b) * 3 + t) * 2 + n) * 4 + k)]);
          EXPECT_LT(quat_log(quat_mul(q, quat_conj(mu))).norm(), 0.07);
        }
        const Vec3d p = Eigen::Map<const Vec3d>(&ps[3 * ((size_t(s) * 2 + b) * 3 + t)]);
        const Vec3d mp = Eigen::Map<const Vec3d>(&mup[3 * ((size_t(b) * 3 + t) * 4 + k)]);
        EXPECT_LT((p - mp).norm(), 0.07);
      }
    }
}

TEST(Distribution, StartNoiseHasStd001) {
  // Identity increments and negligible step noise: q_1 - q_{H-1} is the start noise alone.
  Outputs o(1, 1, 1, 1, 1e-7, 105);
  Eigen::Map<Quatd>{&o.dq[0]} = quat_identity<double>();
  o.m = {0, 0, 0};
  const MixtureView<double> v = o.view();
  const int count = 50000;
  std::vector<double> qs(size_t(count) * 4), ps(size_t(count) * 3);
  sample_mixture(v, count, 5, qs.data(), ps.data(), static_cast<int*>(nullptr));
  const Quatd q0 = Eigen::Map<const Quatd>(&o.q0[0]);
  const Vec3d p0 = Eigen::Map<const Vec3d>(&o.p0[0]);
  std::vector<Vec3d> er, ep;
  for (int s = 0; s < count; ++s) {
    er.push_back(quat_log(quat_mul(Quatd(Eigen::Map<const Quatd>(&qs[4 * s])), quat_conj(q0))));
    ep.push_back(Vec3d(Eigen::Map<const Vec3d>(&ps[3 * s])) - p0);
  }
  const Mat3d Cr = empirical_cov(er), Cp = empirical_cov(ep);
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(std::sqrt(Cr(a, a)), 0.01, 2e-4);
    EXPECT_NEAR(std::sqrt(Cp(a, a)), 0.01, 2e-4);
  }
  EXPECT_LT(std::abs(Cr(0, 1)), 1e-6);
}

TEST(Distribution, SamplingIsReproducible) {
  Outputs o(2, 3, 2, 3, 0.05, 106);
  const MixtureView<double> v = o.view();
  std::vector<double> a(10 * 2 * 3 * 2 * 4), b(a.size()), c(a.size()), pa(10 * 2 * 3 * 3),
      pb(pa.size());
  sample_mixture(v, 10, 42, a.data(), pa.data(), static_cast<int*>(nullptr));
  sample_mixture(v, 10, 42, b.data(), pb.data(), static_cast<int*>(nullptr));
  sample_mixture(v, 10, 43, c.data(), static_cast<double*>(nullptr), static_cast<int*>(nullptr));
  EXPECT_EQ(a, b);
  EXPECT_EQ(pa, pb);
  EXPECT_NE(a, c);
  // The rotation samples do not depend on whether positions are requested.
  sample_mixture(v, 10, 42, c.data(), static_cast<double*>(nullptr), static_cast<int*>(nullptr));
  EXPECT_EQ(a, c);
  // Float follows the same stream.
  std::vector<float> lf(o.logits.begin(), o.logits.end()), q0(o.q0.begin(), o.q0.end()),
      dq(o.dq.begin(), o.dq.end()), w(o.w.begin(), o.w.end()), qf(a.size());
  MixtureView<float> vf;
  vf.B = 2, vf.T = 3, vf.N = 2, vf.Z = 3;
  vf.logits = lf.data(), vf.q0 = q0.data(), vf.dq = dq.data(), vf.w = w.data();
  sample_mixture(vf, 10, 42, qf.data(), static_cast<float*>(nullptr), static_cast<int*>(nullptr));
  for (size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(qf[i], a[i], 1e-4);
}

TEST(Distribution, MlModeTakesMostLikelyComponent) {
  Outputs o(2, 3, 2, 3, 0.05, 107);
  o.logits = {0.1, 2.0, -1.0, 3.0, 0.0, 2.9};
  const MixtureView<double> v = o.view();
  std::vector<double> q(2 * 3 * 2 * 4), p(2 * 3 * 3), mup(2 * 3 * 3 * 3);
  ml_mode(v, q.data(), p.data());
  position_components(v, mup.data(), static_cast<double*>(nullptr));
  const int kstar[2] = {1, 0};
  for (int b = 0; b < 2; ++b) {
    EXPECT_EQ(most_likely_mode(v, b), kstar[b]);
    for (int t = 0; t < 3; ++t) {
      for (int n = 0; n < 2; ++n)
        for (int c = 0; c < 4; ++c)
          EXPECT_EQ(q[4 * ((b * 3 + t) * 2 + n) + c],
                    o.mu[4 * (((b * 3 + t) * 2 + n) * 3 + kstar[b]) + c]);
      for (int c = 0; c < 3; ++c)
        EXPECT_EQ(p[3 * (b * 3 + t) + c], mup[3 * ((b * 3 + t) * 3 + kstar[b]) + c]);
    }
  }
}

TEST(Distribution, PositionMixtureMean) {
  Outputs o(2, 3, 1, 3, 0.05, 108);
  const MixtureView<double> v = o.view();
  std::vector<double> p(2 * 3 * 3), mup(2 * 3 * 3 * 3), pi(6);
  position_mixture_mean(v, p.data());
  position_components(v, mup.data(), static_cast<double*>(nullptr));
  mixture_weights(o.logits.data(), 2, 3, pi.data());
  for (int b = 0; b < 2; ++b)
    for (int t = 0; t < 3; ++t)
      for (int c = 0; c < 3; ++c) {
        double e = 0;
        for (int k = 0; k < 3; ++k) e += pi[b * 3 + k] * mup[3 * ((b * 3 + t) * 3 + k) + c];
        EXPECT_NEAR(p[3 * (b * 3 + t) + c], e, 1e-14);
      }
}

// The loss's per-(t, n) log-likelihoods agree with a mixture built from rotation_covariances and
// position_components: the two modules describe the same distribution.
TEST(Distribution, CovariancesAgreeWithLossLogLikelihoods) {
  const int B = 2, T = 4, N = 3, Z = 3;
  Outputs o(B, T, N, Z, 0.1, 109);
  const MixtureView<double> v = o.view();
  std::mt19937_64 rng(9);
  std::vector<double> yq(size_t(B) * T * N * 4), yp(size_t(B) * T * 3);
  for (size_t i = 0; i < yq.size() / 4; ++i)
    Eigen::Map<Quatd>{&yq[4 * i]} =
        quat_mul(quat_exp(random_vec(rng, 0.2)), Quatd(Eigen::Map<const Quatd>(&o.mu[4 * i * Z])));
  for (double& x : yp) x = std::normal_distribution<double>(0.0, 1.0)(rng);
  std::vector<double> llq(size_t(B) * T * N), llp(size_t(B) * T);
  MixtureLossWorkspace<double> ws;
  const MixtureLogLik<double> ll{llq.data(), llp.data()};
  mixture_loss<double>(v, MixtureTargets<double>{yq.data(), yp.data()}, ws, nullptr, &ll);
  std::vector<double> Sig(size_t(B) * T * N * Z * 9), mup(size_t(B) * T * Z * 3),
      Sigp(size_t(B) * T * Z * 9), pi(B * Z);
  rotation_covariances(v, Sig.data());
  position_components(v, mup.data(), Sigp.data());
  mixture_weights(o.logits.data(), B, Z, pi.data());
  auto density = [](const Vec3d& e, const Mat3d& S) {
    return std::exp(-0.5 * e.dot(S.inverse() * e)) /
           std::sqrt(std::pow(2 * M_PI, 3) * S.determinant());
  };
  for (int b = 0; b < B; ++b)
    for (int t = 0; t < T; ++t) {
      for (int n = 0; n < N; ++n) {
        const size_t btn = (size_t(b) * T + t) * N + n;
        const Quatd y = Eigen::Map<const Quatd>(&yq[4 * btn]);
        double acc = 0;
        for (int k = 0; k < Z; ++k) {
          const Quatd mu = Eigen::Map<const Quatd>(&o.mu[4 * (btn * Z + k)]);
          acc += pi[b * Z + k] * density(quat_log(quat_mul(y, quat_conj(mu))),
                                         Mat3d(Eigen::Map<const RowMat3>(&Sig[9 * (btn * Z + k)])));
        }
        EXPECT_NEAR(llq[btn], std::log(acc), 1e-10 * std::abs(std::log(acc)) + 1e-12);
      }
      double acc = 0;
      for (int k = 0; k < Z; ++k) {
        const size_t i = (size_t(b) * T + t) * Z + k;
        acc +=
            pi[b * Z + k] * density(Vec3d(Eigen::Map<const Vec3d>(&yp[3 * (size_t(b) * T + t)])) -
                                        Vec3d(Eigen::Map<const Vec3d>(&mup[3 * i])),
                                    Mat3d(Eigen::Map<const RowMat3>(&Sigp[9 * i])));
      }
      EXPECT_NEAR(llp[size_t(b) * T + t], std::log(acc), 1e-10 * std::abs(std::log(acc)) + 1e-12);
    }
}

// ---------------------------------------------------------------- W-Mean (spec 5.4)

double angle_between(const Quatd& a, const Quatd& b) {
  return quat_log(quat_mul(a, quat_conj(b))).norm();  // sign-invariant
}

TEST(WeightedMean, OneHotReturnsThatQuaternion) {
  std::mt19937_64 rng(201);
  for (int it = 0; it < 20; ++it) {
    std::vector<double> qs(5 * 4);
    for (int k = 0; k < 5; ++k) Eigen::Map<Quatd>{&qs[4 * k]} = random_unit(rng);
    std::vector<double> w(5, 0.0);
    w[it % 5] = 1.0;
    const Quatd m = quat_weighted_mean(qs.data(), w.data(), 5);
    const Quatd e = Eigen::Map<const Quatd>(&qs[4 * (it % 5)]);
    EXPECT_NEAR(std::abs(m.dot(e)), 1.0, 1e-12);
    EXPECT_NEAR(m.norm(), 1.0, 1e-12);
  }
}

TEST(WeightedMean, EqualWeightsGiveSlerpMidpointAndIgnoreSigns) {
  std::mt19937_64 rng(202);
  for (int it = 0; it < 20; ++it) {
    const Quatd a = random_unit(rng);
    const Quatd b = quat_mul(quat_exp(random_vec(rng, 0.8)), a);
    std::vector<double> qs(8);
    Eigen::Map<Quatd>{&qs[0]} = a;
    Eigen::Map<Quatd>{&qs[4]} = b;
    const double w[2] = {0.5, 0.5};
    const Quatd m = quat_weighted_mean(qs.data(), w, 2);
    EXPECT_LT(angle_between(m, quat_slerp(a, b, 0.5)), 1e-9);
    // Flipping an input's sign changes nothing.
    Eigen::Map<Quatd>{&qs[4]} = -b;
    EXPECT_LT(angle_between(quat_weighted_mean(qs.data(), w, 2), m), 1e-9);
  }
}

TEST(WeightedMean, WeightsAreSquared) {
  // Two orthogonal-ish rotations about one axis: with squared weights the mean lies at the
  // angle where tan(2 x) matches the weighted second moments, not at the linear blend.
  const Quatd a = quat_identity<double>();
  const Quatd b = quat_exp(Vec3d(0, 0, 1.0));
  std::vector<double> qs(8);
  Eigen::Map<Quatd>{&qs[0]} = a;
  Eigen::Map<Quatd>{&qs[4]} = b;
  const double w[2] = {0.25, 0.75};
  const Quatd m = quat_weighted_mean(qs.data(), w, 2);
  // Closed form: in the (w, z) plane M = w0^2 e0 e0^T + w1^2 e1 e1^T with e1 at half angle 0.5,
  // whose principal direction is at 0.5 * atan2(w1^2 sin 1, w0^2 + w1^2 cos 1) from e0.
  const double half =
      0.5 * std::atan2(w[1] * w[1] * std::sin(1.0), w[0] * w[0] + w[1] * w[1] * std::cos(1.0));
  EXPECT_LT(angle_between(m, quat_exp(Vec3d(0, 0, 2 * half))), 1e-9);
}

TEST(WeightedMean, BatchUsesPiPerSequence) {
  Outputs o(2, 2, 2, 3, 0.05, 203);
  const MixtureView<double> v = o.view(false);
  std::vector<double> q(2 * 2 * 2 * 4), pi(6);
  weighted_mean(v, q.data());
  mixture_weights(o.logits.data(), 2, 3, pi.data());
  for (int b = 0; b < 2; ++b)
    for (int t = 0; t < 2; ++t)
      for (int n = 0; n < 2; ++n) {
        const Quatd e = quat_weighted_mean(&o.mu[4 * (((b * 2 + t) * 2 + n) * 3)], &pi[b * 3], 3);
        EXPECT_NEAR(std::abs(e.dot(Quatd(Eigen::Map<const Quatd>(&q[4 * ((b * 2 + t) * 2 + n)])))),
                    1.0, 1e-12);
      }
}

}  // namespace
}  // namespace motron
