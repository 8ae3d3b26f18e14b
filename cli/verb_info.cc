// motron-sim info FILE: what a motion file holds (skeleton, joints, dynamic joints and their
// types, frame rate, frames, duration). Reads .bvh, .txt (H3.6M expmap), .mclip, gzip or not.
#include <cstdio>
#include <string>

#include "motron/sim/mocap_import.h"
#include "verbs.h"

namespace motron::cli {

void add_info_verb(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("info", "Describe a motion file (.bvh, .txt, .mclip)");
  static std::string file;
  static bool list_joints = false;
  cmd->add_option("FILE", file, "motion file")->required();
  cmd->add_flag("--joints", list_joints, "list every joint with its parent and flags");
  cmd->callback([] {
    const Clip clip = sim::import_clip(file);
    const Skeleton& s = clip.skeleton;
    const std::vector<int> dyn = s.dynamic_joints();
    const std::vector<int> types = s.node_types();
    const std::vector<std::string> type_names = s.node_type_names();
    std::printf("file: %s\n", file.c_str());
    std::printf("skeleton: %s (signature %016llx)\n", s.name.c_str(),
                static_cast<unsigned long long>(s.signature()));
    std::printf("joints: %d (%zu dynamic, %zu static), root '%s' %s\n", s.num_joints(), dyn.size(),
                s.num_joints() - dyn.size(), s.joints[0].c_str(),
                s.is_static[0] ? "static" : "dynamic");
    std::printf("node types: %d\n", s.num_node_types());
    std::printf("dynamic joints:");
    for (size_t k = 0; k < dyn.size(); ++k)
      std::printf(" %s[%s]", s.joints[dyn[k]].c_str(), type_names[types[k]].c_str());
    std::printf("\n");
    std::printf("rate: %g Hz\nframes: %d\nduration: %.3f s\n", clip.fps, clip.num_frames(),
                clip.duration());
    if (list_joints) {
      for (int j = 0; j < s.num_joints(); ++j)
        std::printf("  %2d %-20s parent %2d  mirror %-20s %s  offset (%.4f, %.4f, %.4f) m\n", j,
                    s.joints[j].c_str(), s.parents[j], s.joints[s.mirror[j]].c_str(),
                    s.is_static[j] ? "static " : "dynamic", s.offsets[j].x(), s.offsets[j].y(),
                    s.offsets[j].z());
    }
  });
}

}  // namespace motron::cli
