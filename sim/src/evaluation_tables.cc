#include "evaluation_tables.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <string>

namespace motron::sim {

namespace {

// The coverage metrics of the sample balls (motron/metrics/coverage.h): coverage_<level>[_group]
// and root_coverage_<level>, radius_90 among them.
std::string coverage_label(const std::string& m) {
  const bool root = m[0] == 'r';
  std::string rest = m.substr(root ? 14 : 9);
  std::string group = " (all movable joints)";
  for (const char* g : {"_visible", "_occluded"})
    if (rest.size() > std::strlen(g) &&
        rest.compare(rest.size() - std::strlen(g), std::string::npos, g) == 0) {
      group = std::string(" (") + (g + 1) + " joints: position " +
              (g[1] == 'v' ? "depends on no" : "depends on an") + " occluded rotation)";
      rest.resize(rest.size() - std::strlen(g));
    }
  if (root) group = " (root position, world)";
  if (rest.rfind("radius_90", 0) == 0)
    return "Mean radius of the 90 % sample ball" + group + (root ? ", m" : ", mm");
  return "Coverage of the " + rest + " % sample ball around the sample mean" + group +
         ": share of truths inside";
}

const char* metric_label(const std::string& m) {
  if (m == "mae_l2") return "MAE-L2 (rad, ZYX Euler, joints 1..J-1)";
  if (m == "mpjpe_mm") return "MPJPE (mm, all joints, root rotation ignored)";
  if (m == "nll") return "NLL (-log p per step, mean over nodes)";
  if (m == "kde_nll") return "KDE-NLL (sum over movable joints, clipped at 20)";
  if (m == "apd") return "APD (m)";
  if (m == "ade") return "ADE (m)";
  if (m == "fde") return "FDE (m)";
  if (m == "angle_error_rad_visible") return "Joint angle error of visible joints (rad, geodesic)";
  if (m == "angle_error_rad_occluded")
    return "Joint angle error of occluded joints (rad, geodesic)";
  if (m == "rotation_std_rad_visible") return "Predicted rotation std of visible joints (rad)";
  if (m == "rotation_std_rad_occluded") return "Predicted rotation std of occluded joints (rad)";
  if (m.rfind("coverage_", 0) == 0 || m.rfind("root_coverage_", 0) == 0) {
    // Built once per metric name.
    static std::map<std::string, std::string> labels;
    std::string& l = labels[m];
    if (l.empty()) l = coverage_label(m);
    return l.c_str();
  }
  if (m == "root_error_m")
    return "Root position error (m, world; zero_velocity = hold still, constant_velocity = last "
           "velocity)";
  return "";
}

}  // namespace

std::vector<int> table_steps(double fps, int horizon) {
  std::vector<int> steps;
  for (double ms : {80.0, 160.0, 320.0, 400.0, 560.0, 720.0, 880.0, 1000.0}) {
    const int s = int(std::lround(ms * fps / 1000.0));
    if (s >= 1 && s <= horizon && (steps.empty() || steps.back() != s)) steps.push_back(s);
  }
  if (steps.empty()) steps.push_back(horizon);
  return steps;
}

void print_tables(const MetricTable& table, double fps, const std::vector<int>& steps,
                  MetricTable::Average avg, size_t windows) {
  std::vector<std::string> actions = table.actions();
  actions.push_back("average");
  for (const std::string& metric : table.metrics()) {
    std::printf("\n%s\n%-22s", metric_label(metric), "ms");
    for (int s : steps) std::printf(" %8.0f", s * 1000.0 / fps);
    std::printf("\n");
    for (const std::string& action : actions) {
      bool header = false;
      for (const std::string& method : table.methods()) {
        if (std::isnan(table.value(method, action, metric, steps.front(), avg))) continue;
        if (!header) {
          if (action == "average")
            std::printf(
                "average (%s, %zu windows)\n",
                avg == MetricTable::Average::kOverActions ? "mean of actions" : "pooled windows",
                windows);
          else
            std::printf("%s\n", action.c_str());
          header = true;
        }
        std::printf("  %-20s", method.c_str());
        for (int s : steps) std::printf(" %8.3f", table.value(method, action, metric, s, avg));
        std::printf("\n");
      }
    }
  }
}

}  // namespace motron::sim
