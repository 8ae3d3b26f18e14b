// Pieces of a scenario run (runner.cc sequences them): what is built once (Setup,
// runner_setup.cc), what the stages of the control loop hand to each other (RunState), the
// stages themselves (runner_stages.cc) and the outputs written at the end (runner_outputs.cc).
#pragma once

#include <chrono>
#include <cstdint>
#include <limits>
#include <memory>
#include <sstream>
#include <vector>

#include "motron/eval/streaming_forecaster.h"
#include "motron/scenarios/scene/contacts.h"
#include "motron/scenarios/runner/forecaster_setup.h"
#include "motron/scenarios/occlusion/occlusion.h"
#include "motron/scenarios/runner/run_render.h"
#include "motron/scenarios/runner/runner.h"
#include "motron/scenarios/safety/safety.h"
#include "motron/scenarios/scene/scene.h"
#include "motron/scenarios/scene/task_control.h"
#include "motron/sim/mujoco_util.h"

namespace motron::scenarios::runner {

using Clock = std::chrono::steady_clock;

// SplitMix64 of (seed, salt): independent random streams per occlusion model and per step.
uint64_t mix_seed(uint64_t seed, uint64_t salt);

// Adds the wall time of its scope to one stage of timings.csv.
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
  std::vector<int> exempt;  // the handover zone's joints
  int hand = -1;            // the joint a handover reaches for
  double intrusion_m = 0;   // ISO 13855 C for the sensor's detection capability
  double pfl_speed = 0;     // the tool's speed limit near the zone (m/s)
  int latency_steps = 0;    // observations arrive this many control periods late (T_r)
  // The clip against forecaster.checkpoint's training data (held_out.h); "" without one.
  std::string clip_split;

  explicit Setup(const Scenario& scenario);
};

// The sensor must not sit inside a body: checked with the robot at its start pose and the
// human at its first pose.
void check_sensors(const Setup& st, mjData* d);

// Writes the human's true pose at time t into d's qpos (velocities zero: kinematic) and
// returns it in *local / *root.
void place_human(const Setup& st, double t, mjData* d, std::vector<Quatd>* local, Vec3d* root);

// Figures summed over the steps of a run, turned into results rows by finish_metrics.
struct Tallies {
  double min_dist = std::numeric_limits<double>::infinity();      // outside the handover zone
  double min_dist_any = std::numeric_limits<double>::infinity();  // any human body
  long contact_steps = 0, contact_events = 0;
  bool in_contact = false;
  long stops = 0;
  bool stopped = false;
  double stop_time = 0, scale_sum = 0, risk_max = 0;
  long queries = 0, padded_queries = 0;
  long visible_sum = 0, dynamic_sum = 0;
  // Against the oracle's decision at the same step (the same rule, observations and robot, the
  // true future as the forecast): seconds stopped where it would go on, and going on where it
  // would stop; the predicted risk of each forecast-based decision beside the violation the true
  // future produces for the trajectory taken (calibration bins of kRiskBins, Brier score).
  double false_stop_s = 0, missed_stop_s = 0;
  // Seconds the robot stood in the walker's corridor (read_distances).
  double corridor_s = 0;
  long calib_n = 0;
  double brier_sum = 0;
  long bin_n[4] = {0, 0, 0, 0}, bin_violations[4] = {0, 0, 0, 0};
};

// Upper edges of the predicted-risk bins of the calibration rows (the last bin ends at 1).
constexpr double kRiskBins[4] = {0.01, 0.1, 0.3, 1.0};

// What the stages of one run hand to each other. Built once, before the first step; every pose
// buffer is sized here, so the stages reuse them from step to step.
struct RunState {
  RunState(Setup& setup, const RunOptions& options, Clock::time_point start);

  Setup& st;
  const RunOptions& opt;
  RunSummary out;  // metrics and timings fill as the run goes

  // Fixed for the run.
  sim::DataPtr data;
  mjData* d = nullptr;
  double dt = 0;      // control period
  int substeps = 1;   // physics steps per control step
  long steps = 1;     // control steps at most
  double step_s = 0;  // forecast step (1 / model fps)
  std::unique_ptr<StreamingForecaster> stream;
  std::vector<uint8_t> dynamic;  // per joint: not a static joint
  std::unique_ptr<RunRenderer> renderer;
  Clock::time_point t_start, last_progress;

  // The current control step.
  long k = 0;
  double t = 0;
  bool query_step = false;  // the forecaster is queried at this step
  double dist_now = 0;      // human–robot distance outside the zone at this step
  SafetyDecision dec;
  double speed_cap = 1;  // the power-and-force-limiting cap of this step
  // The oracle in the same rule, beside the run (never acting): its forecast and its layer.
  std::unique_ptr<OracleForecaster> shadow_oracle;
  std::unique_ptr<SafetyLayer> shadow;
  Forecast shadow_forecast;
  PoseSequence shadow_history;
  SafetyDecision shadow_dec;
  int outcome = -1;  // the true future violates the trajectory taken (1), does not (0), unknown

  // The truth at t.
  std::vector<Quatd> local;
  Vec3d root = Vec3d::Zero();
  std::vector<Vec3d> true_world;
  std::vector<Quatd> rot;  // FK's world rotations (discarded)

  // What the robot observes (obs_world: its joints by FK); held: the last frame not dropped.
  // The sensor pipeline holds each capture for latency_steps control periods; until the
  // first one arrives nothing is delivered (`delivered` false).
  Observation obs, held;
  std::vector<Observation> pipeline;  // ring of latency_steps + 1 captures
  bool delivered = false;
  double held_time_s = 0;  // capture time of what the robot holds (older after a dropped frame)
  std::vector<Vec3d> obs_world, last_seen_world;
  std::vector<double> last_seen_time;  // capture time of each joint's last sighting
  std::vector<uint8_t> seen_once;
  HumanBelief belief;  // what the safety rules know (safety.h)

  // The latest forecast (reused between queries).
  const Forecast* forecast = nullptr;
  double forecast_present = 0;
  bool forecast_padded = false;

  // Scratch of the scoring and target stages.
  std::vector<Quatd> pred, truth_pose, fk_local;
  std::vector<Vec3d> fc_world;
  PoseSequence truth_seq;

  Tallies tally;
  ContactLog contacts{*st.scene, st.exempt, st.s.safety};  // classified human–robot contacts
  std::ostringstream masks, trace;                         // masks.csv and trace.csv as they grow
};

// The stages of one control step, in the order run_scenario calls them (docs/scenarios.md,
// "Control loop").
void replay_human(RunState& r);
void read_distances(RunState& r);
void sense(RunState& r);
void feed_forecaster(RunState& r);
void score_forecast(RunState& r);
void aim_and_plan(RunState& r);
void decide_safety(RunState& r);
// Step r.k from its time up to the safety decision: replay_human ... decide_safety in order. The
// whole-run loop (runner.cc) and the step-wise session (runner_session.cc) share it.
void step_until_decision(RunState& r);
void render_frame(RunState& r);
bool record_task(RunState& r);
void step_physics(RunState& r);
void report_progress(RunState& r);

// After the last step: the run-level figures, then the files.
void finish_metrics(RunState& r);
void write_outputs(RunState& r);

}  // namespace motron::scenarios::runner
