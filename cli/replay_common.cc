#include "replay_common.h"

#include <cstdio>

#include "motron/error.h"
#include "motron/sim/mocap_import.h"

namespace motron::cli {

Skeleton skeleton_from_source(const std::string& source) {
  if (source == "h36m") return h36m_skeleton();
  return sim::import_clip(source).skeleton;
}

sim::ReplayStats replay_and_report(const Clip& clip, const Humanoid& humanoid) {
  const sim::HumanoidReplay binding(humanoid.model.get(), clip.skeleton);
  sim::DataPtr data(mj_makeData(humanoid.model.get()));
  const sim::ReplayStats stats = sim::replay_clip(binding, clip, data.get());
  std::printf("clip:             %s\n", clip.source.c_str());
  std::printf("skeleton:         %s (%d joints, %zu dynamic)\n", clip.skeleton.name.c_str(),
              clip.num_joints(), clip.skeleton.dynamic_joints().size());
  std::printf("frames:           %d\n", clip.num_frames());
  std::printf("duration:         %.3f s\n", clip.duration());
  std::printf("fps:              %g\n", clip.fps);
  std::printf("humanoid:         %s (%d bodies, nq %d)\n", humanoid.label.c_str(),
              humanoid.model->nbody, humanoid.model->nq);
  std::printf("total mass:       %.2f kg\n", mj_getTotalmass(humanoid.model.get()));
  std::printf("max FK-vs-MuJoCo deviation: %.3g m\n", stats.max_deviation);
  std::printf("replay time:      %.2f us per frame (qpos + mj_forward)\n",
              1e6 * stats.seconds_per_frame());
  std::printf("real-time factor: %.0fx\n", stats.real_time_factor(clip.fps));
  return stats;
}

}  // namespace motron::cli
