// `motron-sim export-model`: an inference-only copy of a checkpoint (configuration, skeleton and
// parameters; no optimiser or data-order state, about 3/4 of a training file), optionally the
// weighted average of several checkpoints of one model (checkpoint_average.h).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace motron {

struct ModelExportResult {
  int64_t parameters = 0;
  int64_t iteration = -1;  // the export's (the largest of an average's parts); -1 unknown
  size_t parts = 1;        // checkpoints averaged
};

// Reads `in` (and `average_with`), writes `out` atomically. `weights`: one per checkpoint (`in`
// first), empty = equal. Throws motron::Error naming the file at fault.
ModelExportResult export_model(const std::string& in, const std::string& out,
                               const std::vector<std::string>& average_with = {},
                               const std::vector<double>& weights = {});

}  // namespace motron
