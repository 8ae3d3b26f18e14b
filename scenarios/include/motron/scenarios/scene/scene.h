// One MuJoCo scene for a scenario: the replayed humanoid, the robot and the obstacles.
//
// Composition: the humanoid is generated from the clip's skeleton with the prefix "human/" and
// the scene settings of sim/mjcf_humanoid.h (floor, light, sky, off-screen size); the robot's
// MJCF file is merged in by copying the children of its <default>, <asset>, <custom>,
// <worldbody>, <contact> and <actuator> sections (tinyxml2 DeepClone), its base body placed at
// the scenario's pose; obstacles become static bodies "obstacle/NAME".
//
// The human is kinematic: the runner writes its qpos from the clip before every physics step.
// Its geoms get contype 2 / conaffinity 0, so they collide with nothing but the robot (whose
// geoms carry conaffinity bit 2). Human–robot contacts are DETECTED, NOT RESOLVED: the human
// geoms get margin `kProximityMargin` (1.5 m) and gap 1001.5 m. MuJoCo 2.2.2 lists a pair
// closer than the margin in mjData.contact and makes it active only when dist < margin - gap
// (here -1000 m), so every human–robot pair within 1.5 m is listed with its signed distance and
// none is ever active: a penetration exerts no force on either body (the walk clip through a
// free-standing base moves it 0 m). The runner reads the minimum human–robot distance from
// there, and the contact log (contacts.h) classifies the penetrating pairs (distance < 0).
#pragma once

#include <mujoco/mujoco.h>

#include <string>
#include <vector>

#include "motron/clip.h"
#include "motron/scenarios/scenario/scenario.h"
#include "motron/sim/mujoco_util.h"
#include "motron/sim/replay.h"

namespace motron::scenarios {

constexpr double kProximityMargin = 1.5;  // metres: distances beyond are reported as >= this

struct RobotBinding {
  int root_body = -1;                      // the robot's base body
  std::vector<int> joints;                 // robot joints (hinge/slide), in model order
  std::vector<int> qpos, dof;              // their qpos / dof addresses
  std::vector<int> actuators;              // actuator driving each joint (-1 if none)
  std::vector<double> range_lo, range_hi;  // joint ranges (-inf/+inf when unlimited)
  std::vector<double> velocity_limit;      // from <custom> NAME/velocity_limit, else +inf
  std::vector<double> deceleration_limit;  // from <custom> NAME/deceleration_limit (required)
  int tool_site = -1;                      // handover: "ur5e/tool"-like site (the "*tool" site)
  std::vector<int> geoms;                  // collision geoms of the robot
};

class Scene {
 public:
  // `clip` is the placed clip (world coordinates). Throws motron::Error naming the scenario
  // file and field for a robot model without the task's site or actuators, and for MuJoCo
  // compile errors.
  Scene(const Scenario& scenario, const Clip& clip);

  const mjModel* model() const { return model_.get(); }
  const std::string& xml() const { return xml_; }
  const sim::HumanoidReplay& human() const { return *replay_; }
  const std::string& human_prefix() const { return prefix_; }
  int human_root_body() const { return human_root_; }
  const std::vector<int>& joint_body() const { return joint_body_; }
  bool is_human_body(int body) const;
  bool is_robot_body(int body) const;
  const RobotBinding& robot() const { return robot_; }

 private:
  sim::ModelPtr model_;
  std::string xml_, prefix_;
  std::unique_ptr<sim::HumanoidReplay> replay_;
  int human_root_ = -1;
  std::vector<int> joint_body_;
  RobotBinding robot_;
};

// The scenario's clip placed in the world (human.position / yaw / time offset applied) and
// checked against the history the forecaster needs.
Clip place_clip(const Scenario& scenario, const Clip& clip);

}  // namespace motron::scenarios
