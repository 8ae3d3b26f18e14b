// `motron-sim train` as a library function, so tests can train without spawning the program:
// config -> skeleton -> training/validation sequences -> Trainer loop with progress lines,
// validation, checkpoints (ckpt_NNNNNN.bin, ckpt_last.bin, ckpt_best.bin) and a clean stop on
// request (Ctrl-C/SIGTERM in the CLI: finish the iteration, write a checkpoint, return).
// In sim/ beside training_data.h, whose loaders it calls; the CLI adds only the signal handlers.
#pragma once

#include <atomic>
#include <iosfwd>
#include <string>
#include <vector>

#include "motron/config/config_yaml.h"
#include "motron/skeleton.h"

namespace motron::sim {

struct TrainRunOptions {
  std::string config_path;
  std::string resume;  // checkpoint to continue from ("" = fresh start)
  // Weights to start from with a fresh optimiser, continuing their iteration count
  // (Trainer::init_from); excludes `resume`.
  std::string init_from;
  long init_iteration = -1;  // iteration to continue from with init_from; -1 = the checkpoint's
  long warmup = -1;          // train.lr_warmup override; -1 = config (init_from: 250 if 0)
  long iterations = -1;  // stop after this iteration (total, resumed ones included); -1 = config
  std::string out_dir;   // "" = train.out_dir of the config
  int threads = -1;      // -1 = train.threads of the config
  long long seed = -1;   // train.seed override (repeated runs of one config); -1 = config
  std::ostream* log = nullptr;              // progress lines (null = silent)
  const std::atomic<bool>* stop = nullptr;  // set asynchronously to stop after an iteration
};

struct TrainRunResult {
  long start_iteration = 0;  // 0, or the iteration of the resumed / initial checkpoint
  long end_iteration = 0;
  std::vector<double> losses;  // L of every iteration run
  std::vector<double> val_losses;
  double best_val_loss = 0;  // NaN if never validated
  bool stopped = false;      // stopped by request before the target iteration
  std::string last_checkpoint;
  long num_windows = 0;
};

TrainRunResult run_training(const TrainRunOptions& options);

// The skeleton of a configuration (built-in, from-data or a clip file).
Skeleton config_skeleton(const ConfigFile& cfg);

}  // namespace motron::sim
