// Distances between points and MuJoCo geoms (sphere, capsule, cylinder, box, ellipsoid as its
// bounding sphere), used by the safety layer on forecast human points against the robot's
// planned geometry. MuJoCo 2.2.2 has no point-geom distance query of its own.
#pragma once

#include <mujoco/mujoco.h>

#include "motron/quat.h"

namespace motron::scenarios {

// Signed distance from `p` to the surface of geom g at its pose in d (negative inside).
// Cylinders are treated as capsules (conservative at the rims); planes are ignored (+inf).
double point_geom_distance(const mjModel* m, const mjData* d, int g, const Vec3d& p);

}  // namespace motron::scenarios
