// motron-sim calibrate --checkpoint IN --data DIR --protocol P --out OUT.ckpt [--samples N]
//   [--seed S] [--level A]: the options of sim::run_calibration (motron/sim/calibration_run.h).
//
// Fits the per-step noise factors of the samples (eval/calibration.h, docs/calibration.md) on
// the windows of a protocol and writes an inference-only export with them (model arrays
// rotation_noise_scale / position_noise_scale). Every user of the export then samples with them:
// evaluate, forecast, the scenarios' safety layer.
#include <memory>

#include "motron/sim/calibration_run.h"
#include "verbs.h"

namespace motron::cli {

void add_calibrate_verb(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "calibrate",
      "Fit per-step factors on the samples' noise so that the sample balls cover the truth as "
      "a calibrated distribution would (docs/calibration.md); writes an export that carries them");
  auto a = std::make_shared<sim::CalibrationRunOptions>();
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
  cmd->callback([a] { sim::run_calibration(*a); });
}

}  // namespace motron::cli
