// Small RAII and error-handling helpers around MuJoCo's C API.
#pragma once

#include <mujoco/mujoco.h>

#include <memory>
#include <string>

namespace motron::sim {

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

// MuJoCo's default error handler waits for Enter and writes MUJOCO_LOG.TXT into the working
// directory; ours throws motron::Error instead. Installed once, idempotent.
void install_mujoco_error_handler();

// Loads an MJCF file or XML string; throws motron::Error with MuJoCo's message on failure.
ModelPtr load_model_file(const std::string& path);
ModelPtr load_model_string(const std::string& xml, const std::string& label = "<string>");

}  // namespace motron::sim
