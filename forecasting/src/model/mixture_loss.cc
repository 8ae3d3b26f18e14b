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
  // The running loss. Kept in memory, not in a local: the compiler cannot then prove it apart
  // from the gamma / gsum stores of the per-step loop and keeps no register chain, so
  // `loss += c * lp` is contracted to one FMA (where the target has FMA) whatever the loops
  // around it look like. As a register-carried sum, GCC's FMA-chain avoidance (-march=native on
  // AMD Zen) kept or split that FMA depending on how the loops around it were versioned: cutting
  // mixture_loss into stages changed the double loss in its last bit until the sum moved here.
  S loss = 0;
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

// The per-call shapes, constants and scratch pointers every stage below reads: one place to
// look them up, so that each stage's signature names only what it varies over (b, n, k).
template <typename S>
struct LossPass {
  const MixtureView<S>& v;
  const MixtureTargets<S>& y;
  const MixtureGradients<S>* grad;  // null: forward only
  const MixtureLogLik<S>* loglik;   // null: no per-element log-likelihoods
  MixtureLossScratch<S>& sc;
  int B, T, N, Z, P;            // P = 1 with the position branch, else 0
  S c;                          // -1 / (D (N + P)): the weight of one log p term in L
  S s0;                         // Sigma_0 = s0 I (spec 4.2, 13.3)
  size_t per_b;                 // raw covariance outputs of one b: T N Z 6
  RotCell<S>* cells = nullptr;  // [T][Z] of the current (b, n)
  PosCell<S>* pos = nullptr;    // [T][Z] of the current b
  S *gamma = nullptr, *logpi = nullptr, *pi = nullptr, *gsum = nullptr;
  bool want_grad() const { return grad != nullptr; }
};

// Grow the scratch to this call's shapes (never shrink: after the first call of the largest
// shape, no call allocates) and point the pass at it.
template <typename S>
void prepare_scratch(LossPass<S>& p) {
  MixtureLossScratch<S>& sc = p.sc;
  const size_t TZ = size_t(p.T) * p.Z;
  sc.rot.resize(std::max<size_t>(sc.rot.size(), TZ));
  sc.gamma.resize(std::max<size_t>(sc.gamma.size(), TZ));
  sc.logpi.resize(std::max<size_t>(sc.logpi.size(), size_t(p.Z)));
  sc.pi.resize(std::max<size_t>(sc.pi.size(), size_t(p.Z)));
  sc.gamma_sum.resize(std::max<size_t>(sc.gamma_sum.size(), size_t(p.Z)));
  if (p.P) sc.pos.resize(std::max<size_t>(sc.pos.size(), TZ));
  p.cells = sc.rot.data();
  p.pos = sc.pos.data();
  p.gamma = sc.gamma.data();
  p.logpi = sc.logpi.data();
  p.pi = sc.pi.data();
  p.gsum = sc.gamma_sum.data();
  sc.ex.resize(std::max(sc.ex.size(), p.per_b));
  sc.th.resize(std::max(sc.th.size(), p.per_b));
}

// exp and tanh of count raw covariance outputs into sc.ex / sc.th, with Eigen's SIMD kernels
// (one vectorised pass per b instead of 6 scalar calls per cell).
template <typename S>
void activate(MixtureLossScratch<S>& sc, const S* raw, size_t count) {
  using Arr = Eigen::Array<S, Eigen::Dynamic, 1>;
  const Eigen::Map<const Arr> r(raw, Eigen::Index(count));
  Eigen::Map<Arr>(sc.ex.data(), Eigen::Index(count)) = r.exp();
  Eigen::Map<Arr>(sc.th.data(), Eigen::Index(count)) = r.tanh();
}

// ---------------------------------------------------------------- mixture weights (spec 3.2, 4.4)

// Forward: log softmax of logits[0..Z); also the softmax itself.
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

// Backward: d lp / d logits_j = gamma_j - pi_j for every one of the T (N + P) mixture terms of
// sequence b, so the gradient needs only the summed responsibilities gsum (spec 4.4).
template <typename S>
void logits_backward(const LossPass<S>& p, int b) {
  const S count = S(p.T) * S(p.N + p.P);
  for (int k = 0; k < p.Z; ++k)
    p.grad->logits[size_t(b) * p.Z + k] = p.c * (p.gsum[k] - count * p.pi[k]);
}

// ---------------------------------------------------------------- per-step mixture
// (spec 4.3, 13.4)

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

// Forward over the T steps of one (b, n) or of b's position: adds c lp_t to sc.loss in step
// order (the order fixes the float sum, so training stays bit-reproducible), keeps gamma_t for
// the backward, sums gamma per mode for logits_backward, and writes lp_t to loglik[t * stride]
// when asked. Backward: d lp / d lN_k = gamma_k, which the cell backwards read from p.gamma.
template <typename S, typename Cell>
void mixture_forward(const LossPass<S>& p, const Cell* cells, S* loglik, size_t stride) {
  for (int t = 0; t < p.T; ++t) {
    S* g = p.gamma + t * p.Z;
    const Cell* row = cells + t * p.Z;
    const S lp = mixture_step(
        p.logpi, [row](int k) { return row[k].lN; }, p.Z, g);
    p.sc.loss += p.c * lp;
    if (loglik) loglik[t * stride] = lp;
    for (int k = 0; k < p.Z; ++k) p.gsum[k] += g[k];
  }
}

// ---------------------------------------------------------------- rotation cells (spec 4.1-4.2)

// Forward for one (b, n, k): integrate Sigma_t = L_t L_t^T + R(dq_t) Sigma_{t-1} R(dq_t)^T from
// Sigma_0 = s0 I and evaluate lN_t = log N_SO3(y_t; mu_t, Sigma_t), keeping in cells[t Z + k]
// what rotation_backward needs (the Jacobian of Log only when gradients are wanted).
template <typename S>
void rotation_forward(const LossPass<S>& p, int b, int n, int k) {
  const int T = p.T, N = p.N, Z = p.Z;
  const size_t base_b = size_t(b) * T * N * Z;
  Mat3<S> Sprev = Mat3<S>::Identity() * p.s0;
  for (int t = 0; t < T; ++t) {
    const size_t i = ((size_t(b) * T + t) * N + n) * Z + k;
    RotCell<S>& cell = p.cells[t * Z + k];
    const Quat<S> dq = Eigen::Map<const Quat<S>>(p.v.dq + 4 * i);
    const Quat<S> mu = Eigen::Map<const Quat<S>>(p.v.mu + 4 * i);
    const Quat<S> yq = Eigen::Map<const Quat<S>>(p.y.q + 4 * ((size_t(b) * T + t) * N + n));
    const size_t j = 6 * (i - base_b);
    cov_head_from_activations(&p.sc.ex[j], &p.sc.th[j + 3], S(1), cell.head);
    cell.R = quat_to_matrix(dq);
    cell.Sigma = lower_outer(cell.head.L) + sandwich(cell.R, Sprev);
    Mat3<S> Li;
    S logdet;
    spd3_inverse_factor(cell.Sigma, Li, logdet);
    cell.Sinv = inverse_from_factor(Li);
    const Quat<S> r = quat_mul(yq, quat_conj(mu));
    Vec3<S> e;
    if (p.want_grad()) {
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

// Backward of e = Log(r), r = y (x) mu* for one cell, cg = c gamma: d/dmu = conj(y* (x) J^T de).
template <typename S>
void rotation_mean_backward(const RotCell<S>& cell, S cg, const S* y4, S* grad_mu4) {
  const Vec3<S> ge = -cg * cell.u;
  Quat<S> gr;
  gr[0] = cell.Jw.dot(ge);
  gr.template tail<3>().noalias() = cell.Ju.transpose() * ge;
  const Quat<S> yq = Eigen::Map<const Quat<S>>(y4);
  const Quat<S> gmc = quat_mul(quat_conj(yq), gr);
  Eigen::Map<Quat<S>> out(grad_mu4);
  out = quat_conj(gmc);
}

// Backward for one (b, n, k), reverse time: A accumulates dL/dSigma_t, i.e. the direct term of
// step t plus, through Sigma_{t+1} = ... + R_{t+1} Sigma_t R_{t+1}^T, R^T A R of the later steps.
template <typename S>
void rotation_backward(const LossPass<S>& p, int b, int n, int k) {
  const int T = p.T, N = p.N, Z = p.Z;
  const MixtureGradients<S>& g = *p.grad;
  Mat3<S> A = Mat3<S>::Zero();
  for (int t = T - 1; t >= 0; --t) {
    const size_t i = ((size_t(b) * T + t) * N + n) * Z + k;
    const RotCell<S>& cell = p.cells[t * Z + k];
    const S cg = p.c * p.gamma[t * Z + k];
    add_logprob_cov_grad(S(0.5) * cg, cell.u, cell.Sinv, A);
    if (g.mu)
      rotation_mean_backward(cell, cg, p.y.q + 4 * ((size_t(b) * T + t) * N + n), g.mu + 4 * i);
    if (g.w) cov_head_backward(cell.head, Mat3<S>(S(2) * mul3(A, cell.head.L)), g.w + 6 * i);
    const Mat3<S> AR = mul3(A, cell.R);
    if (g.dq) {
      // dL/dR = 2 A R Sigma_{t-1}.
      const Mat3<S> GR = t > 0 ? Mat3<S>(S(2) * mul3(AR, p.cells[(t - 1) * Z + k].Sigma))
                               : Mat3<S>(AR * (S(2) * p.s0));
      const Quat<S> dq = Eigen::Map<const Quat<S>>(p.v.dq + 4 * i);
      Eigen::Map<Quat<S>>(g.dq + 4 * i) = quat_matrix_grad(dq, GR);
    }
    if (t > 0) A = mul3(Mat3<S>(cell.R.transpose()), AR);
  }
}

// ---------------------------------------------------------------- root position (spec 13.3-13.4)

// Forward for one (b, k): Sigma^p_t = Sigma^p_{t-1} + L_t L_t^T (covariance scaled by 1/f),
// mu^p_t = mu^p_{t-1} + m_t from p_{H-1}, and lN_t = log N(y^p_t; mu^p_t, Sigma^p_t)
// (decisions 13.9.3/13.9.7/13.9.8). The activations of b's wp are in p.sc.ex / th.
template <typename S>
void position_forward(const LossPass<S>& p, int b, int k) {
  const int T = p.T, Z = p.Z;
  const S scale = S(1) / p.v.velocity_factor;
  Mat3<S> Sp = Mat3<S>::Identity() * p.s0;
  Vec3<S> mp = Eigen::Map<const Vec3<S>>(p.v.p0 + 3 * size_t(b));
  for (int t = 0; t < T; ++t) {
    const size_t i = (size_t(b) * T + t) * Z + k;
    PosCell<S>& cell = p.pos[t * Z + k];
    const size_t j = 6 * (size_t(t) * Z + k);
    cov_head_from_activations(&p.sc.ex[j], &p.sc.th[j + 3], scale, cell.head);
    Sp += lower_outer(cell.head.L);
    mp += Eigen::Map<const Vec3<S>>(p.v.m + 3 * i);
    const Vec3<S> e = Eigen::Map<const Vec3<S>>(p.y.p + 3 * (size_t(b) * T + t)) - mp;
    Mat3<S> Li;
    S logdet;
    spd3_inverse_factor(Sp, Li, logdet);
    cell.Sinv = inverse_from_factor(Li);
    cell.lN = gaussian3_logprob(e, cell.Sinv, logdet, cell.u);
  }
}

// Backward for one (b, k), reverse time: Sigma^p_t and mu^p_t feed every later step unchanged,
// so their gradients are running sums over the later steps.
template <typename S>
void position_backward(const LossPass<S>& p, int b, int k) {
  const int T = p.T, Z = p.Z;
  const MixtureGradients<S>& g = *p.grad;
  Mat3<S> A = Mat3<S>::Zero();   // dL/dSigma^p_t, summed over later steps
  Vec3<S> gm = Vec3<S>::Zero();  // dL/dmu^p_t, summed over later steps
  for (int t = T - 1; t >= 0; --t) {
    const size_t i = (size_t(b) * T + t) * Z + k;
    const PosCell<S>& cell = p.pos[t * Z + k];
    const S cg = p.c * p.gamma[t * Z + k];
    add_logprob_cov_grad(S(0.5) * cg, cell.u, cell.Sinv, A);
    gm += cg * cell.u;
    if (g.m) Eigen::Map<Vec3<S>>(g.m + 3 * i) = gm;
    if (g.wp) cov_head_backward(cell.head, Mat3<S>(S(2) * mul3(A, cell.head.L)), g.wp + 6 * i);
  }
}

// ---------------------------------------------------------------- the stages in order

// One (b, n): all Z modes forward, the per-step mixture, then all modes backward (the backward
// needs the responsibilities of every mode, hence the three passes). Scratch is [T][Z], in L1.
template <typename S>
void rotation_node(const LossPass<S>& p, int b, int n) {
  for (int k = 0; k < p.Z; ++k) rotation_forward(p, b, n, k);
  S* ll = p.loglik && p.loglik->q ? p.loglik->q + size_t(b) * p.T * p.N + n : nullptr;
  mixture_forward(p, p.cells, ll, size_t(p.N));
  if (!p.want_grad()) return;
  for (int k = 0; k < p.Z; ++k) rotation_backward(p, b, n, k);
}

// b's root position, as rotation_node; reuses sc.ex / th for the activations of b's wp.
template <typename S>
void position_branch(const LossPass<S>& p, int b) {
  activate(p.sc, p.v.wp + size_t(b) * p.T * p.Z * 6, size_t(p.T) * p.Z * 6);
  for (int k = 0; k < p.Z; ++k) position_forward(p, b, k);
  S* ll = p.loglik && p.loglik->p ? p.loglik->p + size_t(b) * p.T : nullptr;
  mixture_forward(p, p.pos, ll, 1);
  if (!p.want_grad()) return;
  for (int k = 0; k < p.Z; ++k) position_backward(p, b, k);
}

}  // namespace

template <typename S>
S mixture_loss(const MixtureView<S>& v, const MixtureTargets<S>& y, MixtureLossWorkspace<S>& ws,
               const MixtureGradients<S>* grad, const MixtureLogLik<S>* loglik, int batch_divisor) {
  check_view(v, y);
  const int B = v.B, T = v.T, N = v.N, Z = v.Z;
  const int P = v.has_position() ? 1 : 0;
  const S c = S(-1) / (S(batch_divisor > 0 ? batch_divisor : B) * S(N + P));
  LossPass<S> p{v,
                y,
                grad,
                loglik,
                ws.scratch(),
                B,
                T,
                N,
                Z,
                P,
                c,
                S(kMixtureInitialVariance),
                size_t(T) * N * Z * 6};
  prepare_scratch(p);

  p.sc.loss = 0;
  for (int b = 0; b < B; ++b) {
    log_softmax(v.logits + size_t(b) * Z, Z, p.logpi, p.pi);
    std::fill(p.gsum, p.gsum + Z, S(0));
    activate(p.sc, v.w + b * p.per_b, p.per_b);
    for (int n = 0; n < N; ++n) rotation_node(p, b, n);
    if (P) position_branch(p, b);
    if (grad && grad->logits) logits_backward(p, b);
  }
  return p.sc.loss;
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
