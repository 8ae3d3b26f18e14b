// A motion clip: a skeleton plus, per frame, the root's world transform and every joint's local
// rotation. SI units, Z-up world, quaternions (w, x, y, z).
//
// Joint 0 is the root. Its local rotation (rotations(f, 0)) IS the root's world orientation and
// root_translation(f) is the world position of joint 0; joint 0's skeleton offset is ignored.
#pragma once

#include <string>
#include <vector>

#include "motron/quat.h"
#include "motron/skeleton.h"

namespace motron {

struct Clip {
  Skeleton skeleton;
  double fps = 0.0;
  std::string source;                  // file it came from, for messages
  std::vector<Vec3d> root_translation; // [frames]
  std::vector<Quatd> rotations;        // [frames * joints], row-major by frame

  int num_frames() const { return static_cast<int>(root_translation.size()); }
  int num_joints() const { return skeleton.num_joints(); }
  double duration() const { return fps > 0 ? num_frames() / fps : 0.0; }

  Quatd& rotation(int frame, int joint) { return rotations[size_t(frame) * num_joints() + joint]; }
  const Quatd& rotation(int frame, int joint) const {
    return rotations[size_t(frame) * num_joints() + joint];
  }

  // Allocates storage for `frames` frames (identity rotations, zero translation).
  void resize(int frames);
  // Throws motron::Error if sizes disagree, fps <= 0, or any number is non-finite or a
  // quaternion is far from unit norm.
  void validate() const;
  // Flips quaternion signs so that consecutive frames of each joint lie in one hemisphere.
  void enforce_sign_continuity();
};

}  // namespace motron
