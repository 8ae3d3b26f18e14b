// Pieces shared by the humanoid, replay and demo verbs.
#pragma once

#include <string>

#include "motron/clip.h"
#include "motron/sim/mujoco_util.h"
#include "motron/sim/replay.h"

namespace motron::cli {

// The motron-sim source tree (humanoid_models/, assets/): $MOTRON_SOURCE_DIR if set, else the
// directory the program was configured from, else the parent of the executable's directory.
// Throws motron::Error if none of them holds humanoid_models/.
std::string source_dir();

// A skeleton named on the command line: "h36m" (the built-in H3.6M skeleton) or a mocap file
// (whose clip's skeleton is taken).
Skeleton skeleton_from_source(const std::string& source);

struct Humanoid {
  sim::ModelPtr model;
  std::string label;  // where it came from, for the summary
};

// The humanoid to replay `skeleton` on: the MJCF file `xml_path` if given; else the first
// humanoid_models/*.xml whose bodies and offsets match the skeleton exactly (within 1 um); else
// one generated in memory.
Humanoid resolve_humanoid(const Skeleton& skeleton, const std::string& xml_path);

// Replays every frame of `clip` on `humanoid` with mj_forward and prints the summary (clip,
// skeleton, frames, duration, fps, humanoid, total mass, max FK-vs-MuJoCo deviation, replay time
// per frame, real-time factor). Returns the statistics.
sim::ReplayStats replay_and_report(const Clip& clip, const Humanoid& humanoid);

}  // namespace motron::cli
