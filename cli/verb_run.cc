// motron-sim run SCENARIO.yaml --out DIR [--set field=value ...] [--render]
// motron-sim scenario-check SCENARIO.yaml [--set field=value ...]
// A closed-loop scenario (scenarios/, docs/scenarios.md): the replayed human, the robot and its
// task, occlusion, the forecaster queried every control step and the safety layer.
#include <cmath>
#include <cstdio>
#include <iostream>

#include "motron/error.h"
#include "motron/scenarios/runner/runner.h"
#include "motron/scenarios/scenario/scenario_yaml.h"
#include "verbs.h"

namespace motron::cli {

namespace {

struct RunArgs {
  std::string scenario, out;
  std::vector<std::string> overrides;
  bool render = false;
};

}  // namespace

void add_run_verb(CLI::App& app) {
  auto a = std::make_shared<RunArgs>();
  CLI::App* cmd = app.add_subcommand(
      "run",
      "Run a closed-loop scenario headless: results.csv, summary.json, masks.csv, trace.csv, "
      "timings.csv (and a video with --render)");
  cmd->add_option("scenario", a->scenario, "Scenario file (scenarios/examples/*.yaml)")->required();
  cmd->add_option("--out", a->out, "Output folder")->required();
  cmd->add_option("--set", a->overrides,
                  "Override a scenario field, e.g. --set safety.rule=iso (repeatable)");
  cmd->add_flag("--render", a->render, "Render the run's video and contact sheet");
  cmd->callback([a] {
    const scenarios::Scenario s = scenarios::load_scenario(a->scenario, a->overrides);
    scenarios::RunOptions o;
    o.out_dir = a->out;
    o.render = a->render;
    o.progress = &std::cerr;
    const scenarios::RunSummary r = scenarios::run_scenario(s, o);
    const double rtf = r.timings.total_s > 0 ? r.simulated_s / r.timings.total_s : 0;
    std::printf("run %s: %ld steps, %.2f s simulated in %.2f s (real-time factor %.2fx); task %s",
                s.name.c_str(), r.steps, r.simulated_s, r.timings.total_s, rtf,
                r.success ? "done" : "not done");
    if (r.success) std::printf(" at %.2f s", r.task_time_s);
    std::printf("; min distance %.3f m, %g protective stops; results in %s\n",
                r.metrics.value("min_distance_m", -1, "body"),
                r.metrics.value("protective_stops", -1, "robot"), a->out.c_str());
  });

  auto c = std::make_shared<RunArgs>();
  CLI::App* check =
      app.add_subcommand("scenario-check",
                         "Validate a scenario file (fields, files, checkpoint, robot, sensors) "
                         "without running it");
  check->add_option("scenario", c->scenario, "Scenario file")->required();
  check->add_option("--set", c->overrides, "Override a scenario field (repeatable)");
  check->callback([c] {
    const scenarios::Scenario s = scenarios::load_scenario(c->scenario, c->overrides);
    const std::string path = scenarios::check_scenario(s);
    std::printf("%s: ok (%s, forecaster %s, safety %s, %zu occlusion models, %.1f s); %s\n",
                c->scenario.c_str(), scenarios::task_name(s.robot.task),
                scenarios::forecaster_name(s.forecaster.kind),
                scenarios::safety_rule_name(s.safety.rule), s.occlusion.size(), s.duration_s,
                path.c_str());
  });
}

}  // namespace motron::cli
