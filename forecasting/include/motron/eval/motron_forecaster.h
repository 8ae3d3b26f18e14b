// The Motron network (model/network.h) and its output mixture (spec 4, 5, 13) behind the
// PoseForecaster interface, so that `evaluate` scores it exactly like the baselines, and the
// raw distribution for `forecast`.
//
// Poses in, poses out: the history's dynamic joints (skeleton order = the network's node order)
// get their hemisphere anchored at the present frame (decision 12.2, model/window_signs.h) and
// are fed in float; outputs are full-skeleton
// poses with static joints at the identity and the root translation from the position branch
// (or held at its last value without one).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "motron/eval/forecaster.h"
#include "motron/model/checkpoint.h"
#include "motron/model/network.h"
#include "motron/skeleton.h"

namespace motron {

// One forecast's mixture in double precision, per step t = 1..T, node n and mode k.
struct MotronMixture {
  int T = 0, N = 0, Z = 0;
  bool position = false;
  std::vector<int> node_joint;  // [N] skeleton joint of each node
  std::vector<double> pi;       // [Z]
  std::vector<Quatd> q0;        // [N] q_{H-1}
  std::vector<Quatd> dq;        // [T][N][Z] mean increments
  std::vector<Quatd> mu;        // [T][N][Z] integrated means (spec 4.2)
  std::vector<Mat3d> sigma_dq;  // [T][N][Z] increment covariances
  std::vector<Mat3d> sigma;     // [T][N][Z] integrated covariances Sigma_t (spec 4.2)
  Vec3d p0 = Vec3d::Zero();     // root position at the present frame
  std::vector<Vec3d> m;         // [T][Z] per-frame displacement means
  std::vector<Mat3d> sigma_dp;  // [T][Z]
  std::vector<Vec3d> mu_p;      // [T][Z] integrated position means (spec 13.3)
  std::vector<Mat3d> sigma_p;   // [T][Z] integrated position covariances

  size_t at(int t, int n, int k) const { return (size_t(t) * N + n) * Z + k; }
  // W-Mean of spec 5.4 at (t, n): the top eigenvector of sum_k pi_k^2 mu_k mu_k^T.
  Quatd weighted_mean(int t, int n) const;
  int ml_mode() const;  // argmax pi
};

// How input signs are chosen: kPresentFrame is decision 12.2 as revised on 2026-12-16;
// kFirstFrame is the first rule (the clip's stored signs, continuous from the first frame), kept
// only to measure what the revision changed.
enum class SignRule { kPresentFrame, kFirstFrame };

class MotronDistribution;  // the ForecastDistribution of one Motron forecast (motron_forecaster.cc)

// Calibration of the samples (ModelConfig::rotation_noise_scale / position_noise_scale,
// docs/calibration.md): per step, a factor on each sample's deviation from its mode's mean.
// Empty = 1.
struct NoiseScales {
  std::vector<float> rotation, position;
};

class MotronPoseForecaster : public PoseForecaster {
 public:
  // The model is copied; `horizon` is the largest number of steps predict() will be asked for.
  MotronPoseForecaster(const Model<float>& model, const Skeleton& skeleton, int history,
                       int horizon);
  ~MotronPoseForecaster() override;

  std::string name() const override { return "motron"; }
  std::string point_method() const override { return "wmean"; }
  int history_frames() const override { return history_; }
  int horizon() const { return horizon_; }  // the most steps predict() takes
  // True for models with the position branch (spec 13); without it the root is held.
  bool predicts_root_position() const override;
  // Occluded joints enter as the identity by default, as node dropout trains the network; where
  // the decoder then starts them is the checkpoint's model.occluded_start (identity, or their
  // last visible value read from PoseSequence::visible: flagged and forecast);
  // kHoldLastVisible feeds the last value seen to the encoder too (better joint errors than the
  // identity start, no uncertainty flag: the network believes it sees the joint). Set by the
  // caller that occludes.
  OccludedInput occluded_input() const override { return occluded_; }
  void set_occluded_input(OccludedInput input) { occluded_ = input; }
  // Point = W-Mean, modes = component means with pi, distribution = NLL and sampling (spec 5.2,
  // one k per sample shared by rotations and position, decision 13.9.6). Not thread-safe.
  Forecast predict(const PoseSequence& history, int steps) const override;
  // Allocation-free once `out` and the internal scratch have been sized by a first call; the
  // distribution object is reused unless the caller still holds the previous one elsewhere.
  void predict_into(const PoseSequence& history, int steps, Forecast* out) const override;

  void set_sign_rule(SignRule rule);
  // The calibration (from the checkpoint's model arrays; empty = none). Read when a distribution
  // is sampled, so it also changes the samples of forecasts made before the call (what the fit
  // of calibration.h relies on); the covariances of such forecasts keep the old value. Throws
  // motron::Error for fewer factors than the horizon or a factor that is not positive.
  void set_noise_scales(const std::vector<double>& rotation, const std::vector<double>& position);
  const NoiseScales& noise_scales() const;

  // The mixture of one forecast (for `forecast`).
  MotronMixture mixture(const PoseSequence& history, int steps) const;

  const Skeleton& skeleton() const { return skeleton_; }

 private:
  struct Impl;
  void fill_forecast(const std::shared_ptr<MotronDistribution>& d, int steps, Forecast* out) const;
  Skeleton skeleton_;
  int history_, horizon_;
  OccludedInput occluded_ = OccludedInput::kIdentity;
  std::unique_ptr<Impl> impl_;
};

// The mixture behind a forecast that MotronPoseForecaster::predict()/predict_into() filled (null
// for another forecaster's): the raw distribution without mixture()'s copies (Python bindings).
const MotronMixture* motron_mixture(const Forecast& forecast);

// Builds the network of a checkpoint (net_shape + its parameter blocks). `path` is for messages.
Model<float> model_from_checkpoint(const Checkpoint& ckpt, const std::string& path);

}  // namespace motron
