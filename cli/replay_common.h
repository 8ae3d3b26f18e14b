// Pieces shared by the humanoid, replay and demo verbs.
#pragma once

#include <string>

#include "motron/clip.h"
#include "motron/render/humanoid_lookup.h"
#include "motron/sim/mujoco_util.h"
#include "motron/sim/replay.h"

namespace motron::cli {

// source_dir, Humanoid and resolve_humanoid live in the render library (render_run needs them).
using render::Humanoid;
using render::resolve_humanoid;
using render::source_dir;

// A skeleton named on the command line: "h36m" (the built-in H3.6M skeleton) or a mocap file
// (whose clip's skeleton is taken).
Skeleton skeleton_from_source(const std::string& source);

// Replays every frame of `clip` on `humanoid` with mj_forward and prints the summary (clip,
// skeleton, frames, duration, fps, humanoid, total mass, max FK-vs-MuJoCo deviation, replay time
// per frame, real-time factor). Returns the statistics.
sim::ReplayStats replay_and_report(const Clip& clip, const Humanoid& humanoid);

}  // namespace motron::cli
