#include "motron/eval/motron_forecaster.h"

#include <Eigen/Eigenvalues>
#include <algorithm>

#include "motron/error.h"
#include "motron/model/distribution.h"
#include "motron/model/gaussian3.h"
#include "motron/model/mixture_loss.h"
#include "motron/model/model_setup.h"
#include "motron/model/occluded_start.h"
#include "motron/model/window_signs.h"

namespace motron {

Quatd MotronMixture::weighted_mean(int t, int n) const {
  // A stack buffer for the usual mode counts keeps the control loop allocation-free.
  constexpr int kStackModes = 16;
  double stack[4 * kStackModes];
  std::vector<double> heap;
  double* qs = stack;
  if (Z > kStackModes) {
    heap.resize(size_t(Z) * 4);
    qs = heap.data();
  }
  for (int k = 0; k < Z; ++k)
    for (int c = 0; c < 4; ++c) qs[size_t(k) * 4 + c] = mu[at(t, n, k)][c];
  return quat_weighted_mean<double>(qs, pi.data(), Z);
}

int MotronMixture::ml_mode() const {
  return int(std::max_element(pi.begin(), pi.end()) - pi.begin());
}

// The raw float outputs of one forecast (what mixture_loss reads) plus the double mixture.
class MotronDistribution : public ForecastDistribution {
 public:
  // The forecaster's calibration, read when sampling (MotronPoseForecaster::set_noise_scales).
  std::shared_ptr<const NoiseScales> scales;
  int T = 0, N = 0, Z = 0;
  bool position = false;
  float velocity_factor = 1;
  std::vector<float> logits, q0, dq, mu, w, p0, m, wp;
  MotronMixture mix;
  int joints = 0;
  Vec3d last_root = Vec3d::Zero();

  // The mixture_loss/distribution view of the stored outputs (batch 1, T steps).
  MixtureView<float> view() const {
    MixtureView<float> v;
    v.B = 1;
    v.T = T;
    v.N = N;
    v.Z = Z;
    v.logits = logits.data();
    v.q0 = q0.data();
    v.dq = dq.data();
    v.mu = mu.data();
    v.w = w.data();
    if (position) {
      v.p0 = p0.data();
      v.m = m.data();
      v.wp = wp.data();
    }
    v.velocity_factor = velocity_factor;
    if (scales && scales->rotation.size() >= size_t(T))
      v.rotation_noise_scale = scales->rotation.data();
    if (position && scales && scales->position.size() >= size_t(T))
      v.position_noise_scale = scales->position.data();
    return v;
  }

  std::vector<double> log_likelihood_per_step(const PoseSequence& truth) const override {
    if (truth.frames() < T || truth.joints != joints)
      throw Error("motron: the truth does not match the forecast");
    std::vector<float> yq(size_t(T) * N * 4), yp(position ? size_t(T) * 3 : 0);
    for (int t = 0; t < T; ++t) {
      for (int n = 0; n < N; ++n) {
        const Quatd& q = truth.pose(t)[mix.node_joint[n]];
        for (int c = 0; c < 4; ++c) yq[(size_t(t) * N + n) * 4 + c] = float(q[c]);
      }
      if (position)
        for (int c = 0; c < 3; ++c) yp[size_t(t) * 3 + c] = float(truth.root_translation[t][c]);
    }
    const MixtureView<float> v = view();
    const MixtureTargets<float> y{yq.data(), position ? yp.data() : nullptr};
    std::vector<float> llq(size_t(T) * N), llp(T);
    const MixtureLogLik<float> ll{llq.data(), position ? llp.data() : nullptr};
    mixture_loss(v, y, lws_, static_cast<const MixtureGradients<float>*>(nullptr), &ll);
    std::vector<double> out(T);
    for (int t = 0; t < T; ++t) {
      double s = 0;
      for (int n = 0; n < N; ++n) s += llq[size_t(t) * N + n];
      if (position) s += llp[t];  // the root position counts as one more node (13.9.7)
      out[t] = s / double(N + (position ? 1 : 0));
    }
    return out;
  }

  // Spec 5.2 / decision 13.9.6 through sample_mixture (one k per sample for rotations and
  // position); static joints stay at the identity.
  // Mixture second moment of the rotation error: sum_k pi_k trace(Sigma_tnk) / 3 (spec 4.2's
  // integrated covariance), as a standard deviation.
  double rotation_std(int step, int joint) const override {
    if (step < 0 || step >= T) return NAN;
    for (int n = 0; n < N; ++n) {
      if (mix.node_joint[size_t(n)] != joint) continue;
      double v = 0;
      for (int k = 0; k < Z; ++k)
        v += mix.pi[size_t(k)] * mix.sigma[mix.at(step, n, k)].trace() / 3;
      return std::sqrt(v);
    }
    return NAN;
  }

  std::vector<PoseSequence> sample(int count, uint64_t seed) const override {
    std::vector<PoseSequence> out;
    sample_into(count, seed, &out, nullptr);
    return out;
  }

  void sample_into(int count, uint64_t seed, std::vector<PoseSequence>* out_seq,
                   std::vector<int>* modes, int steps = -1) const override {
    // Steps are the leading axis of every output, so the first `steps` are a valid view.
    const int T = steps > 0 ? std::min(steps, this->T) : this->T;
    MixtureView<float> v = view();
    v.T = T;
    std::vector<float>& q = sample_q_;
    std::vector<float>& p = sample_p_;
    q.resize(size_t(count) * T * N * 4);
    p.resize(position ? size_t(count) * T * 3 : 0);
    sample_k_.resize(size_t(count));
    sample_mixture(v, count, seed, q.data(), position ? p.data() : nullptr, sample_k_.data());
    if (modes) modes->assign(sample_k_.begin(), sample_k_.end());
    std::vector<PoseSequence>& out = *out_seq;
    if (int(out.size()) != count) out.resize(size_t(count));
    for (int s = 0; s < count; ++s) {
      out[s].resize(T, joints);
      for (int t = 0; t < T; ++t) {
        for (int n = 0; n < N; ++n) {
          const float* x = &q[((size_t(s) * T + t) * N + n) * 4];
          out[s].pose(t)[mix.node_joint[n]] = Quatd(x[0], x[1], x[2], x[3]);
        }
        out[s].root_translation[t] =
            position ? Vec3d(p[(size_t(s) * T + t) * 3], p[(size_t(s) * T + t) * 3 + 1],
                             p[(size_t(s) * T + t) * 3 + 2])
                     : last_root;
      }
    }
  }

 private:
  mutable MixtureLossWorkspace<float> lws_;
  mutable std::vector<float> sample_q_, sample_p_;
  mutable std::vector<int> sample_k_;
};

namespace {

Mat3d cov_from_head(const float* raw, double scale) {
  double r[6];
  for (int i = 0; i < 6; ++i) r[i] = raw[i];
  CovHead<double> h;
  cov_head_forward<double>(r, scale, h);
  return h.L * h.L.transpose();
}

// A 3x3 matrix from the distribution module's row-major float layout.
Mat3d mat3_row_major(const float* x) {
  Mat3d M;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) M(r, c) = x[3 * r + c];
  return M;
}

}  // namespace

struct MotronPoseForecaster::Impl {
  Model<float> model;
  std::unique_ptr<NetworkInference<float>> net;
  std::unique_ptr<Workspace<float>> ws;
  std::vector<int> node_joint;
  SignRule sign_rule = SignRule::kPresentFrame;
  // Scratch reused by every query (inputs and the covariance conversions).
  std::vector<float> q, p, sig, mup, sp, start_q;
  std::vector<uint8_t> start_held, node_visible;
  // The distribution of the last predict_into(), reused when no one else holds it.
  std::shared_ptr<MotronDistribution> reusable;
  // Calibration: shared with every distribution, changed in place by set_noise_scales.
  std::shared_ptr<NoiseScales> scales = std::make_shared<NoiseScales>();
  // identity_input: occluded joints came in as the identity (OccludedInput::kIdentity), so a
  // last-visible model starts them at their last visible value (history.visible).
  void run(const PoseSequence& history, int steps, int joints, MotronDistribution* d,
           bool identity_input);

 private:
  // The stages of run(), in order. Each writes into this scratch or into `d`, whose vectors
  // keep their capacity between queries, so a control loop's query allocates nothing.
  void check_query(const PoseSequence& history, int steps, int joints) const;
  void fill_network_input(const PoseSequence& history);
  bool fill_decoder_start(const PoseSequence& history, int joints);
  void copy_raw_outputs(const ForecastResult<float>& r, int steps, int joints,
                        const PoseSequence& history, MotronDistribution* d) const;
  void fill_rotation_mixture(const ForecastResult<float>& r, MotronDistribution* d);
  void fill_position_mixture(const ForecastResult<float>& r, const MixtureView<float>& v,
                             MotronMixture* mx);
};

MotronPoseForecaster::MotronPoseForecaster(const Model<float>& model, const Skeleton& skeleton,
                                           int history, int horizon)
    : skeleton_(skeleton), history_(history), horizon_(horizon), impl_(new Impl) {
  impl_->model = model;
  impl_->node_joint = skeleton.dynamic_joints();
  if (int(impl_->node_joint.size()) != model.shape.joints)
    throw Error("motron: the model has " + std::to_string(model.shape.joints) +
                " joint nodes but the skeleton '" + skeleton.name + "' has " +
                std::to_string(impl_->node_joint.size()) + " dynamic joints");
  if (history < 2) throw Error("motron: the history must be at least 2 frames");
  impl_->scales->rotation = model.shape.rotation_noise_scale;
  impl_->scales->position = model.shape.position_noise_scale;
  impl_->net = std::make_unique<NetworkInference<float>>(impl_->model, history, horizon);
  impl_->ws = std::make_unique<Workspace<float>>(impl_->net->make_workspace());
}

MotronPoseForecaster::~MotronPoseForecaster() = default;

void MotronPoseForecaster::Impl::run(const PoseSequence& history, int steps, int joints,
                                     MotronDistribution* d, bool identity_input) {
  check_query(history, steps, joints);
  fill_network_input(history);
  // Only a last-visible model given identity-filled occlusions moves the decoder's start.
  const bool held_any = identity_input && model.shape.last_visible_start &&
                        !history.visible.empty() && fill_decoder_start(history, joints);
  const ForecastResult<float> r =
      net->forecast(q.data(), model.shape.position ? p.data() : nullptr, *ws,
                    held_any ? start_q.data() : nullptr, held_any ? start_held.data() : nullptr);
  copy_raw_outputs(r, steps, joints, history, d);
  fill_rotation_mixture(r, d);
}

// The caller's history and step count against the model's window, before any work.
void MotronPoseForecaster::Impl::check_query(const PoseSequence& history, int steps,
                                             int joints) const {
  const int H = net->history();
  if (history.frames() != H || history.joints != joints)
    throw Error("motron: the history does not match the model (" + std::to_string(H) +
                " frames of " + std::to_string(joints) + " joints expected)");
  if (steps < 1 || steps > net->horizon())
    throw Error("motron: " + std::to_string(steps) + " steps asked, the model forecasts at most " +
                std::to_string(net->horizon()));
}

// The network's node tensors (q: [H][N][4], p: [H][3]) in float, with the quaternion signs
// chosen by the rule the model was trained with (model/window_signs.h).
void MotronPoseForecaster::Impl::fill_network_input(const PoseSequence& history) {
  const int H = net->history(), N = int(node_joint.size());
  q.resize(size_t(H) * N * 4);
  p.resize(size_t(H) * 3);
  for (int n = 0; n < N; ++n) {
    Quatd prev = Quatd::Zero();
    for (int s = 0; s < H; ++s) {
      Quatd x = history.pose(s)[node_joint[n]];
      // The first rule kept the stored signs, continuous from the window's first frame.
      if (sign_rule == SignRule::kFirstFrame && s > 0 && x.dot(prev) < 0) x = -x;
      prev = x;
      for (int c = 0; c < 4; ++c) q[(size_t(s) * N + n) * 4 + c] = float(x[c]);
    }
  }
  if (sign_rule == SignRule::kPresentFrame) anchor_window_signs(q.data(), H, (float*)nullptr, 0, N);
  for (int s = 0; s < H; ++s)
    for (int c = 0; c < 3; ++c) p[size_t(s) * 3 + c] = float(history.root_translation[s][c]);
}

// Decoder start (model.occluded_start = last-visible, model/occluded_start.h): the encoder
// keeps the identity of an occluded joint, the decoder starts at its last visible value.
// Returns whether any joint is held (start_q / start_held are then the network's start).
bool MotronPoseForecaster::Impl::fill_decoder_start(const PoseSequence& history, int joints) {
  const int H = net->history(), N = int(node_joint.size());
  if (history.visible.size() != size_t(H) * joints)
    throw Error("motron: the history's visibility mask does not match its poses");
  node_visible.resize(size_t(H) * N);
  for (int s = 0; s < H; ++s)
    for (int n = 0; n < N; ++n)
      node_visible[size_t(s) * N + n] = history.visible[size_t(s) * joints + node_joint[n]];
  start_q.resize(size_t(N) * 4);
  start_held.resize(size_t(N));
  const std::vector<float>& mean = model.shape.start_mean;
  return decoder_start(q.data(), node_visible.data(), H, N,
                       mean.empty() ? static_cast<const float*>(nullptr) : mean.data(),
                       start_q.data(), start_held.data()) > 0;
}

// The raw float outputs of the first `steps` steps: what mixture_loss and sample_mixture read
// (the distribution's view()), so likelihoods and samples use the network's own numbers.
void MotronPoseForecaster::Impl::copy_raw_outputs(const ForecastResult<float>& r, int steps,
                                                  int joints, const PoseSequence& history,
                                                  MotronDistribution* d) const {
  const int H = net->history(), N = int(node_joint.size()), Z = r.Z, T = steps;
  const bool position = model.shape.position;
  d->T = T;
  d->N = N;
  d->Z = Z;
  d->position = position;
  d->velocity_factor = float(model.shape.velocity_factor);
  d->joints = joints;
  d->last_root = history.root_translation[H - 1];
  d->scales = scales;
  const size_t tnz = size_t(T) * N * Z;
  d->logits.assign(r.logits, r.logits + Z);
  d->q0.assign(r.q0, r.q0 + size_t(N) * 4);
  d->dq.assign(r.dq, r.dq + tnz * 4);  // steps are the leading axis, so a prefix is steps 1..T
  d->mu.assign(r.mu, r.mu + tnz * 4);
  d->w.assign(r.w, r.w + tnz * 6);
  if (position) {
    d->p0.assign(r.p0, r.p0 + 3);
    d->m.assign(r.m, r.m + size_t(T) * Z * 3);
    d->wp.assign(r.wp, r.wp + size_t(T) * Z * 6);
  }
}

// The double mixture (MotronMixture) of the copied outputs: the quaternions, the per-step
// covariances of the rotation increments and Sigma_t (spec 4.2) from the distribution module.
void MotronPoseForecaster::Impl::fill_rotation_mixture(const ForecastResult<float>& r,
                                                       MotronDistribution* d) {
  const int T = d->T, N = d->N, Z = d->Z;
  const size_t tnz = size_t(T) * N * Z;
  MotronMixture& mx = d->mix;
  mx.T = T;
  mx.N = N;
  mx.Z = Z;
  mx.position = d->position;
  mx.node_joint = node_joint;
  mx.pi.assign(r.pi, r.pi + Z);
  mx.q0.resize(N);
  for (int n = 0; n < N; ++n)
    mx.q0[n] = Quatd(r.q0[4 * n], r.q0[4 * n + 1], r.q0[4 * n + 2], r.q0[4 * n + 3]);
  mx.dq.resize(tnz);
  mx.mu.resize(tnz);
  mx.sigma_dq.resize(tnz);
  mx.sigma.resize(tnz);
  for (size_t i = 0; i < tnz; ++i) {
    mx.dq[i] = Quatd(r.dq[4 * i], r.dq[4 * i + 1], r.dq[4 * i + 2], r.dq[4 * i + 3]);
    mx.mu[i] = Quatd(r.mu[4 * i], r.mu[4 * i + 1], r.mu[4 * i + 2], r.mu[4 * i + 3]);
    mx.sigma_dq[i] = cov_from_head(r.w + 6 * i, 1.0);
  }
  const MixtureView<float> v = d->view();
  sig.resize(tnz * 9);
  rotation_covariances(v, sig.data());
  for (size_t i = 0; i < tnz; ++i) mx.sigma[i] = mat3_row_major(&sig[9 * i]);
  if (d->position) fill_position_mixture(r, v, &mx);
}

// The root position's components (spec 13.3): the velocity heads' covariances, scaled back by
// the velocity factor the network was trained with, and the integrated means and covariances.
void MotronPoseForecaster::Impl::fill_position_mixture(const ForecastResult<float>& r,
                                                       const MixtureView<float>& v,
                                                       MotronMixture* mx) {
  mx->p0 = Vec3d(r.p0[0], r.p0[1], r.p0[2]);
  const size_t tz = size_t(mx->T) * mx->Z;
  mup.resize(tz * 3);
  sp.resize(tz * 9);
  position_components(v, mup.data(), sp.data());
  mx->m.resize(tz);
  mx->sigma_dp.resize(tz);
  mx->mu_p.resize(tz);
  mx->sigma_p.resize(tz);
  const double f = model.shape.velocity_factor;
  for (size_t i = 0; i < tz; ++i) {
    mx->m[i] = Vec3d(r.m[3 * i], r.m[3 * i + 1], r.m[3 * i + 2]);
    mx->sigma_dp[i] = cov_from_head(r.wp + 6 * i, 1.0 / f);
    mx->mu_p[i] = Vec3d(mup[3 * i], mup[3 * i + 1], mup[3 * i + 2]);
    mx->sigma_p[i] = mat3_row_major(&sp[9 * i]);
  }
}

bool MotronPoseForecaster::predicts_root_position() const {
  return impl_->model.shape.position;
}

void MotronPoseForecaster::set_noise_scales(const std::vector<double>& rotation,
                                            const std::vector<double>& position) {
  for (const std::vector<double>* a : {&rotation, &position}) {
    if (!a->empty() && int(a->size()) < horizon_)
      throw Error("motron: a calibration needs one factor per step (" + std::to_string(horizon_) +
                  "), got " + std::to_string(a->size()));
    for (double c : *a)
      if (!(c > 0 && c < 1e3)) throw Error("motron: calibration factors must be positive");
  }
  impl_->scales->rotation.assign(rotation.begin(), rotation.end());
  impl_->scales->position.assign(position.begin(), position.end());
}

const NoiseScales& MotronPoseForecaster::noise_scales() const {
  return *impl_->scales;
}

void MotronPoseForecaster::set_sign_rule(SignRule rule) {
  impl_->sign_rule = rule;
}

MotronMixture MotronPoseForecaster::mixture(const PoseSequence& history, int steps) const {
  MotronDistribution d;
  impl_->run(history, steps, skeleton_.num_joints(), &d, occluded_ == OccludedInput::kIdentity);
  return d.mix;
}

Forecast MotronPoseForecaster::predict(const PoseSequence& history, int steps) const {
  Forecast f;
  auto d = std::make_shared<MotronDistribution>();
  impl_->run(history, steps, skeleton_.num_joints(), d.get(),
             occluded_ == OccludedInput::kIdentity);
  fill_forecast(d, steps, &f);
  return f;
}

void MotronPoseForecaster::predict_into(const PoseSequence& history, int steps,
                                        Forecast* out) const {
  // Reuse the previous distribution unless a caller kept a reference to it (then it must stay
  // as it was): only `out` and impl_ hold it in a control loop.
  std::shared_ptr<MotronDistribution>& d = impl_->reusable;
  if (!d || out->distribution != d || d.use_count() > 2) d = std::make_shared<MotronDistribution>();
  out->distribution.reset();
  impl_->run(history, steps, skeleton_.num_joints(), d.get(),
             occluded_ == OccludedInput::kIdentity);
  fill_forecast(d, steps, out);
}

void MotronPoseForecaster::fill_forecast(const std::shared_ptr<MotronDistribution>& d, int steps,
                                         Forecast* out) const {
  const int J = skeleton_.num_joints();
  const MotronMixture& mx = d->mix;
  Forecast& f = *out;
  f.point.resize(steps, J);
  if (int(f.modes.size()) != mx.Z) f.modes.resize(size_t(mx.Z));
  for (PoseSequence& s : f.modes) s.resize(steps, J);
  f.mode_weights = mx.pi;
  for (int t = 0; t < steps; ++t) {
    for (int n = 0; n < mx.N; ++n) {
      const int j = mx.node_joint[n];
      f.point.pose(t)[j] = mx.weighted_mean(t, n);
      // The decoder never renormalises (spec 1.1); the metrics want rotations.
      for (int k = 0; k < mx.Z; ++k)
        f.modes[k].pose(t)[j] = quat_normalized<double>(mx.mu[mx.at(t, n, k)]);
    }
    Vec3d mean_p = Vec3d::Zero();
    for (int k = 0; k < mx.Z; ++k) {
      const Vec3d pk = mx.position ? mx.mu_p[size_t(t) * mx.Z + k] : d->last_root;
      f.modes[k].root_translation[t] = pk;
      mean_p += mx.pi[k] * pk;  // the mixture mean (spec 13.4), not the quaternion W-Mean
    }
    f.point.root_translation[t] = mx.position ? mean_p : d->last_root;
  }
  f.distribution = d;
}

const MotronMixture* motron_mixture(const Forecast& forecast) {
  const auto* d = dynamic_cast<const MotronDistribution*>(forecast.distribution.get());
  return d ? &d->mix : nullptr;
}

Model<float> model_from_checkpoint(const Checkpoint& ckpt, const std::string& path) {
  Model<float> model(net_shape(ckpt.model, ckpt.skeleton));
  params_from_blocks(ckpt.params, &model, path);
  return model;
}

}  // namespace motron
