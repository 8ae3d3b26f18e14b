// KDE-NLL against a direct double loop, scipy and a known Gaussian; APD/ADE/FDE by hand.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <random>

#include "motron/metrics/sample_metrics.h"

namespace motron {
namespace {

std::vector<Vec3d> test_points() {
  std::vector<Vec3d> p;
  for (int i = 0; i < 12; ++i) p.push_back(Vec3d(std::sin(i), std::cos(2 * i), 0.1 * i));
  return p;
}

// The KDE written out term by term with an explicit inverse and determinant.
double direct_kde_nll(const std::vector<Vec3d>& pts, const Vec3d& x) {
  const double n = double(pts.size());
  Vec3d mean = Vec3d::Zero();
  for (const Vec3d& p : pts) mean += p / n;
  Mat3d cov = Mat3d::Zero();
  for (size_t i = 0; i < pts.size(); ++i)
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) cov(a, b) += (pts[i][a] - mean[a]) * (pts[i][b] - mean[b]);
  cov /= (n - 1);
  const double f2 = std::pow(n, -2.0 / 7.0);
  const Mat3d K = f2 * cov;
  const Mat3d Ki = K.inverse();
  double density = 0.0;
  for (const Vec3d& p : pts) {
    const Vec3d d = x - p;
    density += std::exp(-0.5 * d.dot(Ki * d)) / std::sqrt(std::pow(2 * M_PI, 3) * K.determinant());
  }
  return -std::log(density / n);
}

TEST(KdeNll, MatchesADirectDoubleLoop) {
  const std::vector<Vec3d> pts = test_points();
  for (const Vec3d& x : {Vec3d(0, 0, 0), Vec3d(0.5, -0.2, 0.7), Vec3d(1, 1, 1)})
    EXPECT_NEAR(kde_neg_log_density(pts, x), direct_kde_nll(pts, x), 1e-10);
}

TEST(KdeNll, MatchesScipyGaussianKde) {
  // -scipy.stats.gaussian_kde(points).logpdf(x), scipy 1.10.1 (factor 12^(-1/7) = 0.70118).
  const std::vector<Vec3d> pts = test_points();
  EXPECT_NEAR(kde_neg_log_density(pts, Vec3d(0, 0, 0)), 3.0195192550814163, 1e-10);
  EXPECT_NEAR(kde_neg_log_density(pts, Vec3d(0.5, -0.2, 0.7)), 2.214718526254225, 1e-10);
  EXPECT_NEAR(kde_neg_log_density(pts, Vec3d(3, 3, 3)), 90.12761821777184, 1e-8);
  // Far from the samples the clip of spec 8 applies.
  EXPECT_EQ(kde_nll_clipped(pts, Vec3d(3, 3, 3)), kKdeNllClip);
  EXPECT_NEAR(kde_nll_clipped(pts, Vec3d(0, 0, 0)), 3.0195192550814163, 1e-10);
}

TEST(KdeNll, ApproachesTheSmoothedGaussianForManySamples) {
  // Samples of N(0, s^2 I): the KDE's expectation at 0 is N(0; 0, (1 + f^2) s^2 I). The
  // estimate's relative std is about 1/sqrt(n (4 pi)^1.5 (f s)^3 p(0)) = 0.018 here; 0.06 is 3.3
  // of those.
  std::mt19937 rng(7);
  std::normal_distribution<double> nd(0.0, 0.5);
  const int n = 200000;
  std::vector<Vec3d> pts(n);
  for (Vec3d& p : pts) p = Vec3d(nd(rng), nd(rng), nd(rng));
  const double f2 = std::pow(double(n), -2.0 / 7.0);
  const double expect = 1.5 * std::log(2 * M_PI * (1 + f2) * 0.25);
  EXPECT_NEAR(kde_neg_log_density(pts, Vec3d::Zero()), expect, 0.06);
}

TEST(KdeNll, SingularSamplesGiveInfinityAndClip) {
  const std::vector<Vec3d> flat = {Vec3d(0, 0, 0), Vec3d(1, 0, 0), Vec3d(0, 1, 0), Vec3d(1, 1, 0)};
  EXPECT_TRUE(std::isinf(kde_neg_log_density(flat, Vec3d(0.5, 0.5, 0))));
  EXPECT_EQ(kde_nll_clipped(flat, Vec3d(0.5, 0.5, 0)), kKdeNllClip);
}

TEST(DlowMetrics, HandComputedValues) {
  FlatTrajectory a(2, 3), b(2, 3), gt(2, 3);
  a << 0, 0, 0, 1, 0, 0;
  b << 0, 0, 0, 0, 1, 0;
  gt << 0, 0, 0, 1, 0, 1;
  const std::vector<FlatTrajectory> s = {a, b};
  // ADE: a = (0 + 1)/2, b = (0 + sqrt 3)/2. FDE: a = 1, b = sqrt 3. APD: |a - b| = sqrt 2.
  EXPECT_NEAR(ade(s, gt, 2), 0.5, 1e-12);
  EXPECT_NEAR(fde(s, gt, 2), 1.0, 1e-12);
  EXPECT_NEAR(apd(s, 2), std::sqrt(2.0), 1e-12);
  EXPECT_EQ(apd(s, 1), 0.0);
  EXPECT_EQ(ade(s, gt, 1), 0.0);
  EXPECT_EQ(apd({a}, 2), 0.0);
}

TEST(DlowMetrics, ApdAveragesOverUnorderedPairs) {
  // Three single-step samples on a line at 0, 1, 3: pairs 1, 3, 2 -> mean 2.
  std::vector<FlatTrajectory> s(3, FlatTrajectory(1, 1));
  s[0] << 0;
  s[1] << 1;
  s[2] << 3;
  EXPECT_NEAR(apd(s, 1), 2.0, 1e-12);
}

TEST(DlowMetrics, CurvesEqualThePerHorizonDefinitions) {
  std::mt19937 rng(3);
  std::normal_distribution<double> nd;
  const int S = 7, T = 5, D = 6;
  std::vector<FlatTrajectory> s(S, FlatTrajectory(T, D));
  FlatTrajectory gt(T, D);
  for (auto& m : s)
    for (int i = 0; i < T * D; ++i) m.data()[i] = nd(rng);
  for (int i = 0; i < T * D; ++i) gt.data()[i] = nd(rng);
  const SampleCurves c = sample_metric_curves(s, gt);
  for (int h = 1; h <= T; ++h) {
    EXPECT_NEAR(c.apd[h - 1], apd(s, h), 1e-12);
    EXPECT_NEAR(c.ade[h - 1], ade(s, gt, h), 1e-12);
    EXPECT_NEAR(c.fde[h - 1], fde(s, gt, h), 1e-12);
  }
}

}  // namespace
}  // namespace motron
