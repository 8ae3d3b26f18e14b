// motron-sim study STUDY.yaml --out DIR [--jobs N] [--shard I/N|slurm] [--no-report] [--list]
// motron-sim merge DIR... --out DIR [--report]
// motron-sim report DIR [--no-video]
// Studies (docs/studies.md): sweeps of a base scenario run in parallel worker processes,
// resumable, shardable; the combined results.csv and the HTML report.
#include <unistd.h>

#include <cstdio>
#include <iostream>

#include "motron/error.h"
#include "motron/scenarios/report/report.h"
#include "motron/scenarios/study/study.h"
#include "motron/scenarios/study/study_driver.h"
#include "verbs.h"

namespace motron::cli {

namespace {

struct StudyArgs {
  std::string study, out, shard;
  int jobs = 1;
  bool no_report = false, list = false;
};

struct MergeArgs {
  std::vector<std::string> dirs;
  std::string out;
  bool report = false;
};

struct ReportArgs {
  std::string dir;
  bool no_video = false;
};

void print_runs(const scenarios::Study& st) {
  std::printf("study %s: base %s, %zu runs\n", st.name.c_str(), st.base_path.c_str(),
              st.runs.size());
  for (const scenarios::StudyRun& r : st.runs) {
    std::printf("%s", r.id.c_str());
    for (size_t k = 0; k < st.fields.size(); ++k)
      std::printf(" %s=%s", st.fields[k].c_str(), r.values[k].c_str());
    std::printf("\n");
  }
}

void make_report(const std::string& dir, bool video) {
  scenarios::ReportOptions ro;
  ro.dir = dir;
  ro.video = video;
  ro.progress = &std::cerr;
  const std::string page = scenarios::write_report(ro);
  std::printf("report: %s\n", page.c_str());
}

void study_callback(const StudyArgs& a) {
  const scenarios::Study st = scenarios::load_study(a.study);
  if (a.list) {
    print_runs(st);
    return;
  }
  scenarios::StudyOptions o;
  o.out_dir = a.out;
  o.jobs = a.jobs;
  o.shard = scenarios::parse_shard(a.shard);
  o.progress = &std::cerr;
  o.tty = isatty(STDERR_FILENO);
  const scenarios::StudyOutcome r = scenarios::run_study(st, o);
  const double per_min = r.wall_s > 0 ? 60.0 * (r.finished + r.failed) / r.wall_s : 0;
  std::printf(
      "study %s: %d of %d runs in this folder's shard finished (%d now, %d before), %d failed; "
      "%.1f s, %.1f runs/min; results in %s/results.csv\n",
      st.name.c_str(), r.already + r.finished, r.selected, r.finished, r.already, r.failed,
      r.wall_s, per_min, a.out.c_str());
  if (r.interrupted) {
    std::printf("study interrupted: run the same command again to continue\n");
    throw CLI::RuntimeError(130);
  }
  if (!r.inputs_changed.empty()) {
    std::printf("error: %s: %s; start the study again in a fresh --out folder\n", a.out.c_str(),
                r.inputs_changed.c_str());
    throw CLI::RuntimeError(1);
  }
  if (!a.no_report && o.shard.count == 1) make_report(a.out, st.report.video);
  if (r.failed > 0) {
    std::printf("%d runs failed: see %s/runs.csv and runs/<id>/error.txt\n", r.failed,
                a.out.c_str());
    throw CLI::RuntimeError(1);
  }
}

}  // namespace

void add_study_verbs(CLI::App& app) {
  auto a = std::make_shared<StudyArgs>();
  CLI::App* cmd = app.add_subcommand(
      "study",
      "Run a study (a base scenario swept over fields, docs/studies.md) in parallel worker "
      "processes; resumable; writes results.csv, runs.csv and report.html");
  cmd->add_option("study", a->study, "Study file (scenarios/examples/study_*.yaml)")->required();
  cmd->add_option("--out", a->out, "Study folder (rerun on the same folder to continue)");
  cmd->add_option("--jobs,-j", a->jobs, "Runs at once (worker processes)")
      ->check(CLI::Range(1, 256));
  cmd->add_option("--shard", a->shard,
                  "Run only slice I of N (runs with index % N == I-1), or 'slurm' to read "
                  "SLURM_ARRAY_TASK_ID/SLURM_ARRAY_TASK_COUNT");
  cmd->add_flag("--no-report", a->no_report, "Do not write report.html at the end");
  cmd->add_flag("--list", a->list, "Expand and validate the study, print its runs, run nothing");
  cmd->callback([a] {
    if (a->out.empty() && !a->list) throw Error("study: --out DIR is required");
    study_callback(*a);
  });

  auto m = std::make_shared<MergeArgs>();
  CLI::App* merge = app.add_subcommand(
      "merge", "Combine study folders (shards of one study) into one: runs, runs.csv, results.csv");
  merge->add_option("dirs", m->dirs, "Study folders")->required();
  merge->add_option("--out", m->out, "Merged study folder")->required();
  merge->add_flag("--report", m->report, "Write report.html for the merged study");
  merge->callback([m] {
    const int missing = scenarios::merge_studies(m->dirs, m->out);
    const scenarios::Study st = scenarios::load_study_plan(m->out);
    std::printf("merge: %zu folders into %s: %zu runs, %d missing or failed\n", m->dirs.size(),
                m->out.c_str(), st.runs.size(), missing);
    if (m->report) make_report(m->out, st.report.video);
  });

  auto r = std::make_shared<ReportArgs>();
  CLI::App* report = app.add_subcommand(
      "report",
      "Write DIR/report.html (plots by gnuplot, tables with 95% t-intervals over seeds, "
      "a representative run's video) for a study folder");
  report->add_option("dir", r->dir, "Study folder")->required();
  report->add_flag("--no-video", r->no_video, "Do not render the representative run");
  report->callback([r] {
    const scenarios::Study st = scenarios::load_study_plan(r->dir);
    make_report(r->dir, st.report.video && !r->no_video);
  });
}

}  // namespace motron::cli
