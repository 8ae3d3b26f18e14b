// Turns any PoseForecaster (eval/forecaster.h: the baselines, and Motron through its adapter)
// into the renderer's ForecastFrame: for each horizon, one ghost per mixture mode with its
// weight (or the point forecast as a single mode when the forecaster has no modes), and
// optionally sampled poses from its distribution.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "motron/clip.h"
#include "motron/eval/forecaster.h"
#include "motron/eval/history_occlusion.h"
#include "motron/render/forecast_frame.h"

namespace motron::render {

// The pose of `clip` at time `t` seconds (clamped to the clip): slerp of every local rotation
// and linear root translation between the neighbouring frames.
Pose clip_pose_at(const Clip& clip, double t);

// `count` poses at `fps` ending at time t (the last one at t), as a forecaster's history.
PoseSequence history_at(const Clip& clip, double t, int count, double fps);

struct ForecastRequest {
  std::vector<double> horizons_s = {0.5, 1.0};  // seconds ahead of the present
  double model_fps = 25;  // the forecaster's frame rate: history spacing, step length
  int samples = 0;        // sampled poses per horizon (needs a distribution); 0: none
  uint64_t seed = 1;
  // Joints hidden in the history the forecaster sees (render --occlude-joints), entered as the
  // forecaster's occluded_input() says; they are marked on the human. Empty: all seen.
  HistoryOcclusion occlusion;
};

// Runs `forecaster` on the clip's history ending at time t and converts the result. Horizons
// are rounded to whole model steps (at least one). With request.occlusion, the history is
// occluded as evaluate occludes a window's (apply_history_occlusion; the last value seen is the
// clip's pose occlusion.frames model steps before t) and the sampled poses come from that
// occluded forecast. Throws motron::Error if a forecast has the
// wrong number of joints.
ForecastFrame forecast_frame(const PoseForecaster& forecaster, const Clip& clip, double t,
                             const ForecastRequest& request);

// A stand-in forecaster for testing the renderer without a trained model: two fixed-weight
// "modes", constant velocity (weight 0.6) and half that velocity (weight 0.4), both from the
// constant-velocity baseline.
// It is not a probabilistic forecast; the weights only exercise the opacity mapping.
class StandInMixtureForecaster : public PoseForecaster {
 public:
  std::string name() const override {
    return "baseline: constant velocity 0.6 / half velocity 0.4";
  }
  int history_frames() const override { return 2; }
  Forecast predict(const PoseSequence& history, int steps) const override;
};

}  // namespace motron::render
