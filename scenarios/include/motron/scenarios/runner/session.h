// A scenario run one control step at a time (the Python module's Scenario environment,
// docs/python.md): the setup, the stages and the outputs of run_scenario (runner.h), with each
// control step split at the safety decision, so that a caller can read what the robot knows
// there and replace the speed scale the robot then moves at.
//
// Stepped to the end with no replacement it is run_scenario: the same results.csv byte for byte
// (tested). With a replacement the safety figures of results.csv (protective_stops,
// mean_speed_scale, risk) stay those of the safety layer's own decisions, everything physical
// (distances, contacts, the task) follows the scale applied.
#pragma once

#include <memory>
#include <vector>

#include "motron/eval/forecaster.h"
#include "motron/scenarios/occlusion/observation.h"
#include "motron/scenarios/runner/runner.h"
#include "motron/scenarios/safety/safety.h"
#include "motron/scenarios/scenario/scenario.h"

namespace motron::scenarios {

class ScenarioSession {
 public:
  // Sets the run up (as run_scenario does) and runs the first step to its safety decision.
  ScenarioSession(const Scenario& scenario, const RunOptions& options);
  ~ScenarioSession();

  // Finishes the current step with the safety layer's decision (scale == nullptr) or with the
  // speed scale *scale (clamped to [0, 1]) passed through it: the robot moves at the smaller of
  // *scale and the layer's scale (safety.rule none: *scale), then runs the next step to its
  // decision unless the run ended: the task succeeded at this step (success(), no physics
  // follows, as in run_scenario) or the scenario's duration is used up. At the end the run-level
  // figures are made and the files written (summary()). Throws motron::Error after the end.
  void step(const double* scale);

  bool finished() const;
  bool success() const;
  long step_index() const;  // the current control step k (steps done once finished)
  long max_steps() const;   // control steps of the scenario's duration
  double time_s() const;    // scenario time of the current step
  double control_period_s() const;

  // At the current step's decision point:
  const Scenario& scenario() const;
  const Skeleton& skeleton() const;
  bool delivered() const;                            // an observation has reached the robot
  const Observation& observation() const;            // the latest delivered (held after a drop)
  const std::vector<Vec3d>& observed_world() const;  // its joints in the world (FK)
  const std::vector<Quatd>& true_local() const;      // the human's true pose
  const Vec3d& true_root() const;
  const std::vector<Vec3d>& true_world() const;
  const Forecast* forecast() const;  // the latest forecast (null before the first query)
  double forecast_present_s() const;
  bool forecast_padded() const;
  const SafetyDecision& decision() const;  // the safety layer's
  double distance_m() const;               // human–robot distance outside the handover zone
  double task_error_m() const;             // the task's error against the truth (before physics)
  long contact_steps() const;              // control steps with a human–robot contact so far
  // The robot's joint positions and velocities (its qpos/dof addresses, model order).
  void robot_state(std::vector<double>* qpos, std::vector<double>* qvel) const;

  // After finished(): metrics, timings and results.csv's text, as run_scenario returns them.
  const RunSummary& summary() const;

 private:
  struct Impl;
  void begin_step();
  std::unique_ptr<Impl> impl_;
};

}  // namespace motron::scenarios
