// motron-sim study / merge / report as a user runs them: two shards merged give the unsharded
// results.csv byte for byte; a study killed with SIGKILL mid-way and started again finishes with
// the same results.csv; a failing run is recorded and does not stop the study; the report page.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>
#include <vector>

#include "../test_util.h"

namespace motron::test {
namespace {

namespace fs = std::filesystem;

// 2 occlusion rates x 2 forecasters x 2 seeds of a 2.2 s handover (the forecaster history is
// 2 s); zero-velocity and the oracle need no checkpoint.
std::string small_study(const std::string& dir, const std::string& seeds = "[1, 2]") {
  const std::string path = dir + "/study.yaml";
  std::ofstream(path) << "name: small\n"
                      << "base: " << source_path("scenarios/examples/handover_walk.yaml") << "\n"
                      << "overrides:\n  duration_ms: 2200\n"
                      << "grid:\n"
                      << "  occlusion.0.rate: [0.0, 0.4]\n"
                      << "  forecaster.type: [zero-velocity, oracle]\n"
                      << "seeds: " << seeds << "\n"
                      << "report: {video: false}\n";
  return path;
}

int finished_runs(const std::string& dir) {
  int n = 0;
  if (!fs::exists(dir + "/runs")) return 0;
  for (const auto& e : fs::directory_iterator(dir + "/runs"))
    n += fs::exists(e.path() / "results.csv") ? 1 : 0;
  return n;
}

int lines(const std::string& text) {
  int n = 0;
  for (char c : text) n += c == '\n';
  return n;
}

// `motron-sim study STUDY --out OUT --jobs 2 --no-report` in a child process with stdout and
// stderr in `log`, so a test can signal it mid-study; returns its pid (<= 0 if fork failed).
pid_t start_study(const std::string& study, const std::string& out, const std::string& log) {
  const std::string cli = cli_path();
  const pid_t pid = fork();
  if (pid == 0) {
    FILE* f = std::freopen(log.c_str(), "w", stdout);
    if (f) dup2(fileno(stdout), 2);
    execl(cli.c_str(), cli.c_str(), "study", study.c_str(), "--out", out.c_str(), "--jobs", "2",
          "--no-report", static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

// Occurrences of `what` in `text`.
int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// Waits until the driver's own runs.csv (rewritten after every reaped worker) lists at least
// `n` done runs; false once a run failed or after 2 minutes.
bool wait_for_runs(const std::string& out, int n) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  for (std::string runs; count(runs, ",done,") < n; runs = read_file(out + "/runs.csv")) {
    if (runs.find(",failed,") != std::string::npos) return false;
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

// The children of `parent` (from /proc).
std::vector<pid_t> children_of(pid_t parent) {
  std::vector<pid_t> kids;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    const std::string stat = read_file(e.path().string() + "/stat");
    const size_t close = stat.rfind(')');  // the command name may hold spaces
    if (close == std::string::npos) continue;
    char state = 0;
    int ppid = 0;
    if (std::sscanf(stat.c_str() + close + 1, " %c %d", &state, &ppid) == 2 && ppid == parent)
      kids.push_back(pid_t(std::stoi(name)));
  }
  return kids;
}

// A process that is gone or a zombie: it can write nothing more.
bool exited(pid_t pid) {
  const std::string stat = read_file("/proc/" + std::to_string(pid) + "/stat");
  const size_t close = stat.rfind(')');
  return close == std::string::npos || stat.find(" Z ", close) == close + 1;
}

TEST(StudyCli, TwoShardsMergedEqualOneRun) {
  MOTRON_REQUIRE_CLI();
  const std::string d = scratch_dir("study_shards");
  const std::string study = small_study(d);
  CliRun all = run_cli("study " + study + " --out " + d + "/all --jobs 2 --no-report");
  ASSERT_EQ(all.status, 0) << all.out;
  EXPECT_EQ(finished_runs(d + "/all"), 8);
  const std::string want = read_file(d + "/all/results.csv");
  EXPECT_GT(lines(want), 8 * 50);

  for (const char* s : {"1/2", "2/2"}) {
    CliRun r = run_cli("study " + study + " --out " + d + "/shard" + std::string(1, s[0]) +
                       " --shard " + s + " --jobs 1");
    ASSERT_EQ(r.status, 0) << r.out;
  }
  EXPECT_EQ(finished_runs(d + "/shard1"), 4);
  EXPECT_EQ(finished_runs(d + "/shard2"), 4);
  // Shard 1 holds the even runs.
  EXPECT_TRUE(fs::exists(d + "/shard1/runs/r0000-0.0_zero-velocity_1/results.csv"));
  EXPECT_TRUE(fs::exists(d + "/shard2/runs/r0001-0.0_zero-velocity_2/results.csv"));
  EXPECT_NE(read_file(d + "/shard1/results.csv"), want);

  CliRun m = run_cli("merge " + d + "/shard2 " + d + "/shard1 --out " + d + "/merged");
  ASSERT_EQ(m.status, 0) << m.out;
  EXPECT_EQ(read_file(d + "/merged/results.csv"), want);
  EXPECT_EQ(finished_runs(d + "/merged"), 8);
  EXPECT_EQ(read_file(d + "/merged/runs.csv"), read_file(d + "/all/runs.csv"));

  // A different study is refused.
  const std::string other_dir = scratch_dir("study_shards_other");
  CliRun o = run_cli("study " + small_study(other_dir, "[1]") + " --out " + other_dir +
                     "/out --no-report --list");
  ASSERT_EQ(o.status, 0) << o.out;
  o = run_cli("study " + small_study(other_dir, "[1]") + " --out " + d + "/all --no-report");
  EXPECT_EQ(o.status, 2) << o.out;
  EXPECT_NE(o.out.find("holds a different study"), std::string::npos) << o.out;
}

TEST(StudyCli, SigkillMidStudyThenRerunGivesSameResults) {
  MOTRON_REQUIRE_CLI();
  const std::string d = scratch_dir("study_sigkill");
  const std::string study = small_study(d);
  CliRun ref = run_cli("study " + study + " --out " + d + "/ref --jobs 2 --no-report");
  ASSERT_EQ(ref.status, 0) << ref.out;

  const std::string out = d + "/killed", log = d + "/killed.log";
  const pid_t pid = start_study(study, out, log);
  ASSERT_GT(pid, 0);
  if (!wait_for_runs(out, 3)) {
    kill(pid, SIGKILL);
    waitpid(pid, nullptr, 0);
    FAIL() << "3 runs did not finish within 2 minutes, or one failed:\n" << read_file(log);
  }
  // Freeze the driver and its workers, so that none starts or finishes between the count below
  // and the kill; then the driver dies, and its workers must die with it.
  // (Stopped between reaping one worker and starting the next, it may have none: let it go on.)
  std::vector<pid_t> workers;
  for (int attempt = 0; attempt < 500 && workers.empty(); ++attempt) {
    kill(pid, SIGSTOP);
    workers = children_of(pid);
    if (workers.empty()) {
      kill(pid, SIGCONT);
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }
  for (pid_t w : workers) kill(w, SIGSTOP);
  const int before = finished_runs(out);
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << read_file(log);
  // Let the workers go on: those with the death signal are already killed; one stopped between
  // its fork and setting the death signal now sees its parent gone and exits; a worker that
  // outlived the driver would finish its run and show up below.
  for (pid_t w : workers) kill(w, SIGCONT);
  EXPECT_GE(before, 3);
  ASSERT_LT(before, 8) << "the study finished before it could be killed";
  EXPECT_FALSE(workers.empty()) << "no worker was running at the kill";
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  for (pid_t w : workers) {
    while (!exited(w) && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (!exited(w)) {
      kill(w, SIGKILL);
      ADD_FAILURE() << "worker " << w << " outlived the killed driver";
    }
  }
  EXPECT_EQ(finished_runs(out), before);
  const std::string runs = read_file(out + "/runs.csv");
  EXPECT_LE(count(runs, ",done,"), before) << runs;

  CliRun again = run_cli("study " + study + " --out " + out + " --jobs 2 --no-report");
  ASSERT_EQ(again.status, 0) << again.out;
  EXPECT_NE(again.out.find(std::to_string(before) + " already finished"), std::string::npos)
      << again.out;
  EXPECT_EQ(read_file(out + "/results.csv"), read_file(d + "/ref/results.csv"));
}

TEST(StudyCli, CtrlCStopsWithoutFailingRunsAndRerunFinishes) {
  MOTRON_REQUIRE_CLI();
  const std::string d = scratch_dir("study_sigint");
  const std::string study = small_study(d), out = d + "/out", log = d + "/out.log";
  const pid_t pid = start_study(study, out, log);
  ASSERT_GT(pid, 0);
  if (!wait_for_runs(out, 1)) {
    kill(pid, SIGKILL);
    waitpid(pid, nullptr, 0);
    FAIL() << "no run finished within 2 minutes, or one failed:\n" << read_file(log);
  }
  // One run of eight is done and the driver is polling its workers: the signal arrives mid-study.
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  const std::string text = read_file(log);
  ASSERT_TRUE(WIFEXITED(status)) << text;
  EXPECT_EQ(WEXITSTATUS(status), 130) << text;
  EXPECT_NE(text.find("study interrupted"), std::string::npos) << text;
  const int done = finished_runs(out);
  EXPECT_GE(done, 1);
  EXPECT_LT(done, 8) << "the study ran on after SIGINT";
  // runs.csv: a header and all 8 runs, the finished ones done, the stopped ones not failed.
  ASSERT_TRUE(fs::exists(out + "/runs.csv"));
  const std::string runs = read_file(out + "/runs.csv");
  EXPECT_EQ(lines(runs), 1 + 8) << runs;
  EXPECT_EQ(count(runs, ",done,"), done) << runs;
  EXPECT_EQ(count(runs, ",missing,"), 8 - done) << runs;
  EXPECT_EQ(count(runs, ",failed,"), 0) << runs;
  CliRun again = run_cli("study " + study + " --out " + out + " --jobs 2 --no-report");
  ASSERT_EQ(again.status, 0) << again.out;
  EXPECT_NE(again.out.find(std::to_string(done) + " already finished, " + std::to_string(8 - done) +
                           " to run"),
            std::string::npos)
      << again.out;
  EXPECT_EQ(finished_runs(out), 8);
  EXPECT_EQ(count(read_file(out + "/runs.csv"), ",done,"), 8);
}

TEST(StudyCli, FailingRunIsRecordedAndTheStudyGoesOn) {
  MOTRON_REQUIRE_CLI();
  const std::string d = scratch_dir("study_failing");
  const std::string not_a_checkpoint = source_path("README.md");
  const std::string study = d + "/study.yaml";
  std::ofstream(study) << "name: failing\n"
                       << "base: " << source_path("scenarios/examples/handover_walk.yaml") << "\n"
                       << "overrides: {duration_ms: 2200}\n"
                       << "zip:\n"
                       << "  - forecaster.type: [oracle, motron, zero-velocity]\n"
                       << "    forecaster.checkpoint: [" << not_a_checkpoint << ", "
                       << not_a_checkpoint << ", " << not_a_checkpoint << "]\n"
                       << "report: {video: false}\n";
  CliRun r = run_cli("study " + study + " --out " + d + "/out --jobs 2");
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("1 failed"), std::string::npos) << r.out;
  const std::string runs = read_file(d + "/out/runs.csv");
  EXPECT_NE(runs.find("r0000-oracle_README,done,0,"), std::string::npos) << runs;
  EXPECT_NE(runs.find("r0001-motron_README,failed,2,"), std::string::npos) << runs;
  EXPECT_NE(runs.find("r0002-zero-velocity_README,done,0,"), std::string::npos) << runs;
  const std::string err = read_file(d + "/out/runs/r0001-motron_README/error.txt");
  EXPECT_NE(err.find("exit: 2"), std::string::npos) << err;
  EXPECT_NE(err.find("error: motron-sim: error:"), std::string::npos) << err;
  const std::string results = read_file(d + "/out/results.csv");
  EXPECT_NE(results.find("\nr0000-oracle_README,oracle,"), std::string::npos);
  EXPECT_NE(results.find("\nr0002-zero-velocity_README,zero-velocity,"), std::string::npos);
  EXPECT_EQ(results.find("r0001"), std::string::npos);
  // The report is written anyway (the failed run is counted).
  EXPECT_NE(read_file(d + "/out/report.html").find("2 of 3 runs finished, 1 failed"),
            std::string::npos);
  // Again: the finished runs are kept, the failed one is retried (and fails again).
  r = run_cli("study " + study + " --out " + d + "/out --jobs 2 --no-report");
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("2 already finished, 1 to run"), std::string::npos) << r.out;
}

TEST(StudyCli, ResumeRefusesAChangedCheckpointOrClip) {
  // One short Motron run on copies of the shipped model and clip: the plan records both, a
  // resumed study with a file replaced in between is refused naming it, and the same contents
  // (a fresh copy: another mtime) are accepted.
  MOTRON_REQUIRE_CLI();
  const std::string d = scratch_dir("study_inputs");
  const std::string ckpt = d + "/model.ckpt", clip = d + "/walk.bvh.gz";
  const auto copy = [](const std::string& from, const std::string& to) {
    fs::copy_file(source_path(from), to, fs::copy_options::overwrite_existing);
  };
  copy("models/motron_sim_bandai.ckpt", ckpt);
  copy("assets/mocap/dataset-2_walk_normal_001.bvh.gz", clip);
  const std::string study = d + "/study.yaml";
  std::ofstream(study) << "name: inputs\n"
                       << "base: " << source_path("scenarios/examples/handover_walk.yaml") << "\n"
                       << "overrides: {duration_ms: 400, forecaster.type: motron, "
                       << "forecaster.checkpoint: " << ckpt << ", human.clip: " << clip << "}\n"
                       << "seeds: [1]\n"
                       << "report: {video: false}\n";
  const std::string cmd = "study " + study + " --out " + d + "/out --no-report";
  CliRun r = run_cli(cmd);
  ASSERT_EQ(r.status, 0) << r.out;
  const std::string plan = read_file(d + "/out/plan.yaml");
  EXPECT_NE(plan.find("file: " + ckpt), std::string::npos) << plan;
  EXPECT_NE(plan.find("size: " + std::to_string(fs::file_size(ckpt))), std::string::npos) << plan;
  EXPECT_NE(plan.find("file: " + clip), std::string::npos) << plan;
  r = run_cli(cmd);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("1 already finished, 0 to run"), std::string::npos) << r.out;

  // Another model under the same name (same size: only the CRC-32 tells).
  {
    std::fstream f(ckpt, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(std::streamoff(fs::file_size(ckpt) / 2));
    f.put('\x5a');
  }
  r = run_cli(cmd);
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find(ckpt + " has changed since the study plan recorded it"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("fresh --out folder"), std::string::npos) << r.out;
  EXPECT_EQ(read_file(d + "/out/plan.yaml"), plan);  // the record is kept

  // The same contents again (a new copy, another modification time): accepted.
  copy("models/motron_sim_bandai.ckpt", ckpt);
  r = run_cli(cmd);
  EXPECT_EQ(r.status, 0) << r.out;

  // The clip is a recorded input too.
  std::ofstream(clip, std::ios::app) << "x";
  r = run_cli(cmd);
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find(clip + " has changed"), std::string::npos) << r.out;
}

TEST(StudyCli, ReportPageHasInlinedPlotsAndTables) {
  MOTRON_REQUIRE_CLI();
  MOTRON_REQUIRE(std::system("gnuplot --version > /dev/null 2>&1") == 0,
                 "gnuplot (apt-get install gnuplot-nox)");
  const std::string d = scratch_dir("study_report");
  CliRun r = run_cli("study " + small_study(d) + " --out " + d + "/out --jobs 2");
  ASSERT_EQ(r.status, 0) << r.out;
  const std::string page = read_file(d + "/out/report.html");
  EXPECT_NE(page.find("8 of 8 runs finished"), std::string::npos);
  EXPECT_NE(page.find("data:image/svg+xml;base64,"), std::string::npos);
  EXPECT_NE(page.find("95% CI"), std::string::npos);
  for (const char* f : {"mae_l2_vs_horizon", "joint_angle_error_rad_vs_horizon",
                        "min_distance_m_per_forecaster", "protective_stops_per_forecaster"}) {
    EXPECT_NE(read_file(d + "/out/report/" + f + ".svg").find("<svg"), std::string::npos) << f;
    const std::string csv = read_file(d + "/out/report/" + f + ".csv");
    EXPECT_EQ(csv.rfind("series,", 0), 0u) << f;
    EXPECT_GT(lines(csv), 1) << f;
  }
  // The mae_l2 table against results.csv: per forecaster, occlusion level and horizon, the mean
  // of the two seeds and its 95 % Student-t interval (1 degree of freedom: t = tan(0.475 pi)).
  std::map<std::string, std::vector<double>> cells;  // "forecaster, occlusion R|horizon"
  {
    std::istringstream in(read_file(d + "/out/results.csv"));
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(line,
              "run,occlusion.0.rate,forecaster.type,seed,metric,horizon_ms,joint_group,value");
    while (std::getline(in, line)) {
      std::vector<std::string> c;
      std::istringstream l(line);
      for (std::string cell; std::getline(l, cell, ',');) c.push_back(cell);
      if (c.size() == 8 && c[4] == "mae_l2" && c[6] == "all")
        cells[c[2] + ", occlusion " + c[1] + "|" + c[5]].push_back(std::stod(c[7]));
    }
  }
  const double t = std::tan(0.475 * M_PI);
  std::istringstream table(read_file(d + "/out/report/mae_l2_vs_horizon.csv"));
  std::string row;
  std::getline(table, row);
  EXPECT_EQ(row, "series,forecast horizon (ms),n,mean,ci95_low,ci95_high");
  int rows = 0;
  std::string html_zero_velocity_04;  // the page's row for zero velocity at 0.4, 80 ms
  while (std::getline(table, row)) {
    ++rows;
    const size_t close = row.find("\",");
    ASSERT_EQ(row[0], '"') << row;
    ASSERT_NE(close, std::string::npos) << row;
    const std::string series = row.substr(1, close - 1);
    int horizon = 0, n = 0;
    double mean = 0, lo = 0, hi = 0;
    ASSERT_EQ(
        std::sscanf(row.c_str() + close + 2, "%d,%d,%lf,%lf,%lf", &horizon, &n, &mean, &lo, &hi), 5)
        << row;
    const std::vector<double>& v = cells[series + "|" + std::to_string(horizon)];
    ASSERT_EQ(v.size(), 2u) << row;
    EXPECT_EQ(n, 2) << row;
    const double m = (v[0] + v[1]) / 2, half = t * std::abs(v[0] - v[1]) / 2;
    const double tol = 1e-5 * (std::abs(m) + half) + 1e-9;  // 6 significant digits
    EXPECT_NEAR(mean, m, tol) << row;
    // The report's t quantiles are given to 3 decimals (12.706).
    const double ci_tol = tol + half * 0.0005 / t;
    EXPECT_NEAR(lo, m - half, ci_tol) << row;
    EXPECT_NEAR(hi, m + half, ci_tol) << row;
    if (series == "zero-velocity, occlusion 0.4" && horizon == 80) {
      char cell[160];
      std::snprintf(cell, sizeof(cell), "<td>2</td><td>%g</td><td>[%g, %g]</td>", mean, lo, hi);
      html_zero_velocity_04 =
          std::string("<td>zero velocity, 40 % joint dropout</td><td>80</td>") + cell;
    }
  }
  EXPECT_EQ(rows, int(cells.size()));  // every cell of results.csv is in the table
  // The page's table shows the same numbers.
  ASSERT_FALSE(html_zero_velocity_04.empty());
  EXPECT_NE(page.find(html_zero_velocity_04), std::string::npos) << html_zero_velocity_04;
}

}  // namespace
}  // namespace motron::test
