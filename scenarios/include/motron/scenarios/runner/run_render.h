// The rendered video of a scenario run: one frame per control step with the robot, the real
// human, the forecast ghosts (one per mode, opacity by probability, at render.horizons_ms
// ahead), sampled poses in their mode's colour, the occluded joints marked red, the active
// human–robot contacts (a large sphere at the contact point: red robot-caused, amber
// human-caused) and, for line-of-sight sensors, the sensor, its field-of-view cone and its ray
// to every joint (green seen, red blocked). Written to video.mp4 (H.264 through ffmpeg, renamed
// into place when complete) and contact_sheet.png.
//
// render.camera: interaction keeps the human's root and the robot's base and tool in view
// together (render/interaction_camera.h); fixed and tracking are the renderer's.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "motron/eval/forecaster.h"
#include "motron/render/forecast_frame.h"
#include "motron/render/image.h"
#include "motron/render/renderer.h"
#include "motron/scenarios/scene/contacts.h"
#include "motron/scenarios/occlusion/observation.h"
#include "motron/scenarios/occlusion/occlusion.h"
#include "motron/scenarios/scenario/scenario.h"
#include "motron/scenarios/scene/scene.h"

namespace motron::scenarios {

// A human–robot pair penetrating in `d` (dist < 0 in its contact list, as the runner's contact
// log reads it): where, and who caused it (ContactLog::approach_speed against
// `robot_caused_speed`, as in contacts.h).
struct ActiveContact {
  Vec3d position = Vec3d::Zero();
  ContactClass cls = ContactClass::kHumanCaused;  // of this step alone
  std::string region;                             // the human body's name (contact log style)
  double approach_speed = 0;                      // m/s
};
std::vector<ActiveContact> active_contacts(const Scene& scene, const mjData* d,
                                           double robot_caused_speed);
// The marker drawn for a contact: a sphere larger than the occlusion markers, red when
// robot-caused, amber when human-caused.
render::Marker contact_marker(const ActiveContact& c);

// What one line-of-sight sensor shows in a frame: itself (a blue sphere), its field-of-view cone
// (8 edges, as long as the distance to the human's root, within its range) and a ray to every
// dynamic joint, green when the sensor sees the joint now and red when not. `joint_world` are
// the joints' true positions (the scene's human bodies).
void add_sensor_drawing(const LineOfSightParams& p, const Skeleton& skeleton, const Scene& scene,
                        const mjData* d, const std::vector<Vec3d>& joint_world,
                        render::ForecastFrame* frame);

// The renderer's camera for render.camera (fixed, tracking, interaction) in scene `scene`.
render::CameraSpec run_camera(const RenderSpec& spec, const Scene& scene);

class RunRenderer {
 public:
  RunRenderer(const Scenario& s, const Scene& scene, const Skeleton& skeleton,
              const std::string& out_dir, double model_fps, const std::string& label);
  ~RunRenderer();
  // One frame: the scene as in `d`, the forecast (may be null) whose present is
  // `present_time_s`, the observation's occluded joints, and a status line.
  void frame(double t, int step, mjData* d, const Forecast* forecast, double present_time_s,
             const Observation& obs, const std::string& status);
  // Finishes the video and writes the contact sheet.
  void close();
  // The renderer (its camera, projection) after the last frame; for tests.
  const render::ForecastRenderer& renderer() const;
  const render::Image& last_image() const;

 private:
  // Contacts, sensors: what the scene shows besides the bodies.
  void add_scene_drawing(const mjData* d, render::ForecastFrame* frame);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace motron::scenarios
