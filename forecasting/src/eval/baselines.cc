#include "motron/eval/baselines.h"

#include "motron/error.h"

namespace motron {

namespace {

// A deterministic forecast has only its point estimate.
void clear_mixture(Forecast* f) {
  f->modes.clear();
  f->mode_weights.clear();
  f->distribution.reset();
}

}  // namespace

Forecast ZeroVelocityForecaster::predict(const PoseSequence& history, int steps) const {
  Forecast f;
  predict_into(history, steps, &f);
  return f;
}

void ZeroVelocityForecaster::predict_into(const PoseSequence& history, int steps,
                                          Forecast* f) const {
  if (history.frames() < 1) throw Error("zero_velocity: empty history");
  const int last = history.frames() - 1;
  clear_mixture(f);
  f->point.resize(steps, history.joints);
  for (int t = 0; t < steps; ++t) {
    for (int j = 0; j < history.joints; ++j) f->point.pose(t)[j] = history.pose(last)[j];
    f->point.root_translation[t] = history.root_translation[last];
  }
}

Forecast ConstantVelocityForecaster::predict(const PoseSequence& history, int steps) const {
  Forecast f;
  predict_into(history, steps, &f);
  return f;
}

void ConstantVelocityForecaster::predict_into(const PoseSequence& history, int steps,
                                              Forecast* f) const {
  if (history.frames() < 2) throw Error("constant_velocity: needs two history frames");
  const int last = history.frames() - 1;
  const int J = history.joints;
  clear_mixture(f);
  f->point.resize(steps, J);
  for (int j = 0; j < J; ++j) {
    const Quatd q1 = history.pose(last)[j];
    const Quatd dq = quat_normalized<double>(quat_mul(q1, quat_conj(history.pose(last - 1)[j])));
    Quatd q = q1;
    for (int t = 0; t < steps; ++t) {
      q = quat_normalized<double>(quat_mul(dq, q));
      f->point.pose(t)[j] = q;
    }
  }
  const Vec3d v = history.root_translation[last] - history.root_translation[last - 1];
  for (int t = 0; t < steps; ++t)
    f->point.root_translation[t] = history.root_translation[last] + double(t + 1) * v;
}

}  // namespace motron
