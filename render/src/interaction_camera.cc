#include "motron/render/interaction_camera.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "motron/error.h"

namespace motron::render {

InteractionView interaction_view(const std::vector<Vec3d>& points, double lookat_z,
                                 double azimuth_deg, double elevation_deg,
                                 const InteractionFraming& f) {
  if (points.empty()) throw Error("interaction camera: no points to frame");
  Vec3d lo = points.front(), hi = points.front();
  for (const Vec3d& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  InteractionView v;
  v.lookat = Vec3d(0.5 * (lo.x() + hi.x()), 0.5 * (lo.y() + hi.y()), lookat_z);
  // The camera's axes as mjv_updateCamera makes them.
  const double a = azimuth_deg * M_PI / 180, e = elevation_deg * M_PI / 180;
  const Vec3d fwd(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e));
  const Vec3d up(-std::sin(e) * std::cos(a), -std::sin(e) * std::sin(a), std::cos(e));
  const Vec3d right = fwd.cross(up);
  const double tan_y = std::tan(0.5 * f.fovy_deg * M_PI / 180), tan_x = tan_y * f.aspect;
  // A corner c at depth D + c.fwd is inside the image when |c.right| <= tan_x * depth and
  // |c.up| <= tan_y * depth: the smallest D for each corner, the largest over all corners.
  double need = 0;
  for (const Vec3d& p : points)
    for (double z : {0.0, f.height_m})
      for (double dx : {-f.margin_m, f.margin_m})
        for (double dy : {-f.margin_m, f.margin_m}) {
          const Vec3d c = Vec3d(p.x() + dx, p.y() + dy, z) - v.lookat;
          const double depth_off = c.dot(fwd);
          need = std::max(need, std::abs(c.dot(right)) / tan_x - depth_off);
          need = std::max(need, std::abs(c.dot(up)) / tan_y - depth_off);
        }
  v.distance = std::clamp(need, f.min_distance, f.max_distance);
  return v;
}

InteractionView InteractionSmoother::update(const InteractionView& target, double t) {
  const double dt = t - last_time_;
  if (!started_ || dt < 0 || dt > 1.0 || tau_ <= 0) {
    view_ = target;
  } else {
    // Exact for a constant target over the step, so the lag does not depend on the frame rate.
    const double a = 1 - std::exp(-dt / tau_);
    view_.lookat += a * (target.lookat - view_.lookat);
    view_.distance += a * (target.distance - view_.distance);
  }
  started_ = true;
  last_time_ = t;
  return view_;
}

}  // namespace motron::render
