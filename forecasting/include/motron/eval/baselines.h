// Deterministic baselines of the forecasting literature, behind the PoseForecaster interface.
#pragma once

#include "motron/eval/forecaster.h"

namespace motron {

// Repeats the last observed pose for every step; the root holds still at its last observed
// position (the "hold still" baseline of the root position error).
class ZeroVelocityForecaster : public PoseForecaster {
 public:
  std::string name() const override { return "zero_velocity"; }
  int history_frames() const override { return 1; }
  bool predicts_root_position() const override { return true; }
  Forecast predict(const PoseSequence& history, int steps) const override;
  void predict_into(const PoseSequence& history, int steps, Forecast* out) const override;
};

// Constant angular velocity per joint: dq = q_{H-1} (x) q_{H-2}*, then q_t = dq (x) q_{t-1}
// (the left-multiplied increment of spec 1.2), and the root moves on at its last velocity
// p_{H-1} - p_{H-2} per frame.
class ConstantVelocityForecaster : public PoseForecaster {
 public:
  std::string name() const override { return "constant_velocity"; }
  int history_frames() const override { return 2; }
  bool predicts_root_position() const override { return true; }
  Forecast predict(const PoseSequence& history, int steps) const override;
  void predict_into(const PoseSequence& history, int steps, Forecast* out) const override;
};

}  // namespace motron
