// The rendered video of a scenario run: one frame per control step with the robot, the real
// human, the forecast ghosts (one per mode, opacity by probability, at render.horizons_ms
// ahead), sampled poses in their mode's colour, and the occluded joints marked red. Written to
// video.mp4 (H.264 through ffmpeg, renamed into place when complete) and contact_sheet.png.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "motron/eval/forecaster.h"
#include "motron/render/image.h"
#include "motron/scenarios/observation.h"
#include "motron/scenarios/scenario.h"
#include "motron/scenarios/scene.h"

namespace motron::scenarios {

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

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace motron::scenarios
