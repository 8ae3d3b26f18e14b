#include "motron/sim/calibration_run.h"

#include <cstdio>

#include "motron/error.h"
#include "motron/eval/calibration.h"
#include "motron/eval/motron_forecaster.h"
#include "motron/model/checkpoint.h"
#include "motron/sim/eval_data.h"

namespace motron::sim {

namespace {

CalibrationFit fit(const CalibrationRunOptions& a, const Checkpoint& ckpt) {
  const double fps = ckpt.model.fps;
  const int history = ckpt.model.history, horizon = ckpt.model.horizon;
  std::fprintf(stderr, "calibrate: loading %s (%s) at %g Hz\n", a.data.c_str(), a.protocol.c_str(),
               fps);
  const EvalData data = load_eval_data(a.data, a.protocol, fps, history, horizon);
  for (size_t c = 0; c < data.clips.size(); ++c)
    require_skeleton(ckpt, data.clips[c]->skeleton, data.clip_paths[c]);
  MotronPoseForecaster f(model_from_checkpoint(ckpt, a.checkpoint), ckpt.skeleton, history,
                         horizon);
  CalibrationOptions o;
  o.samples = a.samples;
  o.seed = a.seed;
  o.level = a.level;
  std::fprintf(stderr, "calibrate: %zu windows, %d samples each, %d steps\n", data.windows.size(),
               o.samples, horizon);
  return fit_noise_scales(&f, data.clip_pointers(), data.windows, horizon, o);
}

// The factors and the coverage before and after, per step.
void print_fit(const CalibrationFit& fit, double level, double fps, int horizon) {
  const bool root = !fit.position.empty();
  std::printf("coverage of the %g %% sample ball on the fitting windows (calibrated: %.3f)\n",
              100 * level, fit.target);
  std::printf("%8s %10s %10s %10s", "ms", "factor", "before", "after");
  if (root) std::printf(" %12s %12s %12s", "root factor", "root before", "root after");
  std::printf("\n");
  for (int t = 0; t < horizon; ++t) {
    std::printf("%8.0f %10.3f %10.3f %10.3f", (t + 1) * 1000.0 / fps, fit.rotation[size_t(t)],
                fit.coverage_before[size_t(t)], fit.coverage_after[size_t(t)]);
    if (root)
      std::printf(" %12.3f %12.3f %12.3f", fit.position[size_t(t)],
                  fit.root_coverage_before[size_t(t)], fit.root_coverage_after[size_t(t)]);
    std::printf("\n");
  }
}

}  // namespace

void run_calibration(const CalibrationRunOptions& a) {
  Checkpoint ckpt = load_checkpoint(a.checkpoint);
  const CalibrationFit f = fit(a, ckpt);
  print_fit(f, a.level, ckpt.model.fps, ckpt.model.horizon);
  // An inference-only export of the same model with the factors.
  ckpt.model.rotation_noise_scale = f.rotation;
  ckpt.model.position_noise_scale = f.position;
  ckpt.has_training_state = false;
  ckpt.training = TrainingState();
  save_checkpoint(a.out, ckpt);
  std::printf("wrote %s (calibrated on %zu windows of %s)\n", a.out.c_str(), f.windows,
              a.data.c_str());
}

}  // namespace motron::sim
