// motron_sim.run_scenario / check_scenario: a closed-loop scenario through the same library
// entry as `motron-sim run` (scenarios::load_scenario + scenarios::run_scenario).
#include <algorithm>
#include <cmath>
#include <iostream>
#include <sstream>

#include "bindings.h"
#include "motron/error.h"
#include "motron/scenarios/runner/runner.h"
#include "motron/scenarios/scenario/scenario_yaml.h"
#include "motron/scenarios/runner/session.h"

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

// run_scenario's answer: the summary (summary.json's figures), the results table, its text.
py::dict run_dict(const scenarios::Scenario& s, const scenarios::RunOptions& o,
                  const scenarios::RunSummary& r) {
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
    metrics[py::make_tuple(
        row.metric,
        row.horizon_ms >= 0 ? py::object(py::int_(row.horizon_ms)) : py::object(py::none()),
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
}

// motron_sim.Scenario: the step-wise environment over ScenarioSession, with Gymnasium's
// signatures (reset(seed) -> (obs, info), step(action) -> (obs, reward, terminated, truncated,
// info)) and no dependency on Gymnasium.
class PyScenario {
 public:
  PyScenario(const std::string& path, std::vector<std::string> overrides, const py::object& out_dir,
             bool render, double contact_penalty, double success_bonus)
      : path_(path),
        overrides_(std::move(overrides)),
        contact_penalty_(contact_penalty),
        success_bonus_(success_bonus) {
    base_ = scenarios::load_scenario(path_, overrides_);
    if (!out_dir.is_none()) opt_.out_dir = fspath(out_dir);
    opt_.render = render;
  }

  py::tuple reset(const py::object& seed) {
    scenarios::Scenario s = base_;
    if (!seed.is_none()) s.seed = seed.cast<uint64_t>();
    session_.reset();
    {
      py::gil_scoped_release release;
      session_ = std::make_unique<scenarios::ScenarioSession>(s, opt_);
    }
    prev_error_ = session_->task_error_m();
    prev_contacts_ = session_->contact_steps();
    py::dict info = step_info();
    return py::make_tuple(observation(), info);
  }

  py::tuple step(const py::object& action) {
    if (!session_) throw Error(path_ + ": call reset() before step()");
    if (session_->finished()) throw Error(path_ + ": the episode has ended; call reset()");
    const double layer_scale = session_->decision().scale;
    double a = 0;
    const double* scale = nullptr;
    if (!action.is_none()) {
      auto arr = py::array_t<double, py::array::forcecast>::ensure(action);
      if (!arr || arr.size() != 1)
        throw Error(path_ +
                    ": the action is one speed scale in [0, 1] (or None: the safety layer)");
      a = arr.data()[0];
      scale = &a;
    }
    // The command passes through the safety layer (ScenarioSession::step): never faster than it.
    const double applied =
        scale ? std::min(std::clamp(std::isfinite(a) ? a : 0.0, 0.0, 1.0), layer_scale)
              : layer_scale;
    {
      py::gil_scoped_release release;
      session_->step(scale);
    }
    const bool terminated = session_->success();
    const bool truncated = session_->finished() && !terminated;
    // Reward: task progress (m of task error removed this step), minus contact_penalty per
    // control step in contact, plus success_bonus when the task is done.
    const double err = session_->finished() ? prev_error_ : session_->task_error_m();
    const long contacts = session_->contact_steps();
    double reward = (prev_error_ - err) - contact_penalty_ * double(contacts - prev_contacts_);
    if (terminated) reward += success_bonus_;
    prev_error_ = err;
    prev_contacts_ = contacts;
    py::dict info = step_info();
    info["layer_scale"] = layer_scale;
    info["applied_scale"] = applied;
    if (session_->finished()) {
      const py::dict d = run_dict(session_->scenario(), opt_, session_->summary());
      info["summary"] = d["summary"];
      info["results"] = d["results"];
      info["results_csv"] = d["results_csv"];
    }
    return py::make_tuple(observation(), reward, terminated, truncated, info);
  }

  py::dict observation() const {
    const scenarios::ScenarioSession& s = *session_;
    const int J = s.skeleton().num_joints();
    py::dict o;
    o["t"] = s.time_s();
    o["step"] = s.step_index();
    o["delivered"] = s.delivered();
    const scenarios::Observation& ob = s.observation();
    py::array_t<double> q({py::ssize_t(J), py::ssize_t(4)}), w({py::ssize_t(J), py::ssize_t(3)});
    py::array_t<double> root(3);
    py::array_t<uint8_t> vis(J);
    for (int j = 0; j < J; ++j) {
      put(q.mutable_data(j, 0), ob.local[size_t(j)]);
      put(w.mutable_data(j, 0), s.observed_world()[size_t(j)]);
      vis.mutable_data()[j] = s.delivered() ? ob.visible[size_t(j)] : 0;
    }
    put(root.mutable_data(), ob.root_translation);
    o["pose"] = q;
    o["root"] = root;
    o["visible"] = vis;
    o["joints_world"] = w;
    o["observation_time_s"] = ob.time_s;
    s.robot_state(&qpos_, &qvel_);
    o["robot_qpos"] = py::array_t<double>(py::ssize_t(qpos_.size()), qpos_.data());
    o["robot_qvel"] = py::array_t<double>(py::ssize_t(qvel_.size()), qvel_.data());
    o["distance_m"] = s.distance_m();
    const scenarios::SafetyDecision& dec = s.decision();
    py::dict safety;
    safety["scale"] = dec.scale;
    safety["stop"] = dec.stop;
    safety["risk"] = dec.risk;
    safety["basis"] = scenarios::safety_basis_name(dec.basis);
    o["safety"] = safety;
    const Forecast* f = s.forecast();
    if (!f) {
      o["forecast"] = py::none();
    } else {
      const int T = f->point.frames(), Z = int(f->modes.size());
      py::array_t<double> pq({py::ssize_t(T), py::ssize_t(J), py::ssize_t(4)});
      py::array_t<double> pr({py::ssize_t(T), py::ssize_t(3)});
      py::array_t<double> mr({py::ssize_t(Z), py::ssize_t(T), py::ssize_t(3)});
      py::array_t<double> pi(Z);
      for (int t = 0; t < T; ++t) {
        for (int j = 0; j < J; ++j) put(pq.mutable_data(t, j, 0), f->point.pose(t)[j]);
        put(pr.mutable_data(t, 0), f->point.root_translation[t]);
        for (int k = 0; k < Z; ++k) put(mr.mutable_data(k, t, 0), f->modes[k].root_translation[t]);
      }
      for (int k = 0; k < Z; ++k)
        pi.mutable_data()[k] = k < int(f->mode_weights.size()) ? f->mode_weights[k] : NAN;
      py::dict fd;
      fd["present_time_s"] = s.forecast_present_s();
      fd["padded"] = s.forecast_padded();
      fd["point"] = pq;
      fd["point_root"] = pr;
      fd["pi"] = pi;
      fd["modes_root"] = mr;
      o["forecast"] = fd;
    }
    return o;
  }

  py::dict step_info() const {
    const scenarios::ScenarioSession& s = *session_;
    const int J = s.skeleton().num_joints();
    py::dict info;
    info["task_error_m"] = prev_error_;
    info["contact_steps"] = s.contact_steps();
    info["success"] = s.success();
    info["max_steps"] = s.max_steps();
    py::array_t<double> q({py::ssize_t(J), py::ssize_t(4)}), w({py::ssize_t(J), py::ssize_t(3)});
    py::array_t<double> root(3);
    for (int j = 0; j < J; ++j) {
      put(q.mutable_data(j, 0), s.true_local()[size_t(j)]);
      put(w.mutable_data(j, 0), s.true_world()[size_t(j)]);
    }
    put(root.mutable_data(), s.true_root());
    info["true_pose"] = q;
    info["true_root"] = root;
    info["true_joints_world"] = w;
    return info;
  }

  std::string path_;
  std::vector<std::string> overrides_;
  scenarios::Scenario base_;
  scenarios::RunOptions opt_;
  double contact_penalty_, success_bonus_;
  std::unique_ptr<scenarios::ScenarioSession> session_;
  double prev_error_ = 0;
  long prev_contacts_ = 0;
  mutable std::vector<double> qpos_, qvel_;
};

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
        return run_dict(s, o, r);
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

  py::class_<PyScenario>(
      m, "Scenario",
      "A closed-loop scenario one control step at a time, with Gymnasium's signatures (no "
      "dependency on it): reset(seed) -> (obs, info), step(action) -> (obs, reward, terminated, "
      "truncated, info). The action is the robot's speed scale in [0, 1] for this control step, "
      "passed through the safety layer: the robot moves at the smaller of the action and the "
      "layer's scale (obs['safety']; None keeps the layer's decision; a scenario with "
      "safety.rule none lets any action through); run to "
      "the end with None it is run_scenario. Reward: task error removed this step (m) minus "
      "contact_penalty per step in contact, plus success_bonus when the task is done. The last "
      "step's info holds summary, results and results_csv as run_scenario returns them.")
      .def(py::init([](const py::object& path, const py::object& overrides,
                       const py::object& out_dir, bool render, double contact_penalty,
                       double success_bonus) {
             return std::make_unique<PyScenario>(fspath(path), overrides_of(overrides), out_dir,
                                                 render, contact_penalty, success_bonus);
           }),
           py::arg("path"), py::arg("overrides") = py::none(), py::arg("out_dir") = py::none(),
           py::arg("render") = false, py::arg("contact_penalty") = 1.0,
           py::arg("success_bonus") = 1.0)
      .def(
          "reset",
          [](PyScenario& s, const py::object& seed, const py::object&) { return s.reset(seed); },
          py::arg("seed") = py::none(), py::kw_only(), py::arg("options") = py::none(),
          "Starts an episode (the scenario's seed, or `seed`): (observation, info)")
      .def("step", &PyScenario::step, py::arg("action") = py::none(),
           "One control step: (observation, reward, terminated, truncated, info)")
      .def("close", [](PyScenario& s) { s.session_.reset(); })
      .def_property_readonly(
          "max_steps",
          [](const PyScenario& s) {
            return std::max(1L, long(std::floor(s.base_.duration_s * s.base_.control_rate + 1e-9)));
          })
      .def_property_readonly("control_period_s",
                             [](const PyScenario& s) { return 1.0 / s.base_.control_rate; })
      .def_property_readonly("name", [](const PyScenario& s) { return s.base_.name; })
      .def_property_readonly("action_range",
                             [](const PyScenario&) { return py::make_tuple(0.0, 1.0); });
}

}  // namespace motron::python
