#include "replay_common.h"

#include "motron/sim/mocap_import.h"

namespace motron::cli {

Skeleton skeleton_from_source(const std::string& source) {
  if (source == "h36m") return h36m_skeleton();
  return sim::import_clip(source).skeleton;
}

}  // namespace motron::cli
