#include "motron/metrics/sample_metrics.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>

#include "motron/error.h"

namespace motron {

double kde_neg_log_density(const std::vector<Vec3d>& samples, const Vec3d& x) {
  const int n = static_cast<int>(samples.size());
  if (n < 2) throw Error("kde_neg_log_density: needs at least 2 samples");
  Vec3d mean = Vec3d::Zero();
  for (const Vec3d& s : samples) mean += s;
  mean /= double(n);
  Mat3d cov = Mat3d::Zero();
  for (const Vec3d& s : samples) cov += (s - mean) * (s - mean).transpose();
  cov /= double(n - 1);                                   // unbiased, as numpy.cov in gaussian_kde
  const double factor = std::pow(double(n), -1.0 / 7.0);  // Scott: n^(-1/(d+4)), d = 3
  const Mat3d kernel = factor * factor * cov;
  const Eigen::LLT<Mat3d> llt(kernel);
  const Mat3d L = llt.matrixL();
  if (llt.info() != Eigen::Success || !(L.diagonal().minCoeff() > 0.0))
    return std::numeric_limits<double>::infinity();
  const double log_det = 2.0 * L.diagonal().array().log().sum();
  // log density = logsumexp_i(-m_i/2) - log n - (1/2) log det(2 pi K)
  std::vector<double> e(n);
  double emax = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i) {
    const Vec3d z = L.triangularView<Eigen::Lower>().solve(x - samples[i]);
    e[i] = -0.5 * z.squaredNorm();
    emax = std::max(emax, e[i]);
  }
  double acc = 0.0;
  for (int i = 0; i < n; ++i) acc += std::exp(e[i] - emax);
  const double log_density =
      emax + std::log(acc) - std::log(double(n)) - 0.5 * (3.0 * std::log(2.0 * M_PI) + log_det);
  return -log_density;
}

double kde_nll_clipped(const std::vector<Vec3d>& samples, const Vec3d& x) {
  return std::min(kde_neg_log_density(samples, x), kKdeNllClip);
}

namespace {
void check_steps(const std::vector<FlatTrajectory>& samples, int steps, const char* who) {
  if (samples.empty()) throw Error(std::string(who) + ": no samples");
  if (steps < 1 || steps > samples[0].rows())
    throw Error(std::string(who) + ": steps out of range");
}
}  // namespace

double apd(const std::vector<FlatTrajectory>& samples, int steps) {
  check_steps(samples, steps, "apd");
  const size_t S = samples.size();
  if (S < 2) return 0.0;
  double sum = 0.0;
  for (size_t a = 0; a < S; ++a)
    for (size_t b = a + 1; b < S; ++b)
      sum += (samples[a].topRows(steps) - samples[b].topRows(steps)).norm();
  return sum / (double(S) * double(S - 1) / 2.0);
}

double ade(const std::vector<FlatTrajectory>& samples, const FlatTrajectory& truth, int steps) {
  check_steps(samples, steps, "ade");
  double best = std::numeric_limits<double>::infinity();
  for (const FlatTrajectory& s : samples) {
    const double mean =
        (s.topRows(steps) - truth.topRows(steps)).rowwise().norm().sum() / double(steps);
    best = std::min(best, mean);
  }
  return best;
}

double fde(const std::vector<FlatTrajectory>& samples, const FlatTrajectory& truth, int steps) {
  check_steps(samples, steps, "fde");
  double best = std::numeric_limits<double>::infinity();
  for (const FlatTrajectory& s : samples)
    best = std::min(best, (s.row(steps - 1) - truth.row(steps - 1)).norm());
  return best;
}

SampleCurves sample_metric_curves(const std::vector<FlatTrajectory>& samples,
                                  const FlatTrajectory& truth) {
  if (samples.empty()) throw Error("sample_metric_curves: no samples");
  const int T = int(truth.rows());
  const size_t S = samples.size();
  for (const FlatTrajectory& s : samples)
    if (s.rows() != T || s.cols() != truth.cols())
      throw Error("sample_metric_curves: sample and truth shapes differ");
  SampleCurves c;
  c.apd.assign(T, 0.0);
  c.ade.assign(T, std::numeric_limits<double>::infinity());
  c.fde.assign(T, std::numeric_limits<double>::infinity());
  for (size_t a = 0; a < S; ++a) {
    const Eigen::VectorXd d = (samples[a] - truth).rowwise().norm();
    double cum = 0.0;
    for (int t = 0; t < T; ++t) {
      cum += d[t];
      c.ade[t] = std::min(c.ade[t], cum / double(t + 1));
      c.fde[t] = std::min(c.fde[t], d[t]);
    }
  }
  if (S >= 2) {
    const double pairs = double(S) * double(S - 1) / 2.0;
    for (size_t a = 0; a < S; ++a)
      for (size_t b = a + 1; b < S; ++b) {
        const Eigen::VectorXd d2 = (samples[a] - samples[b]).rowwise().squaredNorm();
        double cum = 0.0;
        for (int t = 0; t < T; ++t) {
          cum += d2[t];
          c.apd[t] += std::sqrt(cum) / pairs;
        }
      }
  }
  return c;
}

}  // namespace motron
