#include "motron/eval/history_occlusion.h"

#include <algorithm>
#include <string>

#include "motron/error.h"
#include "motron/model/train_rng.h"

namespace motron {

HistoryOcclusion draw_history_occlusion(const Skeleton& skeleton, int history, double rate,
                                        uint64_t seed) {
  if (!(rate >= 0 && rate <= 1))
    throw Error("occlusion rate " + std::to_string(rate) + " is not in [0, 1]");
  if (history < 1) throw Error("occlusion: the history must have at least one frame");
  HistoryOcclusion occ;
  if (rate == 0) return occ;
  // The same generator and order of draws as the training sampler (training_batch.cc): first
  // the stretch, then one uniform per node.
  TrainRng rng(seed);
  occ.frames = 1 + static_cast<int>(rng.uniform_int(static_cast<uint64_t>(history)));
  for (int j : skeleton.dynamic_joints())
    if (rng.uniform01() < rate) occ.joints.push_back(j);
  return occ;
}

HistoryOcclusion named_history_occlusion(const Skeleton& skeleton, int history,
                                         const std::vector<std::string>& names,
                                         const std::string& what) {
  HistoryOcclusion occ;
  occ.frames = history;
  for (const std::string& n : names) {
    const int j = skeleton.index_of(n);
    if (j < 0 || skeleton.is_static[size_t(j)])
      throw Error(what + ": '" + n + "' is not a dynamic joint of skeleton '" + skeleton.name +
                  "'");
    occ.joints.push_back(j);
  }
  std::sort(occ.joints.begin(), occ.joints.end());
  occ.joints.erase(std::unique(occ.joints.begin(), occ.joints.end()), occ.joints.end());
  return occ;
}

HistoryOcclusion mask_history_occlusion(const VisibilityMask& mask, const Skeleton& skeleton,
                                        int present, int history) {
  if (mask.joints != skeleton.num_joints())
    throw Error("occlusion: the stored mask has " + std::to_string(mask.joints) +
                " joints, the skeleton " + std::to_string(skeleton.num_joints()));
  if (present < 0 || present >= mask.frames)
    throw Error("occlusion: frame " + std::to_string(present) + " is outside the stored mask's " +
                std::to_string(mask.frames) + " frames");
  HistoryOcclusion occ;
  const int n = std::min(history, present + 1);
  const std::vector<int> dyn = skeleton.dynamic_joints();
  std::vector<uint8_t> pattern(size_t(n) * mask.joints, 1);
  bool any = false;
  for (int i = 0; i < n; ++i)
    for (int j : dyn) {
      const uint8_t v = mask.at(present - n + 1 + i, j);
      pattern[size_t(i) * mask.joints + j] = v;
      any |= v == 0;
    }
  if (!any) return occ;
  occ.frames = n;
  occ.pattern = std::move(pattern);
  occ.pattern_joints = mask.joints;
  for (int j : dyn)
    if (!mask.at(present, j)) occ.joints.push_back(j);
  return occ;
}

void apply_history_occlusion(const HistoryOcclusion& occ, OccludedInput mode,
                             const Quatd* last_seen, PoseSequence* history) {
  if (occ.empty()) return;
  const int F = history->frames();
  if (!occ.pattern.empty()) {
    const int J = history->joints;
    if (occ.pattern_joints != J || occ.pattern.size() != size_t(occ.frames) * J)
      throw Error("occlusion: the mask pattern does not match the history's " + std::to_string(J) +
                  " joints");
    if (history->visible.size() != size_t(F) * J) history->visible.assign(size_t(F) * J, 1);
    const int n = std::min(F, occ.frames);
    const int first = occ.frames - n;  // pattern rows before the history are skipped
    const bool hold = mode == OccludedInput::kHoldLastVisible;
    std::vector<Quatd> held(size_t(J), quat_identity<double>());
    if (last_seen) held.assign(last_seen, last_seen + J);
    for (int i = 0; i < n; ++i) {
      const int f = F - n + i;
      for (int j = 0; j < J; ++j) {
        if (occ.pattern[size_t(first + i) * J + j]) {
          held[size_t(j)] = history->pose(f)[j];
          continue;
        }
        history->pose(f)[j] = hold ? held[size_t(j)] : quat_identity<double>();
        history->visible[size_t(f) * J + j] = 0;
      }
    }
    return;
  }
  for (int j : occ.joints)
    if (j < 0 || j >= history->joints)
      throw Error("occlusion: joint " + std::to_string(j) + " is not in the history's " +
                  std::to_string(history->joints) + " joints");
  const int J = history->joints;
  if (history->visible.size() != size_t(F) * J) history->visible.assign(size_t(F) * J, 1);
  for (int f = std::max(0, F - occ.frames); f < F; ++f)
    for (int j : occ.joints) {
      history->pose(f)[j] = (mode == OccludedInput::kHoldLastVisible && last_seen)
                                ? last_seen[j]
                                : quat_identity<double>();
      history->visible[size_t(f) * J + j] = 0;
    }
}

}  // namespace motron
