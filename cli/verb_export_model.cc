// motron-sim export-model CHECKPOINT OUT [--average-with ... --weights ...]: options only; the
// export is motron::export_model (forecasting/include/motron/model/model_export.h).
#include <cstdio>

#include "motron/model/model_export.h"
#include "verbs.h"

namespace motron::cli {

namespace {

struct ExportArgs {
  std::string in, out;
  std::vector<std::string> average_with;
  std::vector<double> weights;
};

void print_export(const std::string& out, const ModelExportResult& r) {
  std::printf("wrote %s: %lld parameters", out.c_str(), static_cast<long long>(r.parameters));
  if (r.parts > 1) std::printf(", the average of %zu checkpoints", r.parts);
  if (r.iteration >= 0)
    std::printf(", trained %lld iterations", static_cast<long long>(r.iteration));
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
  cmd->callback(
      [a] { print_export(a->out, export_model(a->in, a->out, a->average_with, a->weights)); });
}

}  // namespace motron::cli
