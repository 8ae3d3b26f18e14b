// Distances between points and MuJoCo geoms, used by the safety layer on forecast human points
// against the robot's planned geometry. MuJoCo 2.2.2 has no point-geom distance query of its own.
//
// Every value is the exact signed distance or a lower bound on it, never more: a safety rule
// that reads a lower bound sees the robot at most as far as it is, so it never understates risk.
//   sphere, capsule, box: exact.
//   cylinder: distance to the capsule of the same radius and half-length (the capsule contains
//     the cylinder, so this is a lower bound; it differs only near the rims).
//   ellipsoid: distance to the bounding sphere of radius max(size) (a lower bound).
//   mesh: distance to the axis-aligned box of the mesh's vertices in the geom's frame. MuJoCo
//     collides a mesh as its convex hull, which lies inside that box, so this is a lower bound
//     (exact for box-shaped meshes, up to the diagonal gap near the box's edges otherwise).
//   plane, height field, anything else: refused (motron::Error naming the geom), because
//     +inf would make the geom invisible to both safety rules.
#pragma once

#include <mujoco/mujoco.h>

#include "motron/quat.h"

namespace motron::scenarios {

// Signed distance from `p` (world, m) to the surface of geom g at its pose in d (negative
// inside), or a lower bound on it (see above). Throws motron::Error for an unsupported type.
double point_geom_distance(const mjModel* m, const mjData* d, int g, const Vec3d& p);

// The mesh geom's vertex bounding box in its own frame: lo and hi corners (m). MuJoCo 2.2.2
// stores mesh_vert relative to the frame of the geoms that use the mesh: the compiler moves the
// vertices to the mesh's centroid and principal axes and folds that transform into geom_pos /
// geom_quat. Throws motron::Error if g is not a mesh geom with vertices.
void mesh_geom_box(const mjModel* m, int g, Vec3d* lo, Vec3d* hi);

}  // namespace motron::scenarios
