// The humanoid a clip is replayed and rendered on, and where the shipped humanoid models are:
// shared by `motron-sim render`, `replay`, `humanoid` and the demo (moved here from cli/ so that
// the render run, a library function, can find them too).
#pragma once

#include <string>

#include "motron/clip.h"
#include "motron/sim/mujoco_util.h"

namespace motron::render {

// The motron-sim source tree (humanoid_models/, assets/): $MOTRON_SOURCE_DIR if set, else the
// directory the program was configured from, else the parent of the executable's directory.
// Throws motron::Error if none of them holds humanoid_models/.
std::string source_dir();

struct Humanoid {
  sim::ModelPtr model;
  std::string label;  // where it came from, for the summary
};

// The humanoid to replay `skeleton` on: the MJCF file `xml_path` if given; else the first
// humanoid_models/*.xml whose bodies and offsets match the skeleton exactly (within 1 um); else
// one generated in memory.
Humanoid resolve_humanoid(const Skeleton& skeleton, const std::string& xml_path);

}  // namespace motron::render
