// motron-sim demo: the project's main job on shipped defaults. Runs a fixed sequence of stages on
// the demo clips under assets/mocap; today the only stage is kinematic replay. Later stages
// (rendering a video, the robot scenario) append to demo_stages().
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <vector>

#include "motron/error.h"
#include "motron/sim/mocap_import.h"
#include "replay_common.h"
#include "verbs.h"

namespace motron::cli {

namespace {

namespace fs = std::filesystem;

struct DemoContext {
  std::string source_dir;
  std::vector<std::string> clip_paths;  // sorted
};

struct DemoStage {
  const char* name;
  std::function<void(const DemoContext&)> run;
};

bool is_clip_file(const fs::path& p) {
  const std::string n = p.filename().string();
  for (const char* ext : {".bvh", ".bvh.gz", ".txt", ".txt.gz", ".mclip"}) {
    const std::string e = ext;
    if (n.size() > e.size() && n.compare(n.size() - e.size(), e.size(), e) == 0) return true;
  }
  return false;
}

void replay_stage(const DemoContext& ctx) {
  for (const std::string& path : ctx.clip_paths) {
    const Clip clip = sim::import_clip(path);
    replay_and_report(clip, resolve_humanoid(clip.skeleton, ""));
    std::printf("\n");
  }
}

std::vector<DemoStage> demo_stages() {
  return {{"kinematic replay", replay_stage}};
}

}  // namespace

void add_demo_verb(CLI::App& app) {
  CLI::App* cmd =
      app.add_subcommand("demo", "Run the shipped demo: replay the demo clips under assets/mocap");
  auto mocap_dir = std::make_shared<std::string>();
  cmd->add_option("--mocap-dir", *mocap_dir, "Folder of demo clips (default: assets/mocap)");
  cmd->callback([mocap_dir] {
    DemoContext ctx;
    ctx.source_dir = source_dir();
    const fs::path dir =
        mocap_dir->empty() ? fs::path(ctx.source_dir) / "assets" / "mocap" : fs::path(*mocap_dir);
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir, ec))
      if (e.is_regular_file() && is_clip_file(e.path()))
        ctx.clip_paths.push_back(e.path().string());
    if (ec) throw Error(dir.string() + ": cannot list demo clips: " + ec.message());
    std::sort(ctx.clip_paths.begin(), ctx.clip_paths.end());
    if (ctx.clip_paths.empty()) throw Error(dir.string() + ": no demo clips found");
    for (const DemoStage& stage : demo_stages()) {
      std::printf("== demo: %s (%zu clips) ==\n", stage.name, ctx.clip_paths.size());
      stage.run(ctx);
    }
  });
}

}  // namespace motron::cli
