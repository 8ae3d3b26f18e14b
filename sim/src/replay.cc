#include "motron/sim/replay.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "motron/error.h"
#include "motron/kinematics.h"
#include "motron/sim/mjcf_humanoid.h"

namespace motron::sim {

HumanoidReplay::HumanoidReplay(const mjModel* model, const Skeleton& skeleton,
                               const std::string& prefix)
    : model_(model), offsets_(skeleton.offsets) {
  if (!model) throw Error("replay: no MuJoCo model");
  const HumanoidLayout layout = humanoid_layout(skeleton, prefix);
  const int J = skeleton.num_joints();
  body_.assign(J, -1);
  site_.assign(J, -1);
  qpos_.assign(J, -1);
  const std::string who = "humanoid model for skeleton '" + skeleton.name + "'";
  for (int j = 0; j < J; ++j) {
    const std::string& name = layout.names[j];
    body_[j] = mj_name2id(model, mjOBJ_BODY, name.c_str());
    if (body_[j] < 0) throw Error(who + ": has no body '" + name + "'");
    if (j > 0 && model->body_parentid[body_[j]] != body_[skeleton.parents[j]])
      throw Error(who + ": body '" + name + "' is not a child of body '" +
                  layout.names[skeleton.parents[j]] + "'");
    site_[j] = mj_name2id(model, mjOBJ_SITE, name.c_str());
    const int jnt = mj_name2id(model, mjOBJ_JOINT, name.c_str());
    if (jnt < 0) {
      if (layout.has_joint[j])
        throw Error(who + ": lacks the " + std::string(j == 0 ? "free" : "ball") + " joint '" +
                    name + "'");
      continue;
    }
    const int want = j == 0 ? mjJNT_FREE : mjJNT_BALL;
    if (model->jnt_type[jnt] != want)
      throw Error(who + ": joint '" + name + "' must be a " + (j == 0 ? "free" : "ball") +
                  " joint");
    if (model->jnt_bodyid[jnt] != body_[j])
      throw Error(who + ": joint '" + name + "' does not belong to body '" + name + "'");
    qpos_[j] = model->jnt_qposadr[jnt];
  }
}

void HumanoidReplay::set_qpos(const Clip& clip, int frame, mjData* d) const {
  const int J = num_joints();
  if (clip.num_joints() != J)
    throw Error((clip.source.empty() ? std::string("clip") : clip.source) + ": has " +
                std::to_string(clip.num_joints()) + " joints, the humanoid binding " +
                std::to_string(J));
  if (frame < 0 || frame >= clip.num_frames())
    throw Error("replay: frame " + std::to_string(frame) + " out of range");
  mjtNum* qpos = d->qpos;
  if (qpos_[0] >= 0) {
    const Vec3d& t = clip.root_translation[frame];
    for (int a = 0; a < 3; ++a) qpos[qpos_[0] + a] = t[a];
  }
  for (int j = 0; j < J; ++j) {
    if (qpos_[j] < 0) continue;
    const Quatd& q = clip.rotation(frame, j);
    mjtNum* dst = qpos + qpos_[j] + (j == 0 ? 3 : 0);
    for (int a = 0; a < 4; ++a) dst[a] = q[a];
  }
}

void HumanoidReplay::apply(const Clip& clip, int frame, mjData* d) const {
  set_qpos(clip, frame, d);
  mj_forward(model_, d);
}

Vec3d HumanoidReplay::joint_position(const mjData* d, int joint) const {
  const mjtNum* p = d->xpos + 3 * body_[joint];
  return Vec3d(p[0], p[1], p[2]);
}

double HumanoidReplay::max_deviation(const mjData* d, const std::vector<Vec3d>& positions) const {
  double worst = 0.0;
  for (int j = 0; j < num_joints() && j < static_cast<int>(positions.size()); ++j)
    worst = std::max(worst, (joint_position(d, j) - positions[j]).norm());
  return worst;
}

double HumanoidReplay::offset_mismatch() const {
  double worst = 0.0;
  for (int j = 1; j < num_joints(); ++j) {
    const mjtNum* p = model_->body_pos + 3 * body_[j];
    const mjtNum* q = model_->body_quat + 4 * body_[j];
    worst = std::max(worst, (Vec3d(p[0], p[1], p[2]) - offsets_[j]).norm());
    if (std::abs(q[0] - 1.0) > 1e-9 || std::abs(q[1]) + std::abs(q[2]) + std::abs(q[3]) > 1e-9)
      worst = std::max(worst, 1.0);
  }
  return worst;
}

ReplayStats replay_clip(const HumanoidReplay& replay, const Clip& clip, mjData* d) {
  using Clock = std::chrono::steady_clock;
  ReplayStats stats;
  Clock::duration busy{};
  for (int f = 0; f < clip.num_frames(); ++f) {
    const Clock::time_point t0 = Clock::now();
    replay.apply(clip, f, d);
    busy += Clock::now() - t0;
    stats.max_deviation =
        std::max(stats.max_deviation, replay.max_deviation(d, clip_frame_positions(clip, f)));
    ++stats.frames;
  }
  stats.seconds = std::chrono::duration<double>(busy).count();
  return stats;
}

}  // namespace motron::sim
