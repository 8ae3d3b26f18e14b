// What a scenario run writes at the end: the run-level figures (distances, contacts, stops,
// task, forecast counts) and the files results.csv, summary.json, masks.csv, trace.csv and
// timings.csv, each atomically, results.csv last.
#include <algorithm>
#include <cmath>
#include <filesystem>

#include "motron/atomic_file.h"
#include "motron/error.h"
#include "motron/io/json_string.h"
#include "runner_internal.h"

namespace motron::scenarios::runner {

namespace fs = std::filesystem;

namespace {

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string json_number(double v) {
  return std::isfinite(v) ? format_value(v) : "null";
}

// Contact events by who caused them (docs/scenarios.md, "Contacts and separation"): outside
// the collaborative zone by class, inside it all together with their worst speed. A speed
// maximum is 0 without such events, and a robot moving away counts as 0.
void set_contact_metrics(const ContactLog& contacts, MetricAccumulator* M) {
  long robot_caused = 0, human_caused = 0, zone = 0;
  double robot_speed = 0, zone_speed = 0;
  for (const ContactEvent& e : contacts.events()) {
    if (e.zone) {
      ++zone;
      zone_speed = std::max(zone_speed, e.speed_mps);
    } else if (e.cls == ContactClass::kRobotCaused) {
      ++robot_caused;
      robot_speed = std::max(robot_speed, e.speed_mps);
    } else {
      ++human_caused;
    }
  }
  M->set("robot_caused_contacts", -1, "body", double(robot_caused));
  M->set("robot_caused_contact_speed_max", -1, "body", robot_speed);
  M->set("human_caused_contacts", -1, "body", double(human_caused));
  M->set("zone_contacts", -1, "zone", double(zone));
  M->set("zone_contact_speed_max", -1, "zone", zone_speed);
}

// Whether and when the task succeeded, and a task with cycles' productivity.
void set_task_metrics(const RunState& r, MetricAccumulator* M) {
  M->set("task_success", -1, "task", r.out.success ? 1 : 0);
  M->set("task_time_s", -1, "task", r.out.success ? r.out.task_time_s : NAN);
  // Productivity of a task with cycles (workcell): completed cycles per minute of the run, which
  // ends at the last cycle when the task succeeds.
  if (const int cycles = r.st.task->cycles_done(); cycles >= 0) {
    const double run_s = r.out.success ? r.out.task_time_s : r.out.simulated_s;
    M->set("cycles_done", -1, "task", double(cycles));
    M->set("cycles_per_min", -1, "task", run_s > 0 ? 60.0 * cycles / run_s : 0.0);
  }
}

}  // namespace

// The figures of the whole run, set once after the last step (the per-step ones were added as
// the run went), and the total wall time.
void finish_metrics(RunState& r) {
  MetricAccumulator& M = r.out.metrics;
  RunTimings& tm = r.out.timings;
  const Tallies& y = r.tally;
  const long k = r.k;
  M.set("min_distance_m", -1, "body", std::isfinite(y.min_dist) ? y.min_dist : kProximityMargin);
  M.set("min_distance_m", -1, "any",
        std::isfinite(y.min_dist_any) ? y.min_dist_any : kProximityMargin);
  M.set("contact_steps", -1, "body", double(y.contact_steps));
  M.set("contact_events", -1, "body", double(y.contact_events));
  set_contact_metrics(r.contacts, &M);
  M.set("time_below_separation_s", -1, "body", r.contacts.time_below_separation_s());
  M.set("corridor_blocking_s", -1, "robot", r.tally.corridor_s);
  M.set("protective_stops", -1, "robot", double(y.stops));
  M.set("protective_stop_s", -1, "robot", y.stop_time);
  M.set("mean_speed_scale", -1, "robot", k > 0 ? y.scale_sum / double(k) : 1.0);
  M.set("max_risk", -1, "robot", y.risk_max);
  M.set("false_stop_s", -1, "robot", y.false_stop_s);
  M.set("missed_stop_s", -1, "robot", y.missed_stop_s);
  if (y.calib_n > 0) {
    M.set("risk_brier", -1, "robot", y.brier_sum / double(y.calib_n));
    static const char* kBinNames[4] = {"risk<0.01", "risk<0.1", "risk<0.3", "risk<=1"};
    for (int b = 0; b < 4; ++b) {
      M.set("risk_bin_decisions", -1, kBinNames[b], double(y.bin_n[b]));
      M.set("risk_bin_violations", -1, kBinNames[b], double(y.bin_violations[b]));
    }
  }
  set_task_metrics(r, &M);
  M.set("simulated_s", -1, "task", r.out.simulated_s);
  M.set("forecast_queries", -1, "forecast", double(y.queries));
  M.set("padded_queries", -1, "forecast", double(y.padded_queries));
  if (!r.st.clip_split.empty())
    M.set("clip_held_out", -1, "forecast",
          r.st.clip_split == "validation" ? 1.0
          : r.st.clip_split == "training" ? 0.0
                                          : NAN);
  M.set("visible_fraction", -1, "observation",
        y.dynamic_sum > 0 ? double(y.visible_sum) / double(y.dynamic_sum) : 1.0);

  tm.total_s = std::chrono::duration<double>(Clock::now() - r.t_start).count();
  tm.steps = k;
}

namespace {

// results.csv: tidy and reproducible, one row per metric.
std::string results_csv(const MetricAccumulator& M, const std::string& run) {
  std::ostringstream csv;
  csv << "run,metric,horizon_ms,joint_group,value\n";
  for (const MetricAccumulator::Row& row : M.rows())
    csv << csv_field(run) << ',' << row.metric << ','
        << (row.horizon_ms >= 0 ? std::to_string(row.horizon_ms) : "") << ',' << row.group << ','
        << format_value(row.value) << '\n';
  return csv.str();
}

// summary.json: the run's identity, its metrics with their counts, its contact events.
std::string summary_json(const RunState& r, const std::string& run) {
  const Scenario& s = r.st.s;
  const RunSummary& out = r.out;
  std::ostringstream js;
  js << "{\n  \"run\": " << json_string(run) << ",\n  \"scenario\": " << json_string(s.path)
     << ",\n  \"task\": " << json_string(task_name(s.robot.task))
     << ",\n  \"forecaster\": " << json_string(forecaster_name(s.forecaster.kind))
     << ",\n  \"safety_rule\": " << json_string(safety_rule_name(s.safety.rule))
     << ",\n  \"clip_split\": "
     << (r.st.clip_split.empty() ? std::string("null") : json_string(r.st.clip_split))
     << ",\n  \"seed\": " << s.seed << ",\n  \"steps\": " << r.k
     << ",\n  \"success\": " << (out.success ? "true" : "false")
     << ",\n  \"task_time_s\": " << json_number(out.success ? out.task_time_s : NAN)
     << ",\n  \"metrics\": [";
  bool first = true;
  for (const MetricAccumulator::Row& row : out.metrics.rows()) {
    js << (first ? "\n" : ",\n") << "    {\"metric\": " << json_string(row.metric)
       << ", \"horizon_ms\": " << (row.horizon_ms >= 0 ? std::to_string(row.horizon_ms) : "null")
       << ", \"joint_group\": " << json_string(row.group)
       << ", \"value\": " << json_number(row.value) << ", \"count\": " << row.count << "}";
    first = false;
  }
  js << "\n  ],\n  \"contacts\": [";
  first = true;
  for (const ContactEvent& e : r.contacts.events()) {
    js << (first ? "\n" : ",\n") << "    {\"start_ms\": " << json_number(e.start_s * 1000)
       << ", \"duration_ms\": " << json_number(e.duration_s * 1000)
       << ", \"class\": " << json_string(contact_class_name(e.cls))
       << ", \"region\": " << json_string(e.region) << ", \"zone\": " << (e.zone ? "true" : "false")
       << ", \"speed_mps\": " << json_number(e.speed_mps)
       << ", \"depth_m\": " << json_number(e.depth_m) << "}";
    first = false;
  }
  js << (first ? "]\n}\n" : "\n  ]\n}\n");
  return js.str();
}

// timings.csv: seconds and calls per stage, the total per step and the real-time factor.
std::string timings_csv(const RunTimings& tm, long k, double simulated_s) {
  std::ostringstream tcsv;
  tcsv << "stage,seconds,calls,ms_per_call\n";
  for (const auto& [stage, sec] : tm.seconds) {
    const auto c_it = tm.calls.find(stage);
    const long c = c_it == tm.calls.end() ? 0 : c_it->second;
    tcsv << stage << ',' << format_value(sec) << ',' << c << ','
         << format_value(c > 0 ? 1000 * sec / double(c) : 0) << '\n';
  }
  tcsv << "total," << format_value(tm.total_s) << ',' << k << ','
       << format_value(k > 0 ? 1000 * tm.total_s / double(k) : 0) << '\n';
  tcsv << "real_time_factor," << format_value(tm.total_s > 0 ? simulated_s / tm.total_s : 0)
       << ",,\n";
  return tcsv.str();
}

}  // namespace

// results.csv (tidy, reproducible, also kept in RunSummary) and, with an output folder, the
// other files. results.csv is written last: a folder that has it holds a finished run.
void write_outputs(RunState& r) {
  const RunOptions& opt = r.opt;
  const std::string run = opt.run_id.empty() ? r.st.s.name : opt.run_id;
  r.out.results_csv = results_csv(r.out.metrics, run);
  if (opt.out_dir.empty()) return;
  std::error_code ec;
  fs::create_directories(opt.out_dir, ec);
  if (ec) throw file_error(opt.out_dir, 0, "cannot create the output folder");
  const fs::path dir(opt.out_dir);
  write_file_atomically((dir / "masks.csv").string(), r.masks.str());
  write_file_atomically((dir / "trace.csv").string(), r.trace.str());
  write_file_atomically((dir / "timings.csv").string(),
                        timings_csv(r.out.timings, r.k, r.out.simulated_s));
  write_file_atomically((dir / "summary.json").string(), summary_json(r, run));
  // Last: a folder with results.csv is a finished run.
  write_file_atomically((dir / "results.csv").string(), r.out.results_csv);
}

}  // namespace motron::scenarios::runner
