// Writes the binary seeds the fuzzers start from with the project's own writers, so the seeds
// follow the current formats: tiny checkpoints (with and without a training state) and .mclip
// clips made from the committed BVH seeds. The text seeds (BVH, H3.6M, YAML) are files.
// Usage: fuzz_make_seeds SOURCE_DIR OUT_DIR   (writes OUT_DIR/checkpoint/ and OUT_DIR/clip/)
#include <cstdio>
#include <filesystem>
#include <string>

#include "motron/clip_io.h"
#include "motron/error.h"
#include "motron/model/checkpoint.h"
#include "motron/sim/mocap_import.h"

namespace {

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
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s SOURCE_DIR OUT_DIR\n", argv[0]);
    return 2;
  }
  namespace fs = std::filesystem;
  const fs::path bvh_seeds = fs::path(argv[1]) / "fuzz/corpus/bvh", out = argv[2];
  try {
    fs::create_directories(out / "checkpoint");
    fs::create_directories(out / "clip");
    const motron::Clip tiny = motron::sim::import_bvh((bvh_seeds / "tiny_3joints.bvh").string());
    motron::save_checkpoint((out / "checkpoint/tiny.ckpt").string(),
                            tiny_checkpoint(tiny.skeleton, false));
    motron::save_checkpoint((out / "checkpoint/tiny_training_state.ckpt").string(),
                            tiny_checkpoint(tiny.skeleton, true));
    for (const char* name : {"tiny_3joints", "dataset-2_walk_normal_001-3frames"}) {
      const motron::Clip clip =
          motron::sim::import_bvh((bvh_seeds / (std::string(name) + ".bvh")).string());
      motron::save_clip(clip, (out / "clip" / (std::string(name) + ".mclip")).string());
    }
  } catch (const motron::Error& e) {
    std::fprintf(stderr, "fuzz_make_seeds: %s\n", e.what());
    return 1;
  }
  return 0;
}
