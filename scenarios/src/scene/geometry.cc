#include "motron/scenarios/scene/geometry.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "motron/error.h"

namespace motron::scenarios {

namespace {

std::string geom_label(const mjModel* m, int g) {
  const char* n = mj_id2name(m, mjOBJ_GEOM, g);
  return n ? "'" + std::string(n) + "'" : "#" + std::to_string(g) + " (unnamed)";
}

// Signed distance from l to the box [lo, hi] (all in the same frame): exact, negative inside.
double box_distance(const Vec3d& l, const Vec3d& lo, const Vec3d& hi) {
  const Vec3d centre = (lo + hi) / 2, half = (hi - lo) / 2;
  const Vec3d q = (l - centre).cwiseAbs() - half;
  const double outside = q.cwiseMax(0.0).norm();
  const double inside = std::min(q.maxCoeff(), 0.0);
  return outside + inside;
}

}  // namespace

void mesh_geom_box(const mjModel* m, int g, Vec3d* lo, Vec3d* hi) {
  const int mesh = m->geom_dataid[g];
  if (m->geom_type[g] != mjGEOM_MESH || mesh < 0 || m->mesh_vertnum[mesh] <= 0)
    throw Error("geom " + geom_label(m, g) + " is not a mesh geom with vertices");
  const float* v = m->mesh_vert + 3 * m->mesh_vertadr[mesh];
  *lo = Vec3d(v[0], v[1], v[2]);
  *hi = *lo;
  for (int i = 1; i < m->mesh_vertnum[mesh]; ++i) {
    const Vec3d p(v[3 * i], v[3 * i + 1], v[3 * i + 2]);
    *lo = lo->cwiseMin(p);
    *hi = hi->cwiseMax(p);
  }
}

double point_geom_distance(const mjModel* m, const mjData* d, int g, const Vec3d& p) {
  const Vec3d c(d->geom_xpos[3 * g], d->geom_xpos[3 * g + 1], d->geom_xpos[3 * g + 2]);
  const mjtNum* R = d->geom_xmat + 9 * g;  // row-major, columns are the geom's axes
  const mjtNum* size = m->geom_size + 3 * g;
  const Vec3d r = p - c;
  // The point in the geom's frame.
  const Vec3d l(R[0] * r.x() + R[3] * r.y() + R[6] * r.z(),
                R[1] * r.x() + R[4] * r.y() + R[7] * r.z(),
                R[2] * r.x() + R[5] * r.y() + R[8] * r.z());
  switch (m->geom_type[g]) {
    case mjGEOM_SPHERE:
      return l.norm() - size[0];
    case mjGEOM_CAPSULE:
    case mjGEOM_CYLINDER: {  // a cylinder as its enclosing capsule: a lower bound
      const double z = std::clamp(l.z(), -size[1], size[1]);
      return (l - Vec3d(0, 0, z)).norm() - size[0];
    }
    case mjGEOM_BOX: {
      const Vec3d half(size[0], size[1], size[2]);
      return box_distance(l, -half, half);
    }
    case mjGEOM_ELLIPSOID:  // the bounding sphere: a lower bound
      return l.norm() - std::max(size[0], std::max(size[1], size[2]));
    case mjGEOM_MESH: {  // the vertex box, which contains the convex hull: a lower bound
      Vec3d lo, hi;
      mesh_geom_box(m, g, &lo, &hi);
      return box_distance(l, lo, hi);
    }
    default:
      throw Error("geom " + geom_label(m, g) + ": type " + std::to_string(m->geom_type[g]) +
                  " has no point distance (robot collision geoms must be sphere, capsule, "
                  "cylinder, box, ellipsoid or mesh)");
  }
}

}  // namespace motron::scenarios
