#include "motron/scenarios/runner/held_out.h"

#include <cstdlib>
#include <filesystem>
#include <vector>

namespace motron::scenarios {

namespace fs = std::filesystem;

const char* clip_split_name(ClipSplit s) {
  switch (s) {
    case ClipSplit::kValidation:
      return "validation";
    case ClipSplit::kTraining:
      return "training";
    case ClipSplit::kUnknown:
      return "unknown";
  }
  return "?";
}

namespace {

// Where a recorded train_data folder may be on this machine. A configuration run by a bare file
// name from its own folder (`cd configs && motron-sim train sim_bandai.yaml`, as docs/training.md
// says) records its folders relative to that folder, so a relative entry is looked up from the
// current directory and from the project's configs/ folder.
std::vector<fs::path> training_folder_candidates(const std::string& t) {
  if (fs::path(t).is_absolute()) return {fs::path(t)};
  const char* env = std::getenv("MOTRON_SOURCE_DIR");
  const fs::path source = env && *env ? env : MOTRON_SOURCE_DIR;
  return {fs::path(t), (source / "configs" / t).lexically_normal()};
}

}  // namespace

ClipSplit clip_split(const TrainConfig& train, const std::string& clip_path) {
  const std::string name = fs::path(clip_path).filename().string();
  for (const std::string& v : train.val_data)
    if (fs::path(v).filename().string() == name) return ClipSplit::kValidation;
  for (const std::string& t : train.train_data) {
    if (fs::path(t).filename().string() == name) return ClipSplit::kTraining;
    for (const fs::path& folder : training_folder_candidates(t)) {
      std::error_code ec;
      if (fs::is_directory(folder, ec) && fs::exists(folder / name, ec))
        return ClipSplit::kTraining;
    }
  }
  return ClipSplit::kUnknown;
}

}  // namespace motron::scenarios
