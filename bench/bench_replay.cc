// Kinematic replay cost: one step = write qpos from a clip frame, then mj_forward (what
// `motron-sim replay` does), for the committed H3.6M and Bandai humanoids. mj_kinematics alone is
// timed too, to show how much of mj_forward is kinematics. The counter "rtf" is the real-time
// factor: clip seconds replayed per wall-clock second. Figures go to docs/PERFORMANCE.md.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

#include "motron/sim/mocap_import.h"
#include "motron/sim/mujoco_util.h"
#include "motron/sim/replay.h"

namespace motron::sim {
namespace {

const std::string kSource = MOTRON_SOURCE_DIR;
const std::string kShared = MOTRON_SHARED_DATA;

struct Setup {
  Clip clip;
  ModelPtr model;
};

// H3.6M: S1 walking_1 from the shared data, or a constant pose when it is absent (no H3.6M clip
// is shipped). Bandai: a shipped demo clip.
Setup load(const std::string& humanoid) {
  Setup s;
  s.model = load_model_file(kSource + "/humanoid_models/" + humanoid);
  if (humanoid == "h36m.xml") {
    const std::string walking = kShared + "/h36m/S1/walking_1.txt.gz";
    if (std::filesystem::exists(walking)) {
      s.clip = import_clip(walking);
    } else {
      s.clip.skeleton = h36m_skeleton();
      s.clip.fps = 50;
      s.clip.resize(100);
    }
  } else {
    s.clip = import_clip(kSource + "/assets/mocap/dataset-2_walk_normal_001.bvh.gz");
  }
  return s;
}

void run(benchmark::State& state, const std::string& humanoid, bool full_forward) {
  const Setup s = load(humanoid);
  const HumanoidReplay replay(s.model.get(), s.clip.skeleton);
  DataPtr d(mj_makeData(s.model.get()));
  int f = 0;
  for (auto _ : state) {
    replay.set_qpos(s.clip, f, d.get());
    if (full_forward)
      mj_forward(s.model.get(), d.get());
    else
      mj_kinematics(s.model.get(), d.get());
    benchmark::DoNotOptimize(d->xpos[3]);
    if (++f == s.clip.num_frames()) f = 0;
  }
  state.counters["rtf"] =
      benchmark::Counter(state.iterations() / s.clip.fps, benchmark::Counter::kIsRate);
  state.SetLabel(s.clip.skeleton.name + ", " + std::to_string(s.model->nq) + " qpos, " +
                 std::to_string(s.clip.num_frames()) + " frames");
}

void BM_ReplayForward_H36m(benchmark::State& st) {
  run(st, "h36m.xml", true);
}
void BM_ReplayForward_Bandai(benchmark::State& st) {
  run(st, "bandai.xml", true);
}
void BM_ReplayKinematicsOnly_H36m(benchmark::State& st) {
  run(st, "h36m.xml", false);
}
void BM_ReplayKinematicsOnly_Bandai(benchmark::State& st) {
  run(st, "bandai.xml", false);
}
BENCHMARK(BM_ReplayForward_H36m)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ReplayForward_Bandai)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ReplayKinematicsOnly_H36m)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ReplayKinematicsOnly_Bandai)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace motron::sim

BENCHMARK_MAIN();
