#include "motron/clip.h"

#include <cmath>

#include "motron/error.h"
#include "motron/kinematics.h"

namespace motron {

void Clip::resize(int frames) {
  root_translation.assign(frames, Vec3d::Zero());
  rotations.assign(size_t(frames) * num_joints(), quat_identity<double>());
}

void Clip::validate() const {
  const std::string who = source.empty() ? std::string("clip") : source;
  skeleton.validate();
  if (!(fps > 0.0) || !std::isfinite(fps)) throw Error(who + ": frame rate must be positive");
  if (rotations.size() != root_translation.size() * size_t(num_joints()))
    throw Error(who + ": rotation array does not match frames x joints");
  for (int f = 0; f < num_frames(); ++f) {
    if (!root_translation[f].allFinite())
      throw Error(who + ": frame " + std::to_string(f) + ": non-finite root translation");
    for (int j = 0; j < num_joints(); ++j) {
      const Quatd& q = rotation(f, j);
      if (!q.allFinite())
        throw Error(who + ": frame " + std::to_string(f) + ", joint '" + skeleton.joints[j] +
                    "': non-finite rotation");
      if (std::abs(q.norm() - 1.0) > 1e-6)
        throw Error(who + ": frame " + std::to_string(f) + ", joint '" + skeleton.joints[j] +
                    "': rotation is not a unit quaternion");
    }
  }
}

void Clip::enforce_sign_continuity() {
  for (int f = 1; f < num_frames(); ++f)
    for (int j = 0; j < num_joints(); ++j)
      if (rotation(f, j).dot(rotation(f - 1, j)) < 0.0) rotation(f, j) = -rotation(f, j);
}

std::vector<Vec3d> clip_frame_positions(const Clip& clip, int frame) {
  const int J = clip.num_joints();
  std::vector<Vec3d> pos(J);
  std::vector<Quatd> rot(J);
  forward_kinematics<double>(clip.skeleton, &clip.rotations[size_t(frame) * J],
                             clip.root_translation[frame], true, pos.data(), rot.data());
  return pos;
}

}  // namespace motron
