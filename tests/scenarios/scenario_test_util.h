// Small scenario files for the tests, written into a scratch folder with absolute paths.
#pragma once

#include <fstream>
#include <string>

#include "motron/clip_io.h"
#include "motron/sim/mocap_import.h"
#include "test_util.h"

namespace motron::test {

inline std::string walk_clip() {
  return source_path("assets/mocap/dataset-2_walk_normal_001.bvh.gz");
}
inline std::string sim_model() {
  return source_path("models/motron_sim_bandai.ckpt");
}

// The walk clip's first frame held for `seconds`: a person standing still.
inline std::string standing_clip(const std::string& dir, double seconds) {
  const Clip walk = sim::import_clip(walk_clip());
  Clip c = walk;
  c.resize(int(seconds * walk.fps));
  for (int f = 0; f < c.num_frames(); ++f) {
    for (int j = 0; j < c.num_joints(); ++j) c.rotation(f, j) = walk.rotation(0, j);
    c.root_translation[size_t(f)] = walk.root_translation[0];
  }
  const std::string path = dir + "/standing.mclip";
  save_clip(c, path);
  return path;
}

inline std::string write_text(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

// A crossing scenario: the base drives from (1.5, -3) to (1.5, 3) across y = 0.
inline std::string crossing_yaml(const std::string& clip, const std::string& extra,
                                 const std::string& forecaster = "zero-velocity",
                                 double duration_ms = 3000) {
  return "name: test_crossing\nseed: 1\nduration_ms: " + std::to_string(duration_ms) +
         "\nhuman:\n  clip: " + clip +
         "\n  position: [-3, 0, 0]\n  yaw_deg: 90\nrobot:\n  task: crossing\n  start: [1.5, -3]\n"
         "  goal: [1.5, 3]\nforecaster:\n  type: " +
         forecaster + (forecaster == "motron" ? "\n  checkpoint: " + sim_model() : "") + "\n" +
         extra;
}

}  // namespace motron::test
