// Motron's mixture loss, forward and hand-written backward (spec 4.1-4.4, 13.3-13.4, 13.9.7).
//
// The work is organised per (b, n): the T x Z cells of one node and one sequence are integrated
// forward over time, mixed per step, and then differentiated backward over time, so the scratch
// of one (b, n) stays in L1 cache and no per-cell allocation ever happens.
#include "motron/model/mixture_loss.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "motron/aligned_vector.h"
#include "motron/error.h"
#include "motron/model/gaussian3.h"
#include "motron/quat.h"

namespace motron {

namespace {

// Everything the backward pass needs from one rotation cell (b, t, n, k).
template <typename S>
struct RotCell {
  Mat3<S> Sigma;  // Sigma_t
  Mat3<S> Sinv;   // Sigma_t^-1
  Mat3<S> R;      // R(dq_t)
  Mat3<S> Ju;     // de/d(vector part of r), r = y (x) mu*
  Vec3<S> Jw;     // de/d(scalar part of r)
  Vec3<S> u;      // Sigma_t^-1 e
  S lN;           // log N_SO3(y; mu_t, Sigma_t)
  CovHead<S> head;
};

// Position cell (b, t, k).
template <typename S>
struct PosCell {
  Mat3<S> Sinv;
  Vec3<S> u;
  S lN;
  CovHead<S> head;
};

}  // namespace

template <typename S>
struct MixtureLossScratch {
  std::vector<RotCell<S>> rot;          // [T][Z] for the current (b, n)
  std::vector<PosCell<S>> pos;          // [T][Z] for the current b
  std::vector<S> gamma;                 // [T][Z] responsibilities of the current (b, n) or b
  std::vector<S> logpi, pi, gamma_sum;  // [Z]
  // exp and tanh of the current b's raw covariance outputs. Aligned storage, so that Eigen's
  // SIMD kernels split the work the same way on every call and the results do not depend on
  // where the heap placed the buffer (bit-reproducible training; motron/aligned_vector.h).
  AlignedVector<S> ex, th;
};

template <typename S>
MixtureLossWorkspace<S>::MixtureLossWorkspace() : impl_(new MixtureLossScratch<S>()) {}
template <typename S>
MixtureLossWorkspace<S>::~MixtureLossWorkspace() = default;
template <typename S>
MixtureLossWorkspace<S>::MixtureLossWorkspace(MixtureLossWorkspace&&) noexcept = default;
template <typename S>
MixtureLossWorkspace<S>& MixtureLossWorkspace<S>::operator=(MixtureLossWorkspace&&) noexcept =
    default;

namespace {

template <typename S>
void check_view(const MixtureView<S>& v, const MixtureTargets<S>& y) {
  const std::string where = "mixture_loss";
  if (v.B <= 0 || v.T <= 0 || v.N <= 0 || v.Z <= 0)
    throw Error(where + ": shapes must be positive (B=" + std::to_string(v.B) +
                ", T=" + std::to_string(v.T) + ", N=" + std::to_string(v.N) +
                ", Z=" + std::to_string(v.Z) + ")");
  if (!v.logits || !v.q0 || !v.dq || !v.mu || !v.w || !y.q)
    throw Error(where + ": logits, q0, dq, mu, w and the target q are required");
  if (v.has_position()) {
    if (!v.m || !v.wp || !y.p)
      throw Error(where + ": the position branch needs m, wp and the target p");
    if (!(v.velocity_factor > S(0))) throw Error(where + ": velocity_factor must be positive");
  }
}

// A += h (u u^T - Sinv): the covariance gradient of h * log N (spec 4.1, see gaussian3_logprob).
template <typename S>
inline void add_logprob_cov_grad(S h, const Vec3<S>& u, const Mat3<S>& Sinv, Mat3<S>& A) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) A(i, j) += h * (u[i] * u[j] - Sinv(i, j));
}

// log softmax of logits[0..Z); also the softmax itself.
template <typename S>
void log_softmax(const S* logits, int Z, S* logpi, S* pi) {
  S mx = logits[0];
  for (int k = 1; k < Z; ++k) mx = std::max(mx, logits[k]);
  S sum = 0;
  for (int k = 0; k < Z; ++k) sum += std::exp(logits[k] - mx);
  const S lse = mx + std::log(sum);
  for (int k = 0; k < Z; ++k) {
    logpi[k] = logits[k] - lse;
    pi[k] = std::exp(logpi[k]);
  }
}

// log sum_k exp(logpi_k + lN_k) and the responsibilities gamma_k.
// lN(k) returns the component log density of mode k.
template <typename S, typename LogDensity>
S mixture_step(const S* logpi, LogDensity lN, int Z, S* gamma) {
  S mx = -INFINITY;
  for (int k = 0; k < Z; ++k) {
    gamma[k] = logpi[k] + lN(k);
    mx = std::max(mx, gamma[k]);
  }
  S sum = 0;
  for (int k = 0; k < Z; ++k) {
    gamma[k] = std::exp(gamma[k] - mx);
    sum += gamma[k];
  }
  const S inv = S(1) / sum;
  for (int k = 0; k < Z; ++k) gamma[k] *= inv;
  return mx + std::log(sum);
}

}  // namespace

template <typename S>
S mixture_loss(const MixtureView<S>& v, const MixtureTargets<S>& y, MixtureLossWorkspace<S>& ws,
               const MixtureGradients<S>* grad, const MixtureLogLik<S>* loglik, int batch_divisor) {
  check_view(v, y);
  const int B = v.B, T = v.T, N = v.N, Z = v.Z;
  const int P = v.has_position() ? 1 : 0;
  const S c = S(-1) / (S(batch_divisor > 0 ? batch_divisor : B) * S(N + P));
  const bool want_grad = grad != nullptr;
  const S s0 = S(kMixtureInitialVariance);

  MixtureLossScratch<S>& sc = ws.scratch();
  sc.rot.resize(std::max<size_t>(sc.rot.size(), size_t(T) * Z));
  sc.gamma.resize(std::max<size_t>(sc.gamma.size(), size_t(T) * Z));
  sc.logpi.resize(std::max<size_t>(sc.logpi.size(), size_t(Z)));
  sc.pi.resize(std::max<size_t>(sc.pi.size(), size_t(Z)));
  sc.gamma_sum.resize(std::max<size_t>(sc.gamma_sum.size(), size_t(Z)));
  if (P) sc.pos.resize(std::max<size_t>(sc.pos.size(), size_t(T) * Z));
  RotCell<S>* cells = sc.rot.data();
  S* gamma = sc.gamma.data();
  S* logpi = sc.logpi.data();
  S* pi = sc.pi.data();
  S* gsum = sc.gamma_sum.data();

  // exp/tanh of one b's raw covariance outputs, evaluated with Eigen's SIMD kernels.
  const size_t per_b = size_t(T) * N * Z * 6;
  sc.ex.resize(std::max(sc.ex.size(), per_b));
  sc.th.resize(std::max(sc.th.size(), per_b));
  auto activate = [&](const S* raw, size_t count) {
    using Arr = Eigen::Array<S, Eigen::Dynamic, 1>;
    const Eigen::Map<const Arr> r(raw, Eigen::Index(count));
    Eigen::Map<Arr>(sc.ex.data(), Eigen::Index(count)) = r.exp();
    Eigen::Map<Arr>(sc.th.data(), Eigen::Index(count)) = r.tanh();
  };

  S loss = 0;
  for (int b = 0; b < B; ++b) {
    log_softmax(v.logits + size_t(b) * Z, Z, logpi, pi);
    std::fill(gsum, gsum + Z, S(0));
    activate(v.w + b * per_b, per_b);
    const size_t base_b = size_t(b) * T * N * Z;

    for (int n = 0; n < N; ++n) {
      // ---- Forward: integrate Sigma_t per mode and evaluate the component densities.
      for (int k = 0; k < Z; ++k) {
        Mat3<S> Sprev = Mat3<S>::Identity() * s0;
        for (int t = 0; t < T; ++t) {
          const size_t i = ((size_t(b) * T + t) * N + n) * Z + k;
          RotCell<S>& cell = cells[t * Z + k];
          const Quat<S> dq = Eigen::Map<const Quat<S>>(v.dq + 4 * i);
          const Quat<S> mu = Eigen::Map<const Quat<S>>(v.mu + 4 * i);
          const Quat<S> yq = Eigen::Map<const Quat<S>>(y.q + 4 * ((size_t(b) * T + t) * N + n));
          const size_t j = 6 * (i - base_b);
          cov_head_from_activations(&sc.ex[j], &sc.th[j + 3], S(1), cell.head);
          cell.R = quat_to_matrix(dq);
          cell.Sigma = lower_outer(cell.head.L) + sandwich(cell.R, Sprev);
          Mat3<S> Li;
          S logdet;
          spd3_inverse_factor(cell.Sigma, Li, logdet);
          cell.Sinv = inverse_from_factor(Li);
          const Quat<S> r = quat_mul(yq, quat_conj(mu));
          Vec3<S> e;
          if (want_grad) {
            Mat34<S> J;
            e = quat_log_jacobian(r, J);
            cell.Jw = J.col(0);
            cell.Ju = J.template rightCols<3>();
          } else {
            e = quat_log(r);
          }
          cell.lN = gaussian3_logprob(e, cell.Sinv, logdet, cell.u);
          Sprev = cell.Sigma;
        }
      }
      // ---- Mixture per (t, n) (spec 4.3).
      for (int t = 0; t < T; ++t) {
        S* g = gamma + t * Z;
        const RotCell<S>* row = cells + t * Z;
        const S lp = mixture_step(
            logpi, [row](int k) { return row[k].lN; }, Z, g);
        loss += c * lp;
        if (loglik && loglik->q) loglik->q[(size_t(b) * T + t) * N + n] = lp;
        for (int k = 0; k < Z; ++k) gsum[k] += g[k];
      }
      if (!want_grad) continue;
      // ---- Backward over time per mode: A accumulates dL/dSigma_t (reverse-time).
      for (int k = 0; k < Z; ++k) {
        Mat3<S> A = Mat3<S>::Zero();
        for (int t = T - 1; t >= 0; --t) {
          const size_t i = ((size_t(b) * T + t) * N + n) * Z + k;
          const RotCell<S>& cell = cells[t * Z + k];
          const S cg = c * gamma[t * Z + k];
          add_logprob_cov_grad(S(0.5) * cg, cell.u, cell.Sinv, A);
          if (grad->mu) {
            // e = Log(r), r = y (x) mu*: d/dmu = conj(y* (x) J^T de).
            const Vec3<S> ge = -cg * cell.u;
            Quat<S> gr;
            gr[0] = cell.Jw.dot(ge);
            gr.template tail<3>().noalias() = cell.Ju.transpose() * ge;
            const Quat<S> yq = Eigen::Map<const Quat<S>>(y.q + 4 * ((size_t(b) * T + t) * N + n));
            const Quat<S> gmc = quat_mul(quat_conj(yq), gr);
            Eigen::Map<Quat<S>>(grad->mu + 4 * i) = quat_conj(gmc);
          }
          if (grad->w)
            cov_head_backward(cell.head, Mat3<S>(S(2) * mul3(A, cell.head.L)), grad->w + 6 * i);
          const Mat3<S> AR = mul3(A, cell.R);
          if (grad->dq) {
            // dL/dR = 2 A R Sigma_{t-1}.
            const Mat3<S> GR = t > 0 ? Mat3<S>(S(2) * mul3(AR, cells[(t - 1) * Z + k].Sigma))
                                     : Mat3<S>(AR * (S(2) * s0));
            const Quat<S> dq = Eigen::Map<const Quat<S>>(v.dq + 4 * i);
            Eigen::Map<Quat<S>>(grad->dq + 4 * i) = quat_matrix_grad(dq, GR);
          }
          if (t > 0) A = mul3(Mat3<S>(cell.R.transpose()), AR);
        }
      }
    }

    // ---- Root position (spec 13.3, 13.4, decisions 13.9.3/13.9.7/13.9.8).
    if (P) {
      PosCell<S>* pc = sc.pos.data();
      const S scale = S(1) / v.velocity_factor;
      const Vec3<S> p0 = Eigen::Map<const Vec3<S>>(v.p0 + 3 * size_t(b));
      activate(v.wp + size_t(b) * T * Z * 6, size_t(T) * Z * 6);
      for (int k = 0; k < Z; ++k) {
        Mat3<S> Sp = Mat3<S>::Identity() * s0;
        Vec3<S> mp = p0;
        for (int t = 0; t < T; ++t) {
          const size_t i = (size_t(b) * T + t) * Z + k;
          PosCell<S>& cell = pc[t * Z + k];
          const size_t j = 6 * (size_t(t) * Z + k);
          cov_head_from_activations(&sc.ex[j], &sc.th[j + 3], scale, cell.head);
          Sp += lower_outer(cell.head.L);
          mp += Eigen::Map<const Vec3<S>>(v.m + 3 * i);
          const Vec3<S> e = Eigen::Map<const Vec3<S>>(y.p + 3 * (size_t(b) * T + t)) - mp;
          Mat3<S> Li;
          S logdet;
          spd3_inverse_factor(Sp, Li, logdet);
          cell.Sinv = inverse_from_factor(Li);
          cell.lN = gaussian3_logprob(e, cell.Sinv, logdet, cell.u);
        }
      }
      for (int t = 0; t < T; ++t) {
        S* g = gamma + t * Z;
        const PosCell<S>* row = pc + t * Z;
        const S lp = mixture_step(
            logpi, [row](int k) { return row[k].lN; }, Z, g);
        loss += c * lp;
        if (loglik && loglik->p) loglik->p[size_t(b) * T + t] = lp;
        for (int k = 0; k < Z; ++k) gsum[k] += g[k];
      }
      if (want_grad) {
        for (int k = 0; k < Z; ++k) {
          Mat3<S> A = Mat3<S>::Zero();   // dL/dSigma^p_t, summed over later steps
          Vec3<S> gm = Vec3<S>::Zero();  // dL/dmu^p_t, summed over later steps
          for (int t = T - 1; t >= 0; --t) {
            const size_t i = (size_t(b) * T + t) * Z + k;
            const PosCell<S>& cell = pc[t * Z + k];
            const S cg = c * gamma[t * Z + k];
            add_logprob_cov_grad(S(0.5) * cg, cell.u, cell.Sinv, A);
            gm += cg * cell.u;
            if (grad->m) Eigen::Map<Vec3<S>>(grad->m + 3 * i) = gm;
            if (grad->wp)
              cov_head_backward(cell.head, Mat3<S>(S(2) * mul3(A, cell.head.L)), grad->wp + 6 * i);
          }
        }
      }
    }

    // d lp / d logits_j = gamma_j - pi_j for every mixture term (spec 4.4).
    if (want_grad && grad->logits) {
      const S count = S(T) * S(N + P);
      for (int k = 0; k < Z; ++k) grad->logits[size_t(b) * Z + k] = c * (gsum[k] - count * pi[k]);
    }
  }
  return loss;
}

template class MixtureLossWorkspace<float>;
template class MixtureLossWorkspace<double>;
template float mixture_loss<float>(const MixtureView<float>&, const MixtureTargets<float>&,
                                   MixtureLossWorkspace<float>&, const MixtureGradients<float>*,
                                   const MixtureLogLik<float>*, int);
template double mixture_loss<double>(const MixtureView<double>&, const MixtureTargets<double>&,
                                     MixtureLossWorkspace<double>&, const MixtureGradients<double>*,
                                     const MixtureLogLik<double>*, int);

}  // namespace motron
