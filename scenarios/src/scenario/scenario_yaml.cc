#include "motron/scenarios/scenario/scenario_yaml.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "motron/error.h"

namespace motron::scenarios {

namespace {

constexpr double kDeg = M_PI / 180.0;

void read_human(YamlFields f, HumanSpec* h) {
  if (f.has("sequence")) {
    if (f.has("clip")) f.fail("clip", "give either clip or sequence (whose segments name clips)");
    h->sequence.clear();
    for (YamlFields g : f.list_of_maps("sequence")) {
      ClipSegmentSpec seg;
      g.require("clip");
      g.file_path("clip", &seg.clip);
      double from_ms = 0, to_ms = -1;
      g.number("from_ms", &from_ms, 0, 1e9);
      g.number("to_ms", &to_ms, -1, 1e9);
      if (to_ms >= 0 && to_ms <= from_ms) g.fail("to_ms", "must be after from_ms (or -1: the end)");
      seg.from_s = from_ms / 1000;
      seg.to_s = to_ms < 0 ? -1 : to_ms / 1000;
      g.finish();
      h->sequence.push_back(seg);
    }
    if (h->sequence.empty()) f.fail("sequence", "needs at least one segment");
    h->clip = h->sequence[0].clip;
    double blend_ms = h->blend_s * 1000;
    f.number("blend_ms", &blend_ms, 0, 1e5);
    h->blend_s = blend_ms / 1000;
  } else {
    if (f.has("blend_ms")) f.fail("blend_ms", "only a sequence blends");
    f.require("clip");
    f.file_path("clip", &h->clip);
  }
  std::string humanoid = h->humanoid;
  f.string("humanoid", &humanoid);
  if (humanoid != "auto") {
    f.file_path("humanoid", &h->humanoid);
  }
  f.vec3("position", &h->position);
  double yaw_deg = h->yaw / kDeg, offset_ms = h->time_offset_s * 1000;
  f.number("yaw_deg", &yaw_deg, -360, 360);
  // Negative: the person holds the clip's first frame until the clip starts (a person who waits,
  // then walks).
  f.number("time_offset_ms", &offset_ms, -1e6, 1e9);
  h->yaw = yaw_deg * kDeg;
  h->time_offset_s = offset_ms / 1000;
  double cross_ms = h->cross_time_s * 1000;
  f.vec3("cross_point", &h->cross_point);
  f.number("cross_time_ms", &cross_ms, -1, 1e9);
  if (f.has("cross_time_ms") != f.has("cross_point"))
    f.fail(f.has("cross_time_ms") ? "cross_time_ms" : "cross_point",
           "cross_point and cross_time_ms go together");
  h->cross_time_s = cross_ms < 0 ? -1 : cross_ms / 1000;
  f.finish();
}

void read_robot(YamlFields f, RobotSpec* r) {
  std::string task = "handover";
  f.require("task");
  f.choice("task", &task, {"handover", "crossing", "workcell"});
  r->task = task == "handover"   ? Task::kHandover
            : task == "workcell" ? Task::kWorkcell
                                 : Task::kCrossing;
  r->model = robots_dir() + (arm_task(r->task) ? "/ur5e.xml" : "/mobile_base.xml");
  f.file_path("model", &r->model);
  double yaw_deg = r->base_yaw / kDeg;
  if (arm_task(r->task)) {
    f.vec3("base_position", &r->base_position);
    f.number("base_yaw_deg", &yaw_deg, -360, 360);
    double lead_ms = r->lead_s * 1000, hold_ms = r->hold_s * 1000;
    if (r->task == Task::kHandover) {
      f.string("hand", &r->hand_joint);
      f.number("lead_ms", &lead_ms, 0, 5000);
    } else {
      f.require("stations");
      f.vec3_list("stations", &r->stations);
      if (r->stations.size() < 2) f.fail("stations", "a workcell needs at least two stations");
      f.integer("cycles", &r->cycles, 1, 100000);
    }
    f.number("hold_ms", &hold_ms, 0, 1e6);
    f.number("tolerance_m", &r->tolerance_m, 1e-3, 2);
    f.number("gain", &r->gain, 0.01, 100);
    f.number("max_tool_speed", &r->max_tool_speed, 0.01, 5);
    f.numbers("home_qpos_deg", &r->home_qpos, -360, 360);
    for (double& q : r->home_qpos) q *= kDeg;
    r->lead_s = lead_ms / 1000;
    r->hold_s = hold_ms / 1000;
  } else {
    f.vec3("start", &r->start);
    f.vec3("goal", &r->goal);
    f.number("cruise_speed", &r->cruise_speed, 0.01, 1.5);
    f.number("goal_tolerance_m", &r->goal_tolerance_m, 0.01, 5);
    if ((r->goal - r->start).head<2>().norm() < 1e-6) f.fail("goal", "must differ from start");
  }
  r->base_yaw = yaw_deg * kDeg;
  f.finish();
}

void read_forecaster(YamlFields f, ForecasterSpec* s) {
  std::string type = "motron";
  f.require("type");
  f.choice("type", &type, {"motron", "zero-velocity", "constant-velocity", "oracle", "none"});
  if (type == "motron") s->kind = ForecasterKind::kMotron;
  if (type == "zero-velocity") s->kind = ForecasterKind::kZeroVelocity;
  if (type == "constant-velocity") s->kind = ForecasterKind::kConstantVelocity;
  if (type == "oracle") s->kind = ForecasterKind::kOracle;
  if (type == "none") s->kind = ForecasterKind::kNone;
  if (s->kind == ForecasterKind::kMotron) {
    f.require("checkpoint");
    f.file_path("checkpoint", &s->checkpoint);
  } else {
    // Allowed (sweeps set it) and not loaded as a forecaster, but the held-out check judges the
    // clip against it whichever forecaster runs (runner_setup.cc).
    f.file_path("checkpoint", &s->checkpoint, false);
  }
  double horizon_ms = s->horizon_s * 1000;
  f.number("horizon_ms", &horizon_ms, 1, 10000);
  s->horizon_s = horizon_ms / 1000;
  f.number("fps", &s->fps, 1, 1000);
  f.integer("history", &s->history, 2, 10000);
  std::string occluded = s->occluded_input == OccludedInput::kIdentity ? "identity" : "last-seen";
  f.choice("occluded_input", &occluded, {"identity", "last-seen"});
  s->occluded_input =
      occluded == "identity" ? OccludedInput::kIdentity : OccludedInput::kHoldLastVisible;
  f.finish();
}

void read_safety(YamlFields f, SafetySpec* s) {
  std::string rule = safety_rule_name(s->rule);
  f.choice("rule", &rule, {"forecast", "iso", "none"});
  s->rule = rule == "forecast" ? SafetyRule::kForecast
            : rule == "iso"    ? SafetyRule::kIso
                               : SafetyRule::kNone;
  // Fields of earlier versions whose meaning is now taken by something else: refused by name
  // rather than as unknown, so an old file says what to change.
  if (f.has("slow_risk"))
    f.fail("slow_risk",
           "removed: the forecast rule now checks the speed scales listed in "
           "safety.candidates (docs/scenarios.md, \"Safety rules\")");
  if (f.has("stopping_ms"))
    f.fail("stopping_ms",
           "removed: the stopping time follows the robot's braking model "
           "(<robot>/deceleration_limit in the robot file)");
  if (f.has("intrusion_m"))
    f.fail("intrusion_m", "removed: C follows ISO 13855 from safety.detection_capability_mm");
  f.number("separation_m", &s->separation_m, 0, 5);
  f.integer("samples", &s->samples, 1, 4096);
  f.number("stop_risk", &s->stop_risk, 0, 1);
  f.numbers("candidates", &s->candidates, 1e-3, 1);
  if (s->candidates.empty()) f.fail("candidates", "must list at least one speed scale");
  for (size_t i = 1; i < s->candidates.size(); ++i)
    if (!(s->candidates[i] < s->candidates[i - 1]))
      f.fail("candidates", "must be in decreasing order (fastest first)");
  double horizon_ms = s->horizon_s * 1000, reaction_ms = s->reaction_s * 1000,
         resume_ms = s->resume_s * 1000, capability_mm = s->detection_capability_m * 1000;
  f.number("horizon_ms", &horizon_ms, 1, 10000);
  f.number("body_radius_m", &s->body_radius_m, 0, 1);
  f.number("human_speed", &s->human_speed, 0, 10);
  f.number("reaction_ms", &reaction_ms, 0, 2000);
  f.number("detection_capability_mm", &capability_mm, 1, 1000);
  f.number("resume_ms", &resume_ms, 0, 60000);
  std::string zone = zone_extent_name(s->zone);
  f.choice("zone", &zone, {"none", "hand", "forearm", "arm"});
  s->zone = zone == "none"      ? ZoneExtent::kNone
            : zone == "hand"    ? ZoneExtent::kHand
            : zone == "forearm" ? ZoneExtent::kForearm
                                : ZoneExtent::kArm;
  f.number("pfl_distance_m", &s->pfl_distance_m, 0, 5);
  f.number("pfl_speed", &s->pfl_speed, 0, 10);
  f.number("robot_caused_speed", &s->robot_caused_speed, 0, 10);
  s->horizon_s = horizon_ms / 1000;
  s->reaction_s = reaction_ms / 1000;
  s->resume_s = resume_ms / 1000;
  s->detection_capability_m = capability_mm / 1000;
  f.finish();
}

void read_render(YamlFields f, RenderSpec* r) {
  f.boolean("enabled", &r->enabled);
  f.integer("width", &r->width, 64, 3840);
  f.integer("height", &r->height, 64, 2160);
  f.choice("camera", &r->camera, {"fixed", "tracking", "interaction"});
  f.vec3("look_at", &r->look_at);
  f.number("distance", &r->distance, 0.1, 100);
  f.number("azimuth_deg", &r->azimuth, -360, 360);
  f.number("elevation_deg", &r->elevation, -90, 90);
  std::vector<double> ms;
  for (double h : r->horizons_s) ms.push_back(h * 1000);
  f.numbers("horizons_ms", &ms, 1, 10000, true);
  r->horizons_s.clear();
  for (double m : ms) r->horizons_s.push_back(m / 1000);
  f.integer("samples", &r->samples, 0, 256);
  f.choice("preset", &r->preset, {"fast", "quality"});
  f.finish();
}

void read_obstacle(YamlFields f, ObstacleSpec* o) {
  f.require("position");
  f.string("name", &o->name);
  f.choice("shape", &o->shape, {"box", "cylinder", "sphere"});
  f.vec3("position", &o->position);
  f.vec3("size", &o->size);
  for (int i = 0; i < 3; ++i)
    if (o->size[i] < 0) f.fail("size", "half sizes must be non-negative");
  double yaw_deg = 0;
  f.number("yaw_deg", &yaw_deg, -360, 360);
  o->yaw = yaw_deg * kDeg;
  f.finish();
}

}  // namespace

void read_occlusion(YamlFields f, OcclusionSpec* o) {
  f.require("type");
  f.choice("type", &o->type,
           {"random_dropout", "limbs", "line_of_sight", "rotation_noise", "dropped_frames"});
  if (o->type == "random_dropout") {
    f.number("rate", &o->dropout.rate, 0, 0.99);
    f.number("min_ms", &o->dropout.min_ms, 1, 1e6);
    f.number("max_ms", &o->dropout.max_ms, 1, 1e6);
    if (o->dropout.max_ms < o->dropout.min_ms) f.fail("max_ms", "must be at least min_ms");
    f.boolean("include_root", &o->dropout.include_root);
  } else if (o->type == "limbs") {
    f.require("windows");
    for (YamlFields w : f.list_of_maps("windows")) {
      LimbWindow lw;
      w.require("group");
      w.choice("group", &lw.group, limb_group_names());
      w.number("start_ms", &lw.start_ms, 0, 1e9);
      w.number("end_ms", &lw.end_ms, 0, 1e300);
      if (lw.end_ms <= lw.start_ms) w.fail("end_ms", "must be after start_ms");
      w.finish();
      o->limbs.push_back(lw);
    }
    if (o->limbs.empty()) f.fail("windows", "must list at least one window");
  } else if (o->type == "line_of_sight") {
    LineOfSightParams& p = o->line_of_sight;
    f.string("mount_body", &p.mount_body);
    f.vec3("position", &p.position);
    f.vec3("look_at", &p.look_at);
    f.vec3("forward", &p.forward_local);
    f.number("fov_deg", &p.fov_deg, 1, 360);
    f.number("range_m", &p.range_m, 0.1, 1000);
    f.boolean("self_occlusion", &p.self_occlusion);
    if (p.mount_body.empty() && (p.look_at - p.position).norm() < 1e-9)
      f.fail("look_at", "must differ from position");
  } else if (o->type == "rotation_noise") {
    double sigma_deg = 0;
    f.require("sigma_deg");
    f.number("sigma_deg", &sigma_deg, 0, 180);
    o->sigma = sigma_deg * kDeg;
  } else {
    f.require("rate");
    f.number("rate", &o->rate, 0, 0.99);
  }
  f.finish();
}

std::vector<ObstacleSpec> read_obstacles(YamlFields& f, const std::string& default_prefix) {
  std::vector<ObstacleSpec> out;
  for (YamlFields o : f.list_of_maps("obstacles")) {
    ObstacleSpec spec;
    read_obstacle(o, &spec);
    if (spec.name.empty()) spec.name = default_prefix + std::to_string(out.size());
    out.push_back(spec);
  }
  return out;
}

const char* task_name(Task t) {
  return t == Task::kHandover ? "handover" : t == Task::kWorkcell ? "workcell" : "crossing";
}

const char* forecaster_name(ForecasterKind k) {
  switch (k) {
    case ForecasterKind::kMotron:
      return "motron";
    case ForecasterKind::kZeroVelocity:
      return "zero-velocity";
    case ForecasterKind::kConstantVelocity:
      return "constant-velocity";
    case ForecasterKind::kOracle:
      return "oracle";
    case ForecasterKind::kNone:
      return "none";
  }
  return "?";
}

const char* zone_extent_name(ZoneExtent z) {
  switch (z) {
    case ZoneExtent::kNone:
      return "none";
    case ZoneExtent::kHand:
      return "hand";
    case ZoneExtent::kForearm:
      return "forearm";
    case ZoneExtent::kArm:
      return "arm";
  }
  return "?";
}

const char* safety_rule_name(SafetyRule r) {
  return r == SafetyRule::kForecast ? "forecast" : r == SafetyRule::kIso ? "iso" : "none";
}

std::string robots_dir() {
  const char* env = std::getenv("MOTRON_SOURCE_DIR");
  return std::string(env && *env ? env : MOTRON_SOURCE_DIR) + "/scenarios/robots";
}

Scenario parse_scenario(YAML::Node root, const std::string& path,
                        const std::set<std::string>& overridden) {
  auto ov = std::make_shared<const std::set<std::string>>(overridden);
  YamlFields f(root, path, "", ov);
  Scenario s;
  s.path = path;
  s.name = std::filesystem::path(path).stem().string();
  f.string("name", &s.name);
  f.uint64("seed", &s.seed);
  double duration_ms = s.duration_s * 1000, timestep_ms = s.timestep * 1000;
  f.require("duration_ms");
  f.number("duration_ms", &duration_ms, 1, 3.6e6);
  f.number("control_rate_hz", &s.control_rate, 1, 1000);
  f.integer("forecast_every", &s.forecast_every, 1, 100000);
  f.number("timestep_ms", &timestep_ms, 0.1, 20);
  s.duration_s = duration_ms / 1000;
  s.timestep = timestep_ms / 1000;
  const double control_dt = 1.0 / s.control_rate;
  if (std::fabs(control_dt / s.timestep - std::round(control_dt / s.timestep)) > 1e-6)
    f.fail("timestep_ms", "must divide the control period (1 / control_rate_hz) evenly");
  f.require("human");
  read_human(f.map("human"), &s.human);
  f.require("robot");
  read_robot(f.map("robot"), &s.robot);
  f.require("forecaster");
  read_forecaster(f.map("forecaster"), &s.forecaster);
  if (f.has("safety")) read_safety(f.map("safety"), &s.safety);
  for (YamlFields o : f.list_of_maps("occlusion")) {
    OcclusionSpec spec;
    read_occlusion(o, &spec);
    s.occlusion.push_back(spec);
  }
  s.obstacles = read_obstacles(f, "obstacle");
  std::vector<double> ms;
  for (double h : s.metric_horizons_s) ms.push_back(h * 1000);
  f.numbers("metric_horizons_ms", &ms, 1, 10000);
  s.metric_horizons_s.clear();
  for (double m : ms) s.metric_horizons_s.push_back(m / 1000);
  if (f.has("render")) read_render(f.map("render"), &s.render);
  f.finish();
  return s;
}

Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides) {
  YAML::Node root = load_yaml_file(path);
  std::set<std::string> keys;
  try {
    keys = apply_overrides(root, overrides);
  } catch (const Error& e) {
    throw Error(path + ": " + e.what());
  }
  return parse_scenario(root, path, keys);
}

}  // namespace motron::scenarios
