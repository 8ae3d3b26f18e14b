// Metrics of a set of sampled futures (spec 8): KDE-NLL and the DLow diversity/accuracy metrics
// APD, ADE and FDE. Double precision; positions in metres.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "motron/quat.h"

namespace motron {

// The clip of spec 8: -log density values above this are replaced by it.
constexpr double kKdeNllClip = 20.0;

// -log of a 3-D Gaussian kernel density estimate at x, exactly as scipy.stats.gaussian_kde with
// its defaults: kernel covariance = factor^2 x the UNBIASED sample covariance of the samples, with
// Scott's factor n^(-1/(d+4)) = n^(-1/7); evaluated with log-sum-exp. Not clipped. Returns
// +infinity when the sample covariance is singular (fewer than 4 distinct, non-coplanar points),
// where scipy would raise. Requires at least 2 samples.
double kde_neg_log_density(const std::vector<Vec3d>& samples, const Vec3d& x);

// min(kde_neg_log_density, kKdeNllClip): the per-(window, step, joint) term of spec 8's KDE-NLL.
double kde_nll_clipped(const std::vector<Vec3d>& samples, const Vec3d& x);

// A trajectory of flattened poses: one row per step, D = 3 x (number of chosen joints) columns.
using FlatTrajectory = Eigen::MatrixXd;

// APD over the first `steps` rows: mean Euclidean distance between the flattened trajectories of
// every unordered pair of samples (S(S-1)/2 pairs; 1225 for 50 samples). 0 for one sample.
double apd(const std::vector<FlatTrajectory>& samples, int steps);

// ADE over the first `steps` rows: min over samples of the mean over steps of the per-step
// Euclidean distance to the truth.
double ade(const std::vector<FlatTrajectory>& samples, const FlatTrajectory& truth, int steps);

// FDE at row steps-1: min over samples of the Euclidean distance to the truth at that step.
double fde(const std::vector<FlatTrajectory>& samples, const FlatTrajectory& truth, int steps);

// The same three metrics for every horizon h = 1..T at once (element h-1), in O(S^2 T D) for
// APD rather than recomputing each prefix. Values equal apd/ade/fde(samples, truth, h).
struct SampleCurves {
  std::vector<double> apd, ade, fde;
};
SampleCurves sample_metric_curves(const std::vector<FlatTrajectory>& samples,
                                  const FlatTrajectory& truth);

}  // namespace motron
