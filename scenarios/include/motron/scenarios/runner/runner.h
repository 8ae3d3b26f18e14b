// Runs one scenario headless (optionally rendered) and writes its outputs atomically:
//   results.csv   tidy rows run,metric,horizon_ms,joint_group,value (byte-identical per seed)
//   summary.json  the same figures grouped, plus the scenario's identity
//   masks.csv     the per-step visibility mask the forecaster saw (step,time_ms,dropped,mask)
//   trace.csv     per step: speed scale, stop, risk, allowed speed, nominal speed, human–robot
//                 distance and task error (reproducible like results.csv)
//   timings.csv   wall-clock seconds per stage (not reproducible, kept apart)
//   video.mp4, contact_sheet.png   with rendering on
//
// One control step (period 1 / control_rate): the human is placed at its true pose; mj_forward
// gives the robot's state and the human–robot distances; the occlusion stack degrades the
// observation; the streaming forecaster is fed and (every forecast_every steps) queried; the
// forecast is scored against the true future; the safety layer scales the robot's nominal
// command; physics advances with the human's qpos rewritten before every substep.
#pragma once

#include <iosfwd>
#include <string>

#include "motron/scenarios/runner/run_metrics.h"
#include "motron/scenarios/scenario/scenario.h"

namespace motron::scenarios {

struct RunOptions {
  std::string out_dir;               // "" = write nothing
  bool render = false;               // render even if render.enabled is false
  std::ostream* progress = nullptr;  // progress lines (steps done, real-time factor)
  std::string run_id;                // the "run" column; default: the scenario's name
};

struct RunSummary {
  MetricAccumulator metrics;
  RunTimings timings;
  bool success = false;
  double task_time_s = 0;
  long steps = 0;
  double simulated_s = 0;
  std::string results_csv;  // the text written to results.csv
};

RunSummary run_scenario(const Scenario& scenario, const RunOptions& options);

// Everything a run sets up (clip, scene, forecaster, occlusion models, safety layer, sensor
// placement) without stepping: throws motron::Error for what would fail.
// Returns a one-line description of the human's path for the user (start, end, duration).
std::string check_scenario(const Scenario& scenario);

}  // namespace motron::scenarios
