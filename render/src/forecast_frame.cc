#include "motron/render/forecast_frame.h"

#include <algorithm>
#include <cmath>

namespace motron::render {

double visible_opacity(double p, double p_min, double p_max, OpacityMapping mapping, double cap) {
  if (!(p > 0) || !(cap > 0)) return 0;
  double o = 0;
  switch (mapping) {
    case OpacityMapping::kRelativeToMax:
      o = p_max > 0 ? p / p_max : 0;
      break;
    case OpacityMapping::kAbsolute:
      o = p;
      break;
    case OpacityMapping::kSqrtRelativeToMax:
      o = p_max > 0 ? std::sqrt(p / p_max) : 0;
      break;
    case OpacityMapping::kSpecFigure:
      o = p_max > p_min ? (p - p_min) / (p_max - p_min) : 1.0;
      o = std::max(o, 0.15);
      break;
  }
  return std::clamp(o, 0.0, 1.0) * std::min(cap, 0.95);
}

double geom_alpha_for_opacity(double opacity) {
  const double o = std::clamp(opacity, 0.0, 0.95);
  return 1.0 - std::sqrt(1.0 - o);
}

std::array<float, 3> mode_colour(int k) {
  // Saturated hues that stay distinct from each other, from the grey floor and from the
  // replayed human's own colours; red is kept for occlusion markers.
  static const std::array<float, 3> palette[] = {
      {0.10f, 0.45f, 1.00f},  // blue
      {1.00f, 0.55f, 0.00f},  // orange
      {0.15f, 0.80f, 0.25f},  // green
      {0.65f, 0.30f, 0.95f},  // violet
      {0.00f, 0.80f, 0.85f},  // cyan
      {0.95f, 0.85f, 0.10f},  // yellow
      {0.95f, 0.35f, 0.70f},  // pink
      {0.55f, 0.35f, 0.15f},  // brown
      {0.50f, 0.65f, 0.20f},  // olive
      {0.30f, 0.30f, 0.60f},  // indigo
  };
  const int n = int(sizeof(palette) / sizeof(palette[0]));
  return palette[((k % n) + n) % n];
}

}  // namespace motron::render
