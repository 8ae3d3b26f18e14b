// motron-sim demo: the project's main job on shipped defaults (scenarios/demo/demo.h): replay
// of the demo clips under assets/mocap, the shipped forecaster's modes rendered over them, and
// the default robot study with its report page, OUT/report.html.
#include <memory>

#include "motron/scenarios/demo/demo.h"
#include "verbs.h"

namespace motron::cli {

void add_demo_verb(CLI::App& app) {
  CLI::App* cmd =
      app.add_subcommand("demo",
                         "Run the shipped demo: replay the clips under assets/mocap, then render "
                         "the shipped forecaster's modes over them to MP4 and contact sheets");
  auto o = std::make_shared<scenarios::DemoOptions>();
  cmd->add_option("--mocap-dir", o->mocap_dir, "Folder of demo clips (default: assets/mocap)");
  cmd->add_option("--model", o->model,
                  "Forecaster checkpoint (default: models/motron_sim_bandai.ckpt, shipped)");
  cmd->add_option("--out", o->out_dir, "Folder for the forecast videos, the study and report.html")
      ->capture_default_str();
  cmd->add_option("--study", o->study,
                  "Robot study to run (default: scenarios/examples/study_demo.yaml)")
      ->check(CLI::ExistingFile);
  cmd->callback([o] { scenarios::run_demo(*o); });
}

}  // namespace motron::cli
