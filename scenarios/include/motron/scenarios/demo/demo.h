// The shipped demo (`motron-sim demo`): the project's main job on shipped defaults. A fixed
// sequence of stages on the demo clips: kinematic replay; a rendered forecast video (the shipped
// Motron model's probability-weighted modes over the clip) for every clip whose skeleton the
// model was trained on; the default robot study (scenarios/examples/study_demo.yaml: the small
// edition of the benchmark's crossing family, docs/benchmark.md) with its report page,
// OUT/report.html. Here rather than in cli/ because it ties the replay (sim/), the renderer
// (render/) and the study and its report (scenarios/) together.
#pragma once

#include <string>

namespace motron::scenarios {

// Every empty field takes its shipped default, under the source tree (render::source_dir()).
struct DemoOptions {
  std::string mocap_dir;  // folder of demo clips (default: assets/mocap)
  std::string model;      // forecaster checkpoint (default: models/motron_sim_bandai.ckpt)
  std::string out_dir = "out/demo";  // forecast videos, the study and report.html
  std::string study;  // the robot study (default: scenarios/examples/study_demo.yaml)
};

// Runs the stages in order, printing a "== demo: STAGE (N clips) ==" header before each to
// stdout. Throws motron::Error when no demo clip is found, the model is missing, no clip matches
// its skeleton, or a study run fails. A study left in out_dir by another study file or model is
// replaced.
void run_demo(const DemoOptions& options);

}  // namespace motron::scenarios
