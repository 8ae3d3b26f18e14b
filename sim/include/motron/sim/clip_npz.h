// A clip and its visibility mask as a NumPy .npz (npz_io.h), for Python training code
// (`motron-sim augment --format npz`, `motron-sim convert IN OUT.npz`; docs/augmentation.md).
// Arrays, J joints, F frames, quaternions (w, x, y, z) Hamilton, SI units, Z-up world:
//
//   format_version    <i4  ()          1
//   skeleton          <U   ()          skeleton name ("bandai", "h36m", ...)
//   joint_names       <U   [J]         parents before children, joint 0 the root
//   parents           <i4  [J]         -1 for the root
//   offsets           <f8  [J, 3]      rest offset from the parent (m, parent frame)
//   is_static         |u1  [J]         1: kept for kinematics, never forecast
//   mirror            <i4  [J]         the joint on the other side (or itself)
//   fps               <f8  ()          frames per second
//   rotations         <f8  [F, J, 4]   local rotations; joint 0's is the root's world orientation
//   root_translation  <f8  [F, 3]      world position of joint 0 (m)
//   mask              |u1  [F, J]      1 visible, 0 occluded (all 1 for a clip without a mask)
//   has_mask          |u1  ()          1 if `mask` came from an occlusion model
//   source            <U   ()          the file the clip came from
#pragma once

#include <string>

#include "motron/clip.h"
#include "motron/sim/npz_io.h"
#include "motron/visibility_mask.h"

namespace motron::sim {

constexpr int kClipNpzVersion = 1;

// `mask` may be null (no mask: all visible, has_mask 0); otherwise it must be the clip's size.
NpzArchive clip_to_npz(const Clip& clip, const VisibilityMask* mask);
// Atomic (temporary file, then rename).
void save_clip_npz(const Clip& clip, const VisibilityMask* mask, const std::string& path);

// Back to a validated clip (and its mask, if `mask` is given; `has_mask` tells whether the file
// had one). Throws motron::Error "NAME: ..." for a missing array, a wrong dtype or shape, or
// a clip that does not validate.
Clip clip_from_npz(const NpzArchive& arrays, const std::string& name,
                   VisibilityMask* mask = nullptr, bool* has_mask = nullptr);
Clip load_clip_npz(const std::string& path, VisibilityMask* mask = nullptr,
                   bool* has_mask = nullptr);

}  // namespace motron::sim
