// Test data for `motron-sim evaluate`, `forecast` and `calibrate`: clips read with the importers
// and resampled to the model's rate (phase 0, i.e. H3.6M's "_d0" at 25 Hz), and the test windows of
// a protocol.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "motron/clip.h"
#include "motron/eval/windows.h"
#include "motron/visibility_mask.h"

namespace motron::sim {

// A clip file read with sim::import_clip and resampled to `fps` (phase 0) when its rate differs.
Clip load_clip_at_rate(const std::string& path, double fps);

struct EvalData {
  std::vector<std::unique_ptr<Clip>> clips;  // stable addresses
  std::vector<std::string> clip_paths;       // as found or as written in the CSV
  // An augmented set's stored visibility masks at the evaluation rate (nearest frame), one per
  // clip, null for a clip without one (evaluate --stored-masks).
  std::vector<std::unique_ptr<VisibilityMask>> masks;
  std::vector<EvalWindow> windows;
  bool average_over_actions = true;  // H3.6M: mean of action curves; else pooled windows
  std::vector<std::string> missing;  // H3.6M: actions without any file, or subactions

  std::vector<const Clip*> clip_pointers() const;
  std::vector<const VisibilityMask*> mask_pointers() const;  // empty when no clip has a mask
};

// Builds the windows of `protocol` ("h36m-256", "h36m-8", "stride:S" or a WINDOWS.csv path) over
// the clips in `data_dir`, for a model with `history` frames, `horizon` steps at `fps`.
// H3.6M: files <action>_<1|2>.txt[.gz] in data_dir (a subject folder), the protocol's 25 Hz
// "_d0" sequences (so fps must be 25). stride: every clip file in data_dir and below, sorted by
// path, grouped by action_from_clip_path. CSV: clip paths relative to data_dir.
EvalData load_eval_data(const std::string& data_dir, const std::string& protocol, double fps,
                        int history, int horizon);

}  // namespace motron::sim
