// motron-sim export-model CHECKPOINT OUT: keeps the configuration, skeleton and parameters of a
// training checkpoint and drops the optimiser and data-order state (about 3/4 of the file), so
// that a trained model can be shipped and loaded for inference. The result cannot be resumed, but
// it records the iteration it was taken at (train --init-from continues the schedule from it).
// With --average-with, the parameters are a weighted average of several checkpoints of one model
// (checkpoint_average.h).
#include <cstdio>

#include "motron/error.h"
#include "motron/model/checkpoint.h"
#include "motron/model/checkpoint_average.h"
#include "verbs.h"

namespace motron::cli {

namespace {

struct ExportArgs {
  std::string in, out;
  std::vector<std::string> average_with;
  std::vector<double> weights;
};

void run_export(const ExportArgs& a) {
  Checkpoint ckpt = load_checkpoint(a.in);  // iteration: the training state's, or the export's
  if (!a.average_with.empty()) {
    std::vector<Checkpoint> parts{ckpt};
    std::vector<std::string> names{a.in};
    for (const std::string& p : a.average_with) {
      parts.push_back(load_checkpoint(p));
      names.push_back(p);
    }
    std::vector<double> w = a.weights;
    if (w.empty()) w.assign(parts.size(), 1.0 / static_cast<double>(parts.size()));
    ckpt = average_checkpoints(parts, w, names);
  } else if (!a.weights.empty()) {
    throw Error("export-model: --weights needs --average-with");
  }
  const long long iteration = ckpt.iteration;
  ckpt.has_training_state = false;
  ckpt.training = TrainingState{};
  save_checkpoint(a.out, ckpt);
  std::printf("wrote %s: %lld parameters", a.out.c_str(),
              static_cast<long long>(ckpt.num_parameters()));
  if (!a.average_with.empty())
    std::printf(", the average of %zu checkpoints", a.average_with.size() + 1);
  if (iteration >= 0)
    std::printf(", trained %lld iterations", iteration);
  else
    std::printf(", iteration unknown (a version-1 export)");
  std::printf("\n");
}

}  // namespace

void add_export_model_verb(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "export-model", "Write an inference-only copy of a checkpoint (no optimiser state)");
  auto a = std::make_shared<ExportArgs>();
  cmd->add_option("checkpoint", a->in, "Training checkpoint")->required()->check(CLI::ExistingFile);
  cmd->add_option("out", a->out, "Output file")->required();
  cmd->add_option("--average-with", a->average_with,
                  "Further checkpoints of the same model: write the weighted average of all "
                  "their parameters (the first checkpoint's configuration is kept)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--weights", a->weights,
                  "One weight per checkpoint (the first, then --average-with's), >= 0, sum 1; "
                  "default equal")
      ->delimiter(',');
  cmd->callback([a] { run_export(*a); });
}

}  // namespace motron::cli
