// Motron's output distribution and its training loss (spec sections 4, 13.3-13.4, 13.9.7), with
// hand-written backward passes. Templated on the scalar: float for training and inference,
// double for finite-difference tests. Instantiated for float and double in mixture_loss.cc.
//
// Layouts are row-major contiguous arrays (B batch, T decoded steps = T' of spec 6.2, N joint
// nodes, Z modes); the index of (b, t, n, k) is ((b*T + t)*N + n)*Z + k.
//
// Usage (MuJoCo style: a const description of "what", a mutable workspace for scratch):
//   MixtureView<float> v;  v.B = ...; v.logits = ...; ...
//   MixtureTargets<float> y{target_q, target_p};
//   MixtureGradients<float> g{d_logits, d_dq, d_mu, d_w, d_m, d_wp};
//   MixtureLossWorkspace<float> ws;             // keep it; no allocation after the first call
//   float L = mixture_loss(v, y, ws, &g);        // forward + backward
//   float L = mixture_loss(v, y, ws);            // forward only
#pragma once

#include <memory>

namespace motron {

// Sigma_0 of the rotations (spec 4.2) and of the root position (spec 13.3): (1e-2)^2 I.
constexpr double kMixtureInitialVariance = 1e-4;

// Non-owning view of the network outputs that parameterise the mixture. All pointers refer to
// arrays of S in the layouts below; the position pointers are null without the position branch.
template <typename S>
struct MixtureView {
  int B = 0, T = 0, N = 0, Z = 0;
  const S* logits = nullptr;  // [B][Z], latent head output l (spec 3.2)
  const S* q0 = nullptr;      // [B][N][4], mu_0 = q_{H-1} per node (spec 4.2)
  // [B][T][N][Z][4]: the decoder's mean increments dq_t = Exp(v_t). Enter only Sigma_t via
  // R(dq_t) (spec 4.2).
  const S* dq = nullptr;
  // [B][T][N][Z][4]: the decoder's integrated means mu_t = dq_t (x) mu_{t-1}. Treated here as an
  // independent input: the decoder owns that recursion and its backward.
  const S* mu = nullptr;
  // [B][T][N][Z][6]: raw covariance head: sigma = exp(w[0:3]), rho~ = 0.99 tanh(w[3:6]) with the
  // rho23 partial-correlation reparameterisation of spec 4.1.
  const S* w = nullptr;

  // Root position branch (spec 13, decisions 13.9). All null when absent.
  const S* p0 = nullptr;     // [B][3], p_{H-1}
  const S* m = nullptr;      // [B][T][Z][3], per-frame displacement means (already divided by f)
  const S* wp = nullptr;     // [B][T][Z][6], raw: sigma^p = exp(wp[0:3]) / f, rho as for dq
  S velocity_factor = S(1);  // f (decision 13.9.2/13.9.8)

  // Calibration (`motron-sim calibrate`, docs/calibration.md): per-step factors c_t on each
  // sample's deviation from its mode's mean at step t, q_t -> Exp(c_t Log(q_t mu_t^*)) mu_t and
  // p_t -> mu^p_t + c^p_t (p_t - mu^p_t); the integrated covariances Sigma_t and Sigma^p_t scale
  // by c_t^2. The steps are independent (the recursion runs unscaled). [T] each, null = 1. The
  // loss ignores them: they are fitted after training.
  const S* rotation_noise_scale = nullptr;
  const S* position_noise_scale = nullptr;

  bool has_position() const { return p0 != nullptr; }
};

template <typename S>
struct MixtureTargets {
  const S* q = nullptr;  // [B][T][N][4]
  const S* p = nullptr;  // [B][T][3], required iff the view has position
};

// Gradients of the loss L (overwritten, not accumulated). A null pointer skips that output.
template <typename S>
struct MixtureGradients {
  S* logits = nullptr;  // [B][Z]
  S* dq = nullptr;      // [B][T][N][Z][4], through the Sigma_t recursion only
  S* mu = nullptr;      // [B][T][N][Z][4], direct (through e = Log(y (x) mu*))
  S* w = nullptr;       // [B][T][N][Z][6]
  S* m = nullptr;       // [B][T][Z][3]
  S* wp = nullptr;      // [B][T][Z][6]
};

// Optional per-element outputs of the forward pass (for the NLL metric).
template <typename S>
struct MixtureLogLik {
  S* q = nullptr;  // [B][T][N]: log p_q(y_{b,t,n}) of the per-(t,n) mixture (spec 4.3)
  S* p = nullptr;  // [B][T]:    log p_p(y^p_{b,t}) of the per-t position mixture (spec 13.4)
};

template <typename S>
struct MixtureLossScratch;  // defined in mixture_loss.cc

// Scratch memory, grown on first use and reused afterwards (no allocation per call once the
// shapes stop growing). One per thread; not shared between concurrent calls.
template <typename S>
class MixtureLossWorkspace {
 public:
  MixtureLossWorkspace();
  ~MixtureLossWorkspace();
  MixtureLossWorkspace(MixtureLossWorkspace&&) noexcept;
  MixtureLossWorkspace& operator=(MixtureLossWorkspace&&) noexcept;
  MixtureLossScratch<S>& scratch() { return *impl_; }

 private:
  std::unique_ptr<MixtureLossScratch<S>> impl_;
};
extern template class MixtureLossWorkspace<float>;
extern template class MixtureLossWorkspace<double>;

// L = -(1/D) sum_b sum_t (1/(N+P)) [ sum_n log p_q(y_btn) + P log p_p(y^p_bt) ], P = 1 with the
// position branch else 0, D = batch_divisor if > 0 else B. The 1e-3 scale is applied by the
// trainer. batch_divisor lets a trainer split one batch over threads and still get the loss and
// gradients of the whole batch by summing the parts.
// If grad is non-null, the gradients of L are written to its non-null members.
template <typename S>
S mixture_loss(const MixtureView<S>& v, const MixtureTargets<S>& y, MixtureLossWorkspace<S>& ws,
               const MixtureGradients<S>* grad = nullptr, const MixtureLogLik<S>* loglik = nullptr,
               int batch_divisor = 0);

extern template float mixture_loss<float>(const MixtureView<float>&, const MixtureTargets<float>&,
                                          MixtureLossWorkspace<float>&,
                                          const MixtureGradients<float>*,
                                          const MixtureLogLik<float>*, int);
extern template double mixture_loss<double>(const MixtureView<double>&,
                                            const MixtureTargets<double>&,
                                            MixtureLossWorkspace<double>&,
                                            const MixtureGradients<double>*,
                                            const MixtureLogLik<double>*, int);

}  // namespace motron
