// Occlusion and sensor models (issue 7, item 3). Each model degrades an Observation in place:
// it may clear visibility flags, perturb visible rotations, or mark the whole frame dropped.
// Models compose in the order they are listed in the scenario (an OcclusionStack), and every
// random choice comes from the model's own TrainRng seeded from (scenario seed, model index),
// so the same seed gives the same masks whatever other models are present.
//
// The per-frame, per-joint visibility mask that results is recorded with the run.
#pragma once

#include <mujoco/mujoco.h>

#include <memory>
#include <string>
#include <vector>

#include "motron/model/train_rng.h"
#include "motron/quat.h"
#include "motron/scenarios/occlusion/observation.h"
#include "motron/skeleton.h"

namespace motron::scenarios {

// What a model may look at when degrading the observation of one control step.
struct SensorContext {
  const Skeleton* skeleton = nullptr;
  int step = 0;        // control step index, 0-based
  double time_s = 0;   // scenario time of the step
  double dt_s = 0.04;  // control period
  // The scene at this step (human placed at the true pose, robot at its current state, after
  // mj_forward or mj_kinematics): used by line of sight. May be null for models that need none.
  const mjModel* model = nullptr;
  const mjData* data = nullptr;
  // True world position of every skeleton joint at this step (metres).
  const std::vector<Vec3d>* joint_world = nullptr;
  // MuJoCo body id of every skeleton joint, and the body ids of the human (root body and its
  // descendants) and of the robot (its base body and descendants). Line of sight uses them.
  const std::vector<int>* joint_body = nullptr;
  int human_root_body = -1;
  int robot_root_body = -1;
};

class OcclusionModel {
 public:
  virtual ~OcclusionModel() = default;
  virtual std::string name() const = 0;
  // Degrades `obs` (already filled with the true pose, all joints visible, for the first model).
  virtual void apply(const SensorContext& ctx, Observation* obs) = 0;
};

// (a) Random joint dropout as in the paper's node dropout, made a process in time: each dynamic
// joint independently alternates between visible and occluded stretches. An occluded stretch
// lasts a whole number of control steps drawn uniformly from [min_ms, max_ms]; a new one starts
// with the per-step probability that makes the long-run occluded fraction equal `rate`. At any
// query, an occluded joint has therefore been hidden for a random stretch ending at the present,
// which is what the paper's training-time dropout shows the network.
struct RandomDropoutParams {
  double rate = 0.2;          // long-run fraction of time each joint is occluded, [0, 1)
  double min_ms = 40;         // shortest stretch
  double max_ms = 2000;       // longest stretch
  bool include_root = false;  // occlude joint 0 too (its position stays known)
};
// The joints it acts on: every dynamic joint but the root, and joint 0 only with include_root.
// Each of them draws the same numbers at every step, occluded or not, and the model never reads
// the flags, so its masks do not depend on the other models of a stack. Throws motron::Error
// for a rate outside [0, 1) or min_ms > max_ms; stretch bounds are whole control steps
// (rounded, at least 1), taken from ctx.dt_s. A visible step separates two stretches, so the
// fraction cannot exceed E[L] / (E[L] + 1) (L the stretch length in steps); higher rates
// saturate there.
std::unique_ptr<OcclusionModel> make_random_dropout(const RandomDropoutParams& p, uint64_t seed);

// (b) Named limb groups over time windows: every joint of the group is occluded for
// start_ms <= t < end_ms (t = ctx.time_s; compared within 1 ns, so that step * dt rounding
// does not move a boundary by a step). Groups are resolved here: unknown names throw.
struct LimbWindow {
  std::string group;  // see limb_group_joints
  double start_ms = 0;
  double end_ms = 1e300;
};
std::unique_ptr<OcclusionModel> make_limb_occlusion(const Skeleton& skeleton,
                                                    const std::vector<LimbWindow>& windows);
// Joints of a named group, ascending: left_arm, right_arm, left_leg, right_leg, head, torso,
// arms, legs. Resolved from joint names (side markers and common H3.6M/Bandai names):
//   left_arm  the shallowest left shoulder/clavicle/collar/upper-arm joint and its descendants
//   left_leg  the shallowest left up-leg/upper-leg/hip/thigh joint and its descendants
//   head      the neck (else the head) and its descendants, minus the arms if they hang there
//   torso     the joints between the root and the neck, both excluded
//   arms, legs both sides.
// Static descendants (end sites) are included. Throws motron::Error listing the valid names if
// the name is unknown or the skeleton has no such limb.
std::vector<int> limb_group_joints(const Skeleton& skeleton, const std::string& group);
const std::vector<std::string>& limb_group_names();

// (c) Line of sight from a sensor: a joint is occluded when the ray from the sensor to the
// joint's world position is blocked before the joint (by more than 2 cm, so that a joint on a
// surface is not hidden by it) by any geom that is not the human's: the robot, obstacles, and
// planes too, which in practice only matters for a sensor looking at a joint below the floor.
// MuJoCo's ray skips invisible geoms (alpha 0) and the mount body's geoms. With
// `self_occlusion` the human's own body blocks too, except the geoms of the joint's own body,
// its parent's body, and any human geom the joint lies within 2 cm of (a joint sits inside the
// capsules that meet there). Joints outside the field-of-view cone or beyond the range are
// occluded too. Needs ctx.model, data, joint_world, joint_body and human_root_body.
struct LineOfSightParams {
  // Sensor pose: fixed in the world, or mounted on a body (e.g. the robot's) with a local offset.
  std::string mount_body;                // "" = world
  Vec3d position = Vec3d(2.5, 0, 1.5);   // metres: world, or in the mount body's frame
  Vec3d look_at = Vec3d(0, 0, 1.0);      // world point the sensor faces (fixed sensors)
  Vec3d forward_local = Vec3d(1, 0, 0);  // mounted sensors: optical axis in the body frame
  double fov_deg = 90;                   // full cone angle; 360 = no limit
  double range_m = 8;                    // beyond this a joint is not seen
  bool self_occlusion = false;
};
std::unique_ptr<OcclusionModel> make_line_of_sight(const LineOfSightParams& p);

// Where the sensor is and where it looks at this step: world position, unit optical axis, and
// the mount body id (-1 for a fixed sensor). Throws motron::Error for an unknown mount body or
// a fixed sensor whose look_at equals its position.
struct SensorPose {
  Vec3d position = Vec3d::Zero();
  Vec3d axis = Vec3d::UnitX();
  int mount_body = -1;
};
SensorPose sensor_pose(const LineOfSightParams& p, const mjModel* m, const mjData* d);

// Throws motron::Error("sensor at (x, y, z) is inside geom 'NAME'") if the sensor position lies
// inside a visible geom other than the mount body's (its rays would stop at that geom's inside
// surface and every joint would read as occluded). Exact for planes (the half-space below),
// spheres, capsules, cylinders, ellipsoids and boxes; meshes and height fields are not checked.
void check_sensor_clear(const mjModel* m, const mjData* d, const Vec3d& sensor_pos, int mount_body);

// (d) Gaussian rotation noise on visible joints: q <- Exp(e) (x) q, e ~ N(0, sigma^2 I3).
std::unique_ptr<OcclusionModel> make_rotation_noise(double sigma_rad, uint64_t seed);

// (e) Dropped frames: with probability `rate` per control step the whole frame is lost
// (obs->dropped = true; the streaming forecaster then holds the last observation).
std::unique_ptr<OcclusionModel> make_dropped_frames(double rate, uint64_t seed);

// Applies models in order.
class OcclusionStack {
 public:
  void add(std::unique_ptr<OcclusionModel> m) { models_.push_back(std::move(m)); }
  void apply(const SensorContext& ctx, Observation* obs) {
    for (auto& m : models_) m->apply(ctx, obs);
  }
  size_t size() const { return models_.size(); }
  const OcclusionModel& at(size_t i) const { return *models_[i]; }

 private:
  std::vector<std::unique_ptr<OcclusionModel>> models_;
};

}  // namespace motron::scenarios
