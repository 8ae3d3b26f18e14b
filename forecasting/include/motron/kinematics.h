// Forward kinematics from local rotations (spec 7.3).
#pragma once

#include <vector>

#include "motron/clip.h"
#include "motron/quat.h"
#include "motron/skeleton.h"

namespace motron {

// Joint world positions and orientations for one pose. `local` holds one quaternion per joint;
// joint 0's entry is the root orientation. If `root_rotation` is false the root orientation is
// taken as the identity and the root sits at `root_translation` (spec 7.3 ignores the root).
template <typename S>
void forward_kinematics(const Skeleton& skel, const Quat<S>* local, const Vec3<S>& root_translation,
                        bool root_rotation, Vec3<S>* world_pos, Quat<S>* world_rot) {
  const int J = skel.num_joints();
  for (int j = 0; j < J; ++j) {
    const int p = skel.parents[j];
    if (p < 0) {
      world_rot[j] = root_rotation ? local[j] : quat_identity<S>();
      world_pos[j] = root_translation;
    } else {
      world_rot[j] = quat_mul(world_rot[p], local[j]);
      world_pos[j] = world_pos[p] + quat_rotate(world_rot[p], Vec3<S>(skel.offsets[j].cast<S>()));
    }
  }
}

// World joint positions of one clip frame, root transform included.
std::vector<Vec3d> clip_frame_positions(const Clip& clip, int frame);

}  // namespace motron
