// motron-sim calibrate --checkpoint IN --data DIR --protocol P --out OUT.ckpt [--samples N]
//   [--seed S] [--level A]
//
// Fits the per-step noise factors of the samples (eval/calibration.h, docs/calibration.md) on
// the windows of a protocol and writes an inference-only export with them (model arrays
// rotation_noise_scale / position_noise_scale). Every user of the export then samples with them:
// evaluate, forecast, the scenarios' safety layer.
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "eval_data.h"
#include "motron/error.h"
#include "motron/eval/calibration.h"
#include "motron/eval/motron_forecaster.h"
#include "motron/model/checkpoint.h"
#include "verbs.h"

namespace motron::cli {

namespace {

struct CalibrateArgs {
  std::string checkpoint, data, protocol, out;
  int samples = 100;
  unsigned long long seed = 1;
  double level = 0.9;
};

void run_calibrate(const CalibrateArgs& a) {
  Checkpoint ckpt = load_checkpoint(a.checkpoint);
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
  const CalibrationFit fit = fit_noise_scales(&f, data.clip_pointers(), data.windows, horizon, o);

  const bool root = !fit.position.empty();
  std::printf("coverage of the %g %% sample ball on the fitting windows (calibrated: %.3f)\n",
              100 * a.level, fit.target);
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
  // An inference-only export of the same model with the factors.
  ckpt.model.rotation_noise_scale = fit.rotation;
  ckpt.model.position_noise_scale = fit.position;
  ckpt.has_training_state = false;
  ckpt.training = TrainingState();
  save_checkpoint(a.out, ckpt);
  std::printf("wrote %s (calibrated on %zu windows of %s)\n", a.out.c_str(), fit.windows,
              a.data.c_str());
}

}  // namespace

void add_calibrate_verb(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "calibrate",
      "Fit per-step factors on the samples' noise so that the sample balls cover the truth as "
      "a calibrated distribution would (docs/calibration.md); writes an export that carries them");
  auto a = std::make_shared<CalibrateArgs>();
  cmd->add_option("--checkpoint", a->checkpoint, "Motron checkpoint (export or training state)")
      ->required();
  cmd->add_option("--data", a->data, "Validation data folder (as evaluate --data)")->required();
  cmd->add_option("--protocol", a->protocol, "h36m-256 | h36m-8 | stride:S | WINDOWS.csv")
      ->required();
  cmd->add_option("--out", a->out, "The calibrated export (.ckpt)")->required();
  cmd->add_option("--samples", a->samples, "Samples per window and trial")
      ->check(CLI::Range(10, 100000))
      ->capture_default_str();
  cmd->add_option("--seed", a->seed, "Sampling seed")->capture_default_str();
  cmd->add_option("--level", a->level, "Nominal share of the samples in the fitted ball")
      ->check(CLI::Range(0.01, 0.999))
      ->capture_default_str();
  cmd->callback([a] { run_calibrate(*a); });
}

}  // namespace motron::cli
