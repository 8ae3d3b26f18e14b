// motron-sim model-info CONFIG.yaml|CHECKPOINT: configuration, skeleton, graph nodes and types,
// parameter blocks and the trainable parameter count.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <string>

#include "motron/model/checkpoint.h"
#include "motron/model/config_fields.h"
#include "motron/model/model_setup.h"
#include "motron/model/params.h"
#include "motron/config/config_yaml.h"
#include "train_run.h"
#include "verbs.h"

namespace motron::cli {

namespace {

bool is_checkpoint_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[8] = {};
  in.read(magic, 8);
  return in.gcount() == 8 && std::memcmp(magic, kCheckpointMagic, 8) == 0;
}

std::string grouped(long long v) {
  std::string s = std::to_string(v), out;
  for (size_t i = 0; i < s.size(); ++i) {
    if (i && (s.size() - i) % 3 == 0) out += ',';
    out += s[i];
  }
  return out;
}

void print_model_info(std::ostream& os, ModelConfig model, TrainConfig train,
                      const Skeleton& skel) {
  os << "model:\n";
  for (const ConfigField& f : model_config_fields(model))
    os << "  " << f.name << ": " << config_field_text(f) << "\n";
  if (!model.occluded_start_mean.empty())  // the checkpoint's model-arrays record (version 3)
    os << "  occluded_start_mean: " << model.occluded_start_mean.size() / 4
       << " mean rotations (the training set's, per node)\n";
  os << "train:\n";
  for (const ConfigField& f : train_config_fields(train))
    os << "  " << f.name << ": " << config_field_text(f) << "\n";

  const NetShape shape = net_shape(model, skel);
  const std::vector<int> dyn = skel.dynamic_joints();
  const std::vector<std::string> tnames = skel.node_type_names();
  char sig[24];
  std::snprintf(sig, sizeof sig, "%016llx", static_cast<unsigned long long>(skel.signature()));
  os << "skeleton: " << skel.name << ", " << skel.num_joints() << " joints, " << dyn.size()
     << " dynamic, signature " << sig << "\n";
  os << "   #  joint                 parent  mirror  node  type\n";
  for (int j = 0; j < skel.num_joints(); ++j) {
    int node = -1;
    for (size_t n = 0; n < dyn.size(); ++n)
      if (dyn[n] == j) node = static_cast<int>(n);
    char line[160];
    std::snprintf(
        line, sizeof line, "  %2d  %-20s  %6d  %6d  %4s  %s\n", j, skel.joints[j].c_str(),
        skel.parents[j], skel.mirror[j], node >= 0 ? std::to_string(node).c_str() : "st",
        node >= 0
            ? (std::to_string(shape.node_type[node]) + " " + tnames[shape.node_type[node]]).c_str()
            : "");
    os << line;
  }
  os << "graph: " << shape.nodes() << " nodes (" << shape.joints << " joints"
     << (shape.position ? " + 1 position node" : "") << "), " << shape.types()
     << " types, Z = " << shape.Z << ", E/Bt/Hd/O = " << shape.E << "/" << shape.Bt << "/"
     << shape.Hd << "/" << shape.O << ", velocity factor " << shape.velocity_factor << "\n";
  const ParamLayout layout(shape);
  os << "parameter blocks:\n";
  for (const ParamBlock& b : layout.blocks) {
    std::string dims;
    for (int d : b.dims) dims += (dims.empty() ? "" : "x") + std::to_string(d);
    char line[160];
    std::snprintf(line, sizeof line, "  %-18s %-16s %12s\n", b.name.c_str(), dims.c_str(),
                  grouped(static_cast<long long>(b.size)).c_str());
    os << line;
  }
  os << "trainable parameters: " << grouped(static_cast<long long>(layout.total)) << "\n";
}

}  // namespace

void add_model_info_verb(CLI::App& app) {
  auto path = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand(
      "model-info",
      "Print a model's configuration, skeleton, graph nodes/types and trainable parameter count "
      "from a YAML configuration or a checkpoint");
  cmd->add_option("file", *path, "configs/*.yaml or a checkpoint (.bin)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->callback([path] {
    if (is_checkpoint_file(*path)) {
      const Checkpoint c = load_checkpoint(*path);
      std::cout << "checkpoint: " << *path << " (format version " << c.format_version << ")\n";
      std::cout << "iteration: "
                << (c.iteration >= 0 ? std::to_string(c.iteration)
                                     : std::string("unknown (a version-1 export)"))
                << (c.has_training_state ? ", full training state\n" : ", inference only\n");
      if (c.has_training_state)
        std::cout << "training state: iteration " << c.training.iteration << ", best validation "
                  << (std::isnan(c.training.best_val_loss)
                          ? std::string("-")
                          : std::to_string(c.training.best_val_loss) + " at iteration " +
                                std::to_string(c.training.best_iteration))
                  << ", " << c.training.num_windows << " windows\n";
      print_model_info(std::cout, c.model, c.train, c.skeleton);
      if (c.num_parameters() !=
          static_cast<int64_t>(ParamLayout(net_shape(c.model, c.skeleton)).total))
        std::cout << "warning: the file holds " << c.num_parameters() << " parameters\n";
    } else {
      const ConfigFile cfg = load_config_yaml(*path);
      print_model_info(std::cout, cfg.model, cfg.train, config_skeleton(cfg));
    }
  });
}

}  // namespace motron::cli
