// Runs forecasters over test windows and accumulates every metric of spec 8 into a MetricTable.
//
// Methods and metrics written (per window, per step 1..T):
//   <point_method>        mae_l2, mpjpe_mm                (every forecaster's point estimate)
//   mlmode, bo<N>         mae_l2, mpjpe_mm                (forecasters that return modes)
//   <name>                nll                             (forecasters with a distribution)
//   <name>                kde_nll, apd, ade, fde          (with samples > 0)
//   <name>                coverage_{50,90,99}, coverage_radius_90_mm  (with samples > 0: share
//                                                          of (window, joint) pairs whose true
//                                                          root-relative position lies in the
//                                                          ball around the sample mean holding
//                                                          50/90/99 % of the samples, same joints
//                                                          as kde_nll; metrics/coverage.h)
//   <name>                coverage_*_{visible,occluded}   (with samples and occlusion: joints
//                                                          whose position depends on no / some
//                                                          occluded rotation)
//   <name>                root_coverage_{50,90,99}, root_coverage_radius_90_m  (with samples
//                                                          and root_position: the root position)
//   <point_method>, mlmode, bo<N>   root_error_m          (with root_position, forecasters that
//                                                          predict the root position)
//   <point_method>        angle_error_rad_{visible,occluded}  (with occlusion_rate > 0: mean
//                                                          geodesic joint error of each group)
//   <name>                rotation_std_rad_{visible,occluded} (with occlusion, distributions:
//                                                          mean predicted rotation std)
// Static joints of every prediction (points, modes, samples) are set to the identity first;
// the ground truth is the raw clip. Distances are in mm for mpjpe_mm and metres for apd/ade/fde
// and root_error_m. For the baselines, zero_velocity's root_error_m is the "hold still" root and
// constant_velocity's the root continued at its last velocity.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "motron/clip.h"
#include "motron/eval/forecaster.h"
#include "motron/eval/history_occlusion.h"
#include "motron/eval/windows.h"
#include "motron/metrics/metric_table.h"

namespace motron {

struct EvalOptions {
  int steps = 25;     // T, prediction steps scored
  int samples = 0;    // sampled futures per window for the sample metrics; 0 = off
  uint64_t seed = 0;  // sampling seed; window i uses a seed derived from (seed, i)
  std::vector<int> best_of = {3, 5};
  // Joints whose positions enter kde_nll/apd/ade/fde; empty = movable_joints(skeleton).
  std::vector<int> sample_joints;
  // Score root_error_m for every forecaster whose predicts_root_position() is true. Off by
  // default: on data without a root trajectory (or for a model that holds the root) the
  // baselines' root error says nothing about the model.
  bool root_position = false;
  // Occlusion of every window's history by the training's node-dropout process
  // (history_occlusion.h): rate p per dynamic joint, one stretch of the last k ~ U{1..H} frames
  // per window, H = occlusion_history (0: the longest history of the forecasters); window i
  // draws from window_seed(occlusion_seed, i), so all forecasters see the same joints and frames
  // occluded, each in its own convention (PoseForecaster::occluded_input). 0 = off.
  double occlusion_rate = 0;
  int occlusion_history = 0;
  uint64_t occlusion_seed = 0;
  // Instead of the random draw: these skeleton joints occluded over the whole history of every
  // window (occlusion_history frames; the paper's occluded-leg figure). Names must be dynamic
  // joints of the clips' skeleton; empty = off. Scored like occlusion_rate (the *_occluded rows).
  std::vector<std::string> occluded_joints;
  // How many of the last history frames they are occluded in: -1 = occlusion_history (all),
  // 0 = none (the joints are only scored as the *_occluded group: the reference without
  // occlusion for the same joints).
  int occluded_frames = -1;
  // Instead of both: each clip's stored visibility mask (an augmented set's masks at the
  // evaluation rate, index as `clips`; null = that clip is not occluded), the window's history
  // taken from it (mask_history_occlusion). Scored like occlusion_rate, the *_occluded rows
  // being the joints hidden at the present frame. Empty = off.
  std::vector<const VisibilityMask*> stored_masks;
};

// Called after each window with (windows done, total).
using EvalProgress = std::function<void(size_t, size_t)>;

// Every window must leave room for each forecaster's history and the T steps in its clip.
void evaluate_windows(const std::vector<const Clip*>& clips, const std::vector<EvalWindow>& windows,
                      const std::vector<const PoseForecaster*>& forecasters,
                      const EvalOptions& options, MetricTable* table,
                      const EvalProgress& progress = {});

// Per-step MAE-L2 (radians) and MPJPE (mm) of a predicted sequence against the truth; the
// prediction's static joints are set to the identity on a copy.
struct PointErrors {
  std::vector<double> mae_l2, mpjpe_mm;
};
PointErrors point_errors(const Skeleton& skel, const PoseSequence& prediction,
                         const PoseSequence& truth);

// Per-step root position error: the Euclidean distance between predicted and true root
// positions (world frame, the clip's units: metres), one value per step of the truth.
std::vector<double> root_position_errors(const PoseSequence& prediction, const PoseSequence& truth);

// The history forecaster `f` sees in window `win` under `occ` (empty = none): the clip's last
// f.history_frames() frames up to the present, occluded in f's convention; a joint held by a
// baseline keeps its value of frame present - k, or the identity if that is before the clip
// (under a stored mask: its own last sighting, which may lie inside the mask's window).
PoseSequence window_history(const Clip& clip, const EvalWindow& win, const PoseForecaster& f,
                            const HistoryOcclusion& occ);

// The seed for window i: a splitmix64 mix of (seed, i), so windows are independent and a run is
// reproducible regardless of evaluation order.
uint64_t window_seed(uint64_t seed, uint64_t window_index);

}  // namespace motron
