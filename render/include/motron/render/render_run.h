// The work behind `motron-sim render`, callable from other verbs (the demo renders a video):
// a clip replayed on its humanoid, with the forecast's modes as probability-weighted ghosts for
// each chosen horizon, rendered off-screen to PNG frames, an optional H.264 MP4 and a contact
// sheet.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace motron::render {

struct RenderArgs {
  std::string clip, checkpoint, out, video, humanoid, preset = "fast", camera = "tracking";
  std::string opacity = "sqrt";  // the second and third modes stay visible behind the first
  bool baseline = false, no_png = false;
  std::vector<double> horizons_ms = {500, 1000};
  int width = 640, height = 480, samples = 0, sheet_frames = 12;
  double from_ms = 0, to_ms = -1, fps = 25;
  uint64_t seed = 1;
  // Joints hidden over the whole history of every forecast (skeleton names), as evaluate
  // --occlude-joints hides them; the modes and samples drawn are the occluded forecast's.
  std::vector<std::string> occlude_joints;
  // How Motron takes them: "identity" (node dropout's input) or "last-seen" (evaluate's
  // --occluded-input).
  std::string occluded_input = "identity";
};

// Renders a clip with the chosen forecaster's modes as ghosts and prints a summary; throws
// motron::Error on bad input.
void run_render(const RenderArgs& a);

}  // namespace motron::render
