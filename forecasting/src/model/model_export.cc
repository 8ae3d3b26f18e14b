#include "motron/model/model_export.h"

#include "motron/error.h"
#include "motron/model/checkpoint.h"
#include "motron/model/checkpoint_average.h"

namespace motron {

ModelExportResult export_model(const std::string& in, const std::string& out,
                               const std::vector<std::string>& average_with,
                               const std::vector<double>& weights) {
  if (average_with.empty() && !weights.empty())
    throw Error("export-model: --weights needs --average-with");
  Checkpoint ckpt = load_checkpoint(in);  // iteration: the training state's, or the export's
  if (!average_with.empty()) {
    std::vector<Checkpoint> parts{ckpt};
    std::vector<std::string> names{in};
    for (const std::string& p : average_with) {
      parts.push_back(load_checkpoint(p));
      names.push_back(p);
    }
    std::vector<double> w = weights;
    if (w.empty()) w.assign(parts.size(), 1.0 / static_cast<double>(parts.size()));
    ckpt = average_checkpoints(parts, w, names);
  }
  ModelExportResult r;
  r.iteration = ckpt.iteration;
  r.parts = average_with.size() + 1;
  ckpt.has_training_state = false;
  ckpt.training = TrainingState{};
  save_checkpoint(out, ckpt);
  r.parameters = ckpt.num_parameters();
  return r;
}

}  // namespace motron
