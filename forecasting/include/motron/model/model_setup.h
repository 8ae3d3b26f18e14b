// From a ModelConfig to a network: the built-in skeletons a config may name, the network shape
// for a skeleton, and the conversion between a Model's flat parameters and checkpoint blocks.
#pragma once

#include <string>
#include <vector>

#include "motron/model/checkpoint.h"
#include "motron/model/config.h"
#include "motron/model/params.h"
#include "motron/skeleton.h"

namespace motron {

// ModelConfig::skeleton names that need no file: "h36m" (spec 7.1, joint 0 static),
// "h36m-dynamic-root" (spec 13.9) and "amass-smplh22" (spec 7.2: names, parents and types of
// SMPL-H's 22 joints; the bone offsets are NOT known here and are zero, so it serves shapes and
// parameter counts only). Returns false for any other name.
bool builtin_model_skeleton(const std::string& name, Skeleton* out);

// The SMPL-H 22-joint skeleton of spec 7.2 (zero offsets, see above).
Skeleton amass_smplh22_skeleton();

// Network shape of a config on a skeleton: one node per dynamic joint (skeleton order), types
// from Skeleton::node_types(), sizes from the config, the position node when configured.
NetShape net_shape(const ModelConfig& config, const Skeleton& skeleton);

// The Model's parameters as named blocks (ParamLayout order), and back. from_blocks throws
// motron::Error naming `path` if a block is missing or has another shape.
std::vector<TensorBlock> params_to_blocks(const Model<float>& model);
void params_from_blocks(const std::vector<TensorBlock>& blocks, Model<float>* model,
                        const std::string& path);

}  // namespace motron
