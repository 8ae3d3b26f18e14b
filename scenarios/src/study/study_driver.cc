#include "motron/scenarios/study/study_driver.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <ostream>
#include <sstream>
#include <thread>

#include "motron/atomic_file.h"
#include "motron/error.h"
#include "motron/io/file_bytes.h"

namespace motron::scenarios {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

volatile sig_atomic_t g_stop = 0;
void on_stop_signal(int) {
  g_stop = 1;
}

std::string self_exe() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("/proc/self/exe") : p.string();
}

struct Worker {
  pid_t pid = -1;
  const StudyRun* run = nullptr;
  Clock::time_point start;
};

std::vector<std::string> run_command(const Study& st, const StudyRun& r, const std::string& exe,
                                     const std::string& rdir) {
  std::vector<std::string> args = {exe, "run", st.base_path, "--out", rdir};
  for (const std::string& o : r.overrides) {
    args.push_back("--set");
    args.push_back(o);
  }
  return args;
}

// fork + exec of one run, its output to runs/<id>/log.txt. Throws if the process cannot start.
pid_t spawn_run(const std::vector<std::string>& args, const std::string& log_path) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const int log = open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (log < 0) throw Error(log_path + ": cannot create the run's log: " + std::strerror(errno));
  const int null_in = open("/dev/null", O_RDONLY | O_CLOEXEC);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid == 0) {
    // The worker dies with the driver (SIGKILL included): no orphan keeps writing.
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(127);
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    dup2(log, 1);
    dup2(log, 2);
    if (null_in >= 0) dup2(null_in, 0);
    execv(argv[0], argv.data());
    const char msg[] = "motron-sim study: cannot execute the worker\n";
    (void)!write(2, msg, sizeof(msg) - 1);
    _exit(127);
  }
  close(log);
  if (null_in >= 0) close(null_in);
  if (pid < 0) throw Error(std::string("cannot start a worker process: ") + std::strerror(errno));
  return pid;
}

std::vector<std::string> last_lines(const std::string& text, size_t n) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    // A progress line rewritten with '\r' keeps only its last state.
    const size_t cr = line.find_last_of('\r');
    if (cr != std::string::npos) line = line.substr(cr + 1);
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    lines.push_back(line);
  }
  if (lines.size() > n) lines.erase(lines.begin(), lines.end() - long(n));
  return lines;
}

std::string status_text(int status) {
  if (WIFEXITED(status)) return std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    const char* name = strsignal(sig);
    return "signal " + std::to_string(sig) + (name ? std::string(" (") + name + ")" : "");
  }
  return "unknown";
}

// error.txt of a failed run: key: value lines, then the run's last output lines.
void record_failure(const std::string& rdir, const StudyRun& r, int status,
                    const std::vector<std::string>& cmd) {
  const std::string log = read_file_bytes_if_present((fs::path(rdir) / "log.txt").string());
  const std::vector<std::string> tail = last_lines(log, 20);
  std::string error = tail.empty() ? "no output" : tail.back();
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0)
    error = "the run exited 0 without writing results.csv";
  std::ostringstream os;
  os << "run: " << r.id << "\nstatus: failed\nexit: " << status_text(status) << "\nerror: " << error
     << "\ncommand:";
  for (const std::string& a : cmd) os << ' ' << a;
  os << "\nlast output lines:\n";
  for (const std::string& l : tail) os << "  " << l << '\n';
  write_file_atomically((fs::path(rdir) / "error.txt").string(), os.str());
}

std::string duration_text(double s) {
  if (!std::isfinite(s)) return "?";
  char buf[64];
  const long t = long(std::lround(s));
  if (t >= 3600)
    std::snprintf(buf, sizeof(buf), "%ldh%02ldm", t / 3600, (t / 60) % 60);
  else if (t >= 60)
    std::snprintf(buf, sizeof(buf), "%ldm%02lds", t / 60, t % 60);
  else
    std::snprintf(buf, sizeof(buf), "%lds", t);
  return buf;
}

class Progress {
 public:
  Progress(const StudyOptions& o, const Study& st, int selected, int done)
      : out_(o.progress), tty_(o.tty), name_(st.name), selected_(selected), done_(done) {}

  void finished(const StudyRun& r, bool ok, double seconds, const std::string& detail) {
    if (ok)
      ++done_;
    else
      ++failed_;
    ++completed_now_;
    if (!out_) return;
    if (tty_) {
      if (!ok) *out_ << "\r\033[K" << r.id << " FAILED: " << detail << '\n';
      return;
    }
    char buf[64];
    std::snprintf(buf, sizeof(buf), "%.1f", seconds);
    *out_ << "study " << name_ << ": " << r.id << (ok ? " done" : " FAILED") << " in " << buf
          << " s" << (ok ? "" : " (" + detail + ")") << " [" << counts() << "]" << std::endl;
  }

  // The TTY line; plain output prints only on completions.
  void line(int running) {
    if (!out_ || !tty_) return;
    *out_ << "\r\033[K"
          << "study " << name_ << ": " << counts() << ", " << running << " running" << std::flush;
  }

  void end() {
    if (out_ && tty_) *out_ << '\n';
  }

 private:
  std::string counts() const {
    const double min = std::chrono::duration<double>(Clock::now() - start_).count() / 60;
    const double rate = min > 0 ? completed_now_ / min : 0;
    const int left = selected_ - done_ - failed_;
    char buf[160];
    std::snprintf(buf, sizeof(buf), "%d/%d runs done, %d failed, %.1f runs/min, ETA %s", done_,
                  selected_, failed_, rate,
                  rate > 0 ? duration_text(60.0 * left / rate).c_str() : "?");
    return buf;
  }

  std::ostream* out_;
  bool tty_;
  std::string name_;
  int selected_, done_, failed_ = 0, completed_now_ = 0;
  Clock::time_point start_ = Clock::now();
};

// SIGINT/SIGTERM set a flag for the duration of a study; the previous handlers come back after.
class StopSignals {
 public:
  StopSignals() {
    g_stop = 0;
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }

 private:
  struct sigaction old_int_ {
  }, old_term_{};
};

}  // namespace

void prepare_study_dir(const Study& study, const std::string& dir) {
  std::error_code ec;
  fs::create_directories(fs::path(dir) / "runs", ec);
  if (ec) throw Error(dir + ": cannot create the study folder: " + ec.message());
  const std::string plan = (fs::path(dir) / "plan.yaml").string();
  if (fs::exists(plan)) {
    const Study old = parse_study_plan(read_file_bytes_if_present(plan), plan);
    if (!same_plan(old, study))
      throw Error(dir + " holds a different study (" + old.name + ", " +
                  std::to_string(old.runs.size()) +
                  " runs; see its plan.yaml): use another --out folder, or delete it");
    const std::string changed = input_difference(old, study);
    if (!changed.empty())
      throw Error(dir + ": " + changed +
                  ". Put the recorded version back to continue this folder, or start the study "
                  "in a fresh --out folder");
  }
  write_file_atomically(plan, study_plan_text(study));
}

std::string remove_stale_study(const Study& study, const std::string& dir) {
  const std::string plan = (fs::path(dir) / "plan.yaml").string();
  if (!fs::exists(plan)) return "";
  // Only a plan of the same study name is replaced: a folder that holds another study (a
  // user's --out pointing at their own study) or no readable plan is refused, not emptied.
  const Study old = parse_study_plan(read_file_bytes_if_present(plan), plan);
  if (old.name != study.name)
    throw Error(dir + " holds another study (" + old.name + ", " + std::to_string(old.runs.size()) +
                " runs; see its plan.yaml): use another --out folder, or delete it");
  const std::string why = same_plan(old, study)
                              ? input_difference(old, study)
                              : "its plan (" + std::to_string(old.runs.size()) +
                                    " runs) is from another version of the study file";
  if (why.empty()) return "";
  // plan.yaml goes last: if removing the runs fails halfway, the plan still refuses the folder,
  // so old run results are never counted as finished runs of the new study.
  for (const char* name :
       {"runs", "runs.csv", "results.csv", "report.html", "report", "plan.yaml"}) {
    std::error_code ec;
    fs::remove_all(fs::path(dir) / name, ec);
    if (ec) throw Error(dir + ": cannot remove the previous study's " + name + ": " + ec.message());
  }
  return why;
}

namespace {

// The workers of one run_study: the runs still to start and those running.
struct Pool {
  const Study& study;
  const StudyOptions& opt;
  std::string exe;
  std::deque<const StudyRun*> todo;
  std::map<pid_t, Worker> running;
};

// The runs of this shard still to do into pool->todo; counts the selected and finished ones.
void select_runs(Pool* pool, StudyOutcome* out) {
  for (const StudyRun& r : pool->study.runs) {
    if (!pool->opt.shard.contains(r.index)) continue;
    ++out->selected;
    if (run_finished(pool->opt.out_dir, r))
      ++out->already;
    else
      pool->todo.push_back(&r);
  }
}

// Starts runs until --jobs workers run or none is left.
void start_workers(Pool* pool) {
  while (!pool->todo.empty() && int(pool->running.size()) < pool->opt.jobs) {
    const StudyRun* r = pool->todo.front();
    pool->todo.pop_front();
    const std::string rdir = run_dir(pool->opt.out_dir, *r);
    fs::remove_all(rdir);  // a failed or half-written earlier attempt
    fs::create_directories(rdir);
    Worker w;
    w.run = r;
    w.start = Clock::now();
    w.pid = spawn_run(run_command(pool->study, *r, pool->exe, rdir),
                      (fs::path(rdir) / "log.txt").string());
    pool->running[w.pid] = w;
  }
}

// A worker that ended with `status`: finished, stopped by us (neither done nor failed: the next
// study run retries it), or failed (error.txt written).
void judge_worker(const Pool& pool, const Worker& w, int status, StudyOutcome* out,
                  Progress* progress) {
  const std::string rdir = run_dir(pool.opt.out_dir, *w.run);
  const double sec = std::chrono::duration<double>(Clock::now() - w.start).count();
  const bool ok =
      WIFEXITED(status) && WEXITSTATUS(status) == 0 && run_finished(pool.opt.out_dir, *w.run);
  if (ok) {
    ++out->finished;
    progress->finished(*w.run, true, sec, "");
    return;
  }
  if (out->interrupted && !run_finished(pool.opt.out_dir, *w.run)) return;
  ++out->failed;
  record_failure(rdir, *w.run, status, run_command(pool.study, *w.run, pool.exe, rdir));
  const std::string err = read_file_bytes_if_present((fs::path(rdir) / "error.txt").string());
  const size_t a = err.find("error: ");
  progress->finished(
      *w.run, false, sec,
      "exit " + status_text(status) + ": " +
          (a == std::string::npos ? "" : err.substr(a + 7, err.find('\n', a) - a - 7)));
}

// Reaps the workers that have ended; true when any had.
bool reap_workers(Pool* pool, StudyOutcome* out, Progress* progress) {
  bool reaped = false;
  for (auto it = pool->running.begin(); it != pool->running.end();) {
    int status = 0;
    const pid_t p = waitpid(it->first, &status, WNOHANG);
    if (p == 0 || (p < 0 && errno == EINTR)) {
      ++it;
      continue;
    }
    reaped = true;
    const Worker w = it->second;
    it = pool->running.erase(it);
    judge_worker(*pool, w, status, out, progress);
  }
  return reaped;
}

}  // namespace

StudyOutcome run_study(const Study& study, const StudyOptions& opt) {
  const auto t0 = Clock::now();
  if (opt.jobs < 1) throw Error("--jobs must be at least 1");
  prepare_study_dir(study, opt.out_dir);
  Pool pool{study, opt, opt.exe.empty() ? self_exe() : opt.exe, {}, {}};
  StudyOutcome out;
  out.total = int(study.runs.size());
  select_runs(&pool, &out);
  Progress progress(opt, study, out.selected, out.already);
  if (opt.progress && !opt.tty)
    *opt.progress << "study " << study.name << ": " << out.selected << " runs"
                  << (opt.shard.count > 1 ? " in shard " + std::to_string(opt.shard.index) + "/" +
                                                std::to_string(opt.shard.count)
                                          : std::string())
                  << ", " << out.already << " already finished, " << pool.todo.size()
                  << " to run with " << opt.jobs << " worker" << (opt.jobs > 1 ? "s" : "")
                  << std::endl;

  StopSignals signals;
  auto last_line = Clock::now() - std::chrono::seconds(1);
  bool reaped = false;
  while (!pool.todo.empty() || !pool.running.empty()) {
    if (g_stop && !out.interrupted) {
      out.interrupted = true;
      pool.todo.clear();
      for (auto& [pid, w] : pool.running) kill(pid, SIGTERM);
    }
    start_workers(&pool);
    if (reaped || Clock::now() - last_line > std::chrono::milliseconds(500)) {
      progress.line(int(pool.running.size()));
      last_line = Clock::now();
    }
    reaped = reap_workers(&pool, &out, &progress);
    // Rewritten after every reaped worker: runs.csv tells how far a running study is.
    if (reaped)
      write_file_atomically((fs::path(opt.out_dir) / "runs.csv").string(),
                            runs_index_csv(study, opt.out_dir));
    if (!pool.running.empty() && !reaped)
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  progress.end();
  write_study_tables(study, opt.out_dir);
  // A file replaced while the study ran (workers read it when they start) leaves runs of two
  // versions in the folder.
  out.inputs_changed = inputs_changed_since(study);
  out.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return out;
}

int merge_studies(const std::vector<std::string>& dirs, const std::string& out) {
  if (dirs.empty()) throw Error("merge: name at least one study folder");
  const Study first = load_study_plan(dirs[0]);
  for (size_t i = 1; i < dirs.size(); ++i) {
    const Study other = load_study_plan(dirs[i]);
    if (!same_plan(first, other))
      throw Error("merge: " + dirs[i] + " holds a different study than " + dirs[0] + " (" +
                  other.name + ", " + std::to_string(other.runs.size()) + " runs vs " + first.name +
                  ", " + std::to_string(first.runs.size()) + "; compare their plan.yaml)");
    const std::string changed = input_difference(first, other);
    if (!changed.empty())
      throw Error("merge: " + dirs[i] + " was run with other input files than " + dirs[0] + ": " +
                  changed);
  }
  prepare_study_dir(first, out);
  const fs::path out_abs = fs::weakly_canonical(out);
  for (const StudyRun& r : first.runs) {
    if (run_finished(out, r)) continue;
    // A finished copy anywhere wins; else the first failed record.
    std::string source;
    for (const std::string& d : dirs)
      if (run_finished(d, r)) {
        source = d;
        break;
      }
    if (source.empty())
      for (const std::string& d : dirs)
        if (fs::exists(fs::path(run_dir(d, r)) / "error.txt")) {
          source = d;
          break;
        }
    if (source.empty() || fs::weakly_canonical(source) == out_abs) continue;
    const fs::path dst = run_dir(out, r), tmp = dst.string() + ".merging";
    fs::remove_all(tmp);
    fs::copy(run_dir(source, r), tmp, fs::copy_options::recursive);
    fs::remove_all(dst);
    fs::rename(tmp, dst);
  }
  write_study_tables(first, out);
  int missing = 0;
  for (const StudyRun& r : first.runs) missing += run_finished(out, r) ? 0 : 1;
  return missing;
}

}  // namespace motron::scenarios
