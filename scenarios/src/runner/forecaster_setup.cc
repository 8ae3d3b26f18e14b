#include "motron/scenarios/runner/forecaster_setup.h"

#include <algorithm>
#include <cmath>

#include "motron/clip_ops.h"
#include "motron/error.h"
#include "motron/eval/baselines.h"
#include "motron/eval/motron_forecaster.h"
#include "motron/model/checkpoint.h"

namespace motron::scenarios {

void HumanTruth::pose(double t, Quatd* local, Vec3d* root) const {
  const double f = std::clamp((t + offset_) * clip_->fps, 0.0, double(clip_->num_frames() - 1));
  sample_pose(*clip_, f, local, root);
}

bool HumanTruth::inside(double t) const {
  return (t + offset_) * clip_->fps <= double(clip_->num_frames() - 1) + 1e-9;
}

Forecast OracleForecaster::predict(const PoseSequence& history, int steps) const {
  Forecast f;
  predict_into(history, steps, &f);
  return f;
}

void OracleForecaster::predict_into(const PoseSequence& history, int steps, Forecast* f) const {
  f->modes.clear();
  f->mode_weights.clear();
  f->distribution.reset();
  f->point.resize(steps, history.joints);
  for (int k = 0; k < steps; ++k)
    truth_->pose(present_ + (k + 1) / fps_, f->point.pose(k),
                 &f->point.root_translation[size_t(k)]);
}

ScenarioForecaster make_scenario_forecaster(const Scenario& s, const Clip& clip,
                                            const HumanTruth* truth) {
  ScenarioForecaster out;
  const ForecasterSpec& spec = s.forecaster;
  out.fps = spec.fps;
  out.history = spec.history;
  switch (spec.kind) {
    case ForecasterKind::kMotron: {
      Checkpoint ck;
      try {
        ck = load_checkpoint(spec.checkpoint);
        require_skeleton(ck, clip.skeleton, spec.checkpoint);
      } catch (const Error& e) {
        throw file_error(s.path, 0,
                         std::string("forecaster.checkpoint does not fit human.clip: ") + e.what());
      }
      out.fps = ck.model.fps;
      out.history = ck.model.history;
      out.checkpoint_train = std::make_shared<const TrainConfig>(ck.train);
      const int steps = int(std::lround(spec.horizon_s * out.fps));
      if (steps > ck.model.horizon)
        throw file_error(s.path, 0,
                         "forecaster.horizon_ms = " + std::to_string(int(spec.horizon_s * 1000)) +
                             " is longer than the model's " +
                             std::to_string(int(ck.model.horizon * 1000 / out.fps)) + " ms (" +
                             spec.checkpoint + ")");
      auto motron = std::make_unique<MotronPoseForecaster>(
          model_from_checkpoint(ck, spec.checkpoint), ck.skeleton, out.history, ck.model.horizon);
      motron->set_occluded_input(spec.occluded_input);
      out.forecaster = std::move(motron);
      out.label = "Motron (" + ck.skeleton.name +
                  (spec.occluded_input == OccludedInput::kHoldLastVisible
                       ? ", occluded joints as last seen)"
                       : ")");
      break;
    }
    case ForecasterKind::kZeroVelocity:
      out.forecaster = std::make_unique<ZeroVelocityForecaster>();
      out.label = "zero velocity";
      break;
    case ForecasterKind::kConstantVelocity:
      out.forecaster = std::make_unique<ConstantVelocityForecaster>();
      out.label = "constant velocity";
      break;
    case ForecasterKind::kOracle: {
      auto o = std::make_unique<OracleForecaster>(truth, out.fps);
      out.oracle = o.get();
      out.forecaster = std::move(o);
      out.label = "oracle (true future)";
      break;
    }
    case ForecasterKind::kNone:
      out.label = "no forecast";
      break;
  }
  if (out.forecaster) out.occluded = out.forecaster->occluded_input();
  out.steps = std::max(1, int(std::lround(spec.horizon_s * out.fps)));
  const double needed = (out.history - 1) / out.fps;
  const double available = clip.duration() - s.human.time_offset_s;
  if (available < needed)
    throw file_error(s.path, 0,
                     "human.clip is shorter than the forecaster's history: " +
                         std::to_string(available) + " s after time_offset_ms, " +
                         std::to_string(needed) + " s needed (" + clip.source + ")");
  return out;
}

}  // namespace motron::scenarios
