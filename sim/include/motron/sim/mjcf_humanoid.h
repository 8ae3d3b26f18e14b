// MJCF generation: a MuJoCo humanoid built from a motron::Skeleton.
//
// One body per skeleton joint, body frame = the joint's own frame, positioned at the joint's rest
// offset with identity rest orientation. The root has a free joint, every non-root joint whose
// rotation moves something (a descendant at non-zero offset) a ball joint, so that setting
// qpos from a clip frame reproduces the skeleton's forward kinematics exactly (see replay.h);
// dynamic joints get a ball joint even when they move nothing (a leaf), so that the orientation
// of every forecast joint is replayed too.
// Geometry: density-based capsules from each joint to its children, a sphere for the head and a
// small sphere on bodies that have a joint but no capsule (MuJoCo rejects massless moving
// bodies). Output is deterministic (fixed number formatting), so a regenerated file compares
// byte-equal with a committed one.
#pragma once

#include <string>
#include <vector>

#include "motron/skeleton.h"

namespace motron::sim {

struct HumanoidOptions {
  // Prepended to every body, joint, site and geom name, so that several humanoids can share a
  // scene (e.g. "h1/"). The <mujoco model> name is the skeleton name when `model_name` is empty.
  std::string prefix;
  std::string model_name;
  double density = 1000.0;  // kg/m^3, about that of the human body
  // Add a floor plane, a light, a skybox and <visual> settings for 1280x720 off-screen rendering.
  // Without it the document holds only the humanoid (for merging into a larger scene).
  bool scene = true;
};

// What the generator decided per skeleton joint; used by the replay binding and the tests.
struct HumanoidLayout {
  std::vector<std::string> names;  // MJCF name of the body, site and joint of each skeleton joint
  std::vector<bool> has_joint;     // free joint for the root, ball joint for moving/dynamic ones
};

// Unique, deterministic MJCF names: prefix + joint name, with "_<index>" appended to every joint
// whose name occurs more than once (H3.6M's end joints are all called "Site": "Site_5", ...).
HumanoidLayout humanoid_layout(const Skeleton& skeleton, const std::string& prefix = "");

// The MJCF document as a string. Throws motron::Error if the skeleton is invalid.
std::string humanoid_mjcf(const Skeleton& skeleton, const HumanoidOptions& options = {});

// Writes humanoid_mjcf() to `path` atomically (temporary file in the same folder, then rename).
void write_humanoid_mjcf(const Skeleton& skeleton, const std::string& path,
                         const HumanoidOptions& options = {});

}  // namespace motron::sim
