// AdamW with amsgrad and global-norm gradient clipping on flat float arrays (spec 6.3, 12.1).
// Exactly PyTorch's torch.optim.AdamW(amsgrad=True) update order, so that the hand-computed
// values of the spec (and of the reference) are reproduced:
//   p <- p (1 - lr wd)                                   (decoupled decay first)
//   m <- b1 m + (1 - b1) g,  v <- b2 v + (1 - b2) g^2,  v_max <- max(v_max, v)
//   p <- p - (lr / (1 - b1^t)) m / (sqrt(v_max) / sqrt(1 - b2^t) + eps)
// The state (m, v, v_max, step) is plain data so checkpoints can store it and a resumed run
// continues bit-identically.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "motron/aligned_vector.h"

namespace motron {

struct AdamWOptions {
  double learning_rate = 1e-3;
  double beta1 = 0.9;
  double beta2 = 0.999;
  double eps = 1e-8;
  double weight_decay = 0.01;
  bool amsgrad = true;
};

// The moments are 64-byte aligned like the parameters and gradients they are updated with
// (motron/aligned_vector.h), so the vectorised update splits the arrays the same way in every run.
struct AdamWState {
  int64_t step = 0;            // number of completed steps (t of the bias corrections)
  AlignedVector<float> m;      // first moment
  AlignedVector<float> v;      // second moment
  AlignedVector<float> v_max;  // running elementwise maximum of v (amsgrad); empty without it
};

class AdamW {
 public:
  AdamW() = default;
  AdamW(size_t num_params, const AdamWOptions& options);

  // One update of params[0..n) with gradients grads[0..n), n = num_params().
  void step(float* params, const float* grads);

  size_t num_params() const { return state_.m.size(); }
  const AdamWOptions& options() const { return options_; }
  // The rate of the next steps (a schedule sets it before every step).
  void set_learning_rate(double lr) { options_.learning_rate = lr; }
  AdamWState& state() { return state_; }
  const AdamWState& state() const { return state_; }
  // Replaces the state (from a checkpoint); throws motron::Error if the sizes do not match.
  void set_state(AdamWState state);

 private:
  AdamWOptions options_;
  AdamWState state_;
};

// Global L2 norm of g[0..n), accumulated in double in index order (deterministic).
double global_norm(const float* g, size_t n);

// Scales g so that its global norm is at most max_norm, with PyTorch's clip_grad_norm_ rule:
// if norm > max_norm, g *= max_norm / (norm + 1e-6). Returns the norm before clipping.
double clip_global_norm(float* g, size_t n, double max_norm);

}  // namespace motron
