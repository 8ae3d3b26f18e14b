// motron-sim evaluate --checkpoint FILE --data DIR --protocol P [--samples N] [--seed S] --out DIR
// [--occlusion P | --occlude-joints J,... | --stored-masks]: the options of sim::run_evaluation
// (motron/sim/evaluation_run.h says what is scored, printed and written).
#include <memory>

#include "motron/sim/evaluation_run.h"
#include "verbs.h"

namespace motron::cli {

void add_evaluate_verb(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "evaluate",
      "Score Motron and baselines on test windows (MAE-L2, MPJPE, NLL, KDE-NLL, ..., and the root "
      "position error of position models)");
  auto a = std::make_shared<sim::EvaluationOptions>();
  cmd->add_option("--checkpoint", a->checkpoint, "Motron checkpoint");
  cmd->add_option("--data", a->data,
                  "Test data folder (H3.6M subject folder such as S5, or a folder of clips)")
      ->required();
  cmd->add_option("--protocol", a->protocol,
                  "h36m-256 | h36m-8 | stride:S | WINDOWS.csv (columns clip,start_frame)")
      ->required();
  cmd->add_option(
      "--samples", a->samples,
      "Sampled futures per window for KDE-NLL, APD, ADE, FDE and the coverage of the 50/90/99 % "
      "sample balls (0 = off; 100 or more for coverage)");
  cmd->add_option("--seed", a->seed, "Sampling seed");
  cmd->add_option("--out", a->out, "Output folder for metrics.csv and metrics.json")->required();
  cmd->add_option("--sign-rule", a->sign_rule,
                  "Hemisphere of the input quaternions: present-frame (decision 12.2) or "
                  "first-frame (the first rule, to measure the revision)")
      ->check(CLI::IsMember({"present-frame", "first-frame"}));
  cmd->add_option("--occlusion", a->occlusion,
                  "Occlude the history as node dropout does in training: per window the last k "
                  "~ U{1..H} frames, each dynamic joint with this probability (Motron sees the "
                  "identity, its decoder starting where the checkpoint's model.occluded_start "
                  "says, or the last value seen with --occluded-input last-seen; the "
                  "baselines the last value seen; --seed seeds the draws)")
      ->capture_default_str();
  cmd->add_option(
         "--occlude-joints", a->occlude_joints,
         "Occlude these joints (skeleton names, comma-separated) over the whole history of "
         "every window, as the paper's occluded-leg figure does; scored like --occlusion "
         "(the *_occluded rows are these joints)")
      ->delimiter(',');
  cmd->add_option("--occluded-frames", a->occluded_frames,
                  "With --occlude-joints: occlude them in the last N history frames only; 0 scores "
                  "them as the occluded group without occluding them (the clean reference); -1 = "
                  "the whole history")
      ->check(CLI::Range(-1, 100000))
      ->capture_default_str();
  cmd->add_option("--occluded-input", a->occluded_input,
                  "How Motron takes an occluded joint under --occlusion or --occlude-joints: "
                  "identity (as node dropout "
                  "trains it; the decoder starts at the identity or, for a checkpoint with "
                  "model.occluded_start: last-visible, at the last visible value) or last-seen "
                  "(the value before the stretch fed to the encoder too, as the baselines)")
      ->check(CLI::IsMember({"identity", "last-seen"}))
      ->capture_default_str();
  cmd->add_flag("--stored-masks", a->stored_masks,
                "Occlude each window's history with the data's stored visibility masks (an "
                "augmented set of motron-sim augment, e.g. line-of-sight sensors); scored like "
                "--occlusion, the *_occluded rows being the joints hidden at the present frame");
  cmd->add_flag("--no-calibration", a->no_calibration,
                "Sample without the checkpoint's calibration factors (motron-sim calibrate), to "
                "score the model before calibration");
  cmd->add_flag("--baselines-only", a->baselines_only,
                "Score only the zero- and constant-velocity baselines (no checkpoint needed)");
  cmd->add_option("--fps", a->fps, "Model frame rate without a checkpoint (Hz)")
      ->capture_default_str();
  cmd->add_option("--history", a->history, "History frames H without a checkpoint")
      ->capture_default_str();
  cmd->add_option("--horizon-ms", a->horizon_ms,
                  "Prediction horizon in ms (default: the model's, or 1000 without a checkpoint)");
  cmd->callback([a] { sim::run_evaluation(*a); });
}

}  // namespace motron::cli
