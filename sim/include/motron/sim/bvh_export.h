// BVH text of a clip, the inverse of import_bvh (mocap_import.h; docs/mocap_import.md), for
// `motron-sim augment --format bvh` and `motron-sim convert IN OUT.bvh`. Re-imported, the file
// gives back the clip: joint names, parents, offsets, frame rate, root translation and every
// local rotation (to the float precision assimp parses with, about 1e-7 relative).
//
// Conventions, those the importer reads: Y-up, centimetres; the root has the channels
// "Xposition Yposition Zposition Zrotation Xrotation Yrotation" (its world transform taken back
// from the Z-up world, y_up_to_z_up()), every other joint "Zrotation Xrotation Yrotation"
// (R = Rz Rx Ry, intrinsic, degrees) and its skeleton offset as OFFSET. Values are written with
// %.9g.
//
// What BVH cannot hold: a static joint without children is written as an End Site, which the
// importer names "EndSite_<parent>" (as Bandai's end sites are named) and drops if its offset is
// zero; any other static joint becomes a JOINT with rotation channels and comes back dynamic.
// Joints are written depth first, children in joint order, so a skeleton whose order is not
// depth first comes back reordered. A skeleton named "bandai" is written under a "joint_Root"
// joint (identity, zero offset) as Bandai's own files are, which the importer folds into the
// root and recognises as "bandai"; any other comes back named "bvh". A root whose single chain
// of children branches further down would be folded away by the importer, so it is refused, as
// are joint names with white space or braces and two JOINTs of one name (assimp matches channels
// by name).
#pragma once

#include <string>

#include "motron/clip.h"

namespace motron::sim {

std::string format_bvh(const Clip& clip);
// Atomic (temporary file, then rename). Throws motron::Error naming `path`.
void save_bvh(const Clip& clip, const std::string& path);

// R = Rz(z) Rx(x) Ry(y) of `q`, angles in radians (x in [-pi/2, pi/2]). Exposed for tests.
Vec3d quat_to_euler_zxy(const Quatd& q);

}  // namespace motron::sim
