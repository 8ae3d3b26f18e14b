// Writes the binary seeds the fuzzers start from with the project's own writers, so the seeds
// follow the current formats: tiny checkpoints (with and without a training state) and small
// .mclip clips. The text seeds (BVH, H3.6M, YAML) are committed files. Forecasting layer only.
// Usage: fuzz_make_seeds OUT_DIR   (writes OUT_DIR/checkpoint/ and OUT_DIR/clip/)
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "motron/clip_io.h"
#include "motron/error.h"
#include "motron/model/checkpoint.h"

namespace {

// A hips-and-legs chain of `legs_joints` joints per side (offsets in metres, mirror pairs).
motron::Skeleton tiny_skeleton(int leg_joints) {
  motron::Skeleton s;
  s.name = "fuzz_seed";
  s.joints = {"Hips"};
  s.parents = {-1};
  s.offsets = {motron::Vec3d::Zero()};
  for (const char* side : {"Left", "Right"}) {
    const double x = std::string(side) == "Left" ? 0.1 : -0.1;
    for (int k = 0; k < leg_joints; ++k) {
      s.joints.push_back(std::string(side) + "Leg" + std::to_string(k));
      s.parents.push_back(k == 0 ? 0 : s.num_joints() - 2);
      s.offsets.push_back(k == 0 ? motron::Vec3d(x, 0, -0.05) : motron::Vec3d(0, 0, -0.4));
    }
  }
  s.is_static.assign(s.joints.size(), false);
  s.is_static.back() = true;  // one static end joint
  s.infer_mirror_from_names();
  s.validate();
  return s;
}

motron::Clip tiny_clip(int leg_joints, int frames) {
  motron::Clip c;
  c.skeleton = tiny_skeleton(leg_joints);
  c.fps = 30;
  c.source = "fuzz seed";
  c.resize(frames);
  for (int f = 0; f < frames; ++f) {
    c.root_translation[size_t(f)] = motron::Vec3d(0.02 * f, 0, 0.9);
    for (int j = 0; j < c.num_joints(); ++j)
      c.rotation(f, j) = motron::Quatd(std::cos(0.05 * (f + j)), std::sin(0.05 * (f + j)), 0, 0);
  }
  c.validate();
  return c;
}

// Two small parameter blocks: the loader checks shapes and sizes, not what the numbers mean.
motron::Checkpoint tiny_checkpoint(const motron::Skeleton& skeleton, bool with_training_state) {
  motron::Checkpoint c;
  c.skeleton = skeleton;
  c.params.push_back({"encoder.weight", {2, 3}, {0.5f, -1.0f, 0.25f, 2.0f, 0.0f, -0.5f}});
  c.params.push_back({"encoder.bias", {3}, {0.1f, 0.2f, 0.3f}});
  if (with_training_state) {
    c.has_training_state = true;
    motron::TrainingState& t = c.training;
    t.iteration = 5;
    t.epoch = 1;
    t.cursor = 2;
    t.num_windows = 10;
    t.best_val_loss = 1.5;
    t.best_iteration = 4;
    t.elapsed_seconds = 3.0;
    t.optimizer.step = 5;
    const size_t n = static_cast<size_t>(c.num_parameters());
    t.optimizer.m.assign(n, 0.01f);
    t.optimizer.v.assign(n, 0.001f);
    t.optimizer.v_max.assign(n, 0.002f);
    t.rng_state = "1 2 3 4";
  }
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUT_DIR\n", argv[0]);
    return 2;
  }
  namespace fs = std::filesystem;
  const fs::path out = argv[1];
  try {
    fs::create_directories(out / "checkpoint");
    fs::create_directories(out / "clip");
    const motron::Skeleton skeleton = tiny_skeleton(2);
    motron::save_checkpoint((out / "checkpoint/tiny.ckpt").string(),
                            tiny_checkpoint(skeleton, false));
    motron::save_checkpoint((out / "checkpoint/tiny_training_state.ckpt").string(),
                            tiny_checkpoint(skeleton, true));
    motron::save_clip(tiny_clip(1, 2), (out / "clip/legs1_2frames.mclip").string());
    motron::save_clip(tiny_clip(3, 4), (out / "clip/legs3_4frames.mclip").string());
  } catch (const motron::Error& e) {
    std::fprintf(stderr, "fuzz_make_seeds: %s\n", e.what());
    return 1;
  }
  return 0;
}
