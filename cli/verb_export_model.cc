// motron-sim export-model CHECKPOINT OUT: keeps the configuration, skeleton and parameters of a
// training checkpoint and drops the optimiser and data-order state (about 3/4 of the file), so
// that a trained model can be shipped and loaded for inference. The result cannot be resumed.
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
    Checkpoint ckpt = load_checkpoint(*in);
    const long iteration = ckpt.has_training_state ? long(ckpt.training.iteration) : -1;
    ckpt.has_training_state = false;
    ckpt.training = TrainingState{};
    save_checkpoint(*out, ckpt);
    std::printf("wrote %s: %lld parameters", out->c_str(),
                static_cast<long long>(ckpt.num_parameters()));
    if (iteration >= 0) std::printf(", trained %ld iterations", iteration);
    std::printf("\n");
  });
}

}  // namespace motron::cli
