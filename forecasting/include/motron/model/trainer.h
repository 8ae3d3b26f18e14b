// The Motron training loop without I/O (spec 4.4, 6, 12): batch sampling, a data-parallel
// forward/backward over `threads` std::threads (each with its own network workspace and gradient
// buffer), a fixed-order gradient sum (identical results for a given seed and thread count), the
// loss scale, global-norm clipping and AdamW-amsgrad. Checkpoints capture the complete state, so
// restore() + step() continues bit-identically to an uninterrupted run with the same threads.
// Data loading, progress output and signals are the training run's (sim/training_run.h).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "motron/aligned_vector.h"
#include "motron/model/adamw.h"
#include "motron/model/checkpoint.h"
#include "motron/model/config.h"
#include "motron/model/network.h"
#include "motron/model/params.h"
#include "motron/model/training_batch.h"
#include "motron/skeleton.h"

namespace motron {

struct StepResult {
  double loss = 0;           // L of spec 4.4 on this batch (before the 1e-3 scale)
  double grad_norm = 0;      // global norm of the scaled gradient before clipping
  int horizon = 0;           // T' of this batch
  double learning_rate = 0;  // the scheduled rate this step used
};

// The learning rate of the step that completes `iteration` + 1 with the optimiser's
// `optimizer_step` + 1-th update (TrainConfig's schedule fields). Exactly config.learning_rate
// when neither warm-up nor decay applies, so runs without a schedule are unchanged bit for bit.
double scheduled_learning_rate(const TrainConfig& config, int64_t iteration,
                               int64_t optimizer_step);

class Trainer {
 public:
  // `train` and `val` (may be null or empty) must outlive the trainer. The network is
  // initialised from config.seed (spec 2.3/2.4).
  Trainer(const ModelConfig& model, const TrainConfig& config, const Skeleton& skeleton,
          const SequenceSet* train, const SequenceSet* val);
  ~Trainer();

  // One iteration on the next batch.
  StepResult step();
  // One iteration on a given batch (benchmarks); does not touch the sampler.
  StepResult step_on(const TrainingBatch& batch);
  // Loss L on one batch, forward only, full horizon of the batch.
  double batch_loss(const TrainingBatch& batch);
  // Mean L over the fixed validation batches; NaN if there are none.
  double validate();
  // Records a validation result; returns true if it is the best so far.
  bool record_validation(double loss);

  int64_t iteration() const { return iteration_; }
  int64_t num_windows() const { return sampler_->num_windows(); }
  int num_validation_batches() const { return static_cast<int>(val_batches_.size()); }
  double best_val_loss() const { return best_val_; }
  int64_t best_iteration() const { return best_iteration_; }
  double elapsed_seconds() const { return elapsed_; }
  void add_elapsed(double s) { elapsed_ += s; }

  const Model<float>& model() const { return model_; }
  Model<float>& model() { return model_; }
  const AdamW& optimizer() const { return opt_; }

  Checkpoint make_checkpoint(bool with_training_state) const;
  // Restores parameters (and the training state if present) from a checkpoint of the same
  // model configuration and skeleton; throws motron::Error naming `path` otherwise, or if the
  // training data no longer has the same number of windows.
  void restore(const Checkpoint& ckpt, const std::string& path);
  // Starts from the weights of `ckpt` (an export or a training state) with a fresh optimiser
  // and data order, continuing its iteration count (`iteration`, or 0 if negative) so the
  // horizon curriculum and the learning-rate decay go on where it stopped. Same checks as
  // restore(). Used by `train --init-from`, normally with a warm-up (train.lr_warmup).
  void init_from(const Checkpoint& ckpt, const std::string& path, int64_t iteration);

 private:
  struct ThreadWork;
  // The parameters of `ckpt`, after checking its skeleton and model fields (restore, init_from).
  void restore_weights(const Checkpoint& ckpt, const std::string& path);
  double run_batch(const TrainingBatch& batch, bool with_grad);

  ModelConfig mcfg_;
  TrainConfig tcfg_;
  Skeleton skeleton_;
  Model<float> model_;
  AdamW opt_;
  GraphCache<float> gc_;
  std::unique_ptr<BatchSampler> sampler_;
  std::vector<TrainingBatch> val_batches_;
  std::vector<std::unique_ptr<ThreadWork>> work_;
  AlignedVector<float> grad_;  // summed gradient (64-byte aligned, motron/aligned_vector.h)
  TrainingBatch batch_;
  int64_t iteration_ = 0;
  double best_val_;
  int64_t best_iteration_ = -1;
  double elapsed_ = 0;
};

}  // namespace motron
