// Motion-capture importers. Every importer returns a validated motron::Clip in SI units and the
// Z-up world (see clip.h for the frame convention) and throws motron::Error naming the file (and
// line, where there is one) on bad input. Plain and gzip-compressed files are read alike.
#pragma once

#include <string>

#include "motron/clip.h"

namespace motron::sim {

// BVH through assimp. Centimetres and Y-up in the source. All position channels are composed
// (Bandai's joint_Root may translate while Hips stays put): the clip's root is the first joint
// that has children with rotations (for Bandai: Hips, with joint_Root folded into its world
// transform).
Clip import_bvh(const std::string& path);

// Human3.6M exponential-map text (spec section 9): 99 comma-separated numbers per line at 50 Hz.
// The root increments are integrated (spec 9) and levelled so the floor is horizontal.
Clip import_h36m(const std::string& path);

// Dispatches on the extension (.bvh, .bvh.gz, .txt, .txt.gz, .mclip).
Clip import_clip(const std::string& path);

}  // namespace motron::sim
