// The work behind `motron-sim render`, callable from other verbs (the demo renders a video).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace motron::cli {

struct RenderArgs {
  std::string clip, checkpoint, out, video, humanoid, preset = "fast", camera = "tracking";
  std::string opacity = "sqrt";  // the second and third modes stay visible behind the first
  bool baseline = false, no_png = false;
  std::vector<double> horizons_ms = {500, 1000};
  int width = 640, height = 480, samples = 0, sheet_frames = 12;
  double from_ms = 0, to_ms = -1, fps = 25;
  uint64_t seed = 1;
};

// Renders a clip with the chosen forecaster's modes as ghosts; throws motron::Error on bad input.
void run_render(const RenderArgs& a);

}  // namespace motron::cli
