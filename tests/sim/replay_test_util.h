// Synthetic clips for the humanoid and replay tests.
#pragma once

#include <random>

#include "motron/clip.h"

namespace motron::test {

// Every joint (static ones too) gets a random rotation of up to ~pi, the root a random world
// pose, so that any joint the humanoid forgot to drive shows up as a position error.
inline Clip random_clip(const Skeleton& skeleton, int frames, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  Clip clip;
  clip.skeleton = skeleton;
  clip.fps = 50.0;
  clip.source = "random_clip";
  clip.resize(frames);
  for (int f = 0; f < frames; ++f) {
    clip.root_translation[f] = Vec3d(n(rng), n(rng), 1.0 + 0.1 * n(rng));
    for (int j = 0; j < clip.num_joints(); ++j)
      clip.rotation(f, j) = quat_normalized<double>(Quatd(n(rng), n(rng), n(rng), n(rng)));
  }
  return clip;
}

}  // namespace motron::test
