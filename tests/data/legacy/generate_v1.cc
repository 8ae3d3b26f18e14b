// Writes the version-1 checkpoint and .mclip files of this folder; built by hand against the
// sources of commit 7a6c31f (the last version-1 writer), not part of the build:
//   g++ -std=c++17 -O2 -Iforecasting/include -I/usr/include/eigen3 generate_v1.cc \
//     forecasting/src/{checkpoint,clip_io,atomic_file,skeleton,clip,config_fields,adamw}.cc
//   ./a.out tests/data/legacy
// Values are exact in binary (no libm, no rounding a fused multiply-add could change), so the
// tests rebuild them bit for bit.
#include <limits>
#include <cstdio>
#include "motron/clip_io.h"
#include "motron/model/checkpoint.h"
using namespace motron;
Checkpoint legacy_checkpoint() {
  Checkpoint c;
  c.model.history = 7;
  c.model.horizon = 3;
  c.model.fps = 12.5;
  c.model.position = true;
  c.model.skeleton = "h36m-dynamic-root";
  c.train.train_data = {"a/S1", "b/S7"};
  c.train.seed = 0xFFFFFFFFFFFFull;
  c.train.batch_size = 5;
  c.skeleton = h36m_skeleton(true);
  c.params.push_back({"enc0.W", {2, 3, 4}, {}});
  c.params.push_back({"enc0.G", {3, 3}, {}});
  float x = -1.0f;
  for (TensorBlock& b : c.params) {
    int64_t n = 1;
    for (int64_t d : b.shape) n *= d;
    for (int64_t i = 0; i < n; ++i) b.data.push_back(x += 0.0137f);
  }
  c.params[0].data[5] = std::numeric_limits<float>::denorm_min();
  c.has_training_state = true;
  const size_t n = static_cast<size_t>(c.num_parameters());
  c.training.iteration = 123;
  c.training.epoch = 2;
  c.training.cursor = 17;
  c.training.num_windows = 999;
  c.training.best_val_loss = 0.75;
  c.training.best_iteration = 100;
  c.training.elapsed_seconds = 4.5;
  c.training.optimizer.step = 123;
  for (size_t i = 0; i < n; ++i) {
    c.training.optimizer.m.push_back(0.25f - 0.0078125f * i);
    c.training.optimizer.v.push_back(1e-7f * (i + 1));
    c.training.optimizer.v_max.push_back(2e-7f * (i + 1));
  }
  c.training.rng_state = "1 2 3 4 rng text";
  return c;
}
Clip legacy_clip() {
  Clip c;
  c.skeleton = h36m_skeleton(true);
  c.fps = 25;
  c.source = "synthetic";
  c.resize(4);
  for (int f = 0; f < c.num_frames(); ++f) {
    c.root_translation[f] = Vec3d(0.125 * f, -0.25, 0.875 + 0.0625 * f);
    for (int j = 0; j < c.num_joints(); ++j) {
      // Values with no libm in them, so the test can rebuild them bit for bit anywhere.
      static const double q[4][4] = {
          {1, 0, 0, 0}, {0.5, 0.5, -0.5, 0.5}, {0.6, 0, 0.8, 0}, {0, -0.28, 0, 0.96}};
      const double* r = q[(f + j) % 4];
      c.rotation(f, j) = Quatd(r[0], r[1], r[2], r[3]);
    }
  }
  return c;
}
int main(int argc, char** argv) {
  std::string dir = argv[1];
  Checkpoint c = legacy_checkpoint();
  save_checkpoint(dir + "/checkpoint_v1_training.ckpt", c);
  c.has_training_state = false;
  c.training = TrainingState{};
  save_checkpoint(dir + "/checkpoint_v1_inference.ckpt", c);
  save_clip(legacy_clip(), dir + "/clip_v1.mclip");
  std::printf("ok\n");
}
