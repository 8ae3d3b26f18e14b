// The interaction camera (render.camera: interaction): a free camera that keeps the human and the
// robot in view together, as close as the field of view allows.
//
// Each frame the renderer passes the points to keep in view (the human's root and the robot's
// base and tool). The camera looks at the centre of their horizontal bounding box, at the
// spec's lookat height, from the spec's azimuth and elevation. Each point stands for a column
// from the floor to `height_m` widened by `margin_m` (the bodies around the points); the distance
// is the smallest at which every column's corners project inside the image (the camera's own
// frame: a point nearer the camera needs more room, which a flat bounding box ignores), clamped
// to [min_distance, max_distance]. Target and distance are smoothed over time (first-order lag),
// so that the camera glides instead of jittering with every step.
#pragma once

#include <vector>

#include "motron/quat.h"

namespace motron::render {

struct InteractionFraming {
  double fovy_deg = 45;        // the model's vertical field of view (MuJoCo's default)
  double aspect = 4.0 / 3;     // image width / height
  double margin_m = 0.5;       // room around each point for the body itself (metres)
  double height_m = 1.9;       // each point's column reaches from the floor to this height
  double min_distance = 2.5;   // metres
  double max_distance = 12.0;  // metres
  double smoothing_s = 0.3;    // time constant of the lag; 0 = none
};

struct InteractionView {
  Vec3d lookat = Vec3d::Zero();
  double distance = 0;
};

// The unsmoothed view of `points` (at least one; their x and y), looking at height `lookat_z`
// from `azimuth_deg` / `elevation_deg` (MuJoCo's free-camera convention: the camera looks along
// (cos e cos a, cos e sin a, sin e)).
InteractionView interaction_view(const std::vector<Vec3d>& points, double lookat_z,
                                 double azimuth_deg, double elevation_deg,
                                 const InteractionFraming& framing);

// First-order lag of the view: the first call, a time that goes backwards (a new run) or a gap
// longer than a second (a cut) takes the target as it is.
class InteractionSmoother {
 public:
  explicit InteractionSmoother(double time_constant_s) : tau_(time_constant_s) {}
  InteractionView update(const InteractionView& target, double time_s);

 private:
  double tau_;
  bool started_ = false;
  double last_time_ = 0;
  InteractionView view_;
};

}  // namespace motron::render
