// A kinematic tree: joint names, parents, rest offsets (metres, Z-up world), mirror pairs,
// node types for the typed-graph forecaster, and which joints are static (kept for kinematics,
// never given to the forecaster).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "motron/quat.h"

namespace motron {

struct Skeleton {
  std::string name;                  // e.g. "h36m", "bandai"
  std::vector<std::string> joints;   // joint names, parents before children
  std::vector<int> parents;          // -1 for the root (joint 0)
  std::vector<Vec3d> offsets;        // rest offset from the parent, metres, in the parent frame
  std::vector<bool> is_static;       // static joints are not forecast
  std::vector<int> mirror;           // mirror[j] = the joint on the other side (or j itself)

  int num_joints() const { return static_cast<int>(joints.size()); }
  int index_of(const std::string& joint_name) const;  // -1 if absent

  // Dynamic joints (the forecaster's graph nodes), in joint order.
  std::vector<int> dynamic_joints() const;
  // Type id of each dynamic joint: ids assigned in order of first appearance of the joint name
  // with its side marker removed (spec 2.1), so mirror joints share weights.
  std::vector<int> node_types() const;
  int num_node_types() const;
  // Names of the types, indexed by type id.
  std::vector<std::string> node_type_names() const;

  // Throws motron::Error if the arrays disagree in size, a parent follows its child, or a mirror
  // map is not an involution.
  void validate() const;

  // A stable 64-bit digest of names, parents, static flags and (rounded) offsets, stored in
  // checkpoints so that a model is never run on a skeleton it was not trained for.
  uint64_t signature() const;

  // Fills `mirror` from the joint names (Left/Right prefixes, _L/_R and .L/.R suffixes, and
  // similar); joints without a counterpart map to themselves.
  void infer_mirror_from_names();
};

// Removes the side marker from a joint name: "LeftArm" -> "Arm", "Shoulder_L" -> "Shoulder",
// "l_hip" -> "hip". Returns the name unchanged if it carries no side marker.
std::string strip_side(const std::string& joint_name);
// +1 for a left-side name, -1 for right, 0 for neither.
int side_of(const std::string& joint_name);

// The Human3.6M 32-joint skeleton of spec section 7.1, offsets in metres.
//
// Frame convention used throughout the project: offsets and local joint rotations stay in the
// skeleton's own joint frames (so that Euler-angle metrics match the published protocol), and
// only the root's world transform (Clip::root_rotation / root_translation) is expressed in the
// Z-up world. Importers fold the source's axis change into that root transform.
// `dynamic_root` makes joint 0 a forecast node (the simulator's models, spec 13.9).
Skeleton h36m_skeleton(bool dynamic_root = false);

// The proper rotation taking a Y-up source frame (H3.6M, BVH) to the Z-up world:
// +90 degrees about x, so (x, y, z) -> (x, -z, y).
Mat3d y_up_to_z_up();

}  // namespace motron
