// The robot's task controllers. Each integrates a commanded joint state (positions and the
// velocity held over one control period) under the robot's braking model, computes its nominal
// command from that commanded state, and can roll its own control law out into the future, so
// the safety layer judges exactly the trajectory the robot would fly.
//
// Braking model: every change of the commanded joint velocity over one control period is at
// most deceleration_limit x dt per joint (<robot>/deceleration_limit in the robot file),
// scaled uniformly over the joints so that braking keeps the direction of motion. The same
// limit bounds speeding up. A stop therefore takes max_i |qdot_i| / a_i and covers half the
// distance of moving on at constant speed for that time.
//
// handover: resolved-rate control of the UR5e's tool site towards the target point (where the
//   forecast says the human's hand will be `lead_s` ahead): v = gain (p* - p_tool), clipped to
//   max_tool_speed; qdot = J^T (J J^T + lambda^2 I)^-1 v with J from mj_jacSite (damped least
//   squares, lambda = 0.05) at the commanded joint positions; per-joint velocity limits scale
//   qdot down uniformly; the joint targets of the position servos integrate the commanded
//   velocity. Success: the tool stays within tolerance_m of the TRUE hand for hold_s.
// workcell: the same arm law towards the stations in turn (pick and place), each held for hold_s
//   within tolerance_m; a cycle is one visit to every station. Success: robot.cycles cycles.
// crossing: the planar base drives straight from start to goal at cruise_speed (slowing to
//   2 m/s per metre left, i.e. within cruise_speed / 2 + 0.02 m of the goal), velocity actuators
//   in world axes driven with the commanded velocity. Success: within goal_tolerance_m.
#pragma once

#include <mujoco/mujoco.h>

#include <memory>
#include <vector>

#include "motron/scenarios/scenario/scenario.h"
#include "motron/scenarios/scene/scene.h"

namespace motron::scenarios {

struct TaskTarget {
  bool valid = false;
  Vec3d point = Vec3d::Zero();  // handover: where to bring the tool (world, metres)
};

// What a command pursues: the task, or the task's evasive motion (the base drives back
// towards its start, the arm retracts to its home pose), which the safety layer may choose
// when neither going on nor stopping is verified.
enum class Motion { kTask, kEvade };

// The commanded motion of the robot's joints (joint order of RobotBinding).
struct CommandState {
  std::vector<double> q;     // commanded joint positions (rad or m)
  std::vector<double> qdot;  // commanded joint velocities, held over the current control period
};

class TaskController {
 public:
  TaskController(const Scene& scene, double control_period);
  virtual ~TaskController();
  TaskController(const TaskController&) = delete;
  TaskController& operator=(const TaskController&) = delete;

  virtual void reset(mjData* d) = 0;
  // The nominal (unscaled) command of this control step, from the commanded state.
  void plan(const TaskTarget& target);
  // Advances the commanded state by one control period towards `scale` times the nominal
  // command (under the braking model) and writes d->ctrl.
  void apply(double scale, mjData* d, Motion motion = Motion::kTask);

  // The control law rolled out from the current commanded state: `scale` times the law's
  // command (re-evaluated every control period) for hold_s, then braking to a stop under the
  // braking model, then standing. Writes the joint positions at times taus[i] (seconds from
  // now, ascending) to out[i * joints + j].
  void rollout(double scale, double hold_s, const std::vector<double>& taus,
               std::vector<double>* out, Motion motion = Motion::kTask) const;
  // The robot at joint positions q (one row of rollout's output) into scratch, then
  // mj_kinematics.
  void place(const double* q, mjData* scratch) const;

  int joints() const { return int(state_.q.size()); }
  const CommandState& state() const { return state_; }
  double control_period() const { return dt_; }
  // Speed of the fastest point the task watches (the tool site for the arm, the base for the
  // crossing) under the nominal command, unscaled (m/s).
  double nominal_speed() const { return nominal_speed_; }
  // The same point's speed, and the time to brake to a stop, after one control period towards
  // `scale` times the nominal command: what the ISO rule charges for that scale.
  struct AfterPeriod {
    double speed = 0;          // m/s
    double stopping_time = 0;  // s
  };
  AfterPeriod after_period(double scale) const;
  // Where the tool is at the commanded state (handover), for the power-and-force-limiting zone.
  virtual bool tool_position(Vec3d* p) const {
    (void)p;
    return false;
  }

  // The target the law pursues this step, given the runner's (the forecast hand for a
  // handover): a task with its own targets (the workcell's stations) replaces it.
  virtual TaskTarget aim(const TaskTarget& given) const { return given; }
  // Completed work cycles (workcell), or -1 for a task without cycles.
  virtual int cycles_done() const { return -1; }

  // True once the task is done; `truth` is the true target (handover: the true hand).
  virtual bool update_success(double t, double dt, const Vec3d& truth, const mjData* d) = 0;
  // Distance of the tool to the true target (handover) or of the base to the goal (crossing).
  virtual double task_error(const Vec3d& truth, const mjData* d) const = 0;

 protected:
  // The task's command law: the nominal joint velocity at commanded positions q.
  virtual void law(const std::vector<double>& q, std::vector<double>* qdot) const = 0;
  // The evasive motion's law, in the same terms.
  virtual void evade_law(const std::vector<double>& q, std::vector<double>* qdot) const = 0;
  // Speed of the watched point for joint velocity qdot at the current commanded state.
  virtual double point_speed(const std::vector<double>& qdot) const = 0;
  // Writes the commanded state to the actuators.
  virtual void write_ctrl(mjData* d) const = 0;

  // One control period of the command: velocity towards `desired` under the braking model,
  // positions integrated and clamped to the joint ranges.
  void step(std::vector<double>* q, std::vector<double>* qdot,
            const std::vector<double>& desired) const;

  const mjModel* m_;
  RobotBinding r_;
  double dt_;
  CommandState state_;
  TaskTarget target_;
  std::vector<double> nominal_;  // the law's joint velocity at the current commanded state
  double nominal_speed_ = 0;
  mjData* scratch_ = nullptr;  // kinematics of commanded states (the law, tool position)
};

std::unique_ptr<TaskController> make_task_controller(const Scenario& s, const Scene& scene);

}  // namespace motron::scenarios
