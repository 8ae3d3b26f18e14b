// Gaussian rotation noise on the visible joints (see occlusion.h).
#include <cmath>

#include "motron/error.h"
#include "motron/scenarios/occlusion/occlusion.h"

namespace motron::scenarios {
namespace {

// Box-Muller on TrainRng (std::normal_distribution differs between standard libraries): two
// independent standard normals from two uniforms.
void standard_normal_pair(TrainRng* rng, double* a, double* b) {
  const double u1 = 1.0 - rng->uniform01();  // (0, 1], so the log is finite
  const double u2 = rng->uniform01();
  const double r = std::sqrt(-2.0 * std::log(u1));
  *a = r * std::cos(2.0 * M_PI * u2);
  *b = r * std::sin(2.0 * M_PI * u2);
}

class RotationNoise : public OcclusionModel {
 public:
  RotationNoise(double sigma, uint64_t seed) : sigma_(sigma), rng_(seed) {}

  std::string name() const override { return "rotation_noise"; }

  void apply(const SensorContext&, Observation* obs) override {
    for (int j = 0; j < obs->joints(); ++j) {
      // Four normals per joint, occluded or not, so the stream is the same whatever the other
      // models hid; the fourth is discarded.
      double e[4];
      standard_normal_pair(&rng_, &e[0], &e[1]);
      standard_normal_pair(&rng_, &e[2], &e[3]);
      if (!obs->visible[j] || sigma_ == 0) continue;
      const Vec3d v(sigma_ * e[0], sigma_ * e[1], sigma_ * e[2]);
      obs->local[j] = quat_mul(quat_exp(v), obs->local[j]);
    }
  }

 private:
  double sigma_;
  TrainRng rng_;
};

}  // namespace

std::unique_ptr<OcclusionModel> make_rotation_noise(double sigma_rad, uint64_t seed) {
  if (!(sigma_rad >= 0 && std::isfinite(sigma_rad)))
    throw Error("rotation_noise: sigma must be finite and >= 0, got " + std::to_string(sigma_rad));
  return std::make_unique<RotationNoise>(sigma_rad, seed);
}

}  // namespace motron::scenarios
