// motron-sim model-info CONFIG.yaml|CHECKPOINT: configuration, skeleton, graph nodes and types,
// parameter blocks and the trainable parameter count (sim::print_model_info,
// motron/sim/model_info.h).
#include <iostream>
#include <memory>
#include <string>

#include "motron/sim/model_info.h"
#include "verbs.h"

namespace motron::cli {

void add_model_info_verb(CLI::App& app) {
  auto path = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand(
      "model-info",
      "Print a model's configuration, skeleton, graph nodes/types and trainable parameter count "
      "from a YAML configuration or a checkpoint");
  cmd->add_option("file", *path, "configs/*.yaml or a checkpoint (.bin)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->callback([path] { sim::print_model_info(std::cout, *path); });
}

}  // namespace motron::cli
