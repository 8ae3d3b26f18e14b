// Kinematic replay: drive a MuJoCo humanoid (mjcf_humanoid.h, or any model with the same names)
// from a clip by writing qpos and running mj_forward. No dynamics.
//
// The binding is read-only on the model, and all per-query state lives in the caller's mjData,
// so one binding can serve several threads, each with its own mjData.
#pragma once

#include <mujoco/mujoco.h>

#include <string>
#include <vector>

#include "motron/clip.h"
#include "motron/skeleton.h"

namespace motron::sim {

class HumanoidReplay {
 public:
  // Binds `model` (not owned; must outlive this object) to `skeleton`, with the MJCF names of
  // humanoid_layout(skeleton, prefix). Every skeleton joint needs a body of its name (child of
  // its parent's body); the root a free joint and every joint that humanoid_layout gives one a
  // ball joint (those that move a descendant, and the dynamic ones). Throws motron::Error naming
  // the first missing or mistyped element.
  HumanoidReplay(const mjModel* model, const Skeleton& skeleton, const std::string& prefix = "");

  // Writes frame `frame` of `clip` into d->qpos: root translation and orientation into the free
  // joint, local rotations into the ball joints (MuJoCo quaternions are w-first too). The clip's
  // skeleton must have the bound skeleton's joint count. Does not run mj_forward.
  void set_qpos(const Clip& clip, int frame, mjData* d) const;
  // set_qpos, then mj_forward: d->xpos / d->site_xpos then hold the world joint positions.
  void apply(const Clip& clip, int frame, mjData* d) const;

  // World position of skeleton joint j after apply() (the body origin).
  Vec3d joint_position(const mjData* d, int joint) const;
  // Largest distance between a world joint position in d and the given positions (one per
  // skeleton joint).
  double max_deviation(const mjData* d, const std::vector<Vec3d>& positions) const;

  // Largest difference between the model's body offsets and the skeleton's rest offsets (metres);
  // a model generated from this skeleton gives ~1e-9. A non-identity body orientation counts as
  // a mismatch of 1.
  double offset_mismatch() const;

  const mjModel* model() const { return model_; }
  int num_joints() const { return static_cast<int>(body_.size()); }
  int body_id(int joint) const { return body_[joint]; }
  int site_id(int joint) const { return site_[joint]; }       // -1 if the model has no such site
  int qpos_address(int joint) const { return qpos_[joint]; }  // -1 if the joint has no DOF

 private:
  const mjModel* model_;
  std::vector<Vec3d> offsets_;
  std::vector<int> body_, site_, qpos_;
};

// Result of replaying a whole clip.
struct ReplayStats {
  int frames = 0;
  double max_deviation = 0.0;  // metres: MuJoCo's joint positions vs the skeleton's own FK
  double seconds = 0.0;        // wall time spent in set_qpos + mj_forward (FK check excluded)
  double seconds_per_frame() const { return frames > 0 ? seconds / frames : 0.0; }
  // Clip time replayed per wall-clock second.
  double real_time_factor(double fps) const {
    return seconds > 0 && fps > 0 ? frames / fps / seconds : 0.0;
  }
};

// Applies every frame of `clip` in order and compares each with clip_frame_positions().
ReplayStats replay_clip(const HumanoidReplay& replay, const Clip& clip, mjData* d);

}  // namespace motron::sim
