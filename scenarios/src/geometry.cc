#include "motron/scenarios/geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace motron::scenarios {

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
    case mjGEOM_CYLINDER: {
      const double z = std::clamp(l.z(), -size[1], size[1]);
      return (l - Vec3d(0, 0, z)).norm() - size[0];
    }
    case mjGEOM_BOX: {
      const Vec3d q = l.cwiseAbs() - Vec3d(size[0], size[1], size[2]);
      const double outside = q.cwiseMax(0.0).norm();
      const double inside = std::min(std::max(q.x(), std::max(q.y(), q.z())), 0.0);
      return outside + inside;
    }
    case mjGEOM_ELLIPSOID:
      return l.norm() - std::max(size[0], std::max(size[1], size[2]));
    default:
      return std::numeric_limits<double>::infinity();
  }
}

}  // namespace motron::scenarios
