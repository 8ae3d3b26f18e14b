// motron-sim replay CLIP [--humanoid XML]: kinematic replay of a clip in MuJoCo, with a summary.
#include "motron/sim/mocap_import.h"
#include "motron/sim/replay_summary.h"
#include "replay_common.h"
#include "verbs.h"

namespace motron::cli {

void add_replay_verb(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "replay", "Replay every frame of a clip on a MuJoCo humanoid (mj_forward) and summarise");
  struct Args {
    std::string clip, humanoid;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("CLIP", args->clip, "Mocap clip (.bvh[.gz], .txt[.gz], .mclip)")->required();
  cmd->add_option("--humanoid", args->humanoid,
                  "MJCF humanoid (default: humanoid_models/ if one matches the clip's skeleton, "
                  "else generated from it)");
  cmd->callback([args] {
    const Clip clip = sim::import_clip(args->clip);
    const Humanoid h = resolve_humanoid(clip.skeleton, args->humanoid);
    sim::replay_and_report(clip, h.model.get(), h.label);
  });
}

}  // namespace motron::cli
