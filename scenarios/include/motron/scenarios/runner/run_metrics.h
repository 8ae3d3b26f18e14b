// What a scenario run measures, accumulated step by step and written as tidy rows
// (run, metric, horizon_ms, joint_group, value): forecast error against the true future per
// horizon for all, visible and occluded joints, NLL of the truth, predicted uncertainty, and the
// safety and task figures. Everything here is deterministic for a given seed; wall-clock
// figures live in RunTimings.
#pragma once

#include <map>
#include <string>
#include <tuple>
#include <vector>

namespace motron::scenarios {

class MetricAccumulator {
 public:
  // Adds one value to the mean of (metric, horizon_ms, group). horizon_ms < 0: no horizon.
  void add(const std::string& metric, int horizon_ms, const std::string& group, double value);
  // Sets a single value (overwrites).
  void set(const std::string& metric, int horizon_ms, const std::string& group, double value);

  struct Row {
    std::string metric;
    int horizon_ms;
    std::string group;
    double value;
    long count;
  };
  std::vector<Row> rows() const;  // sorted by (metric, horizon, group)
  double value(const std::string& metric, int horizon_ms, const std::string& group) const;

 private:
  std::map<std::tuple<std::string, int, std::string>, std::pair<double, long>> acc_;
};

struct RunTimings {
  std::map<std::string, double> seconds;  // stage -> wall seconds
  std::map<std::string, long> calls;
  double total_s = 0;
  long steps = 0;
};

// "%.9g" of a value, "nan" for NaN: the one number format of results.csv and summary.json.
std::string format_value(double v);

}  // namespace motron::scenarios
