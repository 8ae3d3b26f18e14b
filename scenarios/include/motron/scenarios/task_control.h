// The robot's task controllers. Each computes a nominal (unscaled) command from what the robot
// believes about the human, exposes the pose that command would reach (for the safety layer),
// and applies the command scaled by the safety layer's speed factor.
//
// handover: resolved-rate control of the UR5e's tool site towards the target point (where the
//   forecast says the human's hand will be `lead_s` ahead): v = gain (p* - p_tool), clipped to
//   max_tool_speed; qdot = J^T (J J^T + lambda^2 I)^-1 v with J from mj_jacSite (damped least
//   squares, lambda = 0.05); per-joint velocity limits scale qdot down uniformly; the joint
//   targets of the position servos integrate s * qdot. Success: the tool stays within
//   tolerance_m of the TRUE hand for hold_s.
// crossing: the planar base drives straight from start to goal at cruise_speed (slowing to
//   2 m/s per metre left, i.e. within cruise_speed / 2 + 0.02 m of the goal), velocity actuators in world axes. Success: within goal_tolerance_m.
#pragma once

#include <mujoco/mujoco.h>

#include <memory>
#include <vector>

#include "motron/scenarios/scenario.h"
#include "motron/scenarios/scene.h"

namespace motron::scenarios {

struct TaskTarget {
  bool valid = false;
  Vec3d point = Vec3d::Zero();  // handover: where to bring the tool (world, metres)
};

class TaskController {
 public:
  virtual ~TaskController() = default;
  virtual void reset(mjData* d) = 0;
  // Nominal command for this control step from the state in d (after mj_forward).
  virtual void plan(const TaskTarget& target, const mjData* d) = 0;
  // Writes the scaled command to d->ctrl; dt = control period.
  virtual void apply(double scale, double dt, mjData* d) = 0;
  // The robot at the pose its nominal command reaches in tau seconds, into scratch (then
  // mj_kinematics).
  virtual void planned_pose(double tau, mjData* scratch) const = 0;
  // Nominal speed used by the ISO rule (m/s): the tool site's commanded speed for the arm, the
  // base's commanded speed for the mobile base.
  virtual double nominal_speed() const = 0;
  // True once the task is done; `truth` is the true target (handover: the true hand).
  virtual bool update_success(double t, double dt, const Vec3d& truth, const mjData* d) = 0;
  // Distance of the tool to the true target (handover) or of the base to the goal (crossing).
  virtual double task_error(const Vec3d& truth, const mjData* d) const = 0;
};

std::unique_ptr<TaskController> make_task_controller(const Scenario& s, const Scene& scene);

}  // namespace motron::scenarios
