#include "motron/model/adamw.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "motron/error.h"

namespace motron {

AdamW::AdamW(size_t num_params, const AdamWOptions& options) : options_(options) {
  state_.m.assign(num_params, 0.0f);
  state_.v.assign(num_params, 0.0f);
  if (options.amsgrad) state_.v_max.assign(num_params, 0.0f);
}

void AdamW::set_state(AdamWState state) {
  const size_t n = num_params();
  if (state.m.size() != n || state.v.size() != n ||
      state.v_max.size() != (options_.amsgrad ? n : 0) || state.step < 0)
    throw Error("optimiser state does not match the model: " + std::to_string(state.m.size()) +
                " moments for " + std::to_string(n) + " parameters");
  state_ = std::move(state);
}

void AdamW::step(float* params, const float* grads) {
  const size_t n = num_params();
  ++state_.step;
  const double t = static_cast<double>(state_.step);
  // Scalars in double, as PyTorch computes them in Python floats; the elementwise maths in float.
  const float decay = static_cast<float>(1.0 - options_.learning_rate * options_.weight_decay);
  const float b1 = static_cast<float>(options_.beta1), b2 = static_cast<float>(options_.beta2);
  const float one_m_b1 = static_cast<float>(1.0 - options_.beta1);
  const float one_m_b2 = static_cast<float>(1.0 - options_.beta2);
  const double bc1 = 1.0 - std::pow(options_.beta1, t);
  const double bc2_sqrt = std::sqrt(1.0 - std::pow(options_.beta2, t));
  const float step_size = static_cast<float>(options_.learning_rate / bc1);
  const float inv_bc2_sqrt = static_cast<float>(1.0 / bc2_sqrt);
  const float eps = static_cast<float>(options_.eps);
  float* m = state_.m.data();
  float* v = state_.v.data();
  float* vmax = options_.amsgrad ? state_.v_max.data() : nullptr;
  for (size_t i = 0; i < n; ++i) {
    const float g = grads[i];
    float p = params[i] * decay;
    m[i] = b1 * m[i] + one_m_b1 * g;
    v[i] = b2 * v[i] + one_m_b2 * g * g;
    float second = v[i];
    if (vmax) {
      vmax[i] = std::max(vmax[i], v[i]);
      second = vmax[i];
    }
    const float denom = std::sqrt(second) * inv_bc2_sqrt + eps;
    p -= step_size * (m[i] / denom);
    params[i] = p;
  }
}

double global_norm(const float* g, size_t n) {
  double s = 0.0;
  for (size_t i = 0; i < n; ++i) s += static_cast<double>(g[i]) * g[i];
  return std::sqrt(s);
}

double clip_global_norm(float* g, size_t n, double max_norm) {
  const double norm = global_norm(g, n);
  if (norm > max_norm) {
    const float scale = static_cast<float>(max_norm / (norm + 1e-6));
    for (size_t i = 0; i < n; ++i) g[i] *= scale;
  }
  return norm;
}

}  // namespace motron
