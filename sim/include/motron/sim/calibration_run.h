// `motron-sim calibrate` as a library function: fits the per-step noise factors of the samples
// (eval/calibration.h, docs/calibration.md) on the windows of a protocol, prints the coverage
// before and after per step, and writes an inference-only export with them (model arrays
// rotation_noise_scale / position_noise_scale). Every user of the export then samples with them:
// evaluate, forecast, the scenarios' safety layer.
#pragma once

#include <string>

namespace motron::sim {

struct CalibrationRunOptions {
  std::string checkpoint, data, protocol, out;
  int samples = 100;
  unsigned long long seed = 1;
  double level = 0.9;
};

void run_calibration(const CalibrationRunOptions& options);

}  // namespace motron::sim
