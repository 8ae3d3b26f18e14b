// motron-sim demo: the project's main job on shipped defaults. Runs a fixed sequence of stages on
// the demo clips under assets/mocap: kinematic replay, then a rendered forecast video (the shipped
// Motron model's probability-weighted modes over the clip) for every clip whose skeleton the
// model was trained on, then the default robot study (scenarios/examples/study_demo.yaml: the
// small edition of the benchmark's crossing family, docs/benchmark.md: three held-out walks,
// two crossing times, no occlusion and 30 % dropout, every forecaster under the forecast rule,
// the ISO rule and no safety layer, on both cores) with its report page, OUT/report.html.
#include <unistd.h>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <thread>
#include <vector>

#include "motron/error.h"
#include "motron/model/checkpoint.h"
#include "motron/scenarios/report/report.h"
#include "motron/scenarios/study/study.h"
#include "motron/scenarios/study/study_driver.h"
#include "motron/sim/file_list.h"
#include "motron/sim/mocap_import.h"
#include "motron/render/render_run.h"
#include "replay_common.h"
#include "verbs.h"

namespace motron::cli {

namespace {

namespace fs = std::filesystem;

struct DemoContext {
  std::string source_dir;
  std::vector<std::string> clip_paths;  // sorted
  std::string model_path;               // shipped forecaster
  std::string out_dir;                  // videos and contact sheets
  std::string study;  // the robot study (default scenarios/examples/study_demo.yaml)
};

struct DemoStage {
  const char* name;
  std::function<void(const DemoContext&)> run;
};

void replay_stage(const DemoContext& ctx) {
  for (const std::string& path : ctx.clip_paths) {
    const Clip clip = sim::import_clip(path);
    replay_and_report(clip, resolve_humanoid(clip.skeleton, ""));
    std::printf("\n");
  }
}

std::string stem_of(const std::string& path) {
  std::string n = fs::path(path).filename().string();
  for (const char* ext : {".gz", ".bvh", ".txt", ".mclip"}) {
    const std::string e = ext;
    if (n.size() > e.size() && n.compare(n.size() - e.size(), e.size(), e) == 0)
      n.resize(n.size() - e.size());
  }
  return n;
}

void forecast_video_stage(const DemoContext& ctx) {
  if (!fs::exists(ctx.model_path)) throw Error(ctx.model_path + ": shipped model not found");
  const Checkpoint model = load_checkpoint(ctx.model_path);
  int rendered = 0;
  for (const std::string& path : ctx.clip_paths) {
    const Clip clip = sim::import_clip(path);
    if (clip.skeleton.signature() != model.skeleton.signature()) {
      std::printf("skip %s: %d-joint skeleton, the model is for '%s' (%d joints)\n",
                  fs::path(path).filename().c_str(), clip.num_joints(), model.skeleton.name.c_str(),
                  model.skeleton.num_joints());
      continue;
    }
    render::RenderArgs a;
    a.clip = path;
    a.checkpoint = ctx.model_path;
    a.out = (fs::path(ctx.out_dir) / stem_of(path)).string();
    a.video = (fs::path(a.out) / "forecast.mp4").string();
    a.no_png = true;
    run_render(a);
    ++rendered;
  }
  if (rendered == 0) throw Error("no demo clip matches the shipped model's skeleton");
}

void robot_study_stage(const DemoContext& ctx) {
  const std::string file =
      ctx.study.empty()
          ? (fs::path(ctx.source_dir) / "scenarios" / "examples" / "study_demo.yaml").string()
          : ctx.study;
  const scenarios::Study st = scenarios::load_study(file);
  // The demo owns its folder: a study left by an earlier version (another study file, another
  // shipped model) is replaced rather than refused.
  const std::string stale = scenarios::remove_stale_study(st, ctx.out_dir);
  if (!stale.empty())
    std::fprintf(stderr, "demo: %s: replacing the previous demo study: %s\n", ctx.out_dir.c_str(),
                 stale.c_str());
  scenarios::StudyOptions o;
  o.out_dir = ctx.out_dir;
  o.jobs = int(std::max(1u, std::min(2u, std::thread::hardware_concurrency())));
  o.progress = &std::cerr;
  o.tty = isatty(STDERR_FILENO);
  const scenarios::StudyOutcome r = scenarios::run_study(st, o);
  if (r.failed > 0)
    throw Error(std::to_string(r.failed) + " demo runs failed: see " + ctx.out_dir + "/runs.csv");
  scenarios::ReportOptions ro;
  ro.dir = ctx.out_dir;
  ro.progress = &std::cerr;
  ro.video = st.report.video;
  const std::string page = scenarios::write_report(ro);
  std::printf("\n%s\n", scenarios::headline_table_text(ctx.out_dir).c_str());
  std::printf("demo: %zu scenario runs in %.0f s; report: %s\n", st.runs.size(), r.wall_s,
              fs::absolute(page).c_str());
}

std::vector<DemoStage> demo_stages() {
  return {{"kinematic replay", replay_stage},
          {"forecast video", forecast_video_stage},
          {"robot study and report", robot_study_stage}};
}

}  // namespace

void add_demo_verb(CLI::App& app) {
  CLI::App* cmd =
      app.add_subcommand("demo",
                         "Run the shipped demo: replay the clips under assets/mocap, then render "
                         "the shipped forecaster's modes over them to MP4 and contact sheets");
  auto mocap_dir = std::make_shared<std::string>();
  auto model = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>("out/demo");
  cmd->add_option("--mocap-dir", *mocap_dir, "Folder of demo clips (default: assets/mocap)");
  cmd->add_option("--model", *model,
                  "Forecaster checkpoint (default: models/motron_sim_bandai.ckpt, shipped)");
  cmd->add_option("--out", *out, "Folder for the forecast videos, the study and report.html")
      ->capture_default_str();
  auto study = std::make_shared<std::string>();
  cmd->add_option("--study", *study,
                  "Robot study to run (default: scenarios/examples/study_demo.yaml)")
      ->check(CLI::ExistingFile);
  cmd->callback([mocap_dir, model, out, study] {
    DemoContext ctx;
    ctx.study = *study;
    ctx.source_dir = source_dir();
    ctx.model_path = model->empty()
                         ? (fs::path(ctx.source_dir) / "models" / "motron_sim_bandai.ckpt").string()
                         : *model;
    ctx.out_dir = *out;
    const fs::path dir =
        mocap_dir->empty() ? fs::path(ctx.source_dir) / "assets" / "mocap" : fs::path(*mocap_dir);
    ctx.clip_paths = sim::files_with_suffix(dir.string(), sim::clip_file_suffixes(),
                                            /*recursive=*/false);
    if (ctx.clip_paths.empty()) throw Error(dir.string() + ": no demo clips found");
    for (const DemoStage& stage : demo_stages()) {
      std::printf("== demo: %s (%zu clips) ==\n", stage.name, ctx.clip_paths.size());
      stage.run(ctx);
    }
  });
}

}  // namespace motron::cli
