// Inference side of Motron's output distribution (spec 5, 13.3-13.5, decisions 13.9.6): the
// per-step component covariances, sampling, ML-mode, W-Mean and position point estimates.
// Inputs are the same MixtureView as the loss (mixture_loss.h); layouts as documented there.
// Instantiated for float and double in distribution.cc.
#pragma once

#include <cstdint>

#include "motron/model/mixture_loss.h"
#include "motron/quat.h"

namespace motron {

// pi = softmax(logits) per batch element: [B][Z] -> [B][Z].
template <typename S>
void mixture_weights(const S* logits, int B, int Z, S* pi);

// Sigma_t of every component (spec 4.2): Sigma_0 = 1e-4 I,
// Sigma_t = Sigma^dq_t + R(dq_t) Sigma_{t-1} R(dq_t)^T, output times c_t^2 (the view's
// rotation_noise_scale, 1 without calibration). Output [B][T][N][Z][9], each a
// row-major 3x3 left-tangent covariance in the parent frame. Uses dq and w of the view.
template <typename S>
void rotation_covariances(const MixtureView<S>& v, S* Sigma);

// Position components (spec 13.3, decisions 13.9.3/13.9.8): mu^p_t = p_{H-1} + sum m_tau and
// Sigma^p_t = 1e-4 I + sum Sigma^dp_tau, sigma^p = exp(wp[0:3]) / f. Outputs [B][T][Z][3] and
// [B][T][Z][9] (either may be null). Requires the position branch.
template <typename S>
void position_components(const MixtureView<S>& v, S* mu_p, S* Sigma_p);

// Sampling (spec 5.2, 13.5, decision 13.9.6). For every sample s and sequence b one mode
// k ~ Cat(pi_b) is drawn and shared by all nodes, all steps and the root position. Then
//   q_0 = Exp(eps_0) (x) q_{H-1}, eps_0 ~ N(0, 1e-4 I);
//   q_t = Exp(eta_t) (x) dq^(k)_t (x) q_{t-1}, eta_t ~ N(0, Sigma^dq,(k)_t), independent;
//   p_0 = p_{H-1} + N(0, 1e-4 I);  p_t = p_{t-1} + N(m^(k)_t, Sigma^dp,(k)_t);
// with calibration factors (the view's c_t, c^p_t) each output's deviation from its mode's mean
// is scaled: Exp(c_t Log(q_t mu^(k)_t*)) mu^(k)_t and mu^p,(k)_t + c^p_t (p_t - mu^p,(k)_t).
// Open loop: the decoder is not re-run. Outputs q [num_samples][B][T][N][4], p
// [num_samples][B][T][3] (null to skip; ignored without position), k [num_samples][B] (null to
// skip). Deterministic for a given seed (own Box-Muller on std::mt19937_64, so the stream does not
// depend on the standard library's distributions); the rotation samples and modes do not depend
// on whether positions are requested.
template <typename S>
void sample_mixture(const MixtureView<S>& v, int num_samples, std::uint64_t seed, S* q, S* p,
                    int* k);

// Index of the most likely mode of batch element b (first one on ties).
template <typename S>
int most_likely_mode(const MixtureView<S>& v, int b);

// ML-mode (spec 5.3): the mean trajectory of k* = argmax pi: q [B][T][N][4] from v.mu, and the
// position mean mu^p,(k*) [B][T][3] (null to skip; ignored without position).
template <typename S>
void ml_mode(const MixtureView<S>& v, S* q, S* p);

// Markley-style weighted mean (spec 5.4): the unit eigenvector of M = sum_k w_k^2 q_k q_k^T with
// the largest eigenvalue (weights effectively squared, as in the reference). Sign arbitrary.
// qs: count quaternions, 4 values each, contiguous.
template <typename S>
Quat<S> quat_weighted_mean(const S* qs, const S* weights, int count);

// W-Mean of every (b, t, n) with weights pi_b: q [B][T][N][4].
template <typename S>
void weighted_mean(const MixtureView<S>& v, S* q);

// Mixture mean of the root position, sum_k pi_k mu^p,(k)_t (spec 13.4): [B][T][3].
template <typename S>
void position_mixture_mean(const MixtureView<S>& v, S* p);

}  // namespace motron
