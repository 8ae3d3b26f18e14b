#include "motron/sim/replay_summary.h"

#include <cstdio>

#include "motron/sim/mujoco_util.h"

namespace motron::sim {

ReplayStats replay_and_report(const Clip& clip, const mjModel* humanoid, const std::string& label) {
  const HumanoidReplay binding(humanoid, clip.skeleton);
  DataPtr data(mj_makeData(humanoid));
  const ReplayStats stats = replay_clip(binding, clip, data.get());
  std::printf("clip:             %s\n", clip.source.c_str());
  std::printf("skeleton:         %s (%d joints, %zu dynamic)\n", clip.skeleton.name.c_str(),
              clip.num_joints(), clip.skeleton.dynamic_joints().size());
  std::printf("frames:           %d\n", clip.num_frames());
  std::printf("duration:         %.3f s\n", clip.duration());
  std::printf("fps:              %g\n", clip.fps);
  std::printf("humanoid:         %s (%d bodies, nq %d)\n", label.c_str(), humanoid->nbody,
              humanoid->nq);
  std::printf("total mass:       %.2f kg\n", mj_getTotalmass(humanoid));
  std::printf("max FK-vs-MuJoCo deviation: %.3g m\n", stats.max_deviation);
  std::printf("replay time:      %.2f us per frame (qpos + mj_forward)\n",
              1e6 * stats.seconds_per_frame());
  std::printf("real-time factor: %.0fx\n", stats.real_time_factor(clip.fps));
  return stats;
}

}  // namespace motron::sim
