// motron_sim.run_scenario / check_scenario: a closed-loop scenario through the same library
// entry as `motron-sim run` (scenarios::load_scenario + scenarios::run_scenario).
#include <cmath>
#include <iostream>
#include <sstream>

#include "bindings.h"
#include "motron/error.h"
#include "motron/scenarios/runner.h"
#include "motron/scenarios/scenario_yaml.h"

namespace motron::python {

namespace {

// A YAML scalar or flow sequence for one --set value.
std::string yaml_value(const py::handle& v) {
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    std::string s = "[";
    bool first = true;
    for (const py::handle& x : v) {
      s += (first ? "" : ", ") + yaml_value(x);
      first = false;
    }
    return s + "]";
  }
  if (py::hasattr(v, "__fspath__")) return fspath(v);
  return py::str(v).cast<std::string>();
}

// overrides: None, a dict {field: value} or a list of "field=value" strings (as --set).
std::vector<std::string> overrides_of(const py::object& o) {
  std::vector<std::string> out;
  if (o.is_none()) return out;
  if (py::isinstance<py::dict>(o)) {
    for (const auto& kv : o.cast<py::dict>())
      out.push_back(py::str(kv.first).cast<std::string>() + "=" + yaml_value(kv.second));
    return out;
  }
  if (py::isinstance<py::str>(o)) return {o.cast<std::string>()};
  for (const py::handle& x : o) out.push_back(x.cast<std::string>());
  return out;
}

py::object number(double v) {
  if (std::isnan(v)) return py::none();
  return py::float_(v);
}

}  // namespace

void init_scenario(py::module_& m) {
  m.def(
      "run_scenario",
      [](const py::object& path, const py::object& overrides, const py::object& out_dir,
         bool render, const py::object& run_id, bool progress) {
        const std::string p = fspath(path);
        const std::vector<std::string> ov = overrides_of(overrides);
        scenarios::RunOptions o;
        if (!out_dir.is_none()) o.out_dir = fspath(out_dir);
        o.render = render;
        if (!run_id.is_none()) o.run_id = run_id.cast<std::string>();
        scenarios::Scenario s;
        scenarios::RunSummary r;
        {
          py::gil_scoped_release release;
          s = scenarios::load_scenario(p, ov);
          if (progress) o.progress = &std::cerr;
          r = scenarios::run_scenario(s, o);
        }
        const std::string run = o.run_id.empty() ? s.name : o.run_id;
        py::dict summary;
        summary["run"] = run;
        summary["scenario"] = s.path;
        summary["task"] = scenarios::task_name(s.robot.task);
        summary["forecaster"] = scenarios::forecaster_name(s.forecaster.kind);
        summary["safety_rule"] = scenarios::safety_rule_name(s.safety.rule);
        summary["seed"] = s.seed;
        summary["steps"] = r.steps;
        summary["simulated_s"] = r.simulated_s;
        summary["success"] = r.success;
        summary["task_time_s"] = r.success ? py::object(py::float_(r.task_time_s)) : py::none();
        summary["wall_s"] = r.timings.total_s;
        py::dict timings;
        for (const auto& [stage, sec] : r.timings.seconds) timings[py::str(stage)] = sec;
        summary["timings_s"] = timings;
        // The results table (results.csv's rows): columns as lists / numpy arrays.
        const std::vector<scenarios::MetricAccumulator::Row> rows = r.metrics.rows();
        const py::ssize_t n = py::ssize_t(rows.size());
        py::list metric, group;
        py::array_t<int> horizon(n);
        py::array_t<double> value(n);
        py::array_t<long> count(n);
        py::dict metrics;
        for (py::ssize_t i = 0; i < n; ++i) {
          const auto& row = rows[size_t(i)];
          metric.append(row.metric);
          group.append(row.group);
          horizon.mutable_data()[i] = row.horizon_ms;
          value.mutable_data()[i] = row.value;
          count.mutable_data()[i] = row.count;
          metrics[py::make_tuple(row.metric, row.horizon_ms >= 0 ? py::object(py::int_(row.horizon_ms))
                                                                  : py::object(py::none()),
                                 row.group)] = number(row.value);
        }
        py::dict table;
        table["metric"] = metric;
        table["horizon_ms"] = horizon;
        table["joint_group"] = group;
        table["value"] = value;
        table["count"] = count;
        summary["metrics"] = metrics;
        py::dict out;
        out["summary"] = summary;
        out["results"] = table;
        out["results_csv"] = r.results_csv;
        return out;
      },
      py::arg("path"), py::arg("overrides") = py::none(), py::arg("out_dir") = py::none(),
      py::arg("render") = false, py::arg("run_id") = py::none(), py::arg("progress") = false,
      "Runs one closed-loop scenario headless, as `motron-sim run` (the same library entry). "
      "overrides: {field: value} or ['field=value', ...] (as --set). out_dir: write results.csv, "
      "summary.json, masks.csv, trace.csv, timings.csv there (nothing written if None). Returns "
      "{'summary': dict (run, scenario, task, forecaster, safety_rule, seed, steps, "
      "simulated_s, success, task_time_s, wall_s, timings_s, metrics {(metric, horizon_ms, "
      "joint_group): value}), 'results': the results.csv table as columns (metric, horizon_ms "
      "(-1: none), joint_group, value, count), 'results_csv': results.csv's text}.");

  m.def(
      "check_scenario",
      [](const py::object& path, const py::object& overrides) {
        const std::string p = fspath(path);
        const std::vector<std::string> ov = overrides_of(overrides);
        py::gil_scoped_release release;
        return scenarios::check_scenario(scenarios::load_scenario(p, ov));
      },
      py::arg("path"), py::arg("overrides") = py::none(),
      "Validates a scenario as `motron-sim scenario-check` (fields, files, checkpoint, robot, "
      "sensors) without running it; returns the description of the human's path.");
}

}  // namespace motron::python
