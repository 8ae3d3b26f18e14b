// The tables `motron-sim evaluate` prints: one per metric, a row per method and action, a column
// per reported horizon. Private to evaluation_run.cc.
#pragma once

#include <cstddef>
#include <vector>

#include "motron/metrics/metric_table.h"

namespace motron::sim {

// The reported horizons of spec 8 (80 ... 1000 ms), as steps at the model's rate.
std::vector<int> table_steps(double fps, int horizon);

// Prints every metric of `table` at `steps` to standard output.
void print_tables(const MetricTable& table, double fps, const std::vector<int>& steps,
                  MetricTable::Average avg, size_t windows);

}  // namespace motron::sim
