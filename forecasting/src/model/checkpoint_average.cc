#include "motron/model/checkpoint_average.h"

#include <cmath>

#include "motron/error.h"
#include "motron/model/config_fields.h"

namespace motron {
namespace {

// Every ModelConfig field (the one field table, config_fields.h, so that a field added later is
// compared too) and the model arrays: any difference changes the network's shape or its
// inference (frame rate, occluded start, calibration), so an average across it would not be one
// model.
std::string model_difference(const ModelConfig& a, const ModelConfig& b) {
  ModelConfig ca = a, cb = b;  // the table takes mutable configs
  const std::vector<ConfigField> fa = model_config_fields(ca), fb = model_config_fields(cb);
  for (size_t i = 0; i < fa.size(); ++i)
    if (fa[i].kind == ConfigField::kDouble
            ? *static_cast<const double*>(fa[i].ptr) != *static_cast<const double*>(fb[i].ptr)
            : config_field_text(fa[i]) != config_field_text(fb[i]))  // text: exact but for doubles
      return std::string("model.") + fa[i].name;
  if (a.occluded_start_mean != b.occluded_start_mean) return "the occluded-start mean rotations";
  if (a.rotation_noise_scale != b.rotation_noise_scale ||
      a.position_noise_scale != b.position_noise_scale)
    return "the calibration (average uncalibrated models, then run calibrate on the average)";
  return {};
}

void check_weights(const std::vector<double>& weights, size_t parts) {
  if (weights.size() != parts)
    throw Error("average: " + std::to_string(weights.size()) + " weights for " +
                std::to_string(parts) + " checkpoints");
  double sum = 0;
  for (double w : weights) {
    if (!std::isfinite(w) || w < 0)
      throw Error("average: weight " + std::to_string(w) + " is not a finite number >= 0");
    sum += w;
  }
  if (std::abs(sum - 1.0) > 1e-9)
    throw Error("average: the weights sum to " + std::to_string(sum) + ", not 1");
}

void check_same_model(const Checkpoint& first, const Checkpoint& c, const std::string& name,
                      const std::string& first_name) {
  if (c.skeleton.signature() != first.skeleton.signature())
    throw Error(name + ": another skeleton than " + first_name + "'s");
  const std::string diff = model_difference(first.model, c.model);
  if (!diff.empty()) throw Error(name + ": " + diff + " differs from " + first_name + "'s");
  if (c.params.size() != first.params.size())
    throw Error(name + ": " + std::to_string(c.params.size()) + " parameter blocks, " + first_name +
                " has " + std::to_string(first.params.size()));
  for (size_t b = 0; b < c.params.size(); ++b)
    if (c.params[b].name != first.params[b].name || c.params[b].shape != first.params[b].shape)
      throw Error(name + ": parameter block " + std::to_string(b) + " (" + c.params[b].name +
                  ") does not match " + first_name + "'s (" + first.params[b].name + ")");
}

}  // namespace

Checkpoint average_checkpoints(const std::vector<Checkpoint>& parts,
                               const std::vector<double>& weights,
                               const std::vector<std::string>& names) {
  if (parts.empty()) throw Error("average: no checkpoints");
  if (names.size() != parts.size()) throw Error("average: one name per checkpoint needed");
  check_weights(weights, parts.size());
  for (size_t i = 1; i < parts.size(); ++i)
    check_same_model(parts[0], parts[i], names[i], names[0]);

  Checkpoint out = parts[0];
  out.has_training_state = false;
  out.training = TrainingState{};
  for (const Checkpoint& c : parts) out.iteration = std::max(out.iteration, c.iteration);
  for (size_t b = 0; b < out.params.size(); ++b) {
    std::vector<float>& dst = out.params[b].data;
    for (size_t k = 0; k < dst.size(); ++k) {
      double acc = 0;
      for (size_t i = 0; i < parts.size(); ++i) acc += weights[i] * parts[i].params[b].data[k];
      dst[k] = static_cast<float>(acc);
    }
  }
  return out;
}

}  // namespace motron
