#include "motron/sim/model_info.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <ostream>
#include <string>

#include "motron/config/config_yaml.h"
#include "motron/model/checkpoint.h"
#include "motron/model/config_fields.h"
#include "motron/model/model_setup.h"
#include "motron/model/params.h"
#include "motron/sim/training_run.h"

namespace motron::sim {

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

void print_config(std::ostream& os, ModelConfig model, TrainConfig train) {
  os << "model:\n";
  for (const ConfigField& f : model_config_fields(model))
    os << "  " << f.name << ": " << config_field_text(f) << "\n";
  if (!model.occluded_start_mean.empty())  // the checkpoint's model-arrays record (version 3)
    os << "  occluded_start_mean: " << model.occluded_start_mean.size() / 4
       << " mean rotations (the training set's, per node)\n";
  os << "train:\n";
  for (const ConfigField& f : train_config_fields(train))
    os << "  " << f.name << ": " << config_field_text(f) << "\n";
}

// The joints with their parents, mirrors, graph nodes and node types.
void print_skeleton(std::ostream& os, const Skeleton& skel, const NetShape& shape) {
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
}

// The graph's sizes and the parameter blocks.
void print_network(std::ostream& os, const NetShape& shape) {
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

void print_model(std::ostream& os, const ModelConfig& model, const TrainConfig& train,
                 const Skeleton& skel) {
  print_config(os, model, train);
  const NetShape shape = net_shape(model, skel);
  print_skeleton(os, skel, shape);
  print_network(os, shape);
}

// The checkpoint's own lines (format, iteration, training state) before the model's.
void print_checkpoint(std::ostream& os, const std::string& path) {
  const Checkpoint c = load_checkpoint(path);
  os << "checkpoint: " << path << " (format version " << c.format_version << ")\n";
  os << "iteration: "
     << (c.iteration >= 0 ? std::to_string(c.iteration)
                          : std::string("unknown (a version-1 export)"))
     << (c.has_training_state ? ", full training state\n" : ", inference only\n");
  if (c.has_training_state)
    os << "training state: iteration " << c.training.iteration << ", best validation "
       << (std::isnan(c.training.best_val_loss)
               ? std::string("-")
               : std::to_string(c.training.best_val_loss) + " at iteration " +
                     std::to_string(c.training.best_iteration))
       << ", " << c.training.num_windows << " windows\n";
  print_model(os, c.model, c.train, c.skeleton);
  if (c.num_parameters() != static_cast<int64_t>(ParamLayout(net_shape(c.model, c.skeleton)).total))
    os << "warning: the file holds " << c.num_parameters() << " parameters\n";
}

}  // namespace

void print_model_info(std::ostream& os, const std::string& path) {
  if (is_checkpoint_file(path)) {
    print_checkpoint(os, path);
  } else {
    const ConfigFile cfg = load_config_yaml(path);
    print_model(os, cfg.model, cfg.train, config_skeleton(cfg));
  }
}

}  // namespace motron::sim
