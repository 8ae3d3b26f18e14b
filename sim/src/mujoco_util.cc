#include "motron/sim/mujoco_util.h"

#include <cstdio>
#include <cstring>
#include <mutex>

#include "motron/error.h"

namespace motron::sim {

namespace {
void throw_error(const char* msg) { throw Error(std::string("MuJoCo: ") + msg); }
void print_warning(const char* msg) { std::fprintf(stderr, "motron-sim: MuJoCo warning: %s\n", msg); }
}  // namespace

void install_mujoco_error_handler() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = throw_error;
    mju_user_warning = print_warning;
  });
}

ModelPtr load_model_file(const std::string& path) {
  install_mujoco_error_handler();
  char err[1024] = {0};
  mjModel* m = mj_loadXML(path.c_str(), nullptr, err, sizeof(err));
  if (!m) throw Error(path + ": cannot load MJCF: " + err);
  return ModelPtr(m);
}

ModelPtr load_model_string(const std::string& xml, const std::string& label) {
  install_mujoco_error_handler();
  // MuJoCo 2.2.2 has no public string loader other than the virtual file system.
  mjVFS vfs;
  mj_defaultVFS(&vfs);
  const std::string name = "model.xml";
  if (mj_makeEmptyFileVFS(&vfs, name.c_str(), static_cast<int>(xml.size())) != 0) {
    mj_deleteVFS(&vfs);
    throw Error(label + ": cannot create MuJoCo VFS file");
  }
  int idx = mj_findFileVFS(&vfs, name.c_str());
  std::memcpy(vfs.filedata[idx], xml.data(), xml.size());
  char err[1024] = {0};
  mjModel* m = mj_loadXML(name.c_str(), &vfs, err, sizeof(err));
  mj_deleteVFS(&vfs);
  if (!m) throw Error(label + ": cannot load MJCF: " + err);
  return ModelPtr(m);
}

}  // namespace motron::sim
