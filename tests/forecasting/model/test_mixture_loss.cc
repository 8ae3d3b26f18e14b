// Gradient checks (double, central differences) and value checks of Motron's mixture loss and
// its primitives (spec 4.1-4.4, 11, 13.3-13.4, 13.9.7).
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <vector>

#include "motron/error.h"
#include "motron/model/gaussian3.h"
#include "motron/model/mixture_loss.h"
#include "motron/quat.h"

namespace motron {
namespace {

// |a - b| / max(1e-12, |a| + |b|) over the whole gradient vector.
double rel_error(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return (a - b).norm() / std::max(1e-12, a.norm() + b.norm());
}

// Central-difference gradient of f at x.
Eigen::VectorXd numeric_grad(const std::function<double(const Eigen::VectorXd&)>& f,
                             Eigen::VectorXd x, double h = 1e-6) {
  Eigen::VectorXd g(x.size());
  for (int i = 0; i < x.size(); ++i) {
    const double xi = x[i];
    x[i] = xi + h;
    const double fp = f(x);
    x[i] = xi - h;
    const double fm = f(x);
    x[i] = xi;
    g[i] = (fp - fm) / (2 * h);
  }
  return g;
}

Quatd random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> n;
  Quatd q(n(rng), n(rng), n(rng), n(rng));
  return q / q.norm();
}

Vec3d random_vec(std::mt19937_64& rng, double scale) {
  std::normal_distribution<double> n;
  return Vec3d(n(rng), n(rng), n(rng)) * scale;
}

// ---------------------------------------------------------------- covariance head / Cholesky

// The spec's formulas (4.1) written out literally, to check the simplified factor against.
Mat3d spec_cov_from_raw(const double* raw) {
  const double s[3] = {std::exp(raw[0]), std::exp(raw[1]), std::exp(raw[2])};
  const double r12 = 0.99 * std::tanh(raw[3]), r13 = 0.99 * std::tanh(raw[4]),
               rt23 = 0.99 * std::tanh(raw[5]);
  const double r23 = r12 * r13 + rt23 * std::sqrt((1 - r12 * r12) * (1 - r13 * r13));
  Mat3d L;
  L << 1, 0, 0,                          //
      r12, std::sqrt(1 - r12 * r12), 0,  //
      r13, (r23 - r12 * r13) / std::sqrt(1 - r12 * r12),
      std::sqrt(1 - (r13 * r13 + r23 * r23 - 2 * r12 * r13 * r23) / (1 - r12 * r12));
  Mat3d C;
  C << 1, r12, r13, r12, 1, r23, r13, r23, 1;
  const Mat3d Ds = Vec3d(s[0], s[1], s[2]).asDiagonal();
  const Mat3d SL = Ds * L;
  // diag(sigma) L (diag(sigma) L)^T must equal diag(sigma) C diag(sigma).
  EXPECT_LT((SL * SL.transpose() - Ds * C * Ds).norm(), 1e-12 * (Ds * C * Ds).norm());
  return SL;
}

TEST(CovHead, MatchesSpecCholeskyAndIsPositiveDefinite) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n;
  for (int it = 0; it < 500; ++it) {
    double raw[6];
    for (double& r : raw) r = 2.0 * n(rng);
    if (it % 50 == 0) raw[3] = raw[4] = raw[5] = (it % 100 == 0 ? 9.0 : -9.0);  // rho -> 0.99
    CovHead<double> h;
    cov_head_forward(raw, 1.0, h);
    const Mat3d SL = spec_cov_from_raw(raw);
    EXPECT_LT((h.L - SL).norm(), 1e-12 * SL.norm()) << it;
    const Mat3d D = lower_outer(h.L);
    EXPECT_LT((D - h.L * h.L.transpose()).norm(), 1e-14 * D.norm());
    Eigen::SelfAdjointEigenSolver<Mat3d> es(D);
    EXPECT_GT(es.eigenvalues().minCoeff(), 0.0) << it;
  }
}

TEST(CovHead, BackwardMatchesFiniteDifferences) {
  std::mt19937_64 rng(12);
  std::normal_distribution<double> n;
  for (int it = 0; it < 20; ++it) {
    Eigen::VectorXd raw(6);
    for (int i = 0; i < 6; ++i) raw[i] = n(rng);
    Mat3d G = Mat3d::Random();
    G = G.triangularView<Eigen::Lower>().toDenseMatrix();
    const double scale = 0.04;
    auto f = [&](const Eigen::VectorXd& x) {
      CovHead<double> h;
      cov_head_forward(x.data(), scale, h);
      return (G.array() * h.L.array()).sum();
    };
    CovHead<double> h;
    cov_head_forward(raw.data(), scale, h);
    Eigen::VectorXd g(6);
    cov_head_backward(h, G, g.data());
    EXPECT_LT(rel_error(g, numeric_grad(f, raw)), 1e-6) << it;
  }
}

// ---------------------------------------------------------------- 3x3 SPD solve and log density

TEST(Gaussian3, InverseFactorAndLogProbMatchDirectFormula) {
  std::mt19937_64 rng(13);
  std::normal_distribution<double> n;
  for (int it = 0; it < 200; ++it) {
    double raw[6];
    for (double& r : raw) r = 1.5 * n(rng);
    CovHead<double> h;
    cov_head_forward(raw, 1.0, h);
    const Mat3d Sg = lower_outer(h.L) + 1e-4 * Mat3d::Identity();
    Mat3d Li;
    double logdet;
    spd3_inverse_factor(Sg, Li, logdet);
    const Mat3d Sinv = inverse_from_factor(Li);
    const Mat3d direct_inv = Sg.inverse();
    EXPECT_LT((Sinv - direct_inv).norm(), 1e-9 * direct_inv.norm());
    EXPECT_NEAR(logdet, std::log(Sg.determinant()), 1e-9);
    const Vec3d e = random_vec(rng, 0.5);
    Vec3d u;
    const double lp = gaussian3_logprob(e, Sinv, logdet, u);
    const double direct =
        -0.5 * e.dot(direct_inv * e) - 0.5 * std::log(std::pow(2 * M_PI, 3) * Sg.determinant());
    EXPECT_NEAR(lp, direct, 1e-9 * std::max(1.0, std::abs(direct)));
  }
}

TEST(Gaussian3, LogProbGradientsInErrorAndCovariance) {
  std::mt19937_64 rng(14);
  std::normal_distribution<double> n;
  for (int it = 0; it < 20; ++it) {
    double raw[6];
    for (double& r : raw) r = 0.7 * n(rng);
    CovHead<double> h;
    cov_head_forward(raw, 1.0, h);
    const Mat3d Sg = lower_outer(h.L) + 0.1 * Mat3d::Identity();
    const Vec3d e = random_vec(rng, 0.5);
    // Parameters: e (3) and the 6 lower entries of Sigma (symmetric perturbation).
    const int li[6] = {0, 1, 2, 1, 2, 2}, lj[6] = {0, 0, 0, 1, 1, 2};
    Eigen::VectorXd x(9);
    x.head<3>() = e;
    for (int p = 0; p < 6; ++p) x[3 + p] = Sg(li[p], lj[p]);
    auto f = [&](const Eigen::VectorXd& y) {
      Mat3d S;
      for (int p = 0; p < 6; ++p) S(li[p], lj[p]) = S(lj[p], li[p]) = y[3 + p];
      Mat3d Li;
      double logdet;
      spd3_inverse_factor(S, Li, logdet);
      Vec3d u;
      return gaussian3_logprob(Vec3d(y.head<3>()), inverse_from_factor(Li), logdet, u);
    };
    Mat3d Li;
    double logdet;
    spd3_inverse_factor(Sg, Li, logdet);
    const Mat3d Sinv = inverse_from_factor(Li);
    Vec3d u;
    gaussian3_logprob(e, Sinv, logdet, u);
    const Mat3d GS = 0.5 * (u * u.transpose() - Sinv);
    Eigen::VectorXd g(9);
    g.head<3>() = -u;
    for (int p = 0; p < 6; ++p) g[3 + p] = li[p] == lj[p] ? GS(li[p], lj[p]) : 2 * GS(li[p], lj[p]);
    EXPECT_LT(rel_error(g, numeric_grad(f, x)), 1e-6) << it;
  }
}

// ---------------------------------------------------------------- Log map and R(q)

TEST(Gaussian3, LogJacobianMatchesFiniteDifferences) {
  std::mt19937_64 rng(15);
  std::vector<Quatd> qs;
  for (int i = 0; i < 20; ++i) qs.push_back(random_unit(rng) * (0.8 + 0.4 * (i % 3)));
  for (int i = 0; i < 10; ++i) {  // small angles: the series branch, both hemispheres
    const Quatd q = quat_exp(random_vec(rng, i < 5 ? 1e-3 : 2e-2));
    qs.push_back(i % 2 ? Quatd(-q) : q);
  }
  for (const Quatd& q : qs) {
    Mat34<double> J;
    const Vec3d e = quat_log_jacobian(q, J);
    EXPECT_LT((e - quat_log(q)).norm(), 1e-12 * std::max(1.0, e.norm()));
    auto fd = [&](int row) {
      return numeric_grad([&](const Eigen::VectorXd& x) { return quat_log(Quatd(x))[row]; },
                          Eigen::VectorXd(q));
    };
    Eigen::VectorXd a(12), b(12);
    for (int r = 0; r < 3; ++r) {
      a.segment<4>(4 * r) = J.row(r).transpose();
      b.segment<4>(4 * r) = fd(r);
    }
    EXPECT_LT(rel_error(a, b), 1e-6) << q.transpose();
  }
}

TEST(Gaussian3, RotationMatrixGradientMatchesFiniteDifferences) {
  std::mt19937_64 rng(16);
  for (int it = 0; it < 20; ++it) {
    const Quatd q = random_unit(rng) * 1.1;
    const Mat3d G = Mat3d::Random();
    auto f = [&](const Eigen::VectorXd& x) {
      return (G.array() * quat_to_matrix(Quatd(x)).array()).sum();
    };
    EXPECT_LT(rel_error(quat_matrix_grad(q, G), numeric_grad(f, Eigen::VectorXd(q))), 1e-6);
  }
}

// ---------------------------------------------------------------- the whole loss

// Random but well-behaved decoder outputs: modes scattered around a base rotation per (t, n),
// targets nearby, so no error is close to the Log map's cut at pi.
struct Problem {
  int B, T, N, Z;
  bool position;
  std::vector<double> logits, q0, dq, mu, w, target, p0, m, wp, target_p;
  double f = 25.0;

  Problem(int B_, int T_, int N_, int Z_, bool pos, unsigned seed)
      : B(B_), T(T_), N(N_), Z(Z_), position(pos) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> n;
    const size_t cells = size_t(B) * T * N * Z;
    logits.resize(B * Z);
    for (double& x : logits) x = n(rng);
    q0.resize(B * N * 4);
    for (int i = 0; i < B * N; ++i) Eigen::Map<Quatd>{&q0[4 * i]} = random_unit(rng);
    dq.resize(4 * cells);
    mu.resize(4 * cells);
    w.resize(6 * cells);
    target.resize(size_t(B) * T * N * 4);
    for (int b = 0; b < B; ++b)
      for (int t = 0; t < T; ++t)
        for (int j = 0; j < N; ++j) {
          const Quatd base = random_unit(rng);
          const size_t bt = (size_t(b) * T + t) * N + j;
          Eigen::Map<Quatd>{&target[4 * bt]} = quat_mul(quat_exp(random_vec(rng, 0.3)), base);
          for (int k = 0; k < Z; ++k) {
            const size_t i = bt * Z + k;
            Eigen::Map<Quatd>{&dq[4 * i]} = quat_exp(random_vec(rng, 0.4));
            Eigen::Map<Quatd>{&mu[4 * i]} = quat_mul(quat_exp(random_vec(rng, 0.3)), base);
            for (int c = 0; c < 3; ++c) w[6 * i + c] = std::log(0.2) + 0.4 * n(rng);
            for (int c = 3; c < 6; ++c) w[6 * i + c] = 0.8 * n(rng);
          }
        }
    if (!position) return;
    p0.resize(3 * B);
    for (double& x : p0) x = n(rng);
    m.resize(size_t(B) * T * Z * 3);
    wp.resize(size_t(B) * T * Z * 6);
    target_p.resize(size_t(B) * T * 3);
    for (double& x : m) x = 0.03 * n(rng);
    for (size_t i = 0; i < wp.size(); ++i) wp[i] = (i % 6 < 3 ? 0.0 : 0.8) + 0.5 * n(rng);
    for (int b = 0; b < B; ++b) {
      Vec3d p(p0[3 * b], p0[3 * b + 1], p0[3 * b + 2]);
      for (int t = 0; t < T; ++t) {
        p += random_vec(rng, 0.04);
        Eigen::Map<Vec3d>{&target_p[3 * (size_t(b) * T + t)]} = p;
      }
    }
  }

  template <typename S>
  static std::vector<S> cast(const std::vector<double>& x) {
    return std::vector<S>(x.begin(), x.end());
  }
};

// The loss in scalar S for a Problem (copied to S).
template <typename S>
S loss_of(const Problem& pr, std::vector<double>* g_logits = nullptr,
          std::vector<double>* g_dq = nullptr, std::vector<double>* g_mu = nullptr,
          std::vector<double>* g_w = nullptr, std::vector<double>* g_m = nullptr,
          std::vector<double>* g_wp = nullptr, std::vector<S>* ll_q = nullptr,
          std::vector<S>* ll_p = nullptr) {
  auto lg = Problem::cast<S>(pr.logits), q0 = Problem::cast<S>(pr.q0), dq = Problem::cast<S>(pr.dq),
       mu = Problem::cast<S>(pr.mu), w = Problem::cast<S>(pr.w), y = Problem::cast<S>(pr.target),
       p0 = Problem::cast<S>(pr.p0), m = Problem::cast<S>(pr.m), wp = Problem::cast<S>(pr.wp),
       yp = Problem::cast<S>(pr.target_p);
  MixtureView<S> v;
  v.B = pr.B, v.T = pr.T, v.N = pr.N, v.Z = pr.Z;
  v.logits = lg.data(), v.q0 = q0.data(), v.dq = dq.data(), v.mu = mu.data(), v.w = w.data();
  if (pr.position) {
    v.p0 = p0.data(), v.m = m.data(), v.wp = wp.data();
    v.velocity_factor = S(pr.f);
  }
  MixtureTargets<S> tg{y.data(), pr.position ? yp.data() : nullptr};
  std::vector<S> gl(lg.size()), gdq(dq.size()), gmu(mu.size()), gw(w.size()), gm(m.size()),
      gwp(wp.size());
  MixtureGradients<S> g{gl.data(), gdq.data(), gmu.data(), gw.data(), gm.data(), gwp.data()};
  if (ll_q) ll_q->assign(size_t(pr.B) * pr.T * pr.N, S(0));
  if (ll_p) ll_p->assign(size_t(pr.B) * pr.T, S(0));
  MixtureLogLik<S> ll{ll_q ? ll_q->data() : nullptr, ll_p ? ll_p->data() : nullptr};
  MixtureLossWorkspace<S> ws;
  const bool want = g_logits != nullptr;
  const S L = mixture_loss(v, tg, ws, want ? &g : nullptr, &ll);
  if (want) {
    g_logits->assign(gl.begin(), gl.end());
    g_dq->assign(gdq.begin(), gdq.end());
    g_mu->assign(gmu.begin(), gmu.end());
    g_w->assign(gw.begin(), gw.end());
    g_m->assign(gm.begin(), gm.end());
    g_wp->assign(gwp.begin(), gwp.end());
  }
  return L;
}

Eigen::VectorXd vec(const std::vector<double>& x) {
  return Eigen::Map<const Eigen::VectorXd>(x.data(), x.size());
}

// Finite-difference gradient of the loss with respect to one input array of pr.
Eigen::VectorXd fd_loss(Problem pr, std::vector<double> Problem::*member) {
  Eigen::VectorXd x = vec(pr.*member);
  return numeric_grad(
      [&](const Eigen::VectorXd& y) {
        pr.*member = std::vector<double>(y.data(), y.data() + y.size());
        return loss_of<double>(pr);
      },
      x);
}

void check_loss_gradients(const Problem& pr) {
  std::vector<double> gl, gdq, gmu, gw, gm, gwp;
  loss_of<double>(pr, &gl, &gdq, &gmu, &gw, &gm, &gwp);
  EXPECT_LT(rel_error(vec(gl), fd_loss(pr, &Problem::logits)), 1e-6) << "logits";
  EXPECT_LT(rel_error(vec(gdq), fd_loss(pr, &Problem::dq)), 1e-6) << "dq";
  EXPECT_LT(rel_error(vec(gmu), fd_loss(pr, &Problem::mu)), 1e-6) << "mu";
  EXPECT_LT(rel_error(vec(gw), fd_loss(pr, &Problem::w)), 1e-6) << "w";
  // q0 enters only as mu_0 of the decoder's recursion, which the loss does not see.
  if (pr.position) {
    EXPECT_LT(rel_error(vec(gm), fd_loss(pr, &Problem::m)), 1e-6) << "m";
    EXPECT_LT(rel_error(vec(gwp), fd_loss(pr, &Problem::wp)), 1e-6) << "wp";
  }
}

TEST(MixtureLoss, GradientsMatchFiniteDifferences) {
  check_loss_gradients(Problem(2, 4, 3, 3, false, 21));
}

TEST(MixtureLoss, GradientsMatchFiniteDifferencesWithPosition) {
  check_loss_gradients(Problem(2, 4, 3, 3, true, 22));
}

TEST(MixtureLoss, GradientsMatchFiniteDifferencesSingleStepSingleMode) {
  check_loss_gradients(Problem(1, 1, 2, 1, true, 23));
  check_loss_gradients(Problem(3, 6, 1, 2, false, 24));
}

// Recompute the loss naively: explicit Sigma recursion, Eigen's generic inverse, direct density
// and the plain log of a sum of exponentials.
// comp (optional) receives pi_k N_k per rotation cell [B][T][N][Z].
double naive_loss(const Problem& pr, std::vector<double>* ll_q, std::vector<double>* ll_p,
                  std::vector<double>* comp = nullptr) {
  const int B = pr.B, T = pr.T, N = pr.N, Z = pr.Z, P = pr.position ? 1 : 0;
  double L = 0;
  ll_q->assign(size_t(B) * T * N, 0);
  ll_p->assign(size_t(B) * T, 0);
  auto cov_from_raw = [](const double* raw, double scale) {
    const double s[3] = {std::exp(raw[0]) * scale, std::exp(raw[1]) * scale,
                         std::exp(raw[2]) * scale};
    const double r12 = 0.99 * std::tanh(raw[3]), r13 = 0.99 * std::tanh(raw[4]);
    const double r23 =
        r12 * r13 + 0.99 * std::tanh(raw[5]) * std::sqrt((1 - r12 * r12) * (1 - r13 * r13));
    Mat3d C;
    C << 1, r12, r13, r12, 1, r23, r13, r23, 1;
    const Mat3d D = Vec3d(s[0], s[1], s[2]).asDiagonal();
    return Mat3d(D * C * D);
  };
  auto density = [](const Vec3d& e, const Mat3d& S) {
    return std::exp(-0.5 * e.dot(S.inverse() * e)) /
           std::sqrt(std::pow(2 * M_PI, 3) * S.determinant());
  };
  for (int b = 0; b < B; ++b) {
    double pi[16], zs = 0;
    for (int k = 0; k < Z; ++k) zs += std::exp(pr.logits[b * Z + k]);
    for (int k = 0; k < Z; ++k) pi[k] = std::exp(pr.logits[b * Z + k]) / zs;
    for (int n = 0; n < N; ++n) {
      std::vector<double> acc(T, 0.0);
      for (int k = 0; k < Z; ++k) {
        Mat3d Sg = 1e-4 * Mat3d::Identity();
        for (int t = 0; t < T; ++t) {
          const size_t i = ((size_t(b) * T + t) * N + n) * Z + k;
          const Mat3d R = quat_to_matrix(Quatd(Eigen::Map<const Quatd>(&pr.dq[4 * i])));
          Sg = cov_from_raw(&pr.w[6 * i], 1.0) + R * Sg * R.transpose();
          const Quatd y = Eigen::Map<const Quatd>(&pr.target[4 * ((size_t(b) * T + t) * N + n)]);
          const Quatd mu = Eigen::Map<const Quatd>(&pr.mu[4 * i]);
          const double pk = pi[k] * density(quat_log(quat_mul(y, quat_conj(mu))), Sg);
          acc[t] += pk;
          if (comp) {
            comp->resize(size_t(B) * T * N * Z);
            (*comp)[i] = pk;
          }
        }
      }
      for (int t = 0; t < T; ++t) {
        (*ll_q)[(size_t(b) * T + t) * N + n] = std::log(acc[t]);
        L -= std::log(acc[t]) / (B * double(N + P));
      }
    }
    if (!P) continue;
    std::vector<double> acc(T, 0.0);
    for (int k = 0; k < Z; ++k) {
      Mat3d Sg = 1e-4 * Mat3d::Identity();
      Vec3d mp(pr.p0[3 * b], pr.p0[3 * b + 1], pr.p0[3 * b + 2]);
      for (int t = 0; t < T; ++t) {
        const size_t i = (size_t(b) * T + t) * Z + k;
        Sg += cov_from_raw(&pr.wp[6 * i], 1.0 / pr.f);
        mp += Vec3d(pr.m[3 * i], pr.m[3 * i + 1], pr.m[3 * i + 2]);
        const Vec3d y = Eigen::Map<const Vec3d>(&pr.target_p[3 * (size_t(b) * T + t)]);
        acc[t] += pi[k] * density(y - mp, Sg);
      }
    }
    for (int t = 0; t < T; ++t) {
      (*ll_p)[size_t(b) * T + t] = std::log(acc[t]);
      L -= std::log(acc[t]) / (B * double(N + P));
    }
  }
  return L;
}

TEST(MixtureLoss, MatchesNaiveComputation) {
  for (bool pos : {false, true}) {
    const Problem pr(3, 5, 4, 5, pos, 31 + pos);
    std::vector<double> llq, llp, nq, np;
    const double L =
        loss_of<double>(pr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, &llq, &llp);
    const double Ln = naive_loss(pr, &nq, &np);
    EXPECT_NEAR(L, Ln, 1e-10 * std::abs(Ln));
    EXPECT_LT((vec(llq) - vec(nq)).norm(), 1e-10 * vec(nq).norm());
    if (pos) {
      EXPECT_LT((vec(llp) - vec(np)).norm(), 1e-10 * vec(np).norm());
    }
  }
}

// Spec 4.4: dL/dlogits_{b,k} = -(1/B)(1/(N+P)) sum_{t,n} (gamma - pi).
TEST(MixtureLoss, LogitGradientIsResponsibilityMinusPrior) {
  const Problem pr(2, 3, 4, 3, false, 41);
  std::vector<double> gl, gdq, gmu, gw, gm, gwp;
  loss_of<double>(pr, &gl, &gdq, &gmu, &gw, &gm, &gwp);
  // Responsibilities from the naive densities.
  std::vector<double> nq, np, comp;
  naive_loss(pr, &nq, &np, &comp);
  for (int b = 0; b < pr.B; ++b) {
    double pi[3], zs = 0;
    for (int k = 0; k < pr.Z; ++k) zs += std::exp(pr.logits[b * pr.Z + k]);
    for (int k = 0; k < pr.Z; ++k) pi[k] = std::exp(pr.logits[b * pr.Z + k]) / zs;
    double expect[3] = {0, 0, 0}, sum = 0;
    for (int t = 0; t < pr.T; ++t)
      for (int n = 0; n < pr.N; ++n) {
        const size_t cell = ((size_t(b) * pr.T + t) * pr.N + n) * pr.Z;
        double tot = 0;
        for (int k = 0; k < pr.Z; ++k) tot += comp[cell + k];
        for (int k = 0; k < pr.Z; ++k) expect[k] += comp[cell + k] / tot - pi[k];
      }
    for (int k = 0; k < pr.Z; ++k) {
      EXPECT_NEAR(gl[b * pr.Z + k], -expect[k] / (pr.B * pr.N), 1e-12);
      sum += gl[b * pr.Z + k];
    }
    // The responsibilities and the prior both sum to one over k.
    EXPECT_NEAR(sum, 0.0, 1e-12);
  }
  // Single mode: every responsibility is 1 = pi, so no gradient at all.
  const Problem one(2, 3, 4, 1, true, 42);
  loss_of<double>(one, &gl, &gdq, &gmu, &gw, &gm, &gwp);
  for (double g : gl) EXPECT_EQ(g, 0.0);
}

// The rotation part of the loss as in naive_loss, but with the per-mode log densities kept as
// logarithms and mixed by a log-sum-exp in long double. ll_q receives log p per (b, t, n).
long double long_double_lse_loss(const Problem& pr, std::vector<long double>* ll_q) {
  using LD = long double;
  const int B = pr.B, T = pr.T, N = pr.N, Z = pr.Z;
  ll_q->assign(size_t(B) * T * N, 0);
  auto cov_from_raw = [](const double* raw) {
    const double s[3] = {std::exp(raw[0]), std::exp(raw[1]), std::exp(raw[2])};
    const double r12 = 0.99 * std::tanh(raw[3]), r13 = 0.99 * std::tanh(raw[4]);
    const double r23 =
        r12 * r13 + 0.99 * std::tanh(raw[5]) * std::sqrt((1 - r12 * r12) * (1 - r13 * r13));
    Mat3d C;
    C << 1, r12, r13, r12, 1, r23, r13, r23, 1;
    const Mat3d D = Vec3d(s[0], s[1], s[2]).asDiagonal();
    return Mat3d(D * C * D);
  };
  LD L = 0;
  for (int b = 0; b < B; ++b) {
    LD zmax = -1e300L, zs = 0;
    for (int k = 0; k < Z; ++k) zmax = std::max<LD>(zmax, pr.logits[b * Z + k]);
    for (int k = 0; k < Z; ++k) zs += std::exp(LD(pr.logits[b * Z + k]) - zmax);
    for (int n = 0; n < N; ++n) {
      std::vector<std::vector<LD>> terms(T);  // log pi_k + log N_k per step
      for (int k = 0; k < Z; ++k) {
        const LD log_pi = LD(pr.logits[b * Z + k]) - zmax - std::log(zs);
        Mat3d Sg = 1e-4 * Mat3d::Identity();
        for (int t = 0; t < T; ++t) {
          const size_t i = ((size_t(b) * T + t) * N + n) * Z + k;
          const Mat3d R = quat_to_matrix(Quatd(Eigen::Map<const Quatd>(&pr.dq[4 * i])));
          Sg = cov_from_raw(&pr.w[6 * i]) + R * Sg * R.transpose();
          const Quatd y = Eigen::Map<const Quatd>(&pr.target[4 * ((size_t(b) * T + t) * N + n)]);
          const Quatd mu = Eigen::Map<const Quatd>(&pr.mu[4 * i]);
          const Vec3d e = quat_log(quat_mul(y, quat_conj(mu)));
          const LD quad = e.dot(Sg.inverse() * e);
          const LD log_norm = 1.5L * std::log(2 * LD(M_PI)) + 0.5L * std::log(LD(Sg.determinant()));
          terms[t].push_back(log_pi - 0.5L * quad - log_norm);
        }
      }
      for (int t = 0; t < T; ++t) {
        const LD m = *std::max_element(terms[t].begin(), terms[t].end());
        LD sum = 0;
        for (LD x : terms[t]) sum += std::exp(x - m);
        const LD ll = m + std::log(sum);
        (*ll_q)[(size_t(b) * T + t) * N + n] = ll;
        L -= ll / (B * LD(N));
      }
    }
  }
  return L;
}

TEST(MixtureLoss, ExtremeLogDensitiesStayFinite) {
  // Far-off targets give log densities around -1e4: the naive sum underflows to log(0) = -inf,
  // the log-sum-exp does not.
  Problem pr(1, 2, 2, 3, false, 51);
  for (size_t i = 0; i < pr.w.size(); ++i)
    if (i % 6 < 3) pr.w[i] = std::log(0.01);
  std::vector<double> gl, gdq, gmu, gw, gm, gwp;
  std::vector<double> llq, llp;
  const double L = loss_of<double>(pr, &gl, &gdq, &gmu, &gw, &gm, &gwp, &llq, &llp);
  std::vector<long double> ref_ll;
  const long double ref = long_double_lse_loss(pr, &ref_ll);
  // The regime is the one meant: some cell's density is below double's exp range.
  EXPECT_LT(*std::min_element(ref_ll.begin(), ref_ll.end()), -750.0L);
  EXPECT_TRUE(std::isfinite(L));
  EXPECT_NEAR(L, double(ref), 1e-9 * std::abs(double(ref)));
  ASSERT_EQ(llq.size(), ref_ll.size());
  for (size_t i = 0; i < llq.size(); ++i)
    EXPECT_NEAR(llq[i], double(ref_ll[i]), 1e-9 * std::abs(double(ref_ll[i]))) << "cell " << i;
  for (double g : gw) EXPECT_TRUE(std::isfinite(g));
}

TEST(MixtureLoss, FloatMatchesDouble) {
  const Problem pr(4, 25, 20, 5, true, 61);
  std::vector<double> gl, gdq, gmu, gw, gm, gwp, fl, fdq, fmu, fw, fm, fwp;
  std::vector<float> llf, llpf;
  std::vector<double> lld, llpd;
  const double Ld = loss_of<double>(pr, &gl, &gdq, &gmu, &gw, &gm, &gwp, &lld, &llpd);
  const float Lf = loss_of<float>(pr, &fl, &fdq, &fmu, &fw, &fm, &fwp, &llf, &llpf);
  EXPECT_NEAR(Lf, Ld, 1e-4 * std::abs(Ld));
  std::vector<double> llf_d(llf.begin(), llf.end());
  EXPECT_LT((vec(llf_d) - vec(lld)).norm(), 1e-4 * vec(lld).norm());
  // Gradients: looser, float sums over many cells.
  EXPECT_LT(rel_error(vec(fl), vec(gl)), 1e-3);
  EXPECT_LT(rel_error(vec(fdq), vec(gdq)), 1e-3);
  EXPECT_LT(rel_error(vec(fmu), vec(gmu)), 1e-3);
  EXPECT_LT(rel_error(vec(fw), vec(gw)), 1e-3);
  EXPECT_LT(rel_error(vec(fm), vec(gm)), 1e-3);
  EXPECT_LT(rel_error(vec(fwp), vec(gwp)), 1e-3);
}

TEST(MixtureLoss, BatchDivisorSplitsABatch) {
  const Problem pr(4, 3, 2, 2, true, 71);
  const double whole = loss_of<double>(pr);
  // Two halves with divisor 4 sum to the whole.
  auto half = [&](int b0) {
    Problem h = pr;
    h.B = 2;
    auto slice = [&](std::vector<double>& x, size_t per_b) {
      x = std::vector<double>(x.begin() + b0 * per_b, x.begin() + (b0 + 2) * per_b);
    };
    const size_t T = pr.T, N = pr.N, Z = pr.Z;
    slice(h.logits, Z);
    slice(h.q0, N * 4);
    slice(h.dq, T * N * Z * 4);
    slice(h.mu, T * N * Z * 4);
    slice(h.w, T * N * Z * 6);
    slice(h.target, T * N * 4);
    slice(h.p0, 3);
    slice(h.m, T * Z * 3);
    slice(h.wp, T * Z * 6);
    slice(h.target_p, T * 3);
    auto lg = h.logits, q0 = h.q0, dq = h.dq, mu = h.mu, w = h.w, y = h.target, p0 = h.p0, m = h.m,
         wp = h.wp, yp = h.target_p;
    MixtureView<double> v;
    v.B = 2, v.T = pr.T, v.N = pr.N, v.Z = pr.Z;
    v.logits = lg.data(), v.q0 = q0.data(), v.dq = dq.data(), v.mu = mu.data(), v.w = w.data();
    v.p0 = p0.data(), v.m = m.data(), v.wp = wp.data(), v.velocity_factor = pr.f;
    MixtureLossWorkspace<double> ws;
    return mixture_loss<double>(v, MixtureTargets<double>{y.data(), yp.data()}, ws, nullptr,
                                nullptr, 4);
  };
  EXPECT_NEAR(half(0) + half(2), whole, 1e-12 * std::abs(whole));
}

// One workspace reused across shapes (growing and shrinking) gives the same results as a fresh
// one: no state leaks between calls.
TEST(MixtureLoss, WorkspaceReuseAcrossShapes) {
  const Problem small(1, 2, 2, 2, true, 81), big(3, 5, 4, 4, true, 82);
  auto run = [](const Problem& pr, MixtureLossWorkspace<double>& ws, std::vector<double>& gw) {
    MixtureView<double> v;
    v.B = pr.B, v.T = pr.T, v.N = pr.N, v.Z = pr.Z;
    v.logits = pr.logits.data(), v.q0 = pr.q0.data(), v.dq = pr.dq.data(), v.mu = pr.mu.data();
    v.w = pr.w.data(), v.p0 = pr.p0.data(), v.m = pr.m.data(), v.wp = pr.wp.data();
    v.velocity_factor = pr.f;
    std::vector<double> gl(pr.logits.size());
    gw.assign(pr.w.size(), 0.0);
    MixtureGradients<double> g;
    g.logits = gl.data();
    g.w = gw.data();
    return mixture_loss<double>(v, MixtureTargets<double>{pr.target.data(), pr.target_p.data()}, ws,
                                &g);
  };
  MixtureLossWorkspace<double> shared, fresh1, fresh2;
  std::vector<double> a1, a2, b1, b2;
  const double ls1 = run(small, shared, a1), lb1 = run(big, shared, b1);
  const double ls2 = run(small, shared, a2), lb2 = run(big, fresh1, b2);
  EXPECT_EQ(ls1, ls2);
  EXPECT_EQ(lb1, lb2);
  EXPECT_EQ(a1, a2);
  EXPECT_EQ(b1, b2);
  std::vector<double> c;
  EXPECT_EQ(run(small, fresh2, c), ls1);
}

TEST(MixtureLoss, RejectsMissingInputs) {
  const Problem pr(1, 2, 2, 2, true, 83);
  MixtureView<double> v;
  v.B = 1, v.T = 2, v.N = 2, v.Z = 2;
  v.logits = pr.logits.data(), v.q0 = pr.q0.data(), v.dq = pr.dq.data(), v.w = pr.w.data();
  MixtureLossWorkspace<double> ws;
  const MixtureTargets<double> y{pr.target.data(), nullptr};
  EXPECT_THROW(mixture_loss<double>(v, y, ws), Error);  // mu missing
  v.mu = pr.mu.data();
  EXPECT_NO_THROW(mixture_loss<double>(v, y, ws));
  v.p0 = pr.p0.data();  // position without m, wp and target
  EXPECT_THROW(mixture_loss<double>(v, y, ws), Error);
}

}  // namespace
}  // namespace motron
