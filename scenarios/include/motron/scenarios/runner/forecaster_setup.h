// The forecaster a scenario names, ready for the control loop: Motron from a checkpoint (its
// skeleton must be the clip's), the zero- and constant-velocity baselines, the oracle (the true
// future from the clip) or none.
#pragma once

#include <memory>
#include <string>

#include "motron/clip.h"
#include "motron/eval/forecaster.h"
#include "motron/eval/streaming_forecaster.h"
#include "motron/model/config.h"
#include "motron/scenarios/scenario/scenario.h"

namespace motron::scenarios {

// The human's true pose at scenario time t (clip time t + time_offset, held at the clip's last
// frame after its end).
class HumanTruth {
 public:
  HumanTruth(const Clip* placed_clip, double time_offset_s)
      : clip_(placed_clip), offset_(time_offset_s) {}
  void pose(double t, Quatd* local, Vec3d* root) const;
  // True while scenario time t is inside the clip.
  bool inside(double t) const;
  const Clip& clip() const { return *clip_; }

 private:
  const Clip* clip_;
  double offset_;
};

// The true future as a forecast (point = truth, no distribution). set_present() must be called
// before every query with the time of the history's last frame.
class OracleForecaster : public PoseForecaster {
 public:
  OracleForecaster(const HumanTruth* truth, double fps) : truth_(truth), fps_(fps) {}
  std::string name() const override { return "oracle"; }
  int history_frames() const override { return 1; }
  Forecast predict(const PoseSequence& history, int steps) const override;
  void predict_into(const PoseSequence& history, int steps, Forecast* out) const override;
  void set_present(double t) { present_ = t; }

 private:
  const HumanTruth* truth_;
  double fps_, present_ = 0;
};

struct ScenarioForecaster {
  std::unique_ptr<PoseForecaster> forecaster;  // null for "none"
  OracleForecaster* oracle = nullptr;          // set for "oracle"
  double fps = 25;
  int history = 50;
  int steps = 25;  // forecast steps per query (horizon_ms at fps)
  OccludedInput occluded = OccludedInput::kHoldLastVisible;
  std::string label;  // for overlays and summaries
  // Motron: the training configuration its checkpoint records (for the held-out check, which
  // then need not read the file again).
  std::shared_ptr<const TrainConfig> checkpoint_train;
};

// Throws motron::Error naming the scenario file and field (forecaster.checkpoint,
// forecaster.horizon_ms, human.clip) when the checkpoint does not fit the clip's skeleton, the
// horizon exceeds the model's or the clip is shorter than the history.
ScenarioForecaster make_scenario_forecaster(const Scenario& s, const Clip& clip,
                                            const HumanTruth* truth);

}  // namespace motron::scenarios
