#include "motron/render/humanoid_binding.h"

#include <algorithm>

#include "motron/error.h"
#include "motron/sim/replay.h"

namespace motron::render {

HumanoidBinding::HumanoidBinding(const mjModel* m, const Skeleton& skeleton,
                                 const std::string& body_prefix)
    : skeleton_(skeleton) {
  // The names and joint types are those of the MJCF humanoid generator; sim::HumanoidReplay
  // checks them and throws naming the first missing or mistyped element.
  const sim::HumanoidReplay replay(m, skeleton, body_prefix);
  const int J = skeleton.num_joints();
  body_.resize(J);
  qpos_adr_.resize(J);
  for (int j = 0; j < J; ++j) {
    body_[j] = replay.body_id(j);
    qpos_adr_[j] = replay.qpos_address(j);
  }
  if (qpos_adr_[0] < 0) throw Error("humanoid binding: the root body has no free joint");
  is_human_.assign(m->nbody, false);
  for (int b = 0; b < m->nbody; ++b) {
    // Parents precede children in MuJoCo's body order.
    is_human_[b] = b == body_[0] || (b > 0 && is_human_[m->body_parentid[b]]);
  }
}

void HumanoidBinding::apply(const Pose& pose, mjData* d) const {
  const int J = skeleton_.num_joints();
  if (int(pose.local.size()) != J) {
    throw Error("humanoid binding: pose has " + std::to_string(pose.local.size()) +
                " joint rotations, the skeleton '" + skeleton_.name + "' has " + std::to_string(J));
  }
  mjtNum* q0 = d->qpos + qpos_adr_[0];
  for (int i = 0; i < 3; ++i) q0[i] = pose.root_translation[i];
  const Quatd r = quat_normalized(pose.local[0]);
  for (int i = 0; i < 4; ++i) q0[3 + i] = r[i];
  for (int j = 1; j < J; ++j) {
    if (qpos_adr_[j] < 0) continue;
    const Quatd q = quat_normalized(pose.local[j]);
    for (int i = 0; i < 4; ++i) d->qpos[qpos_adr_[j] + i] = q[i];
  }
}

Pose HumanoidBinding::clip_pose(const Clip& clip, int frame) const {
  if (clip.num_joints() != skeleton_.num_joints()) {
    throw Error(clip.source + ": clip has " + std::to_string(clip.num_joints()) +
                " joints, the humanoid's skeleton has " + std::to_string(skeleton_.num_joints()));
  }
  if (clip.num_frames() == 0) throw Error(clip.source + ": clip has no frames");
  const int f = std::clamp(frame, 0, clip.num_frames() - 1);
  Pose p;
  p.root_translation = clip.root_translation[size_t(f)];
  p.local.assign(clip.rotations.begin() + size_t(f) * clip.num_joints(),
                 clip.rotations.begin() + size_t(f + 1) * clip.num_joints());
  return p;
}

}  // namespace motron::render
