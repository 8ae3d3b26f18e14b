// A scenario: one human replayed from motion capture and one robot with its task in a MuJoCo
// scene, the sensor and occlusion models that degrade what the robot sees, the forecaster the
// robot queries, the safety layer, and what the run writes. Read from YAML (scenario_yaml.h);
// every field is documented in docs/scenarios.md with its unit and default.
//
// Units: SI inside (metres, seconds, radians); the file gives durations in milliseconds
// (`*_ms`) and angles in degrees (`*_deg`), converted on reading.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "motron/eval/forecaster.h"
#include "motron/quat.h"
#include "motron/scenarios/occlusion/occlusion.h"

namespace motron::scenarios {

// One cut of a clip in a sequence (human.sequence): clip time from_s to to_s (< 0: the end).
struct ClipSegmentSpec {
  std::string clip;  // resolved path
  double from_s = 0;
  double to_s = -1;
};

struct HumanSpec {
  std::string clip;  // mocap file (BVH, H3.6M text, .mclip), resolved path; with a
                     // sequence, its first segment's clip
  // A story told by several clips (motron/clip_sequence.h): played in order, each root-aligned
  // to the one before and cross-faded over blend_s. Empty: `clip` alone, whole.
  std::vector<ClipSegmentSpec> sequence;
  double blend_s = 0.5;
  std::string humanoid = "auto";   // "auto" = generated from the clip's skeleton, or an MJCF
  Vec3d position = Vec3d::Zero();  // where the clip's first-frame root lands (x, y; z offset)
  double yaw = 0;                  // rotation of the whole clip about +z (radians)
  double time_offset_s = 0;        // clip time shown at scenario time 0
  // Crossing by design: when cross_time_s >= 0 the placed clip is shifted (after yaw and
  // position) so that its root passes cross_point (x, y) at scenario time cross_time_s.
  Vec3d cross_point = Vec3d::Zero();
  double cross_time_s = -1;
};

enum class Task { kHandover, kCrossing, kWorkcell };
const char* task_name(Task t);
// The tasks of the UR5e arm (the rest drive the mobile base).
inline bool arm_task(Task t) {
  return t == Task::kHandover || t == Task::kWorkcell;
}

struct RobotSpec {
  Task task = Task::kHandover;
  std::string model;  // robot MJCF (default by task: scenarios/robots/*.xml)
  Vec3d base_position = Vec3d(0, 0, 0);
  double base_yaw = 0;  // radians
  // handover: reach the human's hand where the forecast says it will be
  std::string hand_joint = "right_hand";  // "right_hand", "left_hand" or a skeleton joint name
  double lead_s = 0.4;                    // aim at the forecast hand this far ahead
  double tolerance_m = 0.10;              // success radius around the true hand
  double hold_s = 0.2;                    // ... held this long
  double gain = 3.0;                      // resolved-rate gain (1/s)
  double max_tool_speed = 1.0;            // m/s
  std::vector<double> home_qpos;          // arm joints at the start (radians); empty = built-in
  // workcell: the stations the tool serves in turn (world, metres; tolerance_m and hold_s as
  // above), and how many cycles (visits to every station) complete the task
  std::vector<Vec3d> stations;
  int cycles = 3;
  // crossing: drive from start to goal across the human's path
  Vec3d start = Vec3d(0, -3, 0);  // x, y (z ignored)
  Vec3d goal = Vec3d(0, 3, 0);
  double cruise_speed = 1.0;  // m/s
  double goal_tolerance_m = 0.15;
};

enum class ForecasterKind { kMotron, kZeroVelocity, kConstantVelocity, kOracle, kNone };
const char* forecaster_name(ForecasterKind k);

struct ForecasterSpec {
  ForecasterKind kind = ForecasterKind::kMotron;
  std::string checkpoint;  // motron: resolved path
  double horizon_s = 1.0;  // how far each query forecasts
  double fps = 25;         // model rate of the baselines/oracle (Motron: its own)
  int history = 50;        // baselines/oracle history frames (Motron: its own)
  // How Motron takes an occluded joint: the identity (what node dropout trains) or the last
  // value seen. The baselines always hold the last value seen.
  OccludedInput occluded_input = OccludedInput::kIdentity;
};

enum class SafetyRule { kForecast, kIso, kNone };
const char* safety_rule_name(SafetyRule r);

// Which human joints the separation rules leave out (the collaborative zone of a handover, in
// which ISO/TS 15066 power and force limiting replaces separation): nothing, the handover hand
// and its wrist (the hand joint and everything below it), the forearm too (from the elbow
// down), or the whole arm from the shoulder down.
enum class ZoneExtent { kNone, kHand, kForearm, kArm };
const char* zone_extent_name(ZoneExtent z);

struct SafetySpec {
  SafetyRule rule = SafetyRule::kForecast;
  double separation_m = 0.3;    // protective separation distance
  int samples = 32;             // forecast samples S (root motion included)
  double stop_risk = 0.2;       // a candidate is taken only when its risk is at most this
  double horizon_s = 0.9;       // how far ahead each candidate is checked
  double body_radius_m = 0.08;  // radius added around every human joint point
  // The candidate speed scales of the forecast rule, fastest first; braking now is always the
  // last resort (docs/scenarios.md, "Safety rules").
  std::vector<double> candidates = {1.0, 0.75, 0.5, 0.25};
  // ISO 13855 human speed, used by the ISO rule and by every reachable-set bound.
  double human_speed = 1.6;  // m/s
  // T_r: sensing plus computation. The loop delivers each observation this late (rounded up to
  // whole control periods), and both rules charge it.
  double reaction_s = 0.08;
  // ISO 13855 detection capability of the sensor; the ISO rule's intrusion distance C follows
  // from it (motron/scenarios/safety/iso_limits.h).
  double detection_capability_m = 0.04;
  double resume_s = 0.5;  // a protective stop lasts at least this long
  // Collaborative zone (handover): the joints left out, the distance to the zone within which the
  // tool is limited to the power-and-force-limiting speed, and that speed (0 = derived from
  // ISO/TS 15066's transient contact limits for the hand and the robot's mass).
  ZoneExtent zone = ZoneExtent::kHand;
  double pfl_distance_m = 0.25;
  double pfl_speed = 0;
  // Contact classes: robot-caused when the robot's surface moves towards the person faster
  // than this at the contact point, human-caused otherwise.
  double robot_caused_speed = 0.1;  // m/s
};

struct OcclusionSpec {
  std::string type;  // random_dropout | limbs | line_of_sight | rotation_noise | dropped_frames
  RandomDropoutParams dropout;
  std::vector<LimbWindow> limbs;
  LineOfSightParams line_of_sight;
  double sigma = 0;  // rotation_noise (radians)
  double rate = 0;   // dropped_frames
};

struct ObstacleSpec {
  std::string name;
  std::string shape = "box";  // box | cylinder | sphere
  Vec3d position = Vec3d::Zero();
  Vec3d size = Vec3d(0.2, 0.2, 0.5);  // MuJoCo half sizes
  double yaw = 0;
};

struct RenderSpec {
  bool enabled = false;
  int width = 640, height = 480;
  std::string camera = "fixed";
  Vec3d look_at = Vec3d(0, 0, 0.9);
  double distance = 6.0, azimuth = 135, elevation = -25;  // metres, degrees
  std::vector<double> horizons_s = {0.5, 1.0};
  int samples = 8;  // sampled poses per horizon, coloured by their mode
  std::string preset = "fast";
};

struct Scenario {
  std::string path;  // the file it came from (messages)
  std::string name;
  uint64_t seed = 1;
  double duration_s = 8.0;
  double control_rate = 25;  // Hz
  int forecast_every = 1;    // forecast every N control steps
  double timestep = 0.004;   // physics step (s)
  HumanSpec human;
  RobotSpec robot;
  ForecasterSpec forecaster;
  SafetySpec safety;
  std::vector<OcclusionSpec> occlusion;
  std::vector<ObstacleSpec> obstacles;
  std::vector<double> metric_horizons_s = {0.08, 0.16, 0.32, 0.4, 0.56, 0.72, 0.88, 1.0};
  RenderSpec render;
};

}  // namespace motron::scenarios
