// `motron-sim forecast` as a library function: runs Motron on the H frames of a clip that end at
// frame K (the present, at the model's rate) and writes the whole output distribution as JSON
// (spec 5.1): pi; per step, node and mode the mean quaternion (w, x, y, z) and the 3x3
// left-tangent covariance Sigma_t in the parent frame; the W-Mean per step and node; and, for
// position models, the root position mean and covariance per step and mode (metres, world
// frame). To `out`, or to standard output when `out` is empty.
#pragma once

#include <string>

namespace motron::sim {

struct ForecastOptions {
  std::string checkpoint, clip, out;
  int frame = -1;  // the present frame K at the model's rate
};

void run_forecast(const ForecastOptions& options);

}  // namespace motron::sim
