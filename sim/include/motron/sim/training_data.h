// Training data for the Motron trainer: mocap folders -> TrainingSequences at the model rate
// (spec 6.1, 6.5, 9, 13.9). Lives in sim/ because it imports through the MuJoCo-side importers.
//
// Per clip file: import (H3.6M expmap: integrated and levelled at 50 Hz; BVH), then
//   - integer rate ratio k (H3.6M 50 -> 25 Hz: k = 2): every phase 0..k-1 becomes its own
//     sequence ("_d0", "_d1" of the reference);
//   - otherwise (Bandai 30 -> 25 Hz): one sequence resampled with slerp;
//   - with mirroring, the mirrored clip contributes the same sequences again.
// Missing files (e.g. an absent subaction) are simply not there: whatever a folder holds is used.
// An augmented set (`motron-sim augment`, docs/augmentation.md) is a folder like any other: its
// clips/*.mclip are found by the scan, and each one's stored mask masks/NAME.mask.csv (if any)
// is loaded with it into TrainingSequence::visible, mirrored and resampled along with the clip.
#pragma once

#include <string>
#include <vector>

#include "motron/model/config.h"
#include "motron/model/training_batch.h"
#include "motron/skeleton.h"

namespace motron::sim {

// Clip files under `paths` (folders recursively, sorted by path; files as given). In folders,
// .bvh, .mclip and H3.6M files named ACTION_N.txt (each optionally .gz) are taken; other files
// (labels, json, licences) are ignored. Throws motron::Error for a path that does not exist.
// Files under `exclude` (files or folders, compared as canonical paths) are left out: that is how
// validation clips held out by clip stay out of a training folder that contains them.
std::vector<std::string> list_clip_files(const std::vector<std::string>& paths,
                                         const std::vector<std::string>& exclude = {},
                                         int* excluded = nullptr);

// The stored visibility mask of a clip of an augmented set (DIR/clips/NAME.mclip or .bvh with
// DIR/augment.yaml and DIR/masks/NAME.mask.csv), or "" for a clip without one. Throws
// motron::Error for an augment.yaml of an unknown format or version.
std::string augmented_clip_mask_path(const std::string& clip_path);

// The skeleton a config names: a built-in name (model_setup.h), "from-data" (the hierarchy of
// the first clip file of train_data) or the path of a clip file.
Skeleton resolve_model_skeleton(const ModelConfig& model, const TrainConfig& train);

struct DataReport {
  int files = 0;
  int sequences = 0;
  int64_t frames = 0;  // at the model rate, all sequences
  int excluded = 0;    // clip files left out because `exclude` names them
  int skipped = 0;     // clip files of another hierarchy left out (skip_other_skeletons)
};

// Loads every clip under `paths` as sequences of `skeleton`'s dynamic joints at `fps`. A clip
// whose joints (names, parents) differ from the skeleton's is an error naming the file; static
// flags come from `skeleton`. Files are imported on up to `threads` threads; the result does not
// depend on the thread count. Clip files under `exclude` are left out (list_clip_files). With
// `skip_other_skeletons`, clips of another hierarchy are left out (and counted) instead of being
// an error: Bandai set 1 mixes 21- and 26-joint rigs in one folder.
SequenceSet load_training_sequences(const std::vector<std::string>& paths, const Skeleton& skeleton,
                                    double fps, bool mirror, int threads,
                                    DataReport* report = nullptr,
                                    const std::vector<std::string>& exclude = {},
                                    bool skip_other_skeletons = false);

}  // namespace motron::sim
