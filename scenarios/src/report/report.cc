#include "motron/scenarios/report/report.h"

#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <map>
#include <ostream>
#include <sstream>

#include "motron/atomic_file.h"
#include "motron/config/split.h"
#include "motron/error.h"
#include "motron/scenarios/runner/run_render.h"
#include "motron/scenarios/scenario/scenario_yaml.h"
#include "motron/scenarios/study/study.h"
#include "report_internal.h"

namespace motron::scenarios {

namespace fs = std::filesystem;
using namespace report;

namespace {

struct Row {
  int run = 0;
  std::string metric, group;
  int horizon = -1;
  double value = NAN;
};

std::vector<Row> read_results(const Study& st, const std::string& dir) {
  std::map<std::string, int> index;
  for (const StudyRun& r : st.runs) index[r.id] = r.index;
  std::istringstream in(read_file_bytes_if_present((fs::path(dir) / "results.csv").string()));
  std::string line;
  std::getline(in, line);
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    const std::vector<std::string> c = config::split_fields(line, ',', '"');
    if (c.size() < 5 || !index.count(c[0])) continue;
    const size_t n = c.size();
    Row r;
    r.run = index[c[0]];
    r.metric = c[n - 4];
    r.horizon = c[n - 3].empty() ? -1 : std::atoi(c[n - 3].c_str());
    r.group = c[n - 2];
    char* end = nullptr;
    r.value = std::strtod(c[n - 1].c_str(), &end);
    if (end == c[n - 1].c_str()) r.value = NAN;
    rows.push_back(r);
  }
  return rows;
}

// What the report knows of each run: its occlusion level and clip (swept values) and the
// forecaster and safety rule of its scenario.
struct RunInfo {
  std::string occlusion = "-", clip = "-", forecaster, safety;
  std::string family;  // report.family's value ("" without one)
  // In words: the occlusion level ("30 % joint dropout", "" when none is swept) and the cell
  // (the forecaster under the forecast rule, else the rule: "ISO 13855 rule").
  std::string level, cell;
};

int field_index(const Study& st, const std::string& field) {
  for (size_t k = 0; k < st.fields.size(); ++k)
    if (st.fields[k] == field) return int(k);
  return -1;
}

// The type of the occlusion model that report.occlusion (occlusion.N.FIELD) belongs to, from the
// first run's scenario; "" when it cannot be read (a plan from another machine) or is not one.
std::string occlusion_type(const Study& st) {
  const std::string& f = st.report.occlusion;
  if (f.rfind("occlusion.", 0) != 0 || st.runs.empty()) return "";
  try {
    const Scenario s = load_scenario(st.base_path, st.runs.front().overrides);
    const size_t n = size_t(std::atoi(f.c_str() + 10));
    return n < s.occlusion.size() ? s.occlusion[n].type : "";
  } catch (const std::exception&) {
    return "";
  }
}

// Two cells named alike (two forecasters under the ISO rule) get their forecaster added.
void disambiguate_cells(std::vector<RunInfo>* infos) {
  std::map<std::string, std::string> first_forecaster;
  std::map<std::string, bool> ambiguous;
  for (const RunInfo& i : *infos) {
    auto it = first_forecaster.emplace(i.cell, i.forecaster).first;
    if (it->second != i.forecaster) ambiguous[i.cell] = true;
  }
  for (RunInfo& i : *infos)
    if (ambiguous[i.cell]) i.cell += " (" + forecaster_words(i.forecaster) + ")";
}

std::vector<RunInfo> run_infos(const Study& st) {
  const int occ = field_index(st, st.report.occlusion), clip = field_index(st, st.report.clip);
  const int fam = field_index(st, st.report.family);
  const std::string type = occlusion_type(st);
  std::vector<RunInfo> out;
  for (const StudyRun& r : st.runs) {
    RunInfo i;
    if (occ >= 0) i.occlusion = r.values[size_t(occ)];
    if (clip >= 0) i.clip = r.values[size_t(clip)];
    if (fam >= 0) i.family = r.values[size_t(fam)];
    i.forecaster = r.forecaster;
    i.safety = r.safety;
    i.level = level_words(st.report.occlusion, type, i.occlusion);
    // The family leads the facet: every plot and table splits by it first.
    if (!i.family.empty()) i.level = i.family + (i.level.empty() ? "" : ", " + i.level);
    i.cell = cell_words(i.forecaster, i.safety);
    out.push_back(i);
  }
  disambiguate_cells(&out);
  return out;
}

// The occlusion level as an axis label ("joint dropout rate (%)").
std::string occlusion_axis(const Study& st) {
  if (st.report.occlusion.empty()) return "occlusion level";
  return field_words(st.report.occlusion, occlusion_type(st));
}

// Values collected per (series, x) in first-seen order of both.
class Grouping {
 public:
  // `series` is the legend in words, `key` its name in the CSV table, `facet` the facet it
  // belongs to (split_plot).
  void add(const std::string& series, double x, const std::string& xlabel, double v,
           const std::string& key = "", const std::string& facet = "") {
    const std::string id = key.empty() ? series : key;
    size_t s = 0;
    while (s < series_.size() && series_[s].first != id) ++s;
    if (s == series_.size()) {
      series_.push_back({id, {}});
      names_.push_back({series, facet});
    }
    auto& pts = series_[s].second;
    size_t p = 0;
    while (p < pts.size() && pts[p].xlabel != xlabel) ++p;
    if (p == pts.size()) pts.push_back({x, xlabel, {}});
    pts[p].values.push_back(v);
  }

  // `proportion`: the values are 0/1 per run, each point a share with Wilson's interval.
  std::vector<Series> series(bool sort_x, bool proportion = false) const {
    std::vector<Series> out;
    for (size_t k = 0; k < series_.size(); ++k) {
      const auto& [key, pts] = series_[k];
      Series s;
      s.label = names_[k].first;
      s.key = key == s.label ? "" : key;
      s.facet = names_[k].second;
      bool any = false;
      for (const auto& p : pts) {
        Point pt;
        pt.x = p.x;
        pt.xlabel = p.xlabel;
        pt.cell = proportion ? summarize_proportion(p.values) : summarize(p.values);
        any = any || pt.cell.n > 0;
        s.points.push_back(pt);
      }
      if (sort_x)
        std::stable_sort(s.points.begin(), s.points.end(),
                         [](const Point& a, const Point& b) { return a.x < b.x; });
      if (any) out.push_back(s);
    }
    return out;
  }

 private:
  struct Pts {
    double x;
    std::string xlabel;
    std::vector<double> values;
  };
  std::vector<std::pair<std::string, std::vector<Pts>>> series_;
  std::vector<std::pair<std::string, std::string>> names_;  // per series: label, facet
};

// A run's family as the start of a series key ("" without report.family), so that families
// never share a series.
std::string family_key(const RunInfo& i) {
  return i.family.empty() ? std::string() : i.family + ", ";
}

// The CSV tables' series names, as before the page was worded: scripts read them.
std::string occ_key(const Study& st, const std::string& level) {
  if (st.report.occlusion.empty()) return "";
  const std::string& f = st.report.occlusion;
  if (f.rfind("occlusion.", 0) == 0 && f.size() > 5 && f.compare(f.size() - 5, 5, ".rate") == 0)
    return ", occlusion " + level;
  return ", " + f + "=" + level;
}

PlotSpec against_horizon(const Study& st, const std::vector<Row>& rows,
                         const std::vector<RunInfo>& info, const std::string& metric,
                         const std::string& group, const std::string& title) {
  Grouping g;
  for (const Row& r : rows)
    if (r.metric == metric && r.group == group && r.horizon >= 0) {
      const RunInfo& i = info[size_t(r.run)];
      g.add(forecaster_words(i.forecaster), r.horizon, std::to_string(r.horizon), r.value,
            family_key(i) + i.forecaster + occ_key(st, i.occlusion), i.level);
    }
  PlotSpec p;
  p.name = metric + "_vs_horizon";
  p.title = title;
  p.xlabel = "forecast horizon (ms)";
  p.ylabel = metric_words(metric);
  p.series_title = "forecaster";
  p.series = g.series(true);
  return p;
}

int max_horizon(const std::vector<Row>& rows, const std::string& metric) {
  int h = -1;
  for (const Row& r : rows)
    if (r.metric == metric) h = std::max(h, r.horizon);
  return h;
}

PlotSpec uncertainty_plot(const Study& st, const std::vector<Row>& rows,
                          const std::vector<RunInfo>& info) {
  const std::string metric = "predicted_rotation_std_rad";
  const int h = max_horizon(rows, metric);
  Grouping g;
  for (const Row& r : rows)
    if (r.metric == metric && r.horizon == h && (r.group == "occluded" || r.group == "visible")) {
      const RunInfo& i = info[size_t(r.run)];
      const bool rate =
          st.report.occlusion.size() > 5 &&
          st.report.occlusion.compare(st.report.occlusion.size() - 5, 5, ".rate") == 0;
      g.add(forecaster_words(i.forecaster) + ", " + r.group + " joints", 0,
            rate ? percent_text(i.occlusion) : i.occlusion, r.value,
            family_key(i) + i.forecaster + ", " + r.group + " joints", i.family);
    }
  PlotSpec p;
  p.name = "uncertainty_occluded_vs_visible";
  p.title = "Forecast spread " + std::to_string(h) +
            " ms ahead: occluded against visible joints, per occlusion level";
  p.xlabel = occlusion_axis(st);
  p.ylabel = metric_words(metric);
  p.series_title = "forecaster, joints";
  p.categorical_x = true;
  p.series = g.series(false);
  return p;
}

// The run metrics that are 0 or 1 per run, whose cells are shares of runs (Wilson intervals).
bool per_run_share(const std::string& metric) {
  return metric == "task_success";
}

// One bar group per cell (forecaster under the forecast rule, or the rule), one bar per
// occlusion level: the cells are what a reader compares, the levels what degrades them.
PlotSpec safety_plot(const Study& st, const std::vector<Row>& rows,
                     const std::vector<RunInfo>& info, const std::string& metric,
                     const std::string& group, const std::string& title) {
  Grouping g;
  for (const Row& r : rows)
    if (r.metric == metric && r.group == group) {
      const RunInfo& i = info[size_t(r.run)];
      g.add(i.level.empty() ? "all runs" : i.level, 0, i.cell, r.value,
            family_key(i) + "occlusion " + i.occlusion);
    }
  PlotSpec p;
  p.name = metric + "_per_forecaster";
  p.title = title;
  p.xlabel = "forecaster (under the forecast rule) or safety rule";
  p.ylabel = metric_words(metric);
  p.series_title = st.report.occlusion.empty() ? "runs" : "occlusion level";
  p.bars = true;
  p.proportion = per_run_share(metric);
  p.series = g.series(false, p.proportion);
  return p;
}

std::string interval_text(const Cell& c);

// Productivity against risk: for each forecaster and safety rule, one point per value of the
// study's pareto field (e.g. safety.separation_m), at x = the fraction of runs with a contact of
// either class and y = the mean task time of the successful runs. Lower left is better.
struct ParetoPoint {
  std::string series, value;
  int n = 0, contact = 0, robot = 0, success = 0;
  std::vector<double> times;
};

std::vector<ParetoPoint> pareto_points(const Study& st, const std::vector<Row>& rows) {
  std::vector<ParetoPoint> out;
  const int field = field_index(st, st.report.pareto);
  if (field < 0) return out;
  const std::vector<RunInfo> info = run_infos(st);
  std::map<int, std::map<std::string, double>> by_run;
  for (const Row& r : rows)
    if (r.horizon < 0) by_run[r.run][r.metric] = r.value;
  for (const auto& entry : by_run) {
    // Named, not a structured binding: lambdas may not capture those before C++20 (clang).
    const int run = entry.first;
    const std::map<std::string, double>& m = entry.second;
    const RunInfo& i = info[size_t(run)];
    std::string series = i.cell;
    if (!i.level.empty()) series += ", " + i.level;
    const std::string value = st.runs[size_t(run)].values[size_t(field)];
    size_t k = 0;
    while (k < out.size() && !(out[k].series == series && out[k].value == value)) ++k;
    if (k == out.size()) {
      ParetoPoint fresh;
      fresh.series = series;
      fresh.value = value;
      out.push_back(fresh);
    }
    auto get = [&](const char* name) {
      auto it = m.find(name);
      return it == m.end() ? 0.0 : it->second;
    };
    ParetoPoint& p = out[k];
    ++p.n;
    const bool robot = get("robot_caused_contacts") > 0;
    p.robot += robot;
    p.contact += robot || get("human_caused_contacts") > 0;
    if (get("task_success") > 0.5) {
      ++p.success;
      p.times.push_back(get("task_time_s"));
    }
  }
  return out;
}

PlotSpec pareto_plot(const Study& st, const std::vector<ParetoPoint>& pts) {
  Grouping g;
  for (const ParetoPoint& p : pts)
    for (double t : p.times) g.add(p.series, double(p.contact) / p.n, p.value, t);
  PlotSpec plot;
  plot.name = "pareto";
  plot.title = "Task time against the share of runs with a contact, one point per " +
               field_words(st.report.pareto) + " setting";
  plot.series_title = "forecaster or rule";
  plot.xlabel = "share of runs with a robot- or human-caused contact";
  plot.ylabel = "task time of the successful runs (s)";
  plot.series = g.series(true);
  return plot;
}

// Per forecaster and rule: the fastest setting of the pareto field with no robot-caused contact
// in any of its runs.
std::string pareto_best_html(const Study& st, const std::vector<ParetoPoint>& pts) {
  std::map<std::string, const ParetoPoint*> best;
  std::vector<std::string> order;
  for (const ParetoPoint& p : pts) {
    if (!best.count(p.series)) {
      best[p.series] = nullptr;
      order.push_back(p.series);
    }
    if (p.robot > 0 || p.times.empty()) continue;
    const Cell c = summarize(p.times);
    const ParetoPoint*& b = best[p.series];
    if (!b || c.mean < summarize(b->times).mean) b = &p;
  }
  std::ostringstream t;
  t << "<h2>Best productivity with no robot-caused contact</h2>\n<p>Per forecaster and safety "
       "rule, the value of <code>"
    << html_escape(st.report.pareto)
    << "</code> with the shortest task time among those none of whose runs had a robot-caused "
       "contact.</p>\n<table><tr><th>forecaster or rule</th><th>"
    << html_escape(field_words(st.report.pareto))
    << "</th><th>runs</th><th>success</th><th>task time (s)</th><th>runs with any "
       "contact</th></tr>\n";
  for (const std::string& s : order) {
    const ParetoPoint* b = best[s];
    t << "<tr><td>" << html_escape(s) << "</td>";
    if (!b) {
      t << "<td colspan=\"5\">every setting had a robot-caused contact</td></tr>\n";
      continue;
    }
    t << "<td>" << html_escape(b->value) << "</td><td>" << b->n << "</td><td>"
      << number_text(double(b->success) / b->n) << "</td><td>" << interval_text(summarize(b->times))
      << "</td><td>" << number_text(double(b->contact) / b->n) << "</td></tr>\n";
  }
  t << "</table>\n";
  return t.str();
}

std::vector<PlotSpec> all_plots(const Study& st, const std::vector<Row>& rows) {
  const std::vector<RunInfo> info = run_infos(st);
  std::vector<PlotSpec> plots;
  plots.push_back(against_horizon(st, rows, info, "mae_l2", "all",
                                  "Forecast error (Euler angles) against horizon"));
  plots.push_back(against_horizon(st, rows, info, "joint_angle_error_rad", "all",
                                  "Forecast error (joint angles) against horizon"));
  plots.push_back(uncertainty_plot(st, rows, info));
  PlotSpec nll = against_horizon(st, rows, info, "nll", "all",
                                 "Negative log-likelihood of the true future against horizon");
  nll.name = "nll_per_occlusion";
  plots.push_back(nll);
  plots.push_back(
      safety_plot(st, rows, info, "min_distance_m", "body", "Minimum human-robot distance"));
  plots.push_back(
      safety_plot(st, rows, info, "protective_stops", "robot", "Protective stops per run"));
  plots.push_back(safety_plot(st, rows, info, "task_time_s", "task",
                              "Task time of the runs that completed the task"));
  plots.push_back(
      safety_plot(st, rows, info, "task_success", "task", "Share of runs that completed the task"));
  if (!st.report.pareto.empty()) plots.push_back(pareto_plot(st, pareto_points(st, rows)));
  return plots;
}

// ---- the representative run ----

int representative_run(const Study& st, const std::string& dir) {
  if (st.report.video_run >= 0) return st.report.video_run;
  const std::vector<RunInfo> info = run_infos(st);
  // The last occlusion level in sweep order is taken as the highest.
  std::string last_level;
  for (const RunInfo& i : info) last_level = i.occlusion;
  for (const StudyRun& r : st.runs)
    if (r.forecaster == "motron" && info[size_t(r.index)].occlusion == last_level &&
        run_finished(dir, r))
      return r.index;
  for (const StudyRun& r : st.runs)
    if (run_finished(dir, r)) return r.index;
  return -1;
}

// `motron-sim run BASE --render` of the run into DIR/report/representative with the
// interaction camera (both the person and the robot in view, as close as they allow); false on
// failure. A new program, not a fork that runs the
// scenario itself: the caller may have threads (the demo's renderers), and a forked copy of a
// threaded process can deadlock on a lock one of them held.
bool render_run(const Study& st, const StudyRun& r, const std::string& out_dir,
                const std::string& exe, std::ostream* log) {
  std::vector<std::string> args = {exe, "run", st.base_path, "--out", out_dir, "--render"};
  for (const std::string& o : r.overrides) {
    args.push_back("--set");
    args.push_back(o);
  }
  args.push_back("--set");
  args.push_back("render.camera=interaction");
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  fs::create_directories(out_dir);
  const std::string log_path = out_dir + "/log.txt";
  const pid_t pid = fork();
  if (pid == 0) {
    prctl(PR_SET_PDEATHSIG, SIGKILL);  // dies with the report, like the study's workers
    FILE* f = std::freopen(log_path.c_str(), "w", stdout);
    if (f) dup2(fileno(stdout), 2);
    execv(argv[0], argv.data());
    _exit(127);
  }
  if (pid < 0) return false;
  int status = 0;
  waitpid(pid, &status, 0);
  const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  if (!ok && log) *log << "report: rendering " << r.id << " failed; see " << log_path << '\n';
  return ok;
}

std::string self_exe() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("/proc/self/exe") : p.string();
}

// The run's swept values in words: "joint dropout rate (%): 30, clip: dataset-2_walk...".
std::string run_values_text(const Study& st, const StudyRun& r, const std::string& occ_type) {
  std::string s;
  for (size_t k = 0; k < st.fields.size(); ++k) {
    const std::string& f = st.fields[k];
    std::string v = r.values[k];
    if (f == st.report.occlusion && f.size() > 5 && f.compare(f.size() - 5, 5, ".rate") == 0)
      v = percent_text(v);
    if (f.find("clip") != std::string::npos) v = fs::path(v).filename().string();
    s += (s.empty() ? "" : ", ") + field_words(f, occ_type) + ": " + v;
  }
  return s;
}

std::string video_section(const Study& st, const std::string& dir, const ReportOptions& o) {
  const int idx = representative_run(st, dir);
  if (idx < 0) return "<p>No finished run to show.</p>\n";
  const StudyRun& r = st.runs[size_t(idx)];
  const fs::path vdir = fs::path(dir) / "report" / "representative";
  std::string vrel, sheet;
  for (const fs::path& d : {fs::path(run_dir(dir, r)), vdir})
    if (fs::exists(d / "video.mp4")) {
      vrel = fs::relative(d / "video.mp4", dir).string();
      sheet = (d / "contact_sheet.png").string();
    }
  if (vrel.empty() && o.video) {
    if (o.progress) *o.progress << "report: rendering the representative run " << r.id << '\n';
    if (render_run(st, r, vdir.string(), o.exe.empty() ? self_exe() : o.exe, o.progress) &&
        fs::exists(vdir / "video.mp4")) {
      vrel = "report/representative/video.mp4";
      sheet = (vdir / "contact_sheet.png").string();
    }
  }
  std::ostringstream h;
  h << "<h2>Representative run</h2>\n<p><code>" << html_escape(r.id)
    << "</code>: " << html_escape(run_values_text(st, r, occlusion_type(st))) << " (forecaster "
    << html_escape(forecaster_words(r.forecaster)) << ", " << html_escape(rule_words(r.safety))
    << ", seed " << r.seed
    << "). The camera keeps the person and the robot in view; red spheres mark occluded "
       "joints, larger red and amber spheres robot- and human-caused contacts, green and red "
       "rays what a line-of-sight sensor sees and misses.</p>\n<div class=row>";
  if (!vrel.empty())
    h << "<video controls loop muted width=640 src=\"" << html_escape(vrel) << "\"></video>\n";
  else
    h << "<p>No video: " << (o.video ? "rendering failed" : "rendering is off") << ".</p>";
  if (!sheet.empty() && fs::exists(sheet))
    h << "<img class=sheet alt=\"contact sheet\" src=\"data:image/png;base64,"
      << base64(read_file_bytes_if_present(sheet)) << "\">";
  h << "</div>\n";
  return h.str();
}

// ---- the page ----

std::string status_line(const Study& st, const std::string& dir) {
  int done = 0, failed = 0;
  for (const StudyRun& r : st.runs) {
    if (run_finished(dir, r))
      ++done;
    else if (fs::exists(fs::path(run_dir(dir, r)) / "error.txt"))
      ++failed;
  }
  std::ostringstream h;
  h << done << " of " << st.runs.size() << " runs finished, " << failed << " failed, "
    << (int(st.runs.size()) - done - failed) << " missing";
  return h.str();
}

std::string figure_html(const PlotSpec& p, const std::string& svg_b64) {
  std::ostringstream h;
  h << "<h2>" << html_escape(p.title) << "</h2>\n";
  if (p.series.empty()) {
    h << "<p>No data for this figure in the study.</p>\n";
    return h.str();
  }
  h << "<img alt=\"" << html_escape(p.name) << "\" src=\"data:image/svg+xml;base64," << svg_b64
    << "\">\n<details><summary>table ("
    << (p.proportion ? "share and 95 % Wilson interval" : "mean and 95% t-interval")
    << " over the runs of each cell; files "
    << "report/" << html_escape(p.name) << ".svg, .csv)</summary>\n"
    << plot_table_html(p) << "</details>\n";
  return h.str();
}

const char* kStyle =
    "<style>body{font-family:sans-serif;max-width:1400px;margin:1em auto;padding:0 1em;"
    "color:#222}h2{margin-top:1.6em;font-size:1.15em}table{border-collapse:collapse;"
    "font-size:0.85em}td,th{border:1px solid #ccc;padding:2px 6px;text-align:right}"
    "td:first-child{text-align:left}.row{display:flex;gap:1em;flex-wrap:wrap;align-items:"
    "flex-start}.sheet{max-width:640px}img{max-width:100%}code{background:#f3f3f3}</style>\n";

// The headline table: per occlusion level, forecaster and safety rule, what the robot achieved
// (success, task time over the successful runs) and at what risk (runs with a robot-caused or a
// human-caused contact, time below the separation distance). The first thing a reader needs.
// Success and the two contact columns are shares of runs with 95 % Wilson score intervals (the
// t-interval of 0/1 values leaves [0, 1] and is empty at 0 of n); the other columns are means
// with 95 % Student-t intervals.
struct Headline {
  std::string family, occlusion, forecaster, safety;
  std::string level, cell;  // in words (RunInfo)
  int n = 0;
  double success_runs = 0, robot_caused_runs = 0, human_caused_runs = 0;  // counts of runs
  Cell success, robot_caused, human_caused;  // their shares with Wilson intervals
  Cell time, below, false_stop, missed_stop, brier;
  Cell cycles_per_min;  // tasks with cycles (workcell) only: n = 0 otherwise
  Cell corridor;        // seconds the robot stood in the walker's corridor
  // Calibration of the forecast rule's predicted risk: decisions and violations per risk bin.
  double bin_n[4] = {0, 0, 0, 0}, bin_v[4] = {0, 0, 0, 0};
};

const char* kRiskBinNames[4] = {"risk<0.01", "risk<0.1", "risk<0.3", "risk<=1"};

// The per-run values of one headline cell, summarized when every run is in.
struct HeadlineValues {
  std::vector<double> times, belows, falses, misses, briers, cpms, corridors;
};

// The index in `out` of the cell of run info `i`, a new cell when it has none yet.
size_t headline_cell(const RunInfo& i, std::vector<Headline>* out,
                     std::vector<HeadlineValues>* values) {
  size_t k = 0;
  while (k < out->size() && !((*out)[k].family == i.family && (*out)[k].occlusion == i.occlusion &&
                              (*out)[k].forecaster == i.forecaster && (*out)[k].safety == i.safety))
    ++k;
  if (k < out->size()) return k;
  Headline h;
  h.family = i.family;
  h.occlusion = i.occlusion;
  h.forecaster = i.forecaster;
  h.safety = i.safety;
  h.level = i.level.empty() ? "-" : i.level;
  h.cell = i.cell;
  out->push_back(h);
  values->emplace_back();
  return k;
}

using RiskBins =
    std::map<std::string, std::pair<double, double>>;  // bin -> (decisions, violations)

// One run's metrics `m` (and its risk bins, null: none) counted into its cell.
void add_headline_run(const std::map<std::string, double>& m, const RiskBins* bins, Headline* h,
                      HeadlineValues* v) {
  auto get = [&](const char* name) {
    auto it = m.find(name);
    return it == m.end() ? NAN : it->second;
  };
  // A finite value of `name` into `to` (non-finite ones are not part of the cell).
  auto keep = [&](const char* name, std::vector<double>* to) {
    if (std::isfinite(get(name))) to->push_back(get(name));
  };
  ++h->n;
  const bool ok = get("task_success") > 0.5;
  h->success_runs += ok;
  if (ok) v->times.push_back(get("task_time_s"));
  h->robot_caused_runs += get("robot_caused_contacts") > 0;
  h->human_caused_runs += get("human_caused_contacts") > 0;
  keep("time_below_separation_s", &v->belows);
  keep("false_stop_s", &v->falses);
  keep("missed_stop_s", &v->misses);
  keep("risk_brier", &v->briers);
  keep("cycles_per_min", &v->cpms);
  keep("corridor_blocking_s", &v->corridors);
  if (!bins) return;
  for (int b = 0; b < 4; ++b) {
    const auto it = bins->find(kRiskBinNames[b]);
    if (it == bins->end()) continue;
    h->bin_n[b] += it->second.first;
    h->bin_v[b] += it->second.second;
  }
}

// The cell's counts as shares of its runs, its values as means with intervals.
void finish_headline(const HeadlineValues& v, Headline* h) {
  h->success = wilson_interval(h->success_runs, h->n);
  h->robot_caused = wilson_interval(h->robot_caused_runs, h->n);
  h->human_caused = wilson_interval(h->human_caused_runs, h->n);
  h->time = summarize(v.times);
  h->below = summarize(v.belows);
  h->false_stop = summarize(v.falses);
  h->missed_stop = summarize(v.misses);
  h->brier = summarize(v.briers);
  h->cycles_per_min = summarize(v.cpms);
  h->corridor = summarize(v.corridors);
}

std::vector<Headline> headline(const Study& st, const std::vector<Row>& rows) {
  const std::vector<RunInfo> info = run_infos(st);
  std::map<int, std::map<std::string, double>> by_run;
  for (const Row& r : rows)
    if (r.horizon < 0) by_run[r.run][r.metric] = r.value;
  std::map<int, RiskBins> bins;
  for (const Row& r : rows)
    if (r.horizon < 0 && (r.metric == "risk_bin_decisions" || r.metric == "risk_bin_violations"))
      (r.metric == "risk_bin_decisions" ? bins[r.run][r.group].first
                                        : bins[r.run][r.group].second) = r.value;
  std::vector<Headline> out;
  std::vector<HeadlineValues> values;
  for (const auto& [run, m] : by_run) {
    const size_t k = headline_cell(info[size_t(run)], &out, &values);
    const auto b = bins.find(run);
    add_headline_run(m, b == bins.end() ? nullptr : &b->second, &out[k], &values[k]);
  }
  for (size_t k = 0; k < out.size(); ++k) finish_headline(values[k], &out[k]);
  // Families in the order they first appear, then occlusion levels.
  std::map<std::string, size_t> family_order;
  for (const Headline& h : out) family_order.emplace(h.family, family_order.size());
  std::stable_sort(out.begin(), out.end(), [&](const Headline& a, const Headline& b) {
    const size_t fa = family_order[a.family], fb = family_order[b.family];
    return fa != fb ? fa < fb : a.occlusion < b.occlusion;
  });
  return out;
}

std::string interval_text(const Cell& c) {
  if (c.n == 0) return "-";
  char b[64];
  std::snprintf(b, sizeof b, "%.2f [%.2f, %.2f]", c.mean, c.lo, c.hi);
  return b;
}

bool any_cycles(const std::vector<Headline>& hs) {
  for (const Headline& h : hs)
    if (h.cycles_per_min.n > 0) return true;
  return false;
}

std::string headline_html(const std::vector<Headline>& hs) {
  const bool cycles = any_cycles(hs);
  std::ostringstream t;
  t << "<h2>Headline</h2>\n<p>Per occlusion level, forecaster and safety rule: the fraction of "
       "runs that completed the task, the task time of those (s), the fraction of runs with a "
       "robot-caused and with a human-caused contact, and the time the person spent closer "
       "than the separation distance (s); then, against the oracle's decision at the same step "
       "(the forecast rule with the true future, the same observations and robot), the seconds "
       "stopped where it would go on (false stops) and going on where it would stop (missed "
       "stops), the Brier score of the forecast rule's predicted risk against the violation "
       "the true future produces for the trajectory taken, and the time the robot stood in the "
       "walker's corridor (the band 0.3 m either side of where the person's root goes in the "
       "next second, while they walk). Shares of runs with 95 % Wilson score intervals, means "
       "with 95 % Student-t intervals.</p>\n"
       "<table><tr><th>occlusion</th><th>forecaster or safety rule</th><th>runs</th>"
       "<th>success</th><th>task time (s)</th><th>robot-caused contact</th><th>human-caused "
       "contact</th><th>below separation (s)</th><th>false stops (s)</th><th>missed stops (s)"
       "</th><th>risk Brier score</th><th>in the walker's corridor (s)</th>"
    << (cycles ? "<th>cycles per minute</th>" : "") << "</tr>\n";
  for (const Headline& h : hs)
    t << "<tr><td>" << html_escape(h.level) << "</td><td>" << html_escape(h.cell) << "</td><td>"
      << h.n << "</td><td>" << interval_text(h.success) << "</td><td>" << interval_text(h.time)
      << "</td><td>" << interval_text(h.robot_caused) << "</td><td>"
      << interval_text(h.human_caused) << "</td><td>" << interval_text(h.below) << "</td><td>"
      << interval_text(h.false_stop) << "</td><td>" << interval_text(h.missed_stop) << "</td><td>"
      << interval_text(h.brier) << "</td><td>" << interval_text(h.corridor)
      << (cycles ? "</td><td>" + interval_text(h.cycles_per_min) : std::string()) << "</td></tr>\n";
  t << "</table>\n";
  // Reliability of the predicted risk, forecast-rule cells only.
  bool any = false;
  for (const Headline& h : hs)
    for (double n : h.bin_n) any = any || n > 0;
  if (!any) return t.str();
  t << "<h2>Risk calibration</h2>\n<p>The forecast rule's predicted risk of each decision it "
       "based on a forecast, binned, against how often the true future violated the separation "
       "along the trajectory the robot then took (decisions in the bin: observed violation "
       "frequency). A calibrated rule has each frequency inside its bin.</p>\n<table><tr>"
       "<th>occlusion</th><th>forecaster</th>";  // forecast-rule cells: the cell is the forecaster
  for (const char* b : kRiskBinNames) t << "<th>" << html_escape(b) << "</th>";
  t << "</tr>\n";
  for (const Headline& h : hs) {
    double n = 0;
    for (double v : h.bin_n) n += v;
    if (n == 0) continue;
    t << "<tr><td>" << html_escape(h.level) << "</td><td>" << html_escape(h.cell) << "</td>";
    for (int b = 0; b < 4; ++b)
      t << "<td>" << number_text(h.bin_n[b]) << ": "
        << (h.bin_n[b] > 0 ? number_text(h.bin_v[b] / h.bin_n[b]) : std::string("-")) << "</td>";
    t << "</tr>\n";
  }
  t << "</table>\n";
  return t.str();
}

std::string headline_csv(const std::vector<Headline>& hs) {
  std::ostringstream t;
  const bool families = !hs.empty() && !hs.front().family.empty();
  t << (families ? "family," : "")
    << "occlusion,forecaster,safety,runs,success,task_time_s,task_time_lo,task_time_hi,"
       "robot_caused_runs,human_caused_runs,below_separation_s,below_lo,below_hi,false_stop_s,"
       "missed_stop_s,risk_brier,corridor_blocking_s\n";
  for (const Headline& h : hs)
    t << (families ? h.family + "," : "") << h.occlusion << ',' << h.forecaster << ',' << h.safety
      << ',' << h.n << ',' << number_text(h.success.mean) << ',' << number_text(h.time.mean) << ','
      << number_text(h.time.lo) << ',' << number_text(h.time.hi) << ','
      << number_text(h.robot_caused.mean) << ',' << number_text(h.human_caused.mean) << ','
      << number_text(h.below.mean) << ',' << number_text(h.below.lo) << ','
      << number_text(h.below.hi) << ',' << number_text(h.false_stop.mean) << ','
      << number_text(h.missed_stop.mean) << ',' << number_text(h.brier.mean) << ','
      << number_text(h.corridor.mean) << '\n';
  return t.str();
}

}  // namespace

std::string headline_table_text(const std::string& dir) {
  const Study st = load_study_plan(dir);
  const std::vector<Headline> hs = headline(st, read_results(st, dir));
  std::ostringstream t;
  const bool cycles = any_cycles(hs);
  char line[400];
  // Shares of runs with Wilson intervals, means with t-intervals, as on the page; columns are
  // separated by at least two spaces (a cell has single spaces only).
  const char* header = "%-30s  %-35s  %5s  %-18s  %-22s  %-18s  %-18s  %-22s  %7s  %7s  %s\n";
  std::snprintf(line, sizeof line, header, "family, occlusion", "forecaster or safety rule", "runs",
                "success", "task time (s)", "robot-caused", "human-caused", "below separation (s)",
                "false", "missed", cycles ? "cycles" : "");
  t << line;
  std::snprintf(line, sizeof line, header, "", "", "", "", "", "contact", "contact", "", "stops",
                "stops", cycles ? "per min" : "");
  t << line;
  for (const Headline& h : hs) {
    const std::string cpm =
        cycles && h.cycles_per_min.n ? interval_text(h.cycles_per_min) : std::string();
    std::snprintf(line, sizeof line,
                  "%-30s  %-35s  %5d  %-18s  %-22s  %-18s  %-18s  %-22s  %7.2f  %7.2f  %s\n",
                  h.level.c_str(), h.cell.c_str(), h.n, interval_text(h.success).c_str(),
                  interval_text(h.time).c_str(), interval_text(h.robot_caused).c_str(),
                  interval_text(h.human_caused).c_str(), interval_text(h.below).c_str(),
                  h.false_stop.n ? h.false_stop.mean : 0.0,
                  h.missed_stop.n ? h.missed_stop.mean : 0.0, cpm.c_str());
    t << line;
  }
  return t.str();
}

namespace {}  // namespace

std::string write_report(const ReportOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const Study st = load_study_plan(o.dir);
  const fs::path rdir = fs::path(o.dir) / "report";
  fs::create_directories(rdir);
  if (!fs::exists(fs::path(o.dir) / "results.csv")) write_study_tables(st, o.dir);
  const std::vector<Row> rows = read_results(st, o.dir);
  std::ostringstream page;
  page << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>Study "
       << html_escape(st.name) << "</title>\n"
       << kStyle << "</head><body>\n<h1>Study " << html_escape(st.name) << "</h1>\n<p>"
       << status_line(st, o.dir) << ". Base scenario <code>" << html_escape(st.base)
       << "</code>; swept fields: ";
  for (size_t k = 0; k < st.fields.size(); ++k)
    page << (k ? ", " : "") << "<code>" << html_escape(st.fields[k]) << "</code>";
  if (st.fields.empty()) page << "none";
  page << ". Occlusion level: "
       << html_escape(st.report.occlusion.empty() ? "none swept" : occlusion_axis(st)) << " (<code>"
       << html_escape(st.report.occlusion)
       << "</code>). Every point is the mean over the runs of its cell (seeds and the swept "
          "fields not shown in the figure); error bars and table intervals are 95% Student-t "
          "intervals, except for shares of runs (task success), whose are 95 % Wilson score "
          "intervals, which stay inside [0, 1]. Data: <a href=\"results.csv\">results.csv</a>, <a "
          "href=\"runs.csv\">runs.csv</a>.</p>\n";
  const std::vector<Headline> heads = headline(st, rows);
  write_file_atomically((rdir / "headline.csv").string(), headline_csv(heads));
  page << headline_html(heads);
  if (!st.report.pareto.empty()) page << pareto_best_html(st, pareto_points(st, rows));
  page << video_section(st, o.dir, o);
  for (const PlotSpec& figure : all_plots(st, rows)) {
    // The whole figure's table under its own name; each plot drawn of it (split_plot: at most
    // six series each) with its own svg, gp and table.
    write_file_atomically((rdir / (figure.name + ".csv")).string(), plot_table_csv(figure));
    for (const PlotSpec& p : split_plot(figure)) {
      std::string b64;
      const std::string svg = (rdir / (p.name + ".svg")).string();
      if (!p.series.empty()) {
        gnuplot_svg(p, svg);
        b64 = base64(read_file_bytes_if_present(svg));
      }
      if (p.name != figure.name)
        write_file_atomically((rdir / (p.name + ".csv")).string(), plot_table_csv(p));
      page << figure_html(p, b64);
    }
  }
  const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  page << "<p style=\"color:#888\">motron-sim report, " << number_text(sec) << " s.</p>\n"
       << "</body></html>\n";
  const std::string out = (fs::path(o.dir) / "report.html").string();
  write_file_atomically(out, page.str());
  return out;
}

}  // namespace motron::scenarios
