// Speed and separation monitoring in the spirit of ISO/TS 15066, in two flavours:
//
// Forecast-aware (rule "forecast"): S futures are drawn from the forecaster's distribution (root
// motion included; a deterministic forecast is one sample of weight 1), placed in the world by
// forward kinematics, and for every future model step up to `horizon_s` the layer estimates the
// probability that any human joint point (inflated by body_radius) comes within the protective
// separation distance of the robot's *planned* geometry at that step (the robot at the pose its
// nominal, unscaled command would reach). The risk is the largest of these probabilities, and
// the present observation counts as a certain sample at step 0. Speed is scaled by
// 1 - (risk - slow_risk) / (stop_risk - slow_risk) between the two thresholds; at stop_risk the
// robot makes a protective stop, held for at least resume_s.
//
// Worst case (rule "iso"): the classical rule with no forecast. The protective separation
// distance for robot speed v is S_p(v) = v_h (T_r + T_s) + v (T_r + T_s / 2) + C + separation,
// with the ISO 13855 human speed v_h = 1.6 m/s; the robot may move at the largest v with
// S_p(v) <= the current distance between the visible human points and the robot, and stops
// when even v = 0 does not satisfy it.
//
// Joints listed as exempt (the hand a handover must reach and its forearm) take no part.
#pragma once

#include <mujoco/mujoco.h>

#include <functional>
#include <vector>

#include "motron/eval/forecaster.h"
#include "motron/scenarios/observation.h"
#include "motron/scenarios/scenario.h"
#include "motron/skeleton.h"

namespace motron::scenarios {

struct SafetyDecision {
  double scale = 1;          // speed scale in [0, 1]
  bool stop = false;         // protective stop (scale 0)
  double risk = 0;           // forecast rule: estimated probability of a violation
  double allowed_speed = 0;  // iso rule: the largest robot speed the separation allows (m/s)
};

// Places the robot at its planned pose `tau` seconds ahead into `scratch` and runs
// mj_kinematics (the human's qpos in `scratch` is not read).
using RobotPlan = std::function<void(double tau, mjData* scratch)>;

class SafetyLayer {
 public:
  SafetyLayer(const SafetySpec& spec, const mjModel* model, const Skeleton& skeleton,
              std::vector<int> robot_geoms, std::vector<int> exempt_joints);

  // Rule "forecast". `forecast` may be null (no forecaster: only the present counts);
  // present_s is the time of the forecast's last history frame;
  // `observed_world` are the observed joint positions (visible ones are used); step_s is the
  // forecast's step; `root_rotation` the observed root orientation, used when the forecast
  // does not forecast joint 0.
  SafetyDecision forecast_rule(double t, const Forecast* forecast, double present_s, double step_s,
                               const Observation& obs, const std::vector<Vec3d>& observed_world,
                               const RobotPlan& plan, uint64_t sample_seed);
  // Rule "iso". `robot_speed` = the robot's nominal speed of the fastest point (m/s).
  SafetyDecision iso_rule(double t, const Observation& obs,
                          const std::vector<Vec3d>& observed_world, const mjData* now,
                          double robot_speed);

  // Minimum distance from the non-exempt points to the robot geoms in `d` (inflation included).
  double clearance(const mjData* d, const std::vector<Vec3d>& points,
                   const std::vector<uint8_t>* visible) const;

  // True when some non-exempt point (inflated) is closer than `limit` to a robot geom in d:
  // bounding spheres first, exact distances only near them, stopping at the first hit.
  bool any_within(const mjData* d, const std::vector<Vec3d>& points,
                  const std::vector<uint8_t>* visible, double limit) const;

  const SafetySpec& spec() const { return spec_; }

 private:
  SafetyDecision finish(double t, double risk_or_scale, bool by_risk);
  SafetySpec spec_;
  const mjModel* m_;
  Skeleton skel_;
  std::vector<int> geoms_;
  std::vector<uint8_t> exempt_;
  mjData* scratch_ = nullptr;
  double stop_until_ = -1;
  // Reused buffers (the control loop does not allocate after warm-up).
  std::vector<PoseSequence> samples_;
  std::vector<int> modes_;
  std::vector<Vec3d> pos_;
  std::vector<Quatd> rot_, local_;

 public:
  ~SafetyLayer();
  SafetyLayer(const SafetyLayer&) = delete;
  SafetyLayer& operator=(const SafetyLayer&) = delete;
};

}  // namespace motron::scenarios
