// motron-sim VERB [FILE] [--options]
#include <cstdio>
#include <exception>
#include <iostream>

#include "motron/error.h"
#include "verbs.h"

namespace motron::cli {

void add_version_verb(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("version", "Print the program version");
  cmd->callback([] { std::cout << "motron-sim 0.1.0\n"; });
}

}  // namespace motron::cli

int main(int argc, char** argv) {
  CLI::App app{"motron-sim: MuJoCo simulation and data augmentation for Motron motion forecasting"};
  app.require_subcommand(1);
  motron::cli::add_version_verb(app);
  motron::cli::add_render_verb(app);
  motron::cli::add_evaluate_verb(app);
  motron::cli::add_forecast_verb(app);
  motron::cli::add_humanoid_verb(app);
  motron::cli::add_replay_verb(app);
  motron::cli::add_demo_verb(app);
  motron::cli::add_train_verb(app);
  motron::cli::add_model_info_verb(app);
  motron::cli::add_info_verb(app);
  motron::cli::add_convert_verb(app);
  motron::cli::add_export_model_verb(app);
  motron::cli::add_run_verb(app);
  motron::cli::add_study_verbs(app);
  motron::cli::add_augment_verb(app);
  motron::cli::add_calibrate_verb(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11 returns 0 for --help and 105-109 for usage errors; keep them below 128.
    return app.exit(e);
  } catch (const motron::Error& e) {
    std::fprintf(stderr, "motron-sim: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "motron-sim: internal error: %s\n", e.what());
    return 3;
  }
  return 0;
}
