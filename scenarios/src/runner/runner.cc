// A scenario run: the setup (runner_setup.cc), the state its stages share (RunState, built
// here), the control loop that calls the stages in order (runner_stages.cc) and the outputs at
// the end (runner_outputs.cc). See runner.h and docs/scenarios.md ("Control loop").
#include "motron/scenarios/runner/runner.h"

#include <cmath>
#include <cstdio>
#include <limits>

#include "runner_internal.h"

namespace motron::scenarios {

namespace runner {

RunState::RunState(Setup& setup, const RunOptions& options, Clock::time_point start)
    : st(setup), opt(options), t_start(start), last_progress(start) {
  const Scenario& s = st.s;
  const mjModel* m = st.scene->model();
  const Skeleton& skel = st.clip.skeleton;
  const int J = skel.num_joints();
  const size_t n = static_cast<size_t>(J);
  data.reset(mj_makeData(m));
  d = data.get();
  st.task->reset(d);
  local.resize(n);
  place_human(st, 0.0, d, &local, &root);
  mj_forward(m, d);
  check_sensors(st, d);

  dt = 1.0 / s.control_rate;
  substeps = std::max(1, int(std::lround(dt / s.timestep)));
  steps = std::max(1L, long(std::floor(s.duration_s * s.control_rate + 1e-9)));
  if (st.fc.forecaster)
    stream = std::make_unique<StreamingForecaster>(st.fc.forecaster.get(), J, st.fc.fps,
                                                   st.fc.history, st.fc.steps, st.fc.occluded);
  step_s = 1.0 / st.fc.fps;

  dynamic.resize(n);
  for (int j = 0; j < J; ++j) dynamic[size_t(j)] = !skel.is_static[size_t(j)];
  obs.local.resize(n);
  obs.visible.assign(n, 1);
  pipeline.resize(size_t(st.latency_steps) + 1);
  for (Observation& o : pipeline) {
    o.local.resize(n);
    o.visible.assign(n, 1);
  }
  true_world.resize(n);
  obs_world.resize(n);
  fc_world.resize(n);
  rot.resize(n);
  pred.resize(n);
  truth_pose.resize(n);
  fk_local.resize(n);
  last_seen_world.assign(n, Vec3d::Zero());
  last_seen_time.assign(n, -std::numeric_limits<double>::infinity());
  seen_once.assign(n, 0);
  belief.position.resize(n);
  belief.seen_s.resize(n);
  belief.extra_m.resize(n);
  belief.visible.resize(n);
  masks << "step,time_ms,dropped,mask\n";
  trace << "step,time_ms,speed_scale,stop,risk,allowed_speed,nominal_speed,distance_m,task_error_m,"
           "basis,candidate,observation_age_ms,speed_cap,oracle_stop,violated\n";
  shadow_oracle = std::make_unique<OracleForecaster>(st.truth.get(), st.fc.fps);
  SafetySpec shadow_spec = s.safety;
  shadow_spec.rule = SafetyRule::kForecast;
  shadow = std::make_unique<SafetyLayer>(shadow_spec, m, skel, st.scene->robot().geoms, st.exempt,
                                         st.intrusion_m);
  shadow_history.resize(1, J);
  if ((opt.render || s.render.enabled) && !opt.out_dir.empty())
    renderer =
        std::make_unique<RunRenderer>(s, *st.scene, skel, opt.out_dir, st.fc.fps, st.fc.label);
}

}  // namespace runner

std::string check_scenario(const Scenario& scenario) {
  using namespace runner;
  Setup st(scenario);
  sim::DataPtr d(mj_makeData(st.scene->model()));
  std::vector<Quatd> local(static_cast<size_t>(st.clip.num_joints()));
  Vec3d root;
  st.task->reset(d.get());
  place_human(st, 0.0, d.get(), &local, &root);
  mj_forward(st.scene->model(), d.get());
  check_sensors(st, d.get());
  const Clip& c = st.clip;
  const Vec3d a = c.root_translation.front(), b = c.root_translation.back();
  char line[200];
  std::snprintf(line, sizeof line,
                "human root from (%.2f, %.2f) to (%.2f, %.2f) m over %.2f s of clip (%d frames at "
                "%g Hz)",
                a.x(), a.y(), b.x(), b.y(), c.duration(), c.num_frames(), c.fps);
  std::string out = line;
  if (!st.clip_split.empty())
    out += st.clip_split == "validation"
               ? "; the clip is held out of the checkpoint's training (a validation clip)"
           : st.clip_split == "training"
               ? "; WARNING: the clip is one of the checkpoint's training clips"
               : "; the clip is in neither of the checkpoint's training lists (unknown data)";
  return out;
}

RunSummary run_scenario(const Scenario& scenario, const RunOptions& opt) {
  using namespace runner;
  const auto t_start = Clock::now();
  Setup st(scenario);
  RunState r(st, opt, t_start);
  for (r.k = 0; r.k < r.steps; ++r.k) {
    step_until_decision(r);
    render_frame(r);
    if (record_task(r)) {
      // The step that succeeds counts; no physics follows it.
      r.out.success = true;
      r.out.task_time_s = r.t;
      ++r.k;
      break;
    }
    step_physics(r);
    report_progress(r);
  }
  r.out.steps = r.k;
  r.out.simulated_s = r.k * r.dt;
  if (r.renderer) r.renderer->close();
  finish_metrics(r);
  write_outputs(r);
  return std::move(r.out);
}

}  // namespace motron::scenarios
