#include "motron/scenarios/demo/demo.h"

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
#include "motron/render/humanoid_lookup.h"
#include "motron/render/render_run.h"
#include "motron/scenarios/report/report.h"
#include "motron/scenarios/study/study.h"
#include "motron/scenarios/study/study_driver.h"
#include "motron/sim/file_list.h"
#include "motron/sim/mocap_import.h"
#include "motron/sim/replay_summary.h"

namespace motron::scenarios {

namespace {

namespace fs = std::filesystem;

// The options with their defaults filled in, and the clips found.
struct DemoContext {
  std::vector<std::string> clip_paths;  // sorted
  std::string model_path;               // shipped forecaster
  std::string out_dir;                  // videos, contact sheets, the study and its report
  std::string study_file;               // the robot study
};

struct DemoStage {
  const char* name;
  std::function<void(const DemoContext&)> run;
};

DemoContext demo_context(const DemoOptions& o) {
  const fs::path source = render::source_dir();
  DemoContext ctx;
  ctx.model_path =
      o.model.empty() ? (source / "models" / "motron_sim_bandai.ckpt").string() : o.model;
  ctx.out_dir = o.out_dir;
  ctx.study_file =
      o.study.empty() ? (source / "scenarios" / "examples" / "study_demo.yaml").string() : o.study;
  const fs::path dir = o.mocap_dir.empty() ? source / "assets" / "mocap" : fs::path(o.mocap_dir);
  ctx.clip_paths = sim::files_with_suffix(dir.string(), sim::clip_file_suffixes(),
                                          /*recursive=*/false);
  if (ctx.clip_paths.empty()) throw Error(dir.string() + ": no demo clips found");
  return ctx;
}

void replay_stage(const DemoContext& ctx) {
  for (const std::string& path : ctx.clip_paths) {
    const Clip clip = sim::import_clip(path);
    const render::Humanoid h = render::resolve_humanoid(clip.skeleton, "");
    sim::replay_and_report(clip, h.model.get(), h.label);
    std::printf("\n");
  }
}

// A clip's file name without its clip endings: the name of its video folder.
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
    render::run_render(a);
    ++rendered;
  }
  if (rendered == 0) throw Error("no demo clip matches the shipped model's skeleton");
}

// The study on at most two worker processes (one on a one-core machine), progress on stderr.
StudyOutcome run_demo_study(const Study& st, const std::string& out_dir) {
  // The demo owns its folder: a study left by an earlier version (another study file, another
  // shipped model) is replaced rather than refused.
  const std::string stale = remove_stale_study(st, out_dir);
  if (!stale.empty())
    std::fprintf(stderr, "demo: %s: replacing the previous demo study: %s\n", out_dir.c_str(),
                 stale.c_str());
  StudyOptions o;
  o.out_dir = out_dir;
  o.jobs = int(std::max(1u, std::min(2u, std::thread::hardware_concurrency())));
  o.progress = &std::cerr;
  o.tty = isatty(STDERR_FILENO);
  const StudyOutcome r = run_study(st, o);
  if (r.failed > 0)
    throw Error(std::to_string(r.failed) + " demo runs failed: see " + out_dir + "/runs.csv");
  return r;
}

void robot_study_stage(const DemoContext& ctx) {
  const Study st = load_study(ctx.study_file);
  const StudyOutcome r = run_demo_study(st, ctx.out_dir);
  ReportOptions ro;
  ro.dir = ctx.out_dir;
  ro.progress = &std::cerr;
  ro.video = st.report.video;
  const std::string page = write_report(ro);
  std::printf("\n%s\n", headline_table_text(ctx.out_dir).c_str());
  std::printf("demo: %zu scenario runs in %.0f s; report: %s\n", st.runs.size(), r.wall_s,
              fs::absolute(page).c_str());
}

}  // namespace

void run_demo(const DemoOptions& options) {
  const DemoContext ctx = demo_context(options);
  const DemoStage stages[] = {{"kinematic replay", replay_stage},
                              {"forecast video", forecast_video_stage},
                              {"robot study and report", robot_study_stage}};
  for (const DemoStage& stage : stages) {
    std::printf("== demo: %s (%zu clips) ==\n", stage.name, ctx.clip_paths.size());
    stage.run(ctx);
  }
}

}  // namespace motron::scenarios
