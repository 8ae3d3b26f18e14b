// MJCF text shared by the scene composers (scene.cc: scenario scenes; augment_mask.cc: the
// line-of-sight scenes of `augment`): numbers with 10 significant digits, and the obstacle
// bodies, so an obstacle is the same geometry whichever of them places it.
#pragma once

#include <tinyxml2.h>

#include <string>
#include <vector>

#include "motron/quat.h"
#include "motron/scenarios/scenario/scenario.h"

namespace motron::scenarios {

std::string mjcf_number(double v);
std::string mjcf_vec(const Vec3d& v);
std::string mjcf_yaw_quat(double yaw);  // rotation by `yaw` about world Z, w x y z

// Appends each obstacle to `worldbody` as a static body "obstacle/NAME" with one geom of its
// shape: collides with the robot (contype/conaffinity 1), blocks rays, drawn in geom group 1.
void append_obstacles(tinyxml2::XMLDocument* doc, tinyxml2::XMLElement* worldbody,
                      const std::vector<ObstacleSpec>& obstacles);

}  // namespace motron::scenarios
