// `motron-sim convert` as a library function: imports a motion file, optionally resamples and
// mirrors it, and writes it atomically in the format of the output's extension: the binary clip
// format (.mclip), NumPy arrays (.npz, clip_npz.h) or BVH text (.bvh, bvh_export.h). A visibility
// mask (`mask_path`, the augmented sets' CSV, or the mask of an .npz input) follows the clip
// through resampling and mirroring and goes into the .npz, or beside the .bvh as OUT.mask.csv.
// Prints one line saying what was written; throws motron::Error on bad input.
#pragma once

#include <string>

namespace motron::sim {

struct ConvertOptions {
  std::string in, out;
  std::string mask_path;  // "" = none (or the .npz input's own)
  double fps = 0;         // resample to this rate; 0 = keep the clip's
  int phase = 0;          // first source frame when decimating
  bool mirror = false;    // mirror left/right in world space
};

void run_convert(const ConvertOptions& options);

}  // namespace motron::sim
