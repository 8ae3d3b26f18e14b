// Whole-frame loss (see occlusion.h).
#include "motron/error.h"
#include "motron/scenarios/occlusion/occlusion.h"

namespace motron::scenarios {
namespace {

class DroppedFrames : public OcclusionModel {
 public:
  DroppedFrames(double rate, uint64_t seed) : rate_(rate), rng_(seed) {}

  std::string name() const override { return "dropped_frames"; }

  void apply(const SensorContext&, Observation* obs) override {
    // One draw per step, even for a frame an earlier model already dropped.
    if (rng_.uniform01() < rate_) obs->dropped = true;
  }

 private:
  double rate_;
  TrainRng rng_;
};

}  // namespace

std::unique_ptr<OcclusionModel> make_dropped_frames(double rate, uint64_t seed) {
  if (!(rate >= 0 && rate <= 1))
    throw Error("dropped_frames: rate must be in [0, 1], got " + std::to_string(rate));
  return std::make_unique<DroppedFrames>(rate, seed);
}

}  // namespace motron::scenarios
