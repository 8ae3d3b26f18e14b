// `motron-sim evaluate` as a library function: scores Motron (W-Mean, ML-mode, best-of-3/5, NLL
// and, with samples, KDE-NLL/APD/ADE/FDE and coverage) and the zero-velocity and
// constant-velocity baselines on the test windows of a protocol (spec 8), prints per-action
// tables to standard output and writes metrics.csv / metrics.json (long form) into `out`. For a
// model with the position branch (and without a checkpoint) it also scores the root position
// error root_error_m of W-Mean, ML-mode, best-of-N and the baselines (zero velocity = the root
// holds still, constant velocity = the root moves on at its last velocity).
// With `occlusion` the history of every window is occluded by the node-dropout process of
// training (validation "with occlusion", history_occlusion.h); with `stored_masks` by the masks
// an augmented set stores with its clips (line of sight, for example). Progress goes to standard
// error. Throws motron::Error on bad options or data.
#pragma once

#include <string>
#include <vector>

namespace motron::sim {

struct EvaluationOptions {
  std::string checkpoint, data, protocol, out;
  int samples = 0;
  unsigned long long seed = 0;
  bool baselines_only = false;
  std::string sign_rule = "present-frame";
  double fps = 25.0;  // without a checkpoint
  int history = 50;   // without a checkpoint
  double horizon_ms = 0.0;
  double occlusion = 0.0;
  std::vector<std::string> occlude_joints;  // a fixed set over the whole history
  int occluded_frames = -1;
  std::string occluded_input = "identity";
  bool stored_masks = false;    // the data's stored masks (an augmented set)
  bool no_calibration = false;  // sample without the checkpoint's noise factors
};

void run_evaluation(const EvaluationOptions& options);

}  // namespace motron::sim
