// The stages of one control step of a scenario run, in the order run_scenario (runner.cc) calls
// them. Each reads and writes the RunState it is given; the timed ones add to timings.csv under
// the stage name shown in their StageTimer.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "motron/kinematics.h"
#include "motron/metrics/pose_metrics.h"
#include "motron/scenarios/scene/geometry.h"
#include "runner_internal.h"

namespace motron::scenarios::runner {

// The human at its true pose for t, and mj_forward: every later stage (distances, sensing, the
// safety layer's iso rule, rendering) reads the scene in this state.
void replay_human(RunState& r) {
  StageTimer timer{&r.out.timings, "replay"};
  place_human(r.st, r.t, r.d, &r.local, &r.root);
  mj_forward(r.st.scene->model(), r.d);
}

// Human–robot distances and contacts from MuJoCo's contact list (the human geoms' 1.5 m margin
// puts every near pair there, never active): the body metrics and the trace's distance, the
// handover zone left out of all but min_distance "any"; the contact log classifies and groups
// the penetrating pairs and times the separation.
// Whether the robot stands in the walker's corridor now: the band the person's root sweeps over
// the next kCorridorAhead of the true motion, starting kCorridorSkip ahead of the root (the body
// itself is not the corridor), kCorridorHalfWidth either side of the centre line, from the floor
// to head height. Only while the person walks (the root moves at least kCorridorMinTravel in that
// time): a person standing has no corridor to block.
constexpr double kCorridorAhead = 1.0;      // s
constexpr double kCorridorSkip = 0.3;       // m
constexpr double kCorridorHalfWidth = 0.3;  // m
constexpr double kCorridorMinTravel = 0.3;  // m
static bool blocks_corridor(RunState& r) {
  const Setup& st = r.st;
  // r.fk_local is aim_and_plan's scratch, filled there later in the step.
  Vec3d ahead;
  st.truth->pose(r.t + kCorridorAhead, r.fk_local.data(), &ahead);
  Vec3d dir(ahead.x() - r.root.x(), ahead.y() - r.root.y(), 0);
  const double travel = dir.norm();
  if (travel < kCorridorMinTravel) return false;
  dir /= travel;
  const mjModel* m = st.scene->model();
  for (double s = kCorridorSkip; s <= travel + 1e-9; s += 0.1)
    for (double z : {0.2, 0.6, 1.0, 1.4, 1.8}) {
      const Vec3d p(r.root.x() + s * dir.x(), r.root.y() + s * dir.y(), z);
      for (int g : st.scene->robot().geoms)
        if (point_geom_distance(m, r.d, g, p) < kCorridorHalfWidth) return true;
    }
  return false;
}

void read_distances(RunState& r) {
  Tallies& y = r.tally;
  if (blocks_corridor(r)) y.corridor_s += r.dt;
  const StepContacts c = r.contacts.observe(r.d, r.t, r.dt);
  y.min_dist_any = std::min(y.min_dist_any, c.dist_any);
  y.min_dist = std::min(y.min_dist, c.dist_body);
  r.dist_now = c.dist_body;
  y.contact_steps += c.contact_body;
  y.contact_events += c.contact_body && !y.in_contact;
  y.in_contact = c.contact_body;
}

namespace {

// The capture of this step into its pipeline slot, its mask recorded.
void capture(RunState& r) {
  const Skeleton& skel = r.st.clip.skeleton;
  const int J = skel.num_joints();
  const int L = r.st.latency_steps;
  Observation& cap = r.pipeline[size_t(r.k % (L + 1))];
  cap.time_s = r.t;
  cap.root_translation = r.root;
  cap.local.assign(r.local.begin(), r.local.end());
  cap.visible.assign(size_t(J), 1);
  cap.dropped = false;
  forward_kinematics<double>(skel, r.local.data(), r.root, true, r.true_world.data(), r.rot.data());
  SensorContext ctx;
  ctx.skeleton = &skel;
  ctx.step = int(r.k);
  ctx.time_s = r.t;
  ctx.dt_s = r.dt;
  ctx.model = r.st.scene->model();
  ctx.data = r.d;
  ctx.joint_world = &r.true_world;
  ctx.joint_body = &r.st.scene->joint_body();
  ctx.human_root_body = r.st.scene->human_root_body();
  ctx.robot_root_body = r.st.scene->robot().root_body;
  r.st.occlusion.apply(ctx, &cap);
  std::string mask(static_cast<size_t>(J), '1');
  for (int j = 0; j < J; ++j) {
    mask[size_t(j)] = cap.visible[size_t(j)] ? '1' : '0';
    if (r.dynamic[size_t(j)]) {
      r.tally.visible_sum += cap.visible[size_t(j)] != 0;
      ++r.tally.dynamic_sum;
    }
  }
  r.masks << r.k << ',' << format_value(r.t * 1000) << ',' << (cap.dropped ? 1 : 0) << ',' << mask
          << '\n';
}

// The capture of latency_steps ago delivered (r.k >= latency_steps).
void deliver(RunState& r) {
  const Skeleton& skel = r.st.clip.skeleton;
  const int J = skel.num_joints();
  const int L = r.st.latency_steps;
  const Observation& in = r.pipeline[size_t((r.k - L) % (L + 1))];
  Observation& obs = r.obs;
  obs.time_s = in.time_s;
  obs.dropped = in.dropped;
  // A dropped frame delivers nothing new: everyone downstream (forecaster, safety layer,
  // targets) sees the previous delivery. The very first delivery is taken as it is.
  if (in.dropped && r.delivered) {
    obs.local = r.held.local;
    obs.visible = r.held.visible;
    obs.root_translation = r.held.root_translation;
  } else {
    obs.local = in.local;
    obs.visible = in.visible;
    obs.root_translation = in.root_translation;
    obs.dropped = false;
  }
  const bool fresh = !in.dropped || !r.delivered;
  r.delivered = true;
  if (fresh) r.held_time_s = in.time_s;
  r.held.local = obs.local;
  r.held.visible = obs.visible;
  r.held.root_translation = obs.root_translation;
  forward_kinematics<double>(skel, obs.local.data(), obs.root_translation, true, r.obs_world.data(),
                             r.rot.data());
  if (fresh)
    for (int j = 0; j < J; ++j)
      if (obs.visible[size_t(j)]) {
        r.last_seen_world[size_t(j)] = r.obs_world[size_t(j)];
        r.last_seen_time[size_t(j)] = obs.time_s;
        r.seen_once[size_t(j)] = 1;
      }
}

}  // namespace

// What the sensor captures now: the true pose degraded by the occlusion stack, its mask
// recorded (masks.csv, visible fraction). What it delivers is the capture of latency_steps
// control periods ago (T_r, safety.reaction_ms): a dropped frame is replaced by the previous
// delivery, the observed joints are placed in the world, and each joint's last sighting (place
// and capture time) is kept for the safety rules and a forecaster-less target.
void sense(RunState& r) {
  StageTimer timer{&r.out.timings, "occlusion"};
  capture(r);
  if (r.k < r.st.latency_steps) return;  // the first capture is still on its way
  deliver(r);
}

// The forecaster in the loop: fed every step (a lost frame as observe_dropped, so model frames
// keep their spacing), queried every forecast_every steps; between queries the last forecast
// stands.
void feed_forecaster(RunState& r) {
  if (!r.stream || !r.delivered) return;
  StageTimer timer{&r.out.timings, "forecast"};
  // Fed with capture times: the forecast's present is T_r in the past, and the safety rule
  // reads it at the right instants.
  if (r.obs.dropped)
    r.stream->observe_dropped(r.obs.time_s);
  else
    r.stream->observe(r.obs.time_s, r.obs.local.data(), r.obs.root_translation,
                      r.obs.visible.data());
  if (r.query_step) {
    if (r.st.fc.oracle) r.st.fc.oracle->set_present(r.stream->latest_time());
    const StreamingForecast& q = r.stream->query(r.st.fc.steps);
    r.forecast = &q.forecast;
    r.forecast_present = q.present_time_s;
    r.forecast_padded = q.padded;
    ++r.tally.queries;
    r.tally.padded_queries += q.padded;
  }
}

// Scores a fresh forecast against the true future: errors per metric horizon for all, visible
// and occluded joints (visibility at the query's present), predicted spread, and the NLL of the
// whole true future. Queries whose history was still padded (the first H frames) are not scored:
// their input is not a real history.
void score_forecast(RunState& r) {
  if (!(r.stream && r.query_step && r.forecast && !r.forecast_padded)) return;
  StageTimer timer{&r.out.timings, "metrics"};
  const Setup& st = r.st;
  const Scenario& s = st.s;
  const Skeleton& skel = st.clip.skeleton;
  const int J = skel.num_joints();
  const Forecast* forecast = r.forecast;
  const double step_s = r.step_s;
  MetricAccumulator& M = r.out.metrics;
  const std::vector<uint8_t>& hv = r.stream->history_visibility();
  const uint8_t* vis_now = hv.data() + size_t(st.fc.history - 1) * J;
  for (double h : s.metric_horizons_s) {
    const int kk = int(std::lround(h * st.fc.fps));
    if (kk < 1 || kk > st.fc.steps) continue;
    const double tt = r.forecast_present + kk * step_s;
    if (!st.truth->inside(tt)) continue;
    const int hms = int(std::lround(kk * step_s * 1000));
    Vec3d troot;
    st.truth->pose(tt, r.truth_pose.data(), &troot);
    std::copy_n(forecast->point.pose(kk - 1), J, r.pred.begin());
    set_static_joints_identity(skel, r.pred.data());
    const std::vector<Quatd>& pred = r.pred;
    const std::vector<Quatd>& truth_pose = r.truth_pose;
    M.add("mae_l2", hms, "all", mae_l2(pred.data(), truth_pose.data(), J));
    M.add("mpjpe_mm", hms, "all", 1000 * mpjpe(skel, pred.data(), truth_pose.data()));
    M.add("root_position_error_m", hms, "root",
          (forecast->point.root_translation[size_t(kk - 1)] - troot).norm());
    const std::vector<Vec3d> pp = root_relative_positions(skel, pred.data());
    const std::vector<Vec3d> tp = root_relative_positions(skel, truth_pose.data());
    for (int j = 0; j < J; ++j) {
      if (!r.dynamic[size_t(j)]) continue;
      const std::string g = vis_now[j] ? "visible" : "occluded";
      const double angle = rotation_angle_between(pred[size_t(j)], truth_pose[size_t(j)]);
      M.add("joint_angle_error_rad", hms, g, angle);
      M.add("joint_angle_error_rad", hms, "all", angle);
      M.add("joint_position_error_mm", hms, g, 1000 * (pp[size_t(j)] - tp[size_t(j)]).norm());
      M.add("joint_position_error_mm", hms, "all", 1000 * (pp[size_t(j)] - tp[size_t(j)]).norm());
      if (forecast->distribution) {
        const double sd = forecast->distribution->rotation_std(kk - 1, j);
        M.add("predicted_rotation_std_rad", hms, g, sd);
        M.add("predicted_rotation_std_rad", hms, "all", sd);
      }
    }
  }
  // NLL of the whole true future, when it lies inside the clip.
  const double t_end = r.forecast_present + st.fc.steps * step_s;
  if (forecast->distribution && st.truth->inside(t_end)) {
    r.truth_seq.resize(st.fc.steps, J);
    for (int kk = 0; kk < st.fc.steps; ++kk)
      st.truth->pose(r.forecast_present + (kk + 1) * step_s, r.truth_seq.pose(kk),
                     &r.truth_seq.root_translation[size_t(kk)]);
    const std::vector<double> ll = forecast->distribution->log_likelihood_per_step(r.truth_seq);
    for (double h : s.metric_horizons_s) {
      const int kk = int(std::lround(h * st.fc.fps));
      if (kk < 1 || kk > st.fc.steps) continue;
      M.add("nll", int(std::lround(kk * step_s * 1000)), "all", -ll[size_t(kk - 1)]);
    }
  }
}

// What the robot aims at (handover): the forecast hand at t + lead, placed in the world by
// forward kinematics; without a forecast, the hand as last seen; before it was seen, nothing.
// Then the task computes its nominal (unscaled) command, which the safety layer judges.
void aim_and_plan(RunState& r) {
  const Setup& st = r.st;
  const Scenario& s = st.s;
  const Skeleton& skel = st.clip.skeleton;
  const int J = skel.num_joints();
  TaskTarget target;
  if (s.robot.task == Task::kHandover) {
    const int hj = st.hand;
    if (r.forecast) {
      const Forecast* forecast = r.forecast;
      const int kk =
          std::clamp(int(std::lround((r.t + s.robot.lead_s - r.forecast_present) / r.step_s)), 1,
                     forecast->point.frames());
      std::copy_n(forecast->point.pose(kk - 1), J, r.fk_local.begin());
      if (skel.is_static[0]) r.fk_local[0] = r.obs.local[0];
      forward_kinematics<double>(skel, r.fk_local.data(),
                                 forecast->point.root_translation[size_t(kk - 1)], true,
                                 r.fc_world.data(), r.rot.data());
      target.valid = true;
      target.point = r.fc_world[size_t(hj)];
    } else if (r.seen_once[size_t(hj)]) {
      target.valid = true;
      target.point = r.last_seen_world[size_t(hj)];
    }
  }
  st.task->plan(target);
}

// What the safety rules know about the human: every joint where it was last seen and when,
// never-seen joints bounded through the skeleton.
static void update_belief(RunState& r) {
  HumanBelief& b = r.belief;
  const size_t J = r.last_seen_world.size();
  b.sighting.resize(J);
  b.sighted.resize(J);
  for (size_t j = 0; j < J; ++j) {
    b.position[j] = r.last_seen_world[j];
    b.sighting[j] = r.last_seen_world[j];
    b.sighted[j] = std::isfinite(r.last_seen_time[j]) ? 1 : 0;
    b.seen_s[j] = r.last_seen_time[j];
    b.extra_m[j] = 0;
    b.visible[j] = r.delivered && !r.obs.dropped && r.obs.visible[j];
  }
  if (r.delivered) b.root_rotation = r.obs.local[0];
  bound_occluded_joints(r.st.clip.skeleton, r.t, r.st.s.safety.human_speed, &b);
}

// The power-and-force-limiting cap: within pfl_distance_m of the zone's joints (where they may
// be by now) the tool moves no faster than the PFL speed.
static double pfl_cap(const RunState& r) {
  const Setup& st = r.st;
  if (st.exempt.empty() || st.task->nominal_speed() <= 0) return 1;
  Vec3d tool;
  if (!st.task->tool_position(&tool)) return 1;
  const HumanBelief& b = r.belief;
  double nearest = std::numeric_limits<double>::infinity();
  for (int j : st.exempt) {
    if (!std::isfinite(b.seen_s[size_t(j)])) continue;
    const double reach =
        b.extra_m[size_t(j)] + st.s.safety.human_speed * std::max(0.0, r.t - b.seen_s[size_t(j)]);
    nearest = std::min(nearest, (tool - b.position[size_t(j)]).norm() - reach);
  }
  if (!(nearest < st.s.safety.pfl_distance_m)) return 1;
  return std::min(1.0, st.pfl_speed / st.task->nominal_speed());
}

// The oracle's decision at the same step, in the forecast rule with the same observations and
// robot: false and missed stops against it; and, for a forecast-based decision, whether the true
// future violates the trajectory the robot took (the outcome its predicted risk is scored on).
static void shadow_safety(RunState& r, const SafetyDecision& dec) {
  r.outcome = -1;
  r.shadow_dec = SafetyDecision{};
  if (!r.delivered || dec.basis == SafetyBasis::kNothingSeen) return;
  StageTimer timer{&r.out.timings, "oracle shadow"};
  const Setup& st = r.st;
  r.shadow_oracle->set_present(r.held_time_s);
  r.shadow_oracle->predict_into(r.shadow_history, st.fc.steps, &r.shadow_forecast);
  SafetyQuery q;
  q.t = r.t;
  q.forecast = &r.shadow_forecast;
  q.present_s = r.held_time_s;
  q.step_s = 1.0 / st.fc.fps;
  q.belief = &r.belief;
  q.max_scale = r.speed_cap;
  r.shadow_dec = r.shadow->forecast_rule(q, *st.task);
  Tallies& y = r.tally;
  if (dec.stop && !r.shadow_dec.stop) y.false_stop_s += r.dt;
  if (!dec.stop && r.shadow_dec.stop) y.missed_stop_s += r.dt;
  if (dec.basis != SafetyBasis::kForecast) return;
  const double dt = st.task->control_period(), h = st.s.safety.horizon_s;
  double hold = 0;
  switch (dec.candidate) {
    case Candidate::kFailSafe:
      hold = dt;
      break;
    case Candidate::kGoOn:
    case Candidate::kEvade:
    case Candidate::kFollow:
    case Candidate::kRetreat:
      hold = h + dt;
      break;
    case Candidate::kBrake:
      hold = 0;
      break;
  }
  r.outcome = r.shadow->trajectory_risk(q, *st.task, dec.scale, hold, dec.motion) > 0 ? 1 : 0;
  ++y.calib_n;
  y.brier_sum += (dec.risk - r.outcome) * (dec.risk - r.outcome);
  int bin = 0;
  while (bin < 3 && dec.risk >= kRiskBins[bin]) ++bin;
  ++y.bin_n[bin];
  y.bin_violations[bin] += r.outcome;
}

// The safety layer's speed scale and stop flag for this step (rule forecast or iso; none keeps
// full speed), and the robot figures summed over the run.
void decide_safety(RunState& r) {
  const Scenario& s = r.st.s;
  SafetyDecision dec;
  {
    StageTimer timer{&r.out.timings, "safety"};
    update_belief(r);
    SafetyQuery q;
    q.t = r.t;
    q.forecast = r.forecast;
    q.present_s = r.forecast_present;
    q.step_s = r.step_s;
    q.padded = r.forecast_padded;
    q.belief = &r.belief;
    q.max_scale = pfl_cap(r);
    q.seed = mix_seed(s.seed, 1000000 + uint64_t(r.k));
    r.speed_cap = q.max_scale;
    if (s.safety.rule == SafetyRule::kForecast)
      dec = r.st.safety->forecast_rule(q, *r.st.task);
    else if (s.safety.rule == SafetyRule::kIso)
      dec = r.st.safety->iso_rule(q, *r.st.task, r.d);
  }
  shadow_safety(r, dec);
  Tallies& y = r.tally;
  y.stops += dec.stop && !y.stopped;
  y.stopped = dec.stop;
  if (dec.stop) y.stop_time += r.dt;
  y.scale_sum += dec.scale;
  // Steps with nothing seen yet have no risk to speak of (they report 1 and do not move).
  if (dec.basis != SafetyBasis::kNothingSeen) y.risk_max = std::max(y.risk_max, dec.risk);
  r.dec = dec;
}

void step_until_decision(RunState& r) {
  r.t = r.k * r.dt;
  r.query_step = r.k % r.st.s.forecast_every == 0;
  replay_human(r);
  read_distances(r);
  sense(r);
  feed_forecaster(r);
  score_forecast(r);
  aim_and_plan(r);
  decide_safety(r);
}

// One video frame (rendering on): the scene before physics, the forecast and a status line
// naming the safety state.
void render_frame(RunState& r) {
  if (!r.renderer) return;
  StageTimer timer{&r.out.timings, "render"};
  const SafetyDecision& dec = r.dec;
  char status[128];
  const bool waiting = dec.basis == SafetyBasis::kNothingSeen;
  const bool evading = dec.motion == Motion::kEvade;
  std::snprintf(status, sizeof status, "safety %s: %s", safety_rule_name(r.st.s.safety.rule),
                waiting         ? "waiting for the first observation"
                : dec.stop      ? "PROTECTIVE STOP"
                : evading       ? "evading"
                : dec.scale < 1 ? "slowed"
                                : "full speed");
  std::string line = status;
  if (dec.scale < 1 && !dec.stop && !waiting) {
    char b[32];
    std::snprintf(b, sizeof b, " x%.2f", dec.scale);
    line += b;
  }
  r.renderer->frame(r.t, int(r.k), r.d, r.forecast, r.forecast_present, r.obs, line);
}

// Task progress against the truth (the true hand, not the forecast one): the task error, the
// trace row, and whether the task succeeded at this step (then the run ends before physics).
bool record_task(RunState& r) {
  const Setup& st = r.st;
  const SafetyDecision& dec = r.dec;
  const Vec3d true_target = st.hand >= 0 ? r.true_world[size_t(st.hand)] : Vec3d::Zero();
  const double task_err = st.task->task_error(true_target, r.d);
  r.out.metrics.add("task_error_m", -1, "all", task_err);
  r.trace << r.k << ',' << format_value(r.t * 1000) << ',' << format_value(dec.scale) << ','
          << (dec.stop ? 1 : 0) << ',' << format_value(dec.risk) << ','
          << format_value(dec.allowed_speed) << ',' << format_value(st.task->nominal_speed()) << ','
          << format_value(r.dist_now) << ',' << format_value(task_err) << ','
          << safety_basis_name(dec.basis) << ','
          << (st.s.safety.rule == SafetyRule::kForecast ? candidate_name(dec.candidate) : "") << ','
          << (r.delivered ? format_value((r.t - r.held_time_s) * 1000) : std::string()) << ','
          << format_value(r.speed_cap) << ','
          << (r.delivered && dec.basis != SafetyBasis::kNothingSeen
                  ? (r.shadow_dec.stop ? "1" : "0")
                  : "")
          << ',' << (r.outcome < 0 ? std::string() : std::to_string(r.outcome)) << '\n';
  return st.task->update_success(r.t, r.dt, true_target, r.d);
}

// The command scaled by the safety layer, then the physics substeps of one control period with
// the human rewritten before each one, so the dynamics never move the kinematic human.
void step_physics(RunState& r) {
  StageTimer timer{&r.out.timings, "physics"};
  const mjModel* m = r.st.scene->model();
  r.st.task->apply(r.dec.scale, r.d, r.dec.motion);
  for (int sub = 0; sub < r.substeps; ++sub) {
    place_human(r.st, r.t + sub * r.st.s.timestep, r.d, &r.local, &r.root);
    mj_step(m, r.d);
  }
}

// A progress line about every 2 s of wall time, for long runs watched by a person.
void report_progress(RunState& r) {
  if (!r.opt.progress || std::chrono::duration<double>(Clock::now() - r.last_progress).count() <= 2)
    return;
  r.last_progress = Clock::now();
  const double wall = std::chrono::duration<double>(Clock::now() - r.t_start).count();
  const long k = r.k;
  char line[160];
  std::snprintf(line, sizeof line, "run %s: step %ld/%ld, %.1f s simulated, real-time factor %.2fx",
                r.st.s.name.c_str(), k + 1, r.steps, (k + 1) * r.dt,
                wall > 0 ? (k + 1) * r.dt / wall : 0.0);
  *r.opt.progress << line << std::endl;
}

}  // namespace motron::scenarios::runner
