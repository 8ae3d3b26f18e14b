// Maps a skeleton pose onto the joints of a humanoid in a MuJoCo model, so that the renderer
// can place the replayed human and every ghost with plain mj_kinematics.
//
// The model follows the MJCF humanoid generator's layout (sim/mjcf_humanoid.h): one body per
// skeleton joint named by humanoid_layout(skeleton, prefix), body frame = the joint's frame at
// rest, a free joint on the root and ball joints on the joints that move something. Then the
// free joint's qpos is (root translation, root orientation) and each ball joint's qpos is the
// local rotation, and MuJoCo's kinematics equals the skeleton's forward kinematics.
#pragma once

#include <mujoco/mujoco.h>

#include <string>
#include <vector>

#include "motron/clip.h"
#include "motron/render/forecast_frame.h"
#include "motron/skeleton.h"

namespace motron::render {

class HumanoidBinding {
 public:
  // Throws motron::Error naming the first missing or mistyped body or joint.
  HumanoidBinding(const mjModel* m, const Skeleton& skeleton, const std::string& body_prefix = "");

  const Skeleton& skeleton() const { return skeleton_; }
  // Writes the pose into d->qpos (other joints untouched). Throws if the joint count differs.
  void apply(const Pose& pose, mjData* d) const;
  Pose clip_pose(const Clip& clip, int frame) const;  // frame clamped to the clip

  int root_body() const { return body_[0]; }
  int body_of_joint(int joint) const { return body_[size_t(joint)]; }
  // True for the root body and all its descendants (the geoms drawn for a ghost).
  bool is_human_body(int body) const { return body >= 0 && is_human_[size_t(body)]; }

 private:
  Skeleton skeleton_;
  std::vector<int> body_;       // per skeleton joint: MuJoCo body id
  std::vector<int> qpos_adr_;   // per skeleton joint: qpos address of its free/ball joint or -1
  std::vector<bool> is_human_;  // per MuJoCo body
};

}  // namespace motron::render
