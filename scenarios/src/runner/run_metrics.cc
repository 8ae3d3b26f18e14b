#include "motron/scenarios/runner/run_metrics.h"
#include "motron/io/number_text.h"

#include <cmath>
#include <cstdio>

namespace motron::scenarios {

void MetricAccumulator::add(const std::string& metric, int horizon_ms, const std::string& group,
                            double value) {
  if (!std::isfinite(value)) return;
  auto& a = acc_[{metric, horizon_ms, group}];
  a.first += value;
  a.second += 1;
}

void MetricAccumulator::set(const std::string& metric, int horizon_ms, const std::string& group,
                            double value) {
  acc_[{metric, horizon_ms, group}] = {value, 1};
}

std::vector<MetricAccumulator::Row> MetricAccumulator::rows() const {
  std::vector<Row> out;
  for (const auto& [key, v] : acc_)
    out.push_back({std::get<0>(key), std::get<1>(key), std::get<2>(key),
                   v.second > 0 ? v.first / double(v.second) : NAN, v.second});
  return out;
}

double MetricAccumulator::value(const std::string& metric, int horizon_ms,
                                const std::string& group) const {
  auto it = acc_.find({metric, horizon_ms, group});
  if (it == acc_.end() || it->second.second == 0) return NAN;
  return it->second.first / double(it->second.second);
}

std::string format_value(double v) {
  return format_g(v, 9);
}

}  // namespace motron::scenarios
