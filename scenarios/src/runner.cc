#include "motron/scenarios/runner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <ostream>
#include <sstream>

#include "motron/atomic_file.h"
#include "motron/error.h"
#include "motron/kinematics.h"
#include "motron/metrics/pose_metrics.h"
#include "motron/scenarios/forecaster_setup.h"
#include "motron/scenarios/occlusion.h"
#include "motron/scenarios/run_render.h"
#include "motron/scenarios/safety.h"
#include "motron/scenarios/scene.h"
#include "motron/scenarios/task_control.h"
#include "motron/sim/mocap_import.h"

namespace motron::scenarios {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

uint64_t mix_seed(uint64_t seed, uint64_t salt) {
  uint64_t z = seed + 0x9E3779B97F4A7C15ull * (salt + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// The skeleton joint a handover reaches for: "right_hand" / "left_hand" by side and name, or
// an exact joint name.
int hand_joint(const Scenario& s, const Skeleton& skel) {
  const std::string& h = s.robot.hand_joint;
  if (h == "right_hand" || h == "left_hand") {
    const int side = h == "right_hand" ? -1 : 1;
    for (const char* base : {"Hand", "hand", "Wrist", "wrist"})
      for (int j = 0; j < skel.num_joints(); ++j)
        if (side_of(skel.joints[size_t(j)]) == side && strip_side(skel.joints[size_t(j)]) == base)
          return j;
  }
  const int j = skel.index_of(h);
  if (j < 0) throw file_error(s.path, 0, "robot.hand: the skeleton has no joint '" + h + "'");
  return j;
}

// The handover zone that the safety layer and the body-distance metric leave out: the whole
// arm on the hand's side (from the first joint below the midline down to the fingers), the
// collaborative zone in which ISO/TS 15066 lets contact be limited by power and force instead of
// separation. The task is to touch that hand, so separation cannot apply there.
std::vector<int> handover_zone(const Skeleton& skel, int hand) {
  int top = hand;
  while (skel.parents[size_t(top)] >= 0 &&
         side_of(skel.joints[size_t(skel.parents[size_t(top)])]) != 0)
    top = skel.parents[size_t(top)];
  std::vector<int> out;
  for (int j = 0; j < skel.num_joints(); ++j) {
    bool below = false;
    for (int a = j; a >= 0; a = skel.parents[size_t(a)])
      if (a == top) below = true;
    if (below) out.push_back(j);
  }
  return out;
}

std::unique_ptr<OcclusionModel> make_model(const OcclusionSpec& o, const Skeleton& skel,
                                           uint64_t seed) {
  if (o.type == "random_dropout") return make_random_dropout(o.dropout, seed);
  if (o.type == "limbs") return make_limb_occlusion(skel, o.limbs);
  if (o.type == "line_of_sight") return make_line_of_sight(o.line_of_sight);
  if (o.type == "rotation_noise") return make_rotation_noise(o.sigma, seed);
  return make_dropped_frames(o.rate, seed);
}

double geodesic(const Quatd& a, const Quatd& b) {
  const double d = std::min(1.0, std::fabs(a.dot(b)) / (a.norm() * b.norm()));
  return 2 * std::acos(d);
}

struct StageTimer {
  RunTimings* t;
  const char* stage;
  Clock::time_point start = Clock::now();
  ~StageTimer() {
    t->seconds[stage] += std::chrono::duration<double>(Clock::now() - start).count();
    t->calls[stage] += 1;
  }
};

// Everything a run needs, built once (check_scenario stops here).
struct Setup {
  Scenario s;
  Clip clip;
  std::unique_ptr<Scene> scene;
  std::unique_ptr<HumanTruth> truth;
  ScenarioForecaster fc;
  OcclusionStack occlusion;
  std::unique_ptr<SafetyLayer> safety;
  std::unique_ptr<TaskController> task;
  std::vector<int> exempt;
  int hand = -1;

  explicit Setup(const Scenario& scenario) : s(scenario) {
    Clip raw;
    try {
      raw = sim::import_clip(s.human.clip);
    } catch (const Error& e) {
      throw file_error(s.path, 0, std::string("human.clip: ") + e.what());
    }
    clip = place_clip(s, raw);
    truth = std::make_unique<HumanTruth>(&clip, s.human.time_offset_s);
    scene = std::make_unique<Scene>(s, clip);
    fc = make_scenario_forecaster(s, clip, truth.get());
    for (size_t i = 0; i < s.occlusion.size(); ++i) {
      try {
        occlusion.add(make_model(s.occlusion[i], clip.skeleton, mix_seed(s.seed, 100 + i)));
      } catch (const Error& e) {
        throw file_error(s.path, 0, "occlusion." + std::to_string(i) + ": " + e.what());
      }
    }
    if (s.robot.task == Task::kHandover) {
      hand = hand_joint(s, clip.skeleton);
      exempt = handover_zone(clip.skeleton, hand);
    }
    safety = std::make_unique<SafetyLayer>(s.safety, scene->model(), clip.skeleton,
                                           scene->robot().geoms, exempt);
    task = make_task_controller(s, *scene);
  }
};

// The sensor must not sit inside a body: checked with the robot at its start pose and the
// human at its first pose.
void check_sensors(const Setup& st, mjData* d) {
  for (size_t i = 0; i < st.s.occlusion.size(); ++i) {
    const OcclusionSpec& o = st.s.occlusion[i];
    if (o.type != "line_of_sight") continue;
    const mjModel* m = st.scene->model();
    SensorPose pose;
    try {
      pose = sensor_pose(o.line_of_sight, m, d);
    } catch (const Error& e) {
      throw file_error(st.s.path, 0, "occlusion." + std::to_string(i) + ": " + e.what());
    }
    const Vec3d pos = pose.position;
    const int mount = pose.mount_body;
    try {
      check_sensor_clear(m, d, pos, mount);
    } catch (const Error& e) {
      throw file_error(st.s.path, 0, "occlusion." + std::to_string(i) + ".position: " + e.what());
    }
  }
}

void place_human(const Setup& st, double t, mjData* d, std::vector<Quatd>* local, Vec3d* root) {
  st.truth->pose(t, local->data(), root);
  const sim::HumanoidReplay& h = st.scene->human();
  const Skeleton& sk = st.clip.skeleton;
  for (int j = 0; j < sk.num_joints(); ++j) {
    const int a = h.qpos_address(j);
    if (a < 0) continue;
    if (j == 0) {
      for (int c = 0; c < 3; ++c) d->qpos[a + c] = (*root)[c];
      for (int c = 0; c < 4; ++c) d->qpos[a + 3 + c] = (*local)[0][c];
    } else {
      for (int c = 0; c < 4; ++c) d->qpos[a + c] = (*local)[size_t(j)][c];
    }
  }
  // Kinematic: no velocity of its own enters the dynamics.
  const mjModel* m = st.scene->model();
  for (int j = 0; j < m->njnt; ++j)
    if (st.scene->is_human_body(m->jnt_bodyid[j])) {
      const int nd = m->jnt_type[j] == mjJNT_FREE ? 6 : m->jnt_type[j] == mjJNT_BALL ? 3 : 1;
      for (int k = 0; k < nd; ++k) d->qvel[m->jnt_dofadr[j] + k] = 0;
    }
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string json_string(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      char b[8];
      std::snprintf(b, sizeof b, "\\u%04x", c);
      o += b;
      continue;
    }
    o += c;
  }
  return o + "\"";
}

std::string json_number(double v) {
  return std::isfinite(v) ? format_value(v) : "null";
}

}  // namespace

std::string check_scenario(const Scenario& scenario) {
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
  return line;
}

RunSummary run_scenario(const Scenario& scenario, const RunOptions& opt) {
  const auto t_start = Clock::now();
  RunSummary out;
  RunTimings& tm = out.timings;
  Setup st(scenario);
  const Scenario& s = st.s;
  const mjModel* m = st.scene->model();
  const Skeleton& skel = st.clip.skeleton;
  const int J = skel.num_joints();
  sim::DataPtr data(mj_makeData(m));
  mjData* d = data.get();
  st.task->reset(d);
  std::vector<Quatd> local(static_cast<size_t>(J));
  Vec3d root;
  place_human(st, 0.0, d, &local, &root);
  mj_forward(m, d);
  check_sensors(st, d);

  const double dt = 1.0 / s.control_rate;
  const int substeps = std::max(1, int(std::lround(dt / s.timestep)));
  const long steps = std::max(1L, long(std::floor(s.duration_s * s.control_rate + 1e-9)));
  std::unique_ptr<StreamingForecaster> stream;
  if (st.fc.forecaster)
    stream = std::make_unique<StreamingForecaster>(st.fc.forecaster.get(), J, st.fc.fps,
                                                   st.fc.history, st.fc.steps, st.fc.occluded);
  const double step_s = 1.0 / st.fc.fps;

  MetricAccumulator& M = out.metrics;
  std::vector<uint8_t> dynamic(static_cast<size_t>(J));
  for (int j = 0; j < J; ++j) dynamic[size_t(j)] = !skel.is_static[size_t(j)];
  std::vector<uint8_t> exempt(static_cast<size_t>(J), 0);
  for (int j : st.exempt) exempt[size_t(j)] = 1;

  Observation obs, held;
  obs.local.resize(static_cast<size_t>(J));
  obs.visible.assign(static_cast<size_t>(J), 1);
  std::vector<Vec3d> true_world(static_cast<size_t>(J)), obs_world(static_cast<size_t>(J)),
      fc_world(static_cast<size_t>(J));
  std::vector<Quatd> rot(static_cast<size_t>(J)), pred(static_cast<size_t>(J)),
      truth_pose(static_cast<size_t>(J)), fk_local(static_cast<size_t>(J));
  std::vector<Vec3d> last_seen_world(static_cast<size_t>(J), Vec3d::Zero());
  std::vector<uint8_t> seen_once(static_cast<size_t>(J), 0);
  PoseSequence truth_seq;
  std::ostringstream masks, trace;
  masks << "step,time_ms,dropped,mask\n";
  trace
      << "step,time_ms,speed_scale,stop,risk,allowed_speed,nominal_speed,distance_m,task_error_m\n";

  double min_dist = std::numeric_limits<double>::infinity(), min_dist_any = min_dist;
  long contact_steps = 0, contact_events = 0, stops = 0, queries = 0, padded_queries = 0;
  bool in_contact = false, stopped = false;
  double stop_time = 0, scale_sum = 0, risk_max = 0;
  const Forecast* forecast = nullptr;
  double forecast_present = 0;
  bool forecast_padded = false;
  long visible_sum = 0, dynamic_sum = 0;
  auto last_progress = Clock::now();
  const RobotPlan plan = [&](double tau, mjData* scratch) { st.task->planned_pose(tau, scratch); };
  std::unique_ptr<RunRenderer> renderer;
  if ((opt.render || s.render.enabled) && !opt.out_dir.empty())
    renderer =
        std::make_unique<RunRenderer>(s, *st.scene, skel, opt.out_dir, st.fc.fps, st.fc.label);

  long k = 0;
  for (; k < steps; ++k) {
    const double t = k * dt;
    {
      StageTimer timer{&tm, "replay"};
      place_human(st, t, d, &local, &root);
      mj_forward(m, d);
    }
    // Distances and contacts between the human and the robot from MuJoCo's contact list.
    bool contact_now = false;
    double dist_now = kProximityMargin;
    for (int c = 0; c < d->ncon; ++c) {
      const mjContact& con = d->contact[c];
      const int b1 = m->geom_bodyid[con.geom1], b2 = m->geom_bodyid[con.geom2];
      const bool h1 = st.scene->is_human_body(b1), h2 = st.scene->is_human_body(b2);
      if (h1 == h2) continue;
      if (!st.scene->is_robot_body(h1 ? b2 : b1)) continue;
      const int hb = h1 ? b1 : b2;
      bool zone = false;
      for (int j : st.exempt) zone = zone || st.scene->joint_body()[size_t(j)] == hb;
      min_dist_any = std::min(min_dist_any, con.dist);
      if (zone) continue;
      min_dist = std::min(min_dist, con.dist);
      dist_now = std::min(dist_now, con.dist);
      contact_now = contact_now || con.dist < 0;
    }
    contact_steps += contact_now;
    contact_events += contact_now && !in_contact;
    in_contact = contact_now;

    // What the sensor delivers.
    {
      StageTimer timer{&tm, "occlusion"};
      obs.time_s = t;
      obs.root_translation = root;
      std::copy(local.begin(), local.end(), obs.local.begin());
      std::fill(obs.visible.begin(), obs.visible.end(), 1);
      obs.dropped = false;
      forward_kinematics<double>(skel, local.data(), root, true, true_world.data(), rot.data());
      SensorContext ctx;
      ctx.skeleton = &skel;
      ctx.step = int(k);
      ctx.time_s = t;
      ctx.dt_s = dt;
      ctx.model = m;
      ctx.data = d;
      ctx.joint_world = &true_world;
      ctx.joint_body = &st.scene->joint_body();
      ctx.human_root_body = st.scene->human_root_body();
      ctx.robot_root_body = st.scene->robot().root_body;
      st.occlusion.apply(ctx, &obs);
      // A dropped frame delivers nothing new: everyone downstream (forecaster, safety layer,
      // targets) sees the previous observation.
      if (obs.dropped && k > 0) {
        obs.local = held.local;
        obs.visible = held.visible;
        obs.root_translation = held.root_translation;
      }
      held.local = obs.local;
      held.visible = obs.visible;
      held.root_translation = obs.root_translation;
      std::string mask(static_cast<size_t>(J), '1');
      for (int j = 0; j < J; ++j) {
        mask[size_t(j)] = obs.visible[size_t(j)] ? '1' : '0';
        if (dynamic[size_t(j)]) {
          visible_sum += obs.visible[size_t(j)] != 0;
          ++dynamic_sum;
        }
      }
      masks << k << ',' << format_value(t * 1000) << ',' << (obs.dropped ? 1 : 0) << ',' << mask
            << '\n';
      forward_kinematics<double>(skel, obs.local.data(), obs.root_translation, true,
                                 obs_world.data(), rot.data());
      if (!obs.dropped)
        for (int j = 0; j < J; ++j)
          if (obs.visible[size_t(j)]) {
            last_seen_world[size_t(j)] = obs_world[size_t(j)];
            seen_once[size_t(j)] = 1;
          }
    }

    // The forecaster in the loop.
    if (stream) {
      StageTimer timer{&tm, "forecast"};
      if (obs.dropped && k > 0)
        stream->observe_dropped(t);
      else
        stream->observe(t, obs.local.data(), obs.root_translation, obs.visible.data());
      if (k % s.forecast_every == 0) {
        if (st.fc.oracle) st.fc.oracle->set_present(stream->latest_time());
        const StreamingForecast& r = stream->query(st.fc.steps);
        forecast = &r.forecast;
        forecast_present = r.present_time_s;
        forecast_padded = r.padded;
        ++queries;
        padded_queries += r.padded;
      }
    }

    // Scoring the fresh forecast against the true future.
    // Queries whose history was still padded (the first H frames) are not scored: their
    // input is not a real history.
    if (stream && k % s.forecast_every == 0 && forecast && !forecast_padded) {
      StageTimer timer{&tm, "metrics"};
      const std::vector<uint8_t>& hv = stream->history_visibility();
      const uint8_t* vis_now = hv.data() + size_t(st.fc.history - 1) * J;
      for (double h : s.metric_horizons_s) {
        const int kk = int(std::lround(h * st.fc.fps));
        if (kk < 1 || kk > st.fc.steps) continue;
        const double tt = forecast_present + kk * step_s;
        if (!st.truth->inside(tt)) continue;
        const int hms = int(std::lround(kk * step_s * 1000));
        Vec3d troot;
        st.truth->pose(tt, truth_pose.data(), &troot);
        std::copy_n(forecast->point.pose(kk - 1), J, pred.begin());
        set_static_joints_identity(skel, pred.data());
        M.add("mae_l2", hms, "all", mae_l2(pred.data(), truth_pose.data(), J));
        M.add("mpjpe_mm", hms, "all", 1000 * mpjpe(skel, pred.data(), truth_pose.data()));
        M.add("root_position_error_m", hms, "root",
              (forecast->point.root_translation[size_t(kk - 1)] - troot).norm());
        const std::vector<Vec3d> pp = root_relative_positions(skel, pred.data());
        const std::vector<Vec3d> tp = root_relative_positions(skel, truth_pose.data());
        for (int j = 0; j < J; ++j) {
          if (!dynamic[size_t(j)]) continue;
          const std::string g = vis_now[j] ? "visible" : "occluded";
          M.add("joint_angle_error_rad", hms, g, geodesic(pred[size_t(j)], truth_pose[size_t(j)]));
          M.add("joint_angle_error_rad", hms, "all",
                geodesic(pred[size_t(j)], truth_pose[size_t(j)]));
          M.add("joint_position_error_mm", hms, g, 1000 * (pp[size_t(j)] - tp[size_t(j)]).norm());
          M.add("joint_position_error_mm", hms, "all",
                1000 * (pp[size_t(j)] - tp[size_t(j)]).norm());
          if (forecast->distribution) {
            const double sd = forecast->distribution->rotation_std(kk - 1, j);
            M.add("predicted_rotation_std_rad", hms, g, sd);
            M.add("predicted_rotation_std_rad", hms, "all", sd);
          }
        }
      }
      // NLL of the whole true future, when it lies inside the clip.
      const double t_end = forecast_present + st.fc.steps * step_s;
      if (forecast->distribution && st.truth->inside(t_end)) {
        truth_seq.resize(st.fc.steps, J);
        for (int kk = 0; kk < st.fc.steps; ++kk)
          st.truth->pose(forecast_present + (kk + 1) * step_s, truth_seq.pose(kk),
                         &truth_seq.root_translation[size_t(kk)]);
        const std::vector<double> ll = forecast->distribution->log_likelihood_per_step(truth_seq);
        for (double h : s.metric_horizons_s) {
          const int kk = int(std::lround(h * st.fc.fps));
          if (kk < 1 || kk > st.fc.steps) continue;
          M.add("nll", int(std::lround(kk * step_s * 1000)), "all", -ll[size_t(kk - 1)]);
        }
      }
    }

    // What the robot aims at (handover): the forecast hand at the lead time, else the hand as
    // last seen.
    TaskTarget target;
    if (s.robot.task == Task::kHandover) {
      const int hj = st.hand;
      if (forecast) {
        const int kk =
            std::clamp(int(std::lround((t + s.robot.lead_s - forecast_present) / step_s)), 1,
                       forecast->point.frames());
        std::copy_n(forecast->point.pose(kk - 1), J, fk_local.begin());
        if (skel.is_static[0]) fk_local[0] = obs.local[0];
        forward_kinematics<double>(skel, fk_local.data(),
                                   forecast->point.root_translation[size_t(kk - 1)], true,
                                   fc_world.data(), rot.data());
        target.valid = true;
        target.point = fc_world[size_t(hj)];
      } else if (seen_once[size_t(hj)]) {
        target.valid = true;
        target.point = last_seen_world[size_t(hj)];
      }
    }
    st.task->plan(target, d);

    // The safety layer.
    SafetyDecision dec;
    {
      StageTimer timer{&tm, "safety"};
      if (s.safety.rule == SafetyRule::kForecast)
        dec = st.safety->forecast_rule(t, forecast, forecast_present, step_s, obs, obs_world, plan,
                                       mix_seed(s.seed, 1000000 + uint64_t(k)));
      else if (s.safety.rule == SafetyRule::kIso)
        dec = st.safety->iso_rule(t, obs, obs_world, d, st.task->nominal_speed());
    }
    stops += dec.stop && !stopped;
    stopped = dec.stop;
    if (dec.stop) stop_time += dt;
    scale_sum += dec.scale;
    risk_max = std::max(risk_max, dec.risk);

    if (renderer) {
      StageTimer timer{&tm, "render"};
      char status[128];
      std::snprintf(status, sizeof status, "safety %s: %s", safety_rule_name(s.safety.rule),
                    dec.stop        ? "PROTECTIVE STOP"
                    : dec.scale < 1 ? "slowed"
                                    : "full speed");
      std::string line = status;
      if (dec.scale < 1 && !dec.stop) {
        char b[32];
        std::snprintf(b, sizeof b, " x%.2f", dec.scale);
        line += b;
      }
      renderer->frame(t, int(k), d, forecast, forecast_present, obs, line);
    }

    // Task progress against the truth.
    const Vec3d true_target = st.hand >= 0 ? true_world[size_t(st.hand)] : Vec3d::Zero();
    const double task_err = st.task->task_error(true_target, d);
    M.add("task_error_m", -1, "all", task_err);
    trace << k << ',' << format_value(t * 1000) << ',' << format_value(dec.scale) << ','
          << (dec.stop ? 1 : 0) << ',' << format_value(dec.risk) << ','
          << format_value(dec.allowed_speed) << ',' << format_value(st.task->nominal_speed()) << ','
          << format_value(dist_now) << ',' << format_value(task_err) << '\n';
    if (st.task->update_success(t, dt, true_target, d)) {
      out.success = true;
      out.task_time_s = t;
      ++k;
      break;
    }

    // Physics, with the human rewritten before every substep.
    {
      StageTimer timer{&tm, "physics"};
      st.task->apply(dec.scale, dt, d);
      for (int sub = 0; sub < substeps; ++sub) {
        place_human(st, t + sub * s.timestep, d, &local, &root);
        mj_step(m, d);
      }
    }
    if (opt.progress && std::chrono::duration<double>(Clock::now() - last_progress).count() > 2) {
      last_progress = Clock::now();
      const double wall = std::chrono::duration<double>(Clock::now() - t_start).count();
      char line[160];
      std::snprintf(
          line, sizeof line, "run %s: step %ld/%ld, %.1f s simulated, real-time factor %.2fx",
          s.name.c_str(), k + 1, steps, (k + 1) * dt, wall > 0 ? (k + 1) * dt / wall : 0.0);
      *opt.progress << line << std::endl;
    }
  }
  out.steps = k;
  out.simulated_s = k * dt;
  if (renderer) renderer->close();

  M.set("min_distance_m", -1, "body", std::isfinite(min_dist) ? min_dist : kProximityMargin);
  M.set("min_distance_m", -1, "any", std::isfinite(min_dist_any) ? min_dist_any : kProximityMargin);
  M.set("contact_steps", -1, "body", double(contact_steps));
  M.set("contact_events", -1, "body", double(contact_events));
  M.set("protective_stops", -1, "robot", double(stops));
  M.set("protective_stop_s", -1, "robot", stop_time);
  M.set("mean_speed_scale", -1, "robot", k > 0 ? scale_sum / double(k) : 1.0);
  M.set("max_risk", -1, "robot", risk_max);
  M.set("task_success", -1, "task", out.success ? 1 : 0);
  M.set("task_time_s", -1, "task", out.success ? out.task_time_s : NAN);
  M.set("simulated_s", -1, "task", out.simulated_s);
  M.set("forecast_queries", -1, "forecast", double(queries));
  M.set("padded_queries", -1, "forecast", double(padded_queries));
  M.set("visible_fraction", -1, "observation",
        dynamic_sum > 0 ? double(visible_sum) / double(dynamic_sum) : 1.0);

  tm.total_s = std::chrono::duration<double>(Clock::now() - t_start).count();
  tm.steps = k;

  // results.csv: tidy and reproducible.
  const std::string run = opt.run_id.empty() ? s.name : opt.run_id;
  std::ostringstream csv;
  csv << "run,metric,horizon_ms,joint_group,value\n";
  for (const MetricAccumulator::Row& r : M.rows())
    csv << csv_field(run) << ',' << r.metric << ','
        << (r.horizon_ms >= 0 ? std::to_string(r.horizon_ms) : "") << ',' << r.group << ','
        << format_value(r.value) << '\n';
  out.results_csv = csv.str();

  if (!opt.out_dir.empty()) {
    std::error_code ec;
    fs::create_directories(opt.out_dir, ec);
    if (ec) throw file_error(opt.out_dir, 0, "cannot create the output folder");
    std::ostringstream js;
    js << "{\n  \"run\": " << json_string(run) << ",\n  \"scenario\": " << json_string(s.path)
       << ",\n  \"task\": " << json_string(task_name(s.robot.task))
       << ",\n  \"forecaster\": " << json_string(forecaster_name(s.forecaster.kind))
       << ",\n  \"safety_rule\": " << json_string(safety_rule_name(s.safety.rule))
       << ",\n  \"seed\": " << s.seed << ",\n  \"steps\": " << k
       << ",\n  \"success\": " << (out.success ? "true" : "false")
       << ",\n  \"task_time_s\": " << json_number(out.success ? out.task_time_s : NAN)
       << ",\n  \"metrics\": [";
    bool first = true;
    for (const MetricAccumulator::Row& r : M.rows()) {
      js << (first ? "\n" : ",\n") << "    {\"metric\": " << json_string(r.metric)
         << ", \"horizon_ms\": " << (r.horizon_ms >= 0 ? std::to_string(r.horizon_ms) : "null")
         << ", \"joint_group\": " << json_string(r.group) << ", \"value\": " << json_number(r.value)
         << ", \"count\": " << r.count << "}";
      first = false;
    }
    js << "\n  ]\n}\n";
    std::ostringstream tcsv;
    tcsv << "stage,seconds,calls,ms_per_call\n";
    for (const auto& [stage, sec] : tm.seconds) {
      const long c = tm.calls[stage];
      tcsv << stage << ',' << format_value(sec) << ',' << c << ','
           << format_value(c > 0 ? 1000 * sec / double(c) : 0) << '\n';
    }
    tcsv << "total," << format_value(tm.total_s) << ',' << k << ','
         << format_value(k > 0 ? 1000 * tm.total_s / double(k) : 0) << '\n';
    tcsv << "real_time_factor," << format_value(tm.total_s > 0 ? out.simulated_s / tm.total_s : 0)
         << ",,\n";
    write_file_atomically((fs::path(opt.out_dir) / "masks.csv").string(), masks.str());
    write_file_atomically((fs::path(opt.out_dir) / "trace.csv").string(), trace.str());
    write_file_atomically((fs::path(opt.out_dir) / "timings.csv").string(), tcsv.str());
    write_file_atomically((fs::path(opt.out_dir) / "summary.json").string(), js.str());
    // Last: a folder with results.csv is a finished run.
    write_file_atomically((fs::path(opt.out_dir) / "results.csv").string(), out.results_csv);
  }
  return out;
}

}  // namespace motron::scenarios
