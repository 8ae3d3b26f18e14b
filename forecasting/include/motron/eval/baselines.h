// Deterministic baselines of the forecasting literature, behind the PoseForecaster interface.
#pragma once

#include "motron/eval/forecaster.h"

namespace motron {

// Repeats the last observed pose (and root position) for every step.
class ZeroVelocityForecaster : public PoseForecaster {
 public:
  std::string name() const override { return "zero_velocity"; }
  int history_frames() const override { return 1; }
  Forecast predict(const PoseSequence& history, int steps) const override;
  void predict_into(const PoseSequence& history, int steps, Forecast* out) const override;
};

// Constant angular velocity per joint: dq = q_{H-1} (x) q_{H-2}*, then q_t = dq (x) q_{t-1}
// (the left-multiplied increment of spec 1.2), and the root moves at its last velocity.
class ConstantVelocityForecaster : public PoseForecaster {
 public:
  std::string name() const override { return "constant_velocity"; }
  int history_frames() const override { return 2; }
  Forecast predict(const PoseSequence& history, int steps) const override;
  void predict_into(const PoseSequence& history, int steps, Forecast* out) const override;
};

}  // namespace motron
