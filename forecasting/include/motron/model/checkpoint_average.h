// A weighted average of the parameters of several checkpoints of one model ("model soup",
// Wortsman et al. 2022; stochastic weight averaging, Izmailov et al. 2018). Points of one training
// trajectory (a model and its warm restarts) lie in one basin, and their average can generalise
// better than either: here it trades the restarts' better short horizons against the earlier
// model's better long ones (docs/h36m_short_horizons.md). `motron-sim export-model --average-with`.
#pragma once

#include <string>
#include <vector>

#include "motron/model/checkpoint.h"

namespace motron {

// sum_i weights[i] * parts[i].params, accumulated in double per element and rounded once to
// float. The configuration, skeleton and train section are the first part's; the result has no
// training state and records the largest iteration among the parts. Throws motron::Error naming
// the offending part (by `names[i]`) if the skeletons, the network shapes (model configuration
// fields that shape the network) or the parameter blocks differ, if the calibration arrays differ
// (a calibration fitted for one model does not hold for an average), or if the weights are not
// finite, non-negative and summing to 1 (to 1e-9), or their count is not the parts'.
Checkpoint average_checkpoints(const std::vector<Checkpoint>& parts,
                               const std::vector<double>& weights,
                               const std::vector<std::string>& names);

}  // namespace motron
