// motron-sim humanoid SOURCE --out FILE.xml: writes the MuJoCo humanoid of a skeleton.
#include <cstdio>

#include "motron/sim/mjcf_humanoid.h"
#include "motron/sim/mujoco_util.h"
#include "replay_common.h"
#include "verbs.h"

namespace motron::cli {

void add_humanoid_verb(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "humanoid", "Generate the MuJoCo humanoid (MJCF) of a skeleton: h36m or a mocap file");
  struct Args {
    std::string source, out, prefix;
    bool no_scene = false;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("SOURCE", args->source, "h36m, or a mocap clip (.bvh[.gz], .txt[.gz], .mclip)")
      ->required();
  cmd->add_option("--out", args->out, "MJCF file to write")->required();
  cmd->add_option("--prefix", args->prefix, "Prefix for every name (several humanoids per scene)");
  cmd->add_flag("--no-scene", args->no_scene, "Only the humanoid: no floor, light or skybox");
  cmd->callback([args] {
    const Skeleton skeleton = skeleton_from_source(args->source);
    sim::HumanoidOptions opt;
    opt.prefix = args->prefix;
    opt.scene = !args->no_scene;
    sim::write_humanoid_mjcf(skeleton, args->out, opt);
    // Load it back: the file must compile, and the summary reports what MuJoCo made of it.
    const sim::ModelPtr m = sim::load_model_file(args->out);
    std::printf("wrote %s: skeleton %s, %d joints, %d bodies, %d MuJoCo joints, nq %d, %.2f kg\n",
                args->out.c_str(), skeleton.name.c_str(), skeleton.num_joints(), m->nbody - 1,
                m->njnt, m->nq, mj_getTotalmass(m.get()));
  });
}

}  // namespace motron::cli
