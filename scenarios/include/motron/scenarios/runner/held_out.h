// Whether a scenario's clip was part of a model's training: the benchmark must run on clips the
// forecaster never saw. The checkpoint records its training configuration (train_data folders
// or files, val_data files, which training leaves out); clips are matched by file name, since
// the data lives under different folders on different machines.
#pragma once

#include <string>

#include "motron/model/config.h"

namespace motron::scenarios {

enum class ClipSplit {
  kValidation,  // named in val_data: held out of training
  kTraining,    // named in train_data, or a file of that name in one of its folders
  kUnknown,     // neither: the training folders are not on this machine, or the clip is foreign
};
const char* clip_split_name(ClipSplit s);

ClipSplit clip_split(const TrainConfig& train, const std::string& clip_path);

}  // namespace motron::scenarios
