#include "motron/model/config_fields.h"

#include <sstream>
#include <utility>

namespace motron {

std::vector<ConfigField> model_config_fields(ModelConfig& c) {
  using F = ConfigField;
  return {
      {"skeleton", F::kString, &c.skeleton, true,
       "h36m, h36m-dynamic-root, or a BVH/.mclip file whose hierarchy is used"},
      {"fps", F::kDouble, &c.fps, true, "model frame rate (Hz)"},
      {"history", F::kInt, &c.history, true, "H, history frames (>= 2)"},
      {"horizon", F::kInt, &c.horizon, true, "T_max, prediction steps"},
      {"latent", F::kInt, &c.latent, false, "Z, number of modes"},
      {"encoder_hidden", F::kInt, &c.encoder_hidden, false, "E"},
      {"bottleneck", F::kInt, &c.bottleneck, false, "Bt"},
      {"decoder_hidden", F::kInt, &c.decoder_hidden, false, "Hd"},
      {"output_size", F::kInt, &c.output_size, false, "O"},
      {"position", F::kBool, &c.position, false, "root-position branch (spec 13)"},
      {"velocity_factor", F::kDouble, &c.velocity_factor, false,
       "c of spec 13.1; 0 = the model's frame rate"},
      {"occluded_start", F::kString, &c.occluded_start, false,
       "decoder start of a joint occluded at the present frame: identity (the paper) or "
       "last-visible (its last visible value; the encoder still sees the identity)"},
  };
}

std::vector<ConfigField> train_config_fields(TrainConfig& c) {
  using F = ConfigField;
  return {
      {"train_data", F::kStringList, &c.train_data, true,
       "folders/files: H3.6M subject folders or BVH folders"},
      {"val_data", F::kStringList, &c.val_data, false, "validation folders/files"},
      {"skip_other_skeletons", F::kBool, &c.skip_other_skeletons, false,
       "leave out clips of another hierarchy instead of failing"},
      {"batch_size", F::kInt, &c.batch_size, false, "B"},
      {"iterations", F::kLong, &c.iterations, false, "training iterations"},
      {"learning_rate", F::kDouble, &c.learning_rate, false, "AdamW lr"},
      {"lr_warmup", F::kLong, &c.lr_warmup, false,
       "linear warm-up over the first N optimiser steps (0 = none)"},
      {"lr_decay_start", F::kLong, &c.lr_decay_start, false,
       "iteration from which the rate halves every lr_half_life iterations (-1 = never)"},
      {"lr_half_life", F::kLong, &c.lr_half_life, false, "iterations per halving of the rate"},
      {"beta1", F::kDouble, &c.beta1, false, "AdamW beta1"},
      {"beta2", F::kDouble, &c.beta2, false, "AdamW beta2"},
      {"eps", F::kDouble, &c.eps, false, "AdamW eps"},
      {"weight_decay", F::kDouble, &c.weight_decay, false, "decoupled weight decay"},
      {"amsgrad", F::kBool, &c.amsgrad, false, "AdamW amsgrad"},
      {"loss_scale", F::kDouble, &c.loss_scale, false, "loss factor before clipping (1e-3)"},
      {"clip_norm", F::kDouble, &c.clip_norm, false, "global gradient-norm limit"},
      {"curriculum_iterations", F::kLong, &c.curriculum_iterations, false,
       "cosine horizon curriculum length (spec 6.2); 0 = off"},
      {"short_horizon_share", F::kDouble, &c.short_horizon_share, false,
       "share of batches with T' <= short_horizon_max (0 = off, the reference)"},
      {"short_horizon_max", F::kInt, &c.short_horizon_max, false,
       "largest T' of a short-horizon batch"},
      {"mirror", F::kBool, &c.mirror, false, "mirrored copies as extra data (spec 6.5)"},
      {"yaw_augment", F::kBool, &c.yaw_augment, false,
       "random rotation about the vertical per window (spec 13.9.4)"},
      {"node_dropout", F::kDouble, &c.node_dropout, false,
       "occlusion probability per (batch element, node) (spec 12.4)"},
      {"stored_masks", F::kString, &c.stored_masks, false,
       "sequences with a stored mask (augmented sets): replace, add or ignore random dropout"},
      {"seed", F::kUInt64, &c.seed, false, "seed of the training RNG"},
      {"threads", F::kInt, &c.threads, false, "worker threads per batch"},
      {"checkpoint_every", F::kLong, &c.checkpoint_every, false, "iterations between checkpoints"},
      {"validate_every", F::kLong, &c.validate_every, false, "iterations between validations"},
      {"val_batches", F::kInt, &c.val_batches, false, "fixed validation batches"},
      {"log_every", F::kLong, &c.log_every, false, "iterations between progress lines"},
      {"out_dir", F::kString, &c.out_dir, false,
       "output folder (relative to the working folder; data paths are relative to the config "
       "file)"},
  };
}

std::string config_field_text(const ConfigField& f) {
  std::ostringstream os;
  os.precision(10);
  switch (f.kind) {
    case ConfigField::kDouble:
      os << *static_cast<const double*>(f.ptr);
      break;
    case ConfigField::kInt:
      os << *static_cast<const int*>(f.ptr);
      break;
    case ConfigField::kLong:
      os << *static_cast<const long*>(f.ptr);
      break;
    case ConfigField::kUInt64:
      os << *static_cast<const unsigned long long*>(f.ptr);
      break;
    case ConfigField::kBool:
      os << (*static_cast<const bool*>(f.ptr) ? "true" : "false");
      break;
    case ConfigField::kString:
      os << *static_cast<const std::string*>(f.ptr);
      break;
    case ConfigField::kStringList: {
      const auto& v = *static_cast<const std::vector<std::string>*>(f.ptr);
      os << "[";
      for (size_t i = 0; i < v.size(); ++i) os << (i ? ", " : "") << v[i];
      os << "]";
      break;
    }
  }
  return os.str();
}

std::vector<ConfigProblem> check_config(const ModelConfig& m, const TrainConfig& t) {
  std::vector<ConfigProblem> p;
  auto model = [&p](const char* f, const std::string& msg) { p.push_back({"model", f, msg}); };
  auto train = [&p](const char* f, const std::string& msg) { p.push_back({"train", f, msg}); };
  if (m.skeleton.empty()) model("skeleton", "must not be empty");
  if (!(m.fps > 0)) model("fps", "must be > 0");
  if (m.history < 2) model("history", "must be >= 2 (the decoder starts from frame H-2)");
  if (m.horizon < 1) model("horizon", "must be >= 1");
  if (m.latent < 1) model("latent", "must be >= 1");
  if (m.encoder_hidden < 1) model("encoder_hidden", "must be >= 1");
  if (m.bottleneck < 1) model("bottleneck", "must be >= 1");
  if (m.decoder_hidden < 1) model("decoder_hidden", "must be >= 1");
  if (m.output_size < 1) model("output_size", "must be >= 1");
  if (m.velocity_factor < 0) model("velocity_factor", "must be >= 0 (0 = frame rate)");
  if (m.occluded_start != "identity" && m.occluded_start != "last-visible")
    model("occluded_start", "must be identity or last-visible, not '" + m.occluded_start + "'");
  if (!m.occluded_start_mean.empty() && m.occluded_start_mean.size() % 4 != 0)
    model("occluded_start_mean", "must hold 4 numbers per node");
  for (const auto& a : {std::make_pair("rotation_noise_scale", &m.rotation_noise_scale),
                        std::make_pair("position_noise_scale", &m.position_noise_scale)}) {
    if (a.second->empty()) continue;
    if (a.second->size() != size_t(m.horizon))
      model(a.first, "must hold one factor per prediction step (" + std::to_string(m.horizon) +
                         "), not " + std::to_string(a.second->size()));
    for (double c : *a.second)
      if (!(c > 0 && c < 1e3)) model(a.first, "factors must be positive and finite");
  }

  if (t.batch_size < 1) train("batch_size", "must be >= 1");
  if (t.iterations < 0) train("iterations", "must be >= 0");
  if (!(t.learning_rate >= 0)) train("learning_rate", "must be >= 0");
  if (t.lr_warmup < 0) train("lr_warmup", "must be >= 0");
  if (t.lr_decay_start < -1) train("lr_decay_start", "must be >= 0, or -1 for no decay");
  if (t.lr_half_life < 1) train("lr_half_life", "must be >= 1");
  if (!(t.beta1 >= 0 && t.beta1 < 1)) train("beta1", "must be in [0, 1)");
  if (!(t.beta2 >= 0 && t.beta2 < 1)) train("beta2", "must be in [0, 1)");
  if (!(t.eps > 0)) train("eps", "must be > 0");
  if (!(t.weight_decay >= 0)) train("weight_decay", "must be >= 0");
  if (!(t.loss_scale > 0)) train("loss_scale", "must be > 0");
  if (!(t.clip_norm > 0)) train("clip_norm", "must be > 0");
  if (t.curriculum_iterations < 0) train("curriculum_iterations", "must be >= 0");
  if (!(t.short_horizon_share >= 0 && t.short_horizon_share <= 1))
    train("short_horizon_share", "must be in [0, 1]");
  if (t.short_horizon_max < 1) train("short_horizon_max", "must be >= 1");
  if (!(t.node_dropout >= 0 && t.node_dropout <= 1)) train("node_dropout", "must be in [0, 1]");
  if (t.stored_masks != "replace" && t.stored_masks != "add" && t.stored_masks != "ignore")
    train("stored_masks", "must be replace, add or ignore, not '" + t.stored_masks + "'");
  if (t.threads < 1 || t.threads > 256) train("threads", "must be in [1, 256]");
  if (t.checkpoint_every < 1) train("checkpoint_every", "must be >= 1");
  if (t.validate_every < 1) train("validate_every", "must be >= 1");
  if (t.val_batches < 0) train("val_batches", "must be >= 0");
  if (t.log_every < 1) train("log_every", "must be >= 1");
  return p;
}

}  // namespace motron
