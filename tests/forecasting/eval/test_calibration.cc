// The calibration fit (eval/calibration.h): when the truth is drawn from the model itself with
// its noise scaled by a known factor, the fit recovers that factor at every step (rotations and
// root position), and the coverage after the fit is near the calibrated reference; truth drawn
// at the model's own noise gives factors near 1.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "motron/error.h"
#include "motron/eval/calibration.h"
#include "motron/eval/motron_forecaster.h"
#include "motron/model/model_setup.h"
#include "motron/model/network.h"

namespace motron {
namespace {

constexpr int kH = 6, kT = 4;

// A tiny random H3.6M-skeleton model with the position branch whose increments have a small,
// known spread (sigma = 0.05 rad and 0.05 m per step, no correlation), so that the samples stay
// far from wrapping around.
Model<float> tiny_model() {
  ModelConfig cfg;
  cfg.history = kH;
  cfg.horizon = kT;
  cfg.latent = 3;
  cfg.position = true;
  cfg.encoder_hidden = cfg.bottleneck = cfg.decoder_hidden = cfg.output_size = 8;
  Model<float> m(net_shape(cfg, h36m_skeleton()));
  init_model(m, 5);
  auto block = [&m](const std::string& name) {
    const ParamBlock* b = m.layout.find(name);
    EXPECT_NE(b, nullptr) << name;
    return b;
  };
  const ParamBlock* W = block("to_cov.W");
  const ParamBlock* b = block("to_cov.b");
  std::fill(m.data() + W->offset, m.data() + W->offset + W->size, 0.0f);
  for (size_t i = 0; i < b->size; ++i) m.data()[b->offset + i] = i % 6 < 3 ? std::log(0.05f) : 0.f;
  const ParamBlock* Wp = block("pos.Wpc");
  const ParamBlock* bp = block("pos.bpc");
  std::fill(m.data() + Wp->offset, m.data() + Wp->offset + Wp->size, 0.0f);
  const float f = float(m.shape.velocity_factor);
  for (size_t i = 0; i < bp->size; ++i)
    m.data()[bp->offset + i] = i < 3 ? std::log(0.05f * f) : 0.f;
  return m;
}

// Windows whose futures are draws of the model with every noise factor `truth_scale`: each clip
// is a random slow history of kH frames followed by one sample of kT steps.
struct Data {
  std::vector<Clip> clips;
  std::vector<EvalWindow> windows;
};
Data sampled_truth(MotronPoseForecaster* f, double truth_scale, int count, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n;
  Data d;
  const Skeleton skel = h36m_skeleton();
  f->set_noise_scales(std::vector<double>(kT, truth_scale), std::vector<double>(kT, truth_scale));
  for (int c = 0; c < count; ++c) {
    Clip clip;
    clip.skeleton = skel;
    clip.fps = 25;
    clip.resize(kH + kT);
    for (int j : skel.dynamic_joints()) {
      const Vec3d axis = Vec3d(n(rng), n(rng), n(rng)).normalized();
      const double a0 = 0.5 * n(rng), w = 0.05 * n(rng);
      for (int t = 0; t < kH; ++t) clip.rotation(t, j) = quat_axis_angle<double>(axis, a0 + w * t);
    }
    for (int t = 0; t < kH; ++t) clip.root_translation[t] = Vec3d(0.02 * t, 0, 0.9);
    const Forecast fc = f->predict(slice_clip(clip, 0, kH), kT);
    const std::vector<PoseSequence> s = fc.distribution->sample(1, 1000 + c);
    for (int t = 0; t < kT; ++t) {
      std::copy(s[0].pose(t), s[0].pose(t) + skel.num_joints(), &clip.rotation(kH + t, 0));
      clip.root_translation[kH + t] = s[0].root_translation[t];
    }
    d.clips.push_back(clip);
    d.windows.push_back({c, kH - 1, "synthetic"});
  }
  f->set_noise_scales({}, {});
  return d;
}

std::vector<const Clip*> pointers(const Data& d) {
  std::vector<const Clip*> p;
  for (const Clip& c : d.clips) p.push_back(&c);
  return p;
}

TEST(Calibration, TheFitRecoversTheTruthsNoiseFactor) {
  MotronPoseForecaster f(tiny_model(), h36m_skeleton(), kH, kT);
  for (double truth : {2.0, 1.0}) {
    const Data d = sampled_truth(&f, truth, 150, 7);
    CalibrationOptions o;
    o.samples = 100;
    o.iterations = 10;
    const CalibrationFit fit = fit_noise_scales(&f, pointers(d), d.windows, kT, o);
    ASSERT_EQ(fit.rotation.size(), size_t(kT));
    ASSERT_EQ(fit.position.size(), size_t(kT));
    EXPECT_NEAR(fit.target, 90.0 / 101.0, 1e-12);  // k = ceil(0.9 x 100) of N + 1
    for (int t = 0; t < kT; ++t) {
      EXPECT_NEAR(std::log(fit.rotation[t] / truth), 0.0, 0.15) << "truth " << truth << " t " << t;
      EXPECT_NEAR(std::log(fit.position[t] / truth), 0.0, 0.2) << "truth " << truth << " t " << t;
    }
    for (int t = 0; t < kT; ++t) {
      EXPECT_NEAR(fit.coverage_after[t], fit.target, 0.03) << t;
      if (truth == 2.0) EXPECT_LT(fit.coverage_before[t], fit.target - 0.1) << t;
    }
    // The fit stays set on the forecaster (the export then carries it).
    EXPECT_EQ(f.noise_scales().rotation.size(), size_t(kT));
    EXPECT_FLOAT_EQ(f.noise_scales().rotation[kT - 1], float(fit.rotation[kT - 1]));
  }
}

TEST(Calibration, BadOptionsAreRefused) {
  MotronPoseForecaster f(tiny_model(), h36m_skeleton(), kH, kT);
  const Data d = sampled_truth(&f, 1.0, 3, 1);
  CalibrationOptions o;
  EXPECT_THROW(fit_noise_scales(&f, pointers(d), {}, kT, o), Error);
  EXPECT_THROW(fit_noise_scales(&f, pointers(d), d.windows, kT + 1, o), Error);
  o.samples = 5;
  EXPECT_THROW(fit_noise_scales(&f, pointers(d), d.windows, kT, o), Error);
  o.samples = 100;
  o.level = 1.0;
  EXPECT_THROW(fit_noise_scales(&f, pointers(d), d.windows, kT, o), Error);
  EXPECT_THROW(f.set_noise_scales({1.0}, {}), Error);  // fewer factors than steps
  EXPECT_THROW(f.set_noise_scales(std::vector<double>(kT, -1.0), {}), Error);
}

}  // namespace
}  // namespace motron
