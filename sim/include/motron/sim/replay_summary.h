// The kinematic replay summary that `motron-sim replay` and the demo print: one clip replayed
// frame by frame on a MuJoCo humanoid, with what the replay measured.
#pragma once

#include <mujoco/mujoco.h>

#include <string>

#include "motron/clip.h"
#include "motron/sim/replay.h"

namespace motron::sim {

// Replays every frame of `clip` on `humanoid` (labelled `label`, where it came from) with
// mj_forward and prints the summary to stdout (clip, skeleton, frames, duration, fps, humanoid,
// total mass, max FK-vs-MuJoCo deviation, replay time per frame, real-time factor). Returns the
// statistics.
ReplayStats replay_and_report(const Clip& clip, const mjModel* humanoid, const std::string& label);

}  // namespace motron::sim
