// Each verb lives in its own file and adds one CLI11 subcommand. A verb's callback does the
// work and throws motron::Error on bad input; main() turns that into a message and exit code 2.
#pragma once

#include <CLI/CLI.hpp>

namespace motron::cli {

// Registration functions, one per verb file.
void add_version_verb(CLI::App& app);
void add_render_verb(CLI::App& app);     // verb_render.cc
void add_evaluate_verb(CLI::App& app);  // verb_evaluate.cc
void add_forecast_verb(CLI::App& app);  // verb_forecast.cc
void add_humanoid_verb(CLI::App& app);  // verb_humanoid.cc
void add_replay_verb(CLI::App& app);    // verb_replay.cc
void add_demo_verb(CLI::App& app);      // verb_demo.cc
void add_train_verb(CLI::App& app);       // verb_train.cc
void add_model_info_verb(CLI::App& app);  // verb_model_info.cc
void add_info_verb(CLI::App& app);        // verb_info.cc
void add_convert_verb(CLI::App& app);     // verb_convert.cc
void add_export_model_verb(CLI::App& app);  // verb_export_model.cc
void add_run_verb(CLI::App& app);  // verb_run.cc: run and scenario-check
void add_study_verbs(CLI::App& app);  // verb_study.cc: study, merge, report
void add_augment_verb(CLI::App& app);  // verb_augment.cc
void add_calibrate_verb(CLI::App& app);  // verb_calibrate.cc

}  // namespace motron::cli
