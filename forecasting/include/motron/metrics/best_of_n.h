// Best-of-N mode selection (spec 5.5): keep the N most probable mixture components and, per test
// window and separately per metric, report the component whose time-averaged error is lowest.
#pragma once

#include <vector>

namespace motron {

// Indices of the n most probable modes by pi, most probable first; ties keep the lower index
// first. n larger than pi.size() returns all modes.
std::vector<int> top_modes(const std::vector<double>& pi, int n);

// Index of the candidate whose per-step errors have the lowest mean (the first on ties).
// candidates[c][t] is candidate c's error at step t; all candidates must have the same length.
int best_candidate(const std::vector<std::vector<double>>& candidates);

}  // namespace motron
