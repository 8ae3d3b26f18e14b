// Inference-side functions of Motron's output distribution (spec 5, 13.3-13.5, 13.9.6).
#include "motron/model/distribution.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "motron/error.h"
#include "motron/model/gaussian3.h"

namespace motron {

namespace {

template <typename S>
void require_core(const MixtureView<S>& v, const char* fn, bool need_mu, bool need_dq_w) {
  // The message is built only on failure: a control loop calls this every step.
  const auto where = [fn]() { return std::string(fn); };
  if (v.B <= 0 || v.T <= 0 || v.N <= 0 || v.Z <= 0)
    throw Error(where() + ": shapes must be positive");
  if (!v.logits) throw Error(where() + ": logits are required");
  if (need_mu && !v.mu) throw Error(where() + ": mu is required");
  if (need_dq_w && (!v.dq || !v.w || !v.q0)) throw Error(where() + ": q0, dq and w are required");
}

template <typename S>
void require_position(const MixtureView<S>& v, const char* fn) {
  if (!v.has_position() || !v.m || !v.wp)
    throw Error(std::string(fn) + ": the position branch (p0, m, wp) is required");
  if (!(v.velocity_factor > S(0)))
    throw Error(std::string(fn) + ": velocity_factor must be positive");
}

// Standard normal deviates from std::mt19937_64 by Box-Muller: the stream is fixed by the seed
// on every platform, unlike std::normal_distribution.
class NormalSource {
 public:
  explicit NormalSource(std::uint64_t seed) : rng_(seed) {}
  double uniform() {  // [0, 1), 53 bits
    return double(rng_() >> 11) * (1.0 / 9007199254740992.0);
  }
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = 1.0 - uniform();  // (0, 1]
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double a = 2.0 * M_PI * u2;
    spare_ = r * std::sin(a);
    has_spare_ = true;
    return r * std::cos(a);
  }
  template <typename S>
  Vec3<S> normal3() {
    const double x = normal(), y = normal(), z = normal();
    return Vec3<S>(S(x), S(y), S(z));
  }

 private:
  std::mt19937_64 rng_;
  bool has_spare_ = false;
  double spare_ = 0;
};

template <typename S>
size_t cell(const MixtureView<S>& v, int b, int t, int n, int k) {
  return ((size_t(b) * v.T + t) * v.N + n) * v.Z + k;
}

}  // namespace

template <typename S>
void mixture_weights(const S* logits, int B, int Z, S* pi) {
  for (int b = 0; b < B; ++b) {
    const S* l = logits + size_t(b) * Z;
    S mx = l[0];
    for (int k = 1; k < Z; ++k) mx = std::max(mx, l[k]);
    S sum = 0;
    for (int k = 0; k < Z; ++k) sum += (pi[size_t(b) * Z + k] = std::exp(l[k] - mx));
    for (int k = 0; k < Z; ++k) pi[size_t(b) * Z + k] /= sum;
  }
}

template <typename S>
void rotation_covariances(const MixtureView<S>& v, S* Sigma) {
  require_core(v, "rotation_covariances", false, true);
  for (int b = 0; b < v.B; ++b)
    for (int n = 0; n < v.N; ++n)
      for (int k = 0; k < v.Z; ++k) {
        Mat3<S> Sg = Mat3<S>::Identity() * S(kMixtureInitialVariance);
        for (int t = 0; t < v.T; ++t) {
          const size_t i = cell(v, b, t, n, k);
          CovHead<S> h;
          cov_head_forward(v.w + 6 * i, S(1), h);
          const Mat3<S> R = quat_to_matrix(Quat<S>(Eigen::Map<const Quat<S>>(v.dq + 4 * i)));
          Sg = lower_outer(h.L) + sandwich(R, Sg);
          const S c = v.rotation_noise_scale ? v.rotation_noise_scale[t] : S(1);
          Eigen::Map<Eigen::Matrix<S, 3, 3, Eigen::RowMajor>>(Sigma + 9 * i) = c * c * Sg;
        }
      }
}

template <typename S>
void position_components(const MixtureView<S>& v, S* mu_p, S* Sigma_p) {
  require_core(v, "position_components", false, false);
  require_position(v, "position_components");
  const S scale = S(1) / v.velocity_factor;
  for (int b = 0; b < v.B; ++b)
    for (int k = 0; k < v.Z; ++k) {
      Mat3<S> Sg = Mat3<S>::Identity() * S(kMixtureInitialVariance);
      Vec3<S> mp = Eigen::Map<const Vec3<S>>(v.p0 + 3 * size_t(b));
      for (int t = 0; t < v.T; ++t) {
        const size_t i = (size_t(b) * v.T + t) * v.Z + k;
        CovHead<S> h;
        cov_head_forward(v.wp + 6 * i, scale, h);
        Sg += lower_outer(h.L);
        mp += Eigen::Map<const Vec3<S>>(v.m + 3 * i);
        if (mu_p) Eigen::Map<Vec3<S>>(mu_p + 3 * i) = mp;
        const S c = v.position_noise_scale ? v.position_noise_scale[t] : S(1);
        if (Sigma_p)
          Eigen::Map<Eigen::Matrix<S, 3, 3, Eigen::RowMajor>>(Sigma_p + 9 * i) = c * c * Sg;
      }
    }
}

template <typename S>
void sample_mixture(const MixtureView<S>& v, int num_samples, std::uint64_t seed, S* q, S* p,
                    int* k_out) {
  require_core(v, "sample_mixture", false, true);
  const bool pos = v.has_position() && p != nullptr;
  if (pos) require_position(v, "sample_mixture");
  if (num_samples < 0) throw Error("sample_mixture: num_samples must be >= 0");
  if (v.rotation_noise_scale && !v.mu)
    throw Error("sample_mixture: calibration factors need the component means mu");
  const int B = v.B, T = v.T, N = v.N, Z = v.Z;
  // The weights of a single forecast fit on the stack: a control loop samples every step.
  constexpr size_t kStack = 64;
  S stack_pi[kStack];
  std::vector<S> heap_pi;
  S* pi = stack_pi;
  if (size_t(B) * Z > kStack) {
    heap_pi.resize(size_t(B) * Z);
    pi = heap_pi.data();
  }
  mixture_weights(v.logits, B, Z, pi);
  const S sd0 = S(std::sqrt(kMixtureInitialVariance));
  const S pscale = pos ? S(1) / v.velocity_factor : S(1);
  // Modes and rotation noise come from one stream, position noise from another, so the rotation
  // samples do not depend on whether positions are requested.
  NormalSource rng(seed), prng(seed ^ 0x9E3779B97F4A7C15ull);
  for (int s = 0; s < num_samples; ++s)
    for (int b = 0; b < B; ++b) {
      // One mode per (sample, sequence), shared by every node, step and the position.
      const double u = rng.uniform();
      int k = Z - 1;
      double cum = 0;
      for (int j = 0; j < Z; ++j) {
        cum += double(pi[size_t(b) * Z + j]);
        if (u < cum) {
          k = j;
          break;
        }
      }
      if (k_out) k_out[size_t(s) * B + b] = k;
      for (int n = 0; n < N; ++n) {
        Quat<S> qt = quat_mul(quat_exp<S>(rng.normal3<S>() * sd0),
                              Quat<S>(Eigen::Map<const Quat<S>>(v.q0 + 4 * (size_t(b) * N + n))));
        for (int t = 0; t < T; ++t) {
          const size_t i = cell(v, b, t, n, k);
          CovHead<S> h;
          cov_head_forward(v.w + 6 * i, S(1), h);
          const Vec3<S> eta = h.L * rng.normal3<S>();
          const Quat<S> dq = Eigen::Map<const Quat<S>>(v.dq + 4 * i);
          qt = quat_mul(quat_exp<S>(eta), quat_mul(dq, qt));
          Eigen::Map<Quat<S>> out(q + 4 * (((size_t(s) * B + b) * T + t) * N + n));
          if (!v.rotation_noise_scale || v.rotation_noise_scale[t] == S(1)) {
            out = qt;
            continue;
          }
          // Calibration: the sample's deviation from its mode's mean at this step, scaled.
          const Quat<S> mu = Eigen::Map<const Quat<S>>(v.mu + 4 * i);
          const Vec3<S> e = quat_log<S>(quat_mul(qt, quat_conj(mu)));
          out = quat_mul(quat_exp<S>(v.rotation_noise_scale[t] * e), mu);
        }
      }
      if (!pos) continue;
      Vec3<S> pt =
          Vec3<S>(Eigen::Map<const Vec3<S>>(v.p0 + 3 * size_t(b))) + prng.normal3<S>() * sd0;
      Vec3<S> mp = Eigen::Map<const Vec3<S>>(v.p0 + 3 * size_t(b));  // the mode's mean
      for (int t = 0; t < T; ++t) {
        const size_t i = (size_t(b) * T + t) * Z + k;
        CovHead<S> h;
        cov_head_forward(v.wp + 6 * i, pscale, h);
        const Vec3<S> m = Eigen::Map<const Vec3<S>>(v.m + 3 * i);
        pt += m + h.L * prng.normal3<S>();
        mp += m;
        const S c = v.position_noise_scale ? v.position_noise_scale[t] : S(1);
        Eigen::Map<Vec3<S>>(p + 3 * ((size_t(s) * B + b) * T + t)) =
            c == S(1) ? pt : Vec3<S>(mp + c * (pt - mp));
      }
    }
}

template <typename S>
int most_likely_mode(const MixtureView<S>& v, int b) {
  const S* l = v.logits + size_t(b) * v.Z;
  int best = 0;
  for (int k = 1; k < v.Z; ++k)
    if (l[k] > l[best]) best = k;
  return best;
}

template <typename S>
void ml_mode(const MixtureView<S>& v, S* q, S* p) {
  require_core(v, "ml_mode", true, false);
  const bool pos = v.has_position() && p != nullptr;
  if (pos) require_position(v, "ml_mode");
  std::vector<S> mu_p;
  if (pos) {
    mu_p.resize(size_t(v.B) * v.T * v.Z * 3);
    position_components(v, mu_p.data(), static_cast<S*>(nullptr));
  }
  for (int b = 0; b < v.B; ++b) {
    const int k = most_likely_mode(v, b);
    for (int t = 0; t < v.T; ++t) {
      for (int n = 0; n < v.N; ++n)
        for (int c = 0; c < 4; ++c)
          q[4 * ((size_t(b) * v.T + t) * v.N + n) + c] = v.mu[4 * cell(v, b, t, n, k) + c];
      if (pos)
        for (int c = 0; c < 3; ++c)
          p[3 * (size_t(b) * v.T + t) + c] = mu_p[3 * ((size_t(b) * v.T + t) * v.Z + k) + c];
    }
  }
}

template <typename S>
Quat<S> quat_weighted_mean(const S* qs, const S* weights, int count) {
  // Solved in double: the 4x4 eigenproblem is cheap and float gains nothing here.
  Eigen::Matrix4d M = Eigen::Matrix4d::Zero();
  for (int k = 0; k < count; ++k) {
    const Eigen::Vector4d qk = Eigen::Map<const Quat<S>>(qs + 4 * k).template cast<double>();
    const double w = double(weights[k]);
    M.noalias() += (w * w) * (qk * qk.transpose());
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> es(M);
  return es.eigenvectors().col(3).template cast<S>();  // eigenvalues ascend
}

template <typename S>
void weighted_mean(const MixtureView<S>& v, S* q) {
  require_core(v, "weighted_mean", true, false);
  std::vector<S> pi(size_t(v.B) * v.Z);
  mixture_weights(v.logits, v.B, v.Z, pi.data());
  for (int b = 0; b < v.B; ++b)
    for (int t = 0; t < v.T; ++t)
      for (int n = 0; n < v.N; ++n) {
        const Quat<S> m =
            quat_weighted_mean(v.mu + 4 * cell(v, b, t, n, 0), pi.data() + size_t(b) * v.Z, v.Z);
        Eigen::Map<Quat<S>>(q + 4 * ((size_t(b) * v.T + t) * v.N + n)) = m;
      }
}

template <typename S>
void position_mixture_mean(const MixtureView<S>& v, S* p) {
  require_core(v, "position_mixture_mean", false, false);
  require_position(v, "position_mixture_mean");
  std::vector<S> pi(size_t(v.B) * v.Z), mu_p(size_t(v.B) * v.T * v.Z * 3);
  mixture_weights(v.logits, v.B, v.Z, pi.data());
  position_components(v, mu_p.data(), static_cast<S*>(nullptr));
  for (int b = 0; b < v.B; ++b)
    for (int t = 0; t < v.T; ++t) {
      Vec3<S> acc = Vec3<S>::Zero();
      for (int k = 0; k < v.Z; ++k)
        acc += pi[size_t(b) * v.Z + k] *
               Vec3<S>(Eigen::Map<const Vec3<S>>(&mu_p[3 * ((size_t(b) * v.T + t) * v.Z + k)]));
      Eigen::Map<Vec3<S>>(p + 3 * (size_t(b) * v.T + t)) = acc;
    }
}

#define MOTRON_INSTANTIATE_DISTRIBUTION(S)                                                  \
  template void mixture_weights<S>(const S*, int, int, S*);                                 \
  template void rotation_covariances<S>(const MixtureView<S>&, S*);                         \
  template void position_components<S>(const MixtureView<S>&, S*, S*);                      \
  template void sample_mixture<S>(const MixtureView<S>&, int, std::uint64_t, S*, S*, int*); \
  template int most_likely_mode<S>(const MixtureView<S>&, int);                             \
  template void ml_mode<S>(const MixtureView<S>&, S*, S*);                                  \
  template Quat<S> quat_weighted_mean<S>(const S*, const S*, int);                          \
  template void weighted_mean<S>(const MixtureView<S>&, S*);                                \
  template void position_mixture_mean<S>(const MixtureView<S>&, S*);

MOTRON_INSTANTIATE_DISTRIBUTION(float)
MOTRON_INSTANTIATE_DISTRIBUTION(double)
#undef MOTRON_INSTANTIATE_DISTRIBUTION

}  // namespace motron
