// Option glue shared by the humanoid and replay verbs: the humanoid lookup's names, and the
// skeleton a SOURCE argument names. (The replay summary is sim/replay_summary.h.)
#pragma once

#include <string>

#include "motron/clip.h"
#include "motron/render/humanoid_lookup.h"

namespace motron::cli {

// Humanoid and resolve_humanoid live in the render library (render_run needs them).
using render::Humanoid;
using render::resolve_humanoid;

// A skeleton named on the command line: "h36m" (the built-in H3.6M skeleton) or a mocap file
// (whose clip's skeleton is taken).
Skeleton skeleton_from_source(const std::string& source);

}  // namespace motron::cli
