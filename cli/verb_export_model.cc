// motron-sim export-model CHECKPOINT OUT: keeps the configuration, skeleton and parameters of a
// training checkpoint and drops the optimiser and data-order state (about 3/4 of the file), so
// that a trained model can be shipped and loaded for inference. The result cannot be resumed, but
// it records the iteration it was taken at (train --init-from continues the schedule from it).
#include <cstdio>

#include "motron/error.h"
#include "motron/model/checkpoint.h"
#include "verbs.h"

namespace motron::cli {

void add_export_model_verb(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "export-model", "Write an inference-only copy of a checkpoint (no optimiser state)");
  auto in = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  cmd->add_option("checkpoint", *in, "Training checkpoint")->required()->check(CLI::ExistingFile);
  cmd->add_option("out", *out, "Output file")->required();
  cmd->callback([in, out] {
    Checkpoint ckpt = load_checkpoint(*in);  // iteration: the training state's, or the export's
    const long long iteration = ckpt.iteration;
    ckpt.has_training_state = false;
    ckpt.training = TrainingState{};
    save_checkpoint(*out, ckpt);
    std::printf("wrote %s: %lld parameters", out->c_str(),
                static_cast<long long>(ckpt.num_parameters()));
    if (iteration >= 0)
      std::printf(", trained %lld iterations", iteration);
    else
      std::printf(", iteration unknown (a version-1 export)");
    std::printf("\n");
  });
}

}  // namespace motron::cli
