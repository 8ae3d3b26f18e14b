// ScenarioSession (session.h): run_scenario's loop (runner.cc) cut at the safety decision. The
// stage order here must stay run_scenario's; the Python tests check that a session stepped
// without replacements writes run_scenario's results.csv.
#include <algorithm>
#include <cmath>

#include "motron/error.h"
#include "motron/scenarios/runner/session.h"
#include "runner_internal.h"

namespace motron::scenarios {

using namespace runner;

struct ScenarioSession::Impl {
  Impl(const Scenario& s, const RunOptions& o) : opt(o), st(s), r(st, opt, Clock::now()) {}
  RunOptions opt;
  Setup st;
  RunState r;
  bool finished = false;
  double task_error = 0;
};

ScenarioSession::ScenarioSession(const Scenario& scenario, const RunOptions& options)
    : impl_(new Impl(scenario, options)) {
  impl_->r.k = 0;
  begin_step();
}

ScenarioSession::~ScenarioSession() = default;

void ScenarioSession::begin_step() {
  RunState& r = impl_->r;
  step_until_decision(r);
  const Vec3d target = r.st.hand >= 0 ? r.true_world[size_t(r.st.hand)] : Vec3d::Zero();
  impl_->task_error = r.st.task->task_error(target, r.d);
}

void ScenarioSession::step(const double* scale) {
  if (impl_->finished) throw Error(impl_->st.s.path + ": the scenario run has ended; reset it");
  RunState& r = impl_->r;
  if (scale) {
    const double a = std::isfinite(*scale) ? std::clamp(*scale, 0.0, 1.0) : 0.0;
    // The caller's command passes through the safety layer: slower than the layer allows, never
    // faster (a scenario with safety.rule none allows any scale).
    r.dec.scale = std::min(a, r.dec.scale);
    r.dec.stop = r.dec.scale == 0;
  }
  render_frame(r);
  bool end = false;
  if (record_task(r)) {
    r.out.success = true;
    r.out.task_time_s = r.t;
    end = true;
  } else {
    step_physics(r);
    report_progress(r);
  }
  ++r.k;
  if (!end && r.k >= r.steps) end = true;
  if (!end) {
    begin_step();
    return;
  }
  impl_->finished = true;
  r.out.steps = r.k;
  r.out.simulated_s = r.k * r.dt;
  if (r.renderer) r.renderer->close();
  finish_metrics(r);
  write_outputs(r);
}

bool ScenarioSession::finished() const {
  return impl_->finished;
}
bool ScenarioSession::success() const {
  return impl_->r.out.success;
}
long ScenarioSession::step_index() const {
  return impl_->r.k;
}
long ScenarioSession::max_steps() const {
  return impl_->r.steps;
}
double ScenarioSession::time_s() const {
  return impl_->r.t;
}
double ScenarioSession::control_period_s() const {
  return impl_->r.dt;
}
const Scenario& ScenarioSession::scenario() const {
  return impl_->st.s;
}
const Skeleton& ScenarioSession::skeleton() const {
  return impl_->st.clip.skeleton;
}
bool ScenarioSession::delivered() const {
  return impl_->r.delivered;
}
const Observation& ScenarioSession::observation() const {
  return impl_->r.obs;
}
const std::vector<Vec3d>& ScenarioSession::observed_world() const {
  return impl_->r.obs_world;
}
const std::vector<Quatd>& ScenarioSession::true_local() const {
  return impl_->r.local;
}
const Vec3d& ScenarioSession::true_root() const {
  return impl_->r.root;
}
const std::vector<Vec3d>& ScenarioSession::true_world() const {
  return impl_->r.true_world;
}
const Forecast* ScenarioSession::forecast() const {
  return impl_->r.forecast;
}
double ScenarioSession::forecast_present_s() const {
  return impl_->r.forecast_present;
}
bool ScenarioSession::forecast_padded() const {
  return impl_->r.forecast_padded;
}
const SafetyDecision& ScenarioSession::decision() const {
  return impl_->r.dec;
}
double ScenarioSession::distance_m() const {
  return impl_->r.dist_now;
}
double ScenarioSession::task_error_m() const {
  return impl_->task_error;
}
long ScenarioSession::contact_steps() const {
  return impl_->r.tally.contact_steps;
}

void ScenarioSession::robot_state(std::vector<double>* qpos, std::vector<double>* qvel) const {
  const RobotBinding& rb = impl_->st.scene->robot();
  const mjData* d = impl_->r.d;
  qpos->resize(rb.qpos.size());
  qvel->resize(rb.dof.size());
  for (size_t i = 0; i < rb.qpos.size(); ++i) (*qpos)[i] = d->qpos[rb.qpos[i]];
  for (size_t i = 0; i < rb.dof.size(); ++i) (*qvel)[i] = d->qvel[rb.dof[i]];
}

const RunSummary& ScenarioSession::summary() const {
  if (!impl_->finished) throw Error(impl_->st.s.path + ": the run's summary is made at its end");
  return impl_->r.out;
}

}  // namespace motron::scenarios
