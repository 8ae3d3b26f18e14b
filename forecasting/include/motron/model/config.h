// Configuration of a Motron model (spec sections 3, 6, 12, 13.9). Plain data, no parsing here:
// YAML files are read by motron/config/config_yaml.h (motron_config, forecasting/config/), so
// that yaml-cpp stays out of the embeddable core.
#pragma once

#include <string>
#include <vector>

namespace motron {

struct ModelConfig {
  // Skeleton: "h36m" (joint 0 static, spec 7.1), "h36m-dynamic-root" (spec 13.9), or a path to a
  // BVH/.mclip file whose hierarchy is used.
  std::string skeleton = "h36m";
  double fps = 25.0;        // model frame rate (Hz)
  int history = 50;         // H, history frames (>= 2)
  int horizon = 25;         // T_max, prediction steps
  int latent = 5;           // Z, number of modes
  int encoder_hidden = 96;  // E
  int bottleneck = 96;      // Bt
  int decoder_hidden = 96;  // Hd
  int output_size = 128;    // O
  bool position = false;    // root-position branch (spec 13)
  // Velocity factor c of spec 13.1/13.9: the model's frame rate unless set explicitly (> 0).
  double velocity_factor = 0.0;
  double effective_velocity_factor() const { return velocity_factor > 0 ? velocity_factor : fps; }
  // Where the decoder starts a joint that is occluded at the present frame (docs/training.md,
  // "Occluded joints: where the decoder starts"): "identity" (the paper's node dropout: the
  // decoder starts at the identity the encoder was fed, spec 4.2/6.4) or "last-visible" (the
  // encoder still sees the identity, but qbar_0 = mu_0 and the quaternion part of the first
  // decoder input are the joint's last visible value in the history, or, never seen there,
  // occluded_start_mean). Old checkpoints have no such field: identity.
  std::string occluded_start = "identity";
  // [N][4] per network node (dynamic joints in skeleton order): the training set's mean rotation
  // (w >= 0), the last-visible start of a joint never seen in the window. Computed by the
  // trainer at start-up for occluded_start = last-visible; not a YAML field: it is the
  // checkpoint's "model arrays" record (docs/checkpoint_format.md, version 3). Empty: identity.
  std::vector<double> occluded_start_mean;
  // Calibration of the samples (`motron-sim calibrate`, docs/calibration.md): per prediction
  // step t = 1..horizon, a factor on each sample's deviation from its mode's mean (rotations;
  // the root position), fitted on validation windows after training. Empty = 1. Model
  // arrays of checkpoint version 3, no YAML field; training never reads them.
  std::vector<double> rotation_noise_scale;
  std::vector<double> position_noise_scale;
  bool last_visible_start() const { return occluded_start == "last-visible"; }
};

struct TrainConfig {
  // Data: folders and/or files; H3.6M subject folders (S1, ...) or Bandai BVH folders.
  std::vector<std::string> train_data;
  std::vector<std::string> val_data;  // files named here are left out of train_data folders
  // Clips of another hierarchy in train_data/val_data folders: an error (false) or left out and
  // counted in the log (true).
  bool skip_other_skeletons = false;
  int batch_size = 32;
  long iterations = 10000;
  double learning_rate = 1e-3;
  // Learning-rate schedule (docs/training.md). The rate used at an iteration is
  // scheduled_learning_rate() of it: a linear warm-up over the first lr_warmup optimiser steps
  // (after a fresh optimiser: a new run or `train --init-from`, so the first AMSGrad steps, whose
  // second moments are still unknown, cannot undo a trained model), then, from iteration
  // lr_decay_start on (-1 = never), a halving every lr_half_life iterations.
  long lr_warmup = 0;
  long lr_decay_start = -1;
  long lr_half_life = 10000;
  double beta1 = 0.9, beta2 = 0.999, eps = 1e-8;
  double weight_decay = 0.01;
  bool amsgrad = true;
  double loss_scale = 1e-3;  // applied before clipping (spec 4.4)
  double clip_norm = 1.0;
  long curriculum_iterations = 0;
  // A share of batches trained at a short horizon T' ~ U{1..min(short_horizon_max, p)} instead of
  // U{1..p}: under the sum over time (spec 4.4) a batch's gradient grows with T', so the first
  // steps get about 1/200 of the long ones' and converge last (docs/h36m_short_horizons.md).
  // 0 = off (the reference), and then no random draw is spent, so older runs resume unchanged.
  double short_horizon_share = 0.0;
  int short_horizon_max = 4;
  bool mirror = true;         // mirrored copies as extra data (spec 6.5)
  bool yaw_augment = false;   // random rotation about the vertical (spec 13.9.4)
  double node_dropout = 0.0;  // probability per (batch element, node) (spec 12.4)
  // How sequences with a stored visibility mask (augmented sets, docs/augmentation.md) are
  // occluded: "replace" (the mask only, no random node dropout there), "add" (mask or random
  // dropout) or "ignore" (random dropout only). Sequences without a mask are not affected.
  std::string stored_masks = "replace";
  unsigned long long seed = 52345;
  int threads = 2;
  long checkpoint_every = 1000;
  long validate_every = 500;
  int val_batches = 8;
  long log_every = 10;  // iterations between progress lines
  std::string out_dir = "runs/default";
};

}  // namespace motron
