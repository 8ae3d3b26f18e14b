#include "replay_common.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <vector>

#include "motron/error.h"
#include "motron/sim/mjcf_humanoid.h"
#include "motron/sim/mocap_import.h"

namespace motron::cli {

namespace fs = std::filesystem;

std::string source_dir() {
  std::vector<std::string> candidates;
  if (const char* env = std::getenv("MOTRON_SOURCE_DIR")) candidates.push_back(env);
#ifdef MOTRON_SOURCE_DIR
  candidates.push_back(MOTRON_SOURCE_DIR);
#endif
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) candidates.push_back(exe.parent_path().parent_path().string());
  for (const std::string& c : candidates)
    if (!c.empty() && fs::is_directory(fs::path(c) / "humanoid_models")) return c;
  throw Error(
      "cannot find the motron-sim source directory (humanoid_models/, assets/); set "
      "MOTRON_SOURCE_DIR");
}

Skeleton skeleton_from_source(const std::string& source) {
  if (source == "h36m") return h36m_skeleton();
  return sim::import_clip(source).skeleton;
}

Humanoid resolve_humanoid(const Skeleton& skeleton, const std::string& xml_path) {
  if (!xml_path.empty()) return {sim::load_model_file(xml_path), xml_path};
  std::vector<fs::path> models;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(fs::path(source_dir()) / "humanoid_models", ec))
    if (e.path().extension() == ".xml") models.push_back(e.path());
  std::sort(models.begin(), models.end());
  for (const fs::path& p : models) {
    sim::ModelPtr m = sim::load_model_file(p.string());
    try {
      const sim::HumanoidReplay binding(m.get(), skeleton);
      if (binding.offset_mismatch() < 1e-6) return {std::move(m), p.string()};
    } catch (const Error&) {
      // Another skeleton's humanoid: try the next one.
    }
  }
  return {sim::load_model_string(sim::humanoid_mjcf(skeleton), "generated humanoid"),
          "generated in memory from the clip's skeleton"};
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
