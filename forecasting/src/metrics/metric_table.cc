#include "motron/metrics/metric_table.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "motron/error.h"
#include "motron/io/json_string.h"

namespace motron {

namespace {
void remember(std::vector<std::string>& names, const std::string& s) {
  if (std::find(names.begin(), names.end(), s) == names.end()) names.push_back(s);
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string json_number(double v) {
  return std::isfinite(v) ? fmt("%.9g", v) : "null";
}

// CSV fields are quoted only when they need it.
std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}
}  // namespace

void MetricTable::add(const std::string& method, const std::string& action,
                      const std::string& metric, const std::vector<double>& per_step) {
  add_pooled(method, action, metric, per_step, 1.0);
}

void MetricTable::add_pooled(const std::string& method, const std::string& action,
                             const std::string& metric, const std::vector<double>& sum,
                             double weight) {
  if (action == "average") throw Error("MetricTable: 'average' is reserved as an action name");
  if (!(weight > 0)) throw Error("MetricTable: a pooled weight must be positive");
  remember(methods_, method);
  remember(actions_, action);
  remember(metrics_, metric);
  Acc& a = cells_[Key(method, action, metric)];
  if (a.sum.size() < sum.size()) {
    a.sum.resize(sum.size(), 0.0);
    a.weight.resize(sum.size(), 0.0);
    a.count.resize(sum.size(), 0);
  }
  for (size_t t = 0; t < sum.size(); ++t) {
    a.sum[t] += sum[t];
    a.weight[t] += weight;
    a.count[t] += 1;
  }
}

bool MetricTable::average_cell(const std::string& method, const std::string& metric, int step,
                               Average average, double* value, long* windows) const {
  double sum = 0.0, weight = 0.0, mean_sum = 0.0;
  long count = 0, actions = 0;
  for (const std::string& action : actions_) {
    const auto it = cells_.find(Key(method, action, metric));
    if (it == cells_.end() || size_t(step) > it->second.sum.size()) continue;
    const long c = it->second.count[step - 1];
    if (c == 0) continue;
    sum += it->second.sum[step - 1];
    weight += it->second.weight[step - 1];
    count += c;
    mean_sum += it->second.sum[step - 1] / it->second.weight[step - 1];
    ++actions;
  }
  if (actions == 0) return false;
  *value = average == Average::kOverActions ? mean_sum / double(actions) : sum / weight;
  *windows = count;
  return true;
}

double MetricTable::value(const std::string& method, const std::string& action,
                          const std::string& metric, int step, Average average) const {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (step < 1) return nan;
  if (action == "average") {
    double v;
    long w;
    return average_cell(method, metric, step, average, &v, &w) ? v : nan;
  }
  const auto it = cells_.find(Key(method, action, metric));
  if (it == cells_.end() || size_t(step) > it->second.sum.size() || it->second.count[step - 1] == 0)
    return nan;
  return it->second.sum[step - 1] / it->second.weight[step - 1];
}

std::vector<MetricRow> MetricTable::rows(double fps, Average average) const {
  std::vector<MetricRow> out;
  for (const std::string& method : methods_) {
    for (const std::string& metric : metrics_) {
      size_t steps = 0;
      for (const std::string& action : actions_) {
        const auto it = cells_.find(Key(method, action, metric));
        if (it == cells_.end()) continue;
        steps = std::max(steps, it->second.sum.size());
        for (size_t t = 0; t < it->second.sum.size(); ++t) {
          if (it->second.count[t] == 0) continue;
          out.push_back({method, action, metric, int(t + 1), double(t + 1) * 1000.0 / fps,
                         it->second.sum[t] / it->second.weight[t], it->second.count[t]});
        }
      }
      for (size_t t = 0; t < steps; ++t) {
        MetricRow r{method, "average", metric, int(t + 1), double(t + 1) * 1000.0 / fps, 0, 0};
        if (average_cell(method, metric, int(t + 1), average, &r.value, &r.windows))
          out.push_back(r);
      }
    }
  }
  return out;
}

std::string metric_rows_to_csv(const std::vector<MetricRow>& rows) {
  std::string s = "method,action,horizon_ms,metric,value,windows\n";
  for (const MetricRow& r : rows)
    s += csv_field(r.method) + "," + csv_field(r.action) + "," + fmt("%.6g", r.horizon_ms) + "," +
         csv_field(r.metric) + "," + (std::isfinite(r.value) ? fmt("%.9g", r.value) : "nan") + "," +
         std::to_string(r.windows) + "\n";
  return s;
}

std::string metric_rows_to_json(const std::vector<MetricRow>& rows,
                                const std::vector<std::pair<std::string, std::string>>& info) {
  std::string s = "{\n";
  for (const auto& kv : info)
    s += "  " + json_string(kv.first) + ": " + json_string(kv.second) + ",\n";
  s += "  \"rows\": [";
  for (size_t i = 0; i < rows.size(); ++i) {
    const MetricRow& r = rows[i];
    s += i ? ",\n    " : "\n    ";
    s += "{\"method\": " + json_string(r.method) + ", \"action\": " + json_string(r.action) +
         ", \"horizon_ms\": " + json_number(r.horizon_ms) +
         ", \"step\": " + std::to_string(r.step) + ", \"metric\": " + json_string(r.metric) +
         ", \"value\": " + json_number(r.value) + ", \"windows\": " + std::to_string(r.windows) +
         "}";
  }
  s += rows.empty() ? "]\n}\n" : "\n  ]\n}\n";
  return s;
}

}  // namespace motron
