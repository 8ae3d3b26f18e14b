// Occlusion of an evaluation window's history by the node-dropout process that training uses
// (spec 6.4 as decided in 12.4), so that a model can be scored on held-out windows "with
// occlusion" exactly as it was trained against it: per window one stretch of the last k frames,
// k ~ U{1..H}, ending at the present frame; each dynamic joint (the network's nodes) is occluded
// there independently with probability p. The root translation is never occluded (training does
// not occlude it either).
//
// How an occluded joint enters a forecaster is the forecaster's own convention
// (PoseForecaster::occluded_input): Motron gets the identity quaternion, as node dropout trains
// it to (and, for a checkpoint with model.occluded_start = last-visible, starts its decoder at
// the last visible value, from PoseSequence::visible); the baselines hold the value the joint had
// in the last frame before the stretch, the last one seen.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "motron/eval/forecaster.h"
#include "motron/skeleton.h"
#include "motron/visibility_mask.h"

namespace motron {

struct HistoryOcclusion {
  int frames = 0;           // k: the last k frames up to the present are occluded (0 = none)
  std::vector<int> joints;  // skeleton indices of the occluded joints, increasing
  // A stored mask instead of one stretch (mask_history_occlusion): the visibility of the last
  // `frames` frames, [frames][pattern_joints], 1 seen; `joints` then lists the joints hidden at
  // the present frame (the *_occluded group). Empty: every joint in `joints` is hidden in all
  // `frames` frames.
  std::vector<uint8_t> pattern;
  int pattern_joints = 0;

  bool empty() const { return frames == 0 || (joints.empty() && pattern.empty()); }
};

// One draw for a window: k uniform in 1..history, then each of skeleton.dynamic_joints() with
// probability `rate` (in [0, 1]). The same seed gives the same draw. Throws motron::Error for a
// rate outside [0, 1] or history < 1.
HistoryOcclusion draw_history_occlusion(const Skeleton& skeleton, int history, double rate,
                                        uint64_t seed);

// The named joints hidden over the last `history` frames (evaluate and render
// --occlude-joints: the paper's occluded-leg figure), as skeleton indices, increasing, each once.
// Throws motron::Error naming the joint, prefixed by `what` (e.g. "evaluate: --occlude-joints"),
// when a name is not a dynamic joint of the skeleton.
HistoryOcclusion named_history_occlusion(const Skeleton& skeleton, int history,
                                         const std::vector<std::string>& names,
                                         const std::string& what);

// The window's part of a stored mask (an augmented set's, evaluate --stored-masks): the last
// min(history, present + 1) frames up to `present`, dynamic joints only (the network's nodes).
// Empty when the mask hides none of them there. Throws motron::Error when `mask` does not cover
// the frame or has another joint count than the skeleton.
HistoryOcclusion mask_history_occlusion(const VisibilityMask& mask, const Skeleton& skeleton,
                                        int present, int history);

// Applies `occ` to `history`, whose last frame is the window's present frame: occluded joints
// of its last min(k, frames) frames become the identity (kIdentity) or last_seen[joint]
// (kHoldLastVisible; last_seen is the pose of the frame k before the present, or null when the
// joint was never seen, which gives the identity as well). history->visible records which
// entries were occluded (created all-seen if it was empty), whatever the mode. With a pattern,
// kHoldLastVisible holds each joint's last seen value, which may be inside the history.
void apply_history_occlusion(const HistoryOcclusion& occ, OccludedInput mode,
                             const Quatd* last_seen, PoseSequence* history);

}  // namespace motron
