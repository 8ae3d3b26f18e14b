// Random joint dropout as an alternating renewal process per joint (see occlusion.h).
#include <algorithm>
#include <cmath>

#include "motron/error.h"
#include "motron/scenarios/occlusion/occlusion.h"

namespace motron::scenarios {
namespace {

class RandomDropout : public OcclusionModel {
 public:
  RandomDropout(const RandomDropoutParams& p, uint64_t seed) : p_(p), rng_(seed) {}

  std::string name() const override { return "random_dropout"; }

  void apply(const SensorContext& ctx, Observation* obs) override {
    if (!ctx.skeleton) throw Error("random_dropout: no skeleton in the sensor context");
    if (!(ctx.dt_s > 0)) throw Error("random_dropout: control period must be positive");
    const Skeleton& sk = *ctx.skeleton;
    if (!initialised_) init_joints(sk);

    const int lo = steps_of(p_.min_ms, ctx.dt_s), hi = steps_of(p_.max_ms, ctx.dt_s);
    // A stretch is decided on a visible step and starts on the next, so stretches stay apart
    // and their lengths within bounds. A cycle is V visible steps (geometric, mean 1 / s) then
    // L occluded ones; E[L] / (E[L] + 1 / s) = rate gives s = rate / ((1 - rate) E[L]). Above
    // rate = E[L] / (E[L] + 1) s saturates at 1 and the fraction tops out there.
    const double mean_len = 0.5 * (lo + hi);
    const double start_p = std::min(1.0, p_.rate / ((1 - p_.rate) * mean_len));

    for (size_t i = 0; i < joints_.size(); ++i) {
      // Both numbers are drawn every step whatever the state, so the stream depends on the seed
      // (and the stretch bounds) alone.
      const double u = rng_.uniform01();
      const int len = lo + static_cast<int>(rng_.uniform_int(static_cast<uint64_t>(hi - lo + 1)));
      if (remaining_[i] > 0) {
        --remaining_[i];
        const int j = joints_[i];
        if (j < obs->joints()) obs->visible[j] = 0;
      } else if (u < start_p) {
        remaining_[i] = len;
      }
    }
  }

 private:
  static int steps_of(double ms, double dt_s) {
    return std::max(1, static_cast<int>(std::lround(ms * 1e-3 / dt_s)));
  }

  void init_joints(const Skeleton& sk) {
    if (p_.include_root) joints_.push_back(0);
    for (int j = 1; j < sk.num_joints(); ++j)
      if (!sk.is_static[j]) joints_.push_back(j);
    remaining_.assign(joints_.size(), 0);
    initialised_ = true;
  }

  RandomDropoutParams p_;
  TrainRng rng_;
  bool initialised_ = false;    // joints_ is filled on the first step (the skeleton comes with it)
  std::vector<int> joints_;     // the joints this model acts on, ascending
  std::vector<int> remaining_;  // occluded steps left in the current stretch, per entry of joints_
};

}  // namespace

std::unique_ptr<OcclusionModel> make_random_dropout(const RandomDropoutParams& p, uint64_t seed) {
  if (!(p.rate >= 0 && p.rate < 1))
    throw Error("random_dropout: rate must be in [0, 1), got " + std::to_string(p.rate));
  if (!(p.min_ms >= 0 && p.min_ms <= p.max_ms && std::isfinite(p.max_ms)))
    throw Error("random_dropout: need 0 <= min_ms <= max_ms (finite), got " +
                std::to_string(p.min_ms) + " and " + std::to_string(p.max_ms));
  return std::make_unique<RandomDropout>(p, seed);
}

}  // namespace motron::scenarios
