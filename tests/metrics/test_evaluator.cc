// Baselines, the evaluator's method bookkeeping (mlmode, bo-N, nll, samples) and the metric table.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "motron/error.h"
#include "motron/eval/baselines.h"
#include "motron/eval/evaluator.h"
#include "motron/kinematics.h"
#include "motron/metrics/metric_table.h"

namespace motron {
namespace {

// root -> A (1,0,0) -> B (0,1,0) -> C (0,0,1); the root is static.
Skeleton chain_skeleton() {
  Skeleton s;
  s.name = "chain";
  s.joints = {"Root", "A", "B", "C"};
  s.parents = {-1, 0, 1, 2};
  s.offsets = {Vec3d::Zero(), Vec3d(1, 0, 0), Vec3d(0, 1, 0), Vec3d(0, 0, 1)};
  s.is_static = {true, false, false, false};
  s.mirror = {0, 1, 2, 3};
  return s;
}

// Joint A turns about z at `rate` rad per frame, B about x at half that; the root walks along x.
Clip spinning_clip(int frames, double rate) {
  Clip c;
  c.skeleton = chain_skeleton();
  c.fps = 25;
  c.source = "spin";
  c.resize(frames);
  for (int f = 0; f < frames; ++f) {
    c.rotation(f, 1) = quat_axis_angle<double>(Vec3d::UnitZ(), rate * f);
    c.rotation(f, 2) = quat_axis_angle<double>(Vec3d::UnitX(), 0.5 * rate * f);
    c.root_translation[f] = Vec3d(0.1 * f, 0, 0);
  }
  return c;
}

TEST(Baselines, ZeroVelocityRepeatsTheLastPose) {
  const Clip c = spinning_clip(10, 0.1);
  const PoseSequence h = slice_clip(c, 3, 4);
  const Forecast f = ZeroVelocityForecaster().predict(h, 3);
  ASSERT_EQ(f.point.frames(), 3);
  for (int t = 0; t < 3; ++t) {
    for (int j = 0; j < 4; ++j) EXPECT_EQ(f.point.pose(t)[j], c.rotation(6, j));
    EXPECT_EQ(f.point.root_translation[t], c.root_translation[6]);
  }
  EXPECT_FALSE(f.distribution);
  EXPECT_TRUE(f.modes.empty());
}

TEST(Baselines, ConstantVelocityContinuesTheRotation) {
  const Clip c = spinning_clip(20, 0.1);
  const Forecast f = ConstantVelocityForecaster().predict(slice_clip(c, 5, 2), 4);
  for (int t = 0; t < 4; ++t) {
    const int frame = 7 + t;
    for (int j = 0; j < 4; ++j) {
      const Quatd& e = c.rotation(frame, j);
      EXPECT_NEAR(std::abs(f.point.pose(t)[j].dot(e)), 1.0, 1e-12) << t << " " << j;
    }
    EXPECT_NEAR((f.point.root_translation[t] - c.root_translation[frame]).norm(), 0.0, 1e-12);
  }
  // dq multiplies from the left: with a non-identity start it is still exact about world axes.
  Clip d = spinning_clip(20, 0.1);
  const Quatd base = quat_axis_angle<double>(Vec3d(1, 1, 0), 0.7);
  for (int fr = 0; fr < 20; ++fr) d.rotation(fr, 3) = quat_mul(d.rotation(fr, 1), base);
  const Forecast g = ConstantVelocityForecaster().predict(slice_clip(d, 5, 2), 4);
  for (int t = 0; t < 4; ++t)
    EXPECT_NEAR(std::abs(g.point.pose(t)[3].dot(d.rotation(7 + t, 3))), 1.0, 1e-12);
}

TEST(Evaluator, BaselineErrorsOnASpinningChain) {
  const Clip c = spinning_clip(40, 0.1);
  const std::vector<const Clip*> clips = {&c};
  const std::vector<EvalWindow> windows = {{0, 9, "spin"}, {0, 20, "spin"}};
  ZeroVelocityForecaster zv;
  ConstantVelocityForecaster cv;
  EvalOptions opt;
  opt.steps = 5;
  MetricTable table;
  evaluate_windows(clips, windows, {&zv, &cv}, opt, &table);
  for (int step = 1; step <= 5; ++step) {
    // Zero velocity lags by 0.1 t about z on A and 0.05 t about x on B.
    const double expect = std::hypot(0.1 * step, 0.05 * step);
    EXPECT_NEAR(
        table.value("zero_velocity", "spin", "mae_l2", step, MetricTable::Average::kOverActions),
        expect, 1e-9);
    EXPECT_NEAR(table.value("constant_velocity", "spin", "mae_l2", step,
                            MetricTable::Average::kOverActions),
                0.0, 1e-9);
    EXPECT_NEAR(table.value("constant_velocity", "average", "mpjpe_mm", step,
                            MetricTable::Average::kOverActions),
                0.0, 1e-6);
    EXPECT_GT(
        table.value("zero_velocity", "spin", "mpjpe_mm", step, MetricTable::Average::kOverActions),
        0.0);
  }
  // Zero velocity MPJPE at step 1, by hand: A turned by 0.1 less about z moves B and C.
  std::vector<Quatd> pred(4, quat_identity<double>()), truth(4, quat_identity<double>());
  double by_hand = 0;
  for (int w : {9, 20}) {
    for (int j = 1; j < 4; ++j) pred[j] = c.rotation(w, j), truth[j] = c.rotation(w + 1, j);
    std::vector<Vec3d> a(4), b(4);
    std::vector<Quatd> ra(4), rb(4);
    forward_kinematics<double>(c.skeleton, pred.data(), Vec3d::Zero(), false, a.data(), ra.data());
    forward_kinematics<double>(c.skeleton, truth.data(), Vec3d::Zero(), false, b.data(), rb.data());
    for (int j = 0; j < 4; ++j) by_hand += 1000 * (a[j] - b[j]).norm() / 4 / 2;
  }
  EXPECT_NEAR(
      table.value("zero_velocity", "spin", "mpjpe_mm", 1, MetricTable::Average::kOverActions),
      by_hand, 1e-9);
}

// A mixture-like forecaster whose modes are the truth (least likely), zero velocity (most likely)
// and the truth rotated further (middle).
class FakeMixture : public PoseForecaster {
 public:
  explicit FakeMixture(const Clip& c) : clip_(c) {}
  std::string name() const override { return "fake"; }
  std::string point_method() const override { return "fake_mean"; }
  int history_frames() const override { return 3; }
  Forecast predict(const PoseSequence& history, int steps) const override {
    // The history's last frame tells where the truth is: its root x is 0.1 * frame.
    const int present = int(std::lround(history.root_translation.back().x() / 0.1));
    Forecast f;
    f.point = ZeroVelocityForecaster().predict(history, steps).point;
    const PoseSequence truth = slice_clip(clip_, present + 1, steps);
    PoseSequence far = truth;
    for (int t = 0; t < steps; ++t)
      far.pose(t)[1] = quat_mul(quat_axis_angle<double>(Vec3d::UnitZ(), 0.3), far.pose(t)[1]);
    f.modes = {truth, f.point, far};
    f.mode_weights = {0.2, 0.5, 0.3};
    f.distribution = std::make_shared<Dist>(truth);
    return f;
  }

 private:
  struct Dist : ForecastDistribution {
    explicit Dist(PoseSequence t) : truth(std::move(t)) {}
    PoseSequence truth;
    std::vector<double> log_likelihood_per_step(const PoseSequence& y) const override {
      return std::vector<double>(y.frames(), -1.5);
    }
    std::vector<PoseSequence> sample(int count, uint64_t seed) const override {
      std::mt19937_64 rng(seed);
      std::normal_distribution<double> nd(0.0, 0.05);
      std::vector<PoseSequence> out(count, truth);
      for (PoseSequence& s : out)
        for (Quatd& q : s.rotations)
          q = quat_mul(quat_exp<double>(Vec3d(nd(rng), nd(rng), nd(rng))), q);
      return out;
    }
  };
  const Clip& clip_;
};

TEST(Evaluator, ModesDistributionAndSamples) {
  const Clip c = spinning_clip(60, 0.1);
  FakeMixture fm(c);
  EvalOptions opt;
  opt.steps = 4;
  opt.best_of = {2, 3};
  opt.samples = 20;
  opt.seed = 11;
  MetricTable table;
  evaluate_windows({&c}, {{0, 9, "spin"}, {0, 30, "spin"}}, {&fm}, opt, &table);
  const auto A = MetricTable::Average::kOverActions;
  for (int step = 1; step <= 4; ++step) {
    const double zv = std::hypot(0.1 * step, 0.05 * step);
    EXPECT_NEAR(table.value("fake_mean", "spin", "mae_l2", step, A), zv, 1e-9);
    EXPECT_NEAR(table.value("mlmode", "spin", "mae_l2", step, A), zv, 1e-9);  // pi = 0.5 mode
    EXPECT_NEAR(table.value("bo3", "spin", "mae_l2", step, A), 0.0, 1e-9);    // includes the truth
    EXPECT_NEAR(table.value("bo3", "spin", "mpjpe_mm", step, A), 0.0, 1e-6);
    EXPECT_NEAR(table.value("fake", "spin", "nll", step, A), 1.5, 1e-12);
    const double kde = table.value("fake", "spin", "kde_nll", step, A);
    EXPECT_TRUE(std::isfinite(kde));
    EXPECT_LT(kde, 20.0 * 2);  // two movable joints (B and C), each clipped at 20
    EXPECT_GT(table.value("fake", "spin", "apd", step, A), 0.0);
    EXPECT_GT(table.value("fake", "spin", "fde", step, A), 0.0);
  }
  // bo2 chooses between zero velocity (mean error 0.1118 x 2.5 = 0.2795) and the turned truth
  // (0.3 at every step): zero velocity, so its per-step errors are reported.
  EXPECT_NEAR(table.value("bo2", "spin", "mae_l2", 4, A), std::hypot(0.4, 0.2), 1e-9);
  // Same seed, same numbers.
  MetricTable again;
  evaluate_windows({&c}, {{0, 9, "spin"}, {0, 30, "spin"}}, {&fm}, opt, &again);
  EXPECT_EQ(table.value("fake", "spin", "kde_nll", 3, A),
            again.value("fake", "spin", "kde_nll", 3, A));
}

// The root's path only (rotations stay at the identity): p(f) = f v + f^2 a / 2.
Clip root_path_clip(int frames, const Vec3d& v, const Vec3d& a) {
  Clip c;
  c.skeleton = chain_skeleton();
  c.fps = 25;
  c.source = "walk";
  c.resize(frames);
  for (int f = 0; f < frames; ++f) c.root_translation[f] = double(f) * v + 0.5 * f * f * a;
  return c;
}

TEST(Evaluator, RootPositionErrorOfTheBaselinesInClosedForm) {
  const auto A = MetricTable::Average::kOverActions;
  ZeroVelocityForecaster zv;
  ConstantVelocityForecaster cv;
  EvalOptions opt;
  opt.steps = 6;
  opt.root_position = true;
  // Constant velocity, 0.05 m per frame (1.25 m/s at 25 Hz): holding still falls behind by
  // 0.05 t m after t steps; continuing at the last velocity is exact.
  const Clip walk = root_path_clip(40, Vec3d(0.04, -0.03, 0.0), Vec3d::Zero());
  MetricTable t1;
  evaluate_windows({&walk}, {{0, 5, "walk"}, {0, 20, "walk"}}, {&zv, &cv}, opt, &t1);
  for (int step = 1; step <= 6; ++step) {
    EXPECT_NEAR(t1.value("zero_velocity", "walk", "root_error_m", step, A), 0.05 * step, 1e-12);
    EXPECT_NEAR(t1.value("constant_velocity", "walk", "root_error_m", step, A), 0.0, 1e-12);
    // Rotations are the identity throughout: the joint metrics do not see the root's path.
    EXPECT_NEAR(t1.value("zero_velocity", "walk", "mpjpe_mm", step, A), 0.0, 1e-9);
  }
  // Constant acceleration a = 0.01 m/frame^2 along y from rest: from present frame n, the truth
  // at step t is a (n + t)^2 / 2. Holding still misses by a (2 n t + t^2) / 2; the last velocity
  // a (n - 1/2) misses by a t (t + 1) / 2 whatever n is.
  const Clip accel = root_path_clip(40, Vec3d::Zero(), Vec3d(0, 0.01, 0));
  MetricTable t2;
  evaluate_windows({&accel}, {{0, 5, "walk"}, {0, 20, "walk"}}, {&zv, &cv}, opt, &t2);
  for (int step = 1; step <= 6; ++step) {
    const double hold = 0.5 * (0.01 * (2 * 5 * step + step * step) +   // window n = 5
                               0.01 * (2 * 20 * step + step * step));  // window n = 20
    EXPECT_NEAR(t2.value("zero_velocity", "walk", "root_error_m", step, A), 0.5 * hold, 1e-12);
    EXPECT_NEAR(t2.value("constant_velocity", "walk", "root_error_m", step, A),
                0.01 * step * (step + 1) / 2, 1e-12);
  }
  // Off unless asked for.
  MetricTable off;
  opt.root_position = false;
  evaluate_windows({&accel}, {{0, 5, "walk"}}, {&zv, &cv}, opt, &off);
  EXPECT_TRUE(std::isnan(off.value("zero_velocity", "walk", "root_error_m", 1, A)));
  EXPECT_EQ(std::count(off.metrics().begin(), off.metrics().end(), "root_error_m"), 0);
}

TEST(Evaluator, RootPositionErrorNeedsAPositionForecast) {
  // FakeMixture does not say it predicts the root (it holds it): no root rows even when asked.
  const Clip c = spinning_clip(60, 0.1);
  FakeMixture fm(c);
  EvalOptions opt;
  opt.steps = 4;
  opt.root_position = true;
  MetricTable table;
  evaluate_windows({&c}, {{0, 9, "spin"}}, {&fm}, opt, &table);
  EXPECT_TRUE(std::isnan(
      table.value("fake_mean", "spin", "root_error_m", 1, MetricTable::Average::kOverActions)));
  EXPECT_TRUE(std::isnan(
      table.value("mlmode", "spin", "root_error_m", 1, MetricTable::Average::kOverActions)));
  EXPECT_FALSE(
      std::isnan(table.value("mlmode", "spin", "mae_l2", 1, MetricTable::Average::kOverActions)));
}

// A mixture of three root paths around the truth, with known probabilities:
//   A (pi 0.5): truth rotations, root 0.2 m off sideways at every step;
//   B (pi 0.3): zero-velocity rotations, root 0.05 t m ahead after t steps;
//   C (pi 0.2): truth rotations, root 0.1 m below.
// The point is the probability-weighted mean of the three roots (as Motron's W-Mean root, spec
// 13.4): the truth + (0.015 t, 0.1, -0.02).
class RootModes : public PoseForecaster {
 public:
  explicit RootModes(const Clip& c) : clip_(c) {}
  std::string name() const override { return "roots"; }
  std::string point_method() const override { return "roots_mean"; }
  int history_frames() const override { return 2; }
  bool predicts_root_position() const override { return true; }
  Forecast predict(const PoseSequence& history, int steps) const override {
    const int present = int(std::lround(history.root_translation.back().x() / 0.1));
    const PoseSequence truth = slice_clip(clip_, present + 1, steps);
    PoseSequence a = truth, c = truth;
    PoseSequence b = ZeroVelocityForecaster().predict(history, steps).point;
    Forecast f;
    f.point = truth;
    for (int t = 0; t < steps; ++t) {
      a.root_translation[t] = truth.root_translation[t] + Vec3d(0, 0.2, 0);
      b.root_translation[t] = truth.root_translation[t] + Vec3d(0.05 * (t + 1), 0, 0);
      c.root_translation[t] = truth.root_translation[t] + Vec3d(0, 0, -0.1);
      f.point.root_translation[t] =
          0.5 * a.root_translation[t] + 0.3 * b.root_translation[t] + 0.2 * c.root_translation[t];
    }
    f.modes = {b, a, c};  // not in order of pi
    f.mode_weights = {0.3, 0.5, 0.2};
    return f;
  }

 private:
  const Clip& clip_;
};

TEST(Evaluator, RootPositionErrorOfModesAndBestOfN) {
  const Clip c = spinning_clip(60, 0.1);
  RootModes rm(c);
  EvalOptions opt;
  opt.steps = 4;
  opt.best_of = {1, 2, 3};
  opt.root_position = true;
  MetricTable table;
  evaluate_windows({&c}, {{0, 9, "spin"}, {0, 30, "spin"}}, {&rm}, opt, &table);
  const auto A = MetricTable::Average::kOverActions;
  for (int t = 1; t <= 4; ++t) {
    EXPECT_NEAR(table.value("roots_mean", "spin", "root_error_m", t, A),
                std::sqrt(0.015 * t * 0.015 * t + 0.1 * 0.1 + 0.02 * 0.02), 1e-12);
    EXPECT_NEAR(table.value("mlmode", "spin", "root_error_m", t, A), 0.2, 1e-12);  // A
    EXPECT_NEAR(table.value("bo1", "spin", "root_error_m", t, A), 0.2, 1e-12);
    // Of A and B, B's time-averaged root error (0.05 x 2.5 = 0.125) is lower than A's 0.2, so
    // B's per-step errors are reported, also at step 4 where they equal A's.
    EXPECT_NEAR(table.value("bo2", "spin", "root_error_m", t, A), 0.05 * t, 1e-12);
    // C (0.1 at every step) beats B once it is among the candidates.
    EXPECT_NEAR(table.value("bo3", "spin", "root_error_m", t, A), 0.1, 1e-12);
    // Chosen separately per metric: best-of-2 rotations are A's, the truth.
    EXPECT_NEAR(table.value("bo2", "spin", "mae_l2", t, A), 0.0, 1e-12);
    EXPECT_NEAR(table.value("bo3", "spin", "mae_l2", t, A), 0.0, 1e-12);
  }
}

TEST(Evaluator, RefusesWindowsOutsideTheClip) {
  const Clip c = spinning_clip(20, 0.1);
  ConstantVelocityForecaster cv;
  EvalOptions opt;
  opt.steps = 5;
  MetricTable table;
  EXPECT_THROW(evaluate_windows({&c}, {{0, 15, "spin"}}, {&cv}, opt, &table), Error);
  EXPECT_THROW(evaluate_windows({&c}, {{0, 0, "spin"}}, {&cv}, opt, &table), Error);
}

TEST(MetricTable, AveragesOverActionsOrWindows) {
  MetricTable t;
  t.add("m", "a", "x", {1.0, 2.0});
  t.add("m", "a", "x", {3.0, 4.0});
  t.add("m", "b", "x", {10.0});
  const auto A = MetricTable::Average::kOverActions, W = MetricTable::Average::kOverWindows;
  EXPECT_EQ(t.value("m", "a", "x", 1, A), 2.0);
  EXPECT_EQ(t.value("m", "average", "x", 1, A), 6.0);  // (2 + 10) / 2
  EXPECT_NEAR(t.value("m", "average", "x", 1, W), 14.0 / 3, 1e-12);
  EXPECT_EQ(t.value("m", "average", "x", 2, A), 3.0);  // only action a has step 2
  EXPECT_TRUE(std::isnan(t.value("m", "b", "x", 2, A)));
  const std::vector<MetricRow> rows = t.rows(25.0, A);
  ASSERT_EQ(rows.size(), 5u);  // a:1, a:2, b:1, average:1, average:2
  EXPECT_EQ(rows[3].action, "average");
  EXPECT_EQ(rows[3].windows, 3);
  EXPECT_EQ(metric_rows_to_csv(rows),
            "method,action,horizon_ms,metric,value,windows\n"
            "m,a,40,x,2,2\nm,a,80,x,3,2\nm,b,40,x,10,1\nm,average,40,x,6,3\nm,average,80,x,3,2\n");
  const std::string json = metric_rows_to_json(rows, {{"protocol", "h36m-8"}});
  EXPECT_NE(json.find("\"protocol\": \"h36m-8\""), std::string::npos);
  EXPECT_NE(json.find("{\"method\": \"m\", \"action\": \"average\", \"horizon_ms\": 80, "
                      "\"step\": 2, \"metric\": \"x\", \"value\": 3, \"windows\": 2}"),
            std::string::npos);
  EXPECT_THROW(t.add("m", "average", "x", {1.0}), Error);
}

}  // namespace
}  // namespace motron
