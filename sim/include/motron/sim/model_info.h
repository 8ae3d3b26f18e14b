// `motron-sim model-info` as a library function: a model's configuration, skeleton, graph nodes
// and types, parameter blocks and trainable parameter count, from a YAML configuration or a
// checkpoint (told apart by the checkpoint's magic bytes, not the file name).
#pragma once

#include <iosfwd>
#include <string>

namespace motron::sim {

// Prints the description of the configuration or checkpoint at `path` to `os`.
void print_model_info(std::ostream& os, const std::string& path);

}  // namespace motron::sim
