// Three scenario features end to end: human.sequence in the scenario file (segments, units,
// errors, the held-out check over every segment's clip), the workcell task (cycles, cycles per
// minute, the forecast rule's cost with and without a person over the stations, file errors),
// and the forecast rule's retreat when a person walks into the robot's separation. The blending
// maths itself is tests/forecasting/test_clip_sequence.cc's.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "motron/error.h"
#include "motron/model/checkpoint.h"
#include "motron/scenarios/runner/held_out.h"
#include "motron/scenarios/runner/runner.h"
#include "motron/scenarios/scenario/scenario_yaml.h"
#include "runner/runner_internal.h"
#include "scenario_test_util.h"

namespace motron::scenarios {
namespace {

namespace fs = std::filesystem;

// The message of the motron::Error `f` throws ("" and a test failure if it throws none).
template <class F>
std::string error_of(F f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a motron::Error";
  return "";
}

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// A crossing scenario far from the person whose `human` block is given (indented two spaces).
std::string human_yaml(const std::string& human, const std::string& forecaster = "zero-velocity",
                       double duration_ms = 2000) {
  return "name: seq\nseed: 1\nduration_ms: " + std::to_string(duration_ms) + "\nhuman:\n" + human +
         "robot:\n  task: crossing\n  start: [1.5, -3]\n  goal: [1.5, 3]\nforecaster:\n  type: " +
         forecaster + (forecaster == "motron" ? "\n  checkpoint: " + test::sim_model() : "") + "\n";
}

// A workcell whose `robot` lines after `task: workcell` are given.
std::string workcell_yaml(const std::string& robot_lines) {
  return "name: wc\nduration_ms: 2000\nhuman:\n  clip: " + test::walk_clip() +
         "\n  position: [6, 6, 0]\nrobot:\n  task: workcell\n  base_position: [0, 0, 0.72]\n" +
         robot_lines + "forecaster:\n  type: zero-velocity\n";
}

// trace.csv as rows of named fields.
std::vector<std::map<std::string, std::string>> read_trace(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> head;
  std::stringstream hs(line);
  for (std::string h; std::getline(hs, h, ',');) head.push_back(h);
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    std::map<std::string, std::string> row;
    std::stringstream ls(line);
    size_t c = 0;
    for (std::string v; std::getline(ls, v, ',') && c < head.size(); ++c) row[head[c]] = v;
    rows.push_back(row);
  }
  return rows;
}

double metric(const RunSummary& r, const char* name, const char* group) {
  return r.metrics.value(name, -1, group);
}

// ---------------------------------------------------------------------------------------------
// human.sequence in the file

TEST(HumanSequence, SegmentsLoadWithResolvedPathsAndSeconds) {
  const std::string dir = test::scratch_dir("seq_load");
  // A standing person (3 s) then the walk: a relative path, resolved against the file's folder.
  fs::create_directories(dir + "/clips");
  test::standing_clip(dir + "/clips", 3);
  const std::string file = test::write_text(
      dir + "/s.yaml", human_yaml("  sequence:\n    - clip: clips/standing.mclip\n"
                                  "      to_ms: 1500\n    - clip: " +
                                  test::walk_clip() +
                                  "\n      from_ms: 250\n      to_ms: 4000\n"
                                  "    - clip: ./clips/../clips/standing.mclip\n"
                                  "      from_ms: 500\n  blend_ms: 300\n  position: [6, 6, 0]\n"));
  const Scenario s = load_scenario(file);
  ASSERT_EQ(s.human.sequence.size(), 3u);
  const std::string standing_path = (fs::path(dir) / "clips/standing.mclip").lexically_normal();
  EXPECT_EQ(s.human.sequence[0].clip, standing_path);
  EXPECT_EQ(s.human.sequence[0].from_s, 0.0);
  EXPECT_DOUBLE_EQ(s.human.sequence[0].to_s, 1.5);
  EXPECT_EQ(s.human.sequence[1].clip, test::walk_clip());
  EXPECT_DOUBLE_EQ(s.human.sequence[1].from_s, 0.25);
  EXPECT_DOUBLE_EQ(s.human.sequence[1].to_s, 4.0);
  EXPECT_EQ(s.human.sequence[2].clip, standing_path);  // normalised
  EXPECT_DOUBLE_EQ(s.human.sequence[2].from_s, 0.5);
  EXPECT_EQ(s.human.sequence[2].to_s, -1);  // to the end
  EXPECT_DOUBLE_EQ(s.human.blend_s, 0.3);
  EXPECT_EQ(s.human.clip, standing_path);  // the first segment's clip

  // The runner plays the cuts in a row: 1.5 s + 3.75 s + 2.5 s, less two blends of 0.3 s, within
  // a frame of cutting and resampling; the person stands first and walks later.
  runner::Setup st(s);
  EXPECT_NEAR(st.clip.duration(), 1.5 + 3.75 + 2.5 - 2 * 0.3, 2.0 / st.clip.fps + 1e-9);
  std::vector<Quatd> local(size_t(st.clip.num_joints()));
  Vec3d a, b, c;
  st.truth->pose(0.0, local.data(), &a);
  st.truth->pose(1.1, local.data(), &b);
  st.truth->pose(4.0, local.data(), &c);
  EXPECT_LT((a - b).norm(), 1e-9);  // standing
  EXPECT_GT((c - b).norm(), 1.0);   // walked 2.5 s of the walk clip
  EXPECT_NEAR(a.x(), 6.0, 1e-9);    // human.position places the sequence's first frame
  EXPECT_NEAR(a.y(), 6.0, 1e-9);

  // Without blend_ms the default 0.5 s, the committed family's paths resolved from its folder.
  const Scenario w = load_scenario(test::source_path("scenarios/examples/workcell_family.yaml"));
  ASSERT_EQ(w.human.sequence.size(), 3u);
  EXPECT_TRUE(fs::equivalent(w.human.sequence[0].clip, test::walk_clip()));
  EXPECT_DOUBLE_EQ(w.human.sequence[0].from_s, 5.0);
  EXPECT_DOUBLE_EQ(w.human.sequence[2].to_s, 3.0);
  EXPECT_DOUBLE_EQ(w.human.blend_s, 0.6);
  const Scenario d = load_scenario(test::write_text(
      dir + "/default.yaml",
      human_yaml("  sequence:\n    - clip: " + test::walk_clip() + "\n  position: [6, 6, 0]\n")));
  EXPECT_DOUBLE_EQ(d.human.blend_s, 0.5);
  EXPECT_EQ(d.human.sequence.size(), 1u);
  EXPECT_EQ(d.human.sequence[0].to_s, -1);
  EXPECT_EQ(d.human.clip, test::walk_clip());
}

TEST(HumanSequence, MalformedSequencesNameTheirField) {
  const std::string dir = test::scratch_dir("seq_errors");
  const std::string walk = test::walk_clip();
  int n = 0;
  auto load = [&](const std::string& human) {
    return error_of([&] {
      load_scenario(test::write_text(dir + "/s" + std::to_string(++n) + ".yaml",
                                     human_yaml(human + "  position: [6, 6, 0]\n")));
    });
  };
  // Both clip and sequence.
  std::string e = load("  clip: " + walk + "\n  sequence:\n    - clip: " + walk + "\n");
  EXPECT_TRUE(has(e, "human.clip") && has(e, "give either clip or sequence")) << e;
  // blend_ms without a sequence.
  e = load("  clip: " + walk + "\n  blend_ms: 300\n");
  EXPECT_TRUE(has(e, "human.blend_ms") && has(e, "only a sequence blends")) << e;
  // A segment without its clip (the second one).
  e = load("  sequence:\n    - clip: " + walk + "\n    - from_ms: 100\n");
  EXPECT_TRUE(has(e, "human.sequence.1.clip is required")) << e;
  // to_ms not after from_ms, equal or before.
  e = load("  sequence:\n    - clip: " + walk + "\n      from_ms: 1000\n      to_ms: 1000\n");
  EXPECT_TRUE(has(e, "human.sequence.0.to_ms") && has(e, "must be after from_ms")) << e;
  e = load("  sequence:\n    - clip: " + walk + "\n    - clip: " + walk +
           "\n      from_ms: 2000\n      to_ms: 500\n");
  EXPECT_TRUE(has(e, "human.sequence.1.to_ms") && has(e, "must be after from_ms")) << e;
  // An empty sequence.
  e = load("  sequence: []\n");
  EXPECT_TRUE(has(e, "human.sequence needs at least one segment")) << e;
  // A segment's unknown key and a segment that is not a mapping.
  e = load("  sequence:\n    - clip: " + walk + "\n      until_ms: 100\n");
  EXPECT_TRUE(has(e, "human.sequence.0.until_ms is not a known field")) << e;
  e = load("  sequence:\n    - " + walk + "\n");
  EXPECT_TRUE(has(e, "human.sequence.0 must be a mapping")) << e;
  // A segment's clip that does not exist.
  e = load("  sequence:\n    - clip: " + walk + "\n    - clip: nowhere.bvh\n");
  EXPECT_TRUE(has(e, "human.sequence.1.clip") && has(e, "does not exist")) << e;

  // A cut outside its clip (the walk is 9.1 s long) loads, and fails when the run is set up,
  // naming human.sequence and the segment.
  const Scenario late = load_scenario(test::write_text(
      dir + "/late.yaml", human_yaml("  sequence:\n    - clip: " + walk + "\n      to_ms: 3000\n" +
                                     "    - clip: " + walk + "\n      from_ms: 2000\n" +
                                     "      to_ms: 20000\n  position: [6, 6, 0]\n")));
  ASSERT_EQ(late.human.sequence.size(), 2u);
  e = error_of([&] { runner::Setup st(late); });
  EXPECT_TRUE(has(e, "human.sequence") && has(e, "sequence segment 1") &&
              has(e, "is not inside the clip"))
      << e;
  e = error_of([&] { run_scenario(late, RunOptions{}); });
  EXPECT_TRUE(has(e, "human.sequence") && has(e, "is not inside the clip")) << e;
  e = error_of([&] { check_scenario(late); });
  EXPECT_TRUE(has(e, "human.sequence")) << e;
  // from_ms past the clip's end likewise.
  const Scenario past = load_scenario(test::write_text(
      dir + "/past.yaml", human_yaml("  sequence:\n    - clip: " + walk +
                                     "\n      from_ms: 9500\n  position: [6, 6, 0]\n")));
  e = error_of([&] { runner::Setup st(past); });
  EXPECT_TRUE(has(e, "human.sequence") && has(e, "sequence segment 0")) << e;
}

// The held-out check over a sequence: one training clip anywhere in it makes the run's clip a
// training clip, else one unknown clip makes it unknown. A training clip is made by giving the
// walk a name that the shipped model's training folders hold (the check goes by file name).
TEST(HumanSequence, TheHeldOutCheckCoversEverySegment) {
  const TrainConfig train = load_checkpoint(test::sim_model()).train;
  const std::string walk = test::walk_clip();
  const std::string back =
      test::source_path("assets/mocap/benchmark/dataset-1_walk-back_active_001.bvh.gz");
  ASSERT_EQ(clip_split(train, walk), ClipSplit::kValidation);
  ASSERT_EQ(clip_split(train, back), ClipSplit::kValidation);
  std::set<std::string> val;
  for (const std::string& v : train.val_data) val.insert(fs::path(v).filename().string());
  std::string training_name;
  for (const std::string& entry : train.train_data) {
    // A relative folder is the configuration folder's (held_out.cc looks there too).
    const fs::path t = fs::path(entry).is_absolute()
                           ? fs::path(entry)
                           : (fs::path(test::source_path("configs")) / entry).lexically_normal();
    std::error_code ec;
    if (!fs::is_directory(t, ec)) continue;
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(t)) {
      const std::string n = e.path().filename().string();
      if (n.size() > 7 && n.substr(n.size() - 7) == ".bvh.gz" && !val.count(n)) names.push_back(n);
    }
    std::sort(names.begin(), names.end());
    if (!names.empty()) {
      training_name = names.front();
      break;
    }
  }
  MOTRON_REQUIRE(!training_name.empty(), "a training folder of " << test::sim_model());
  const std::string dir = test::scratch_dir("seq_held_out");
  const std::string trained = dir + "/" + training_name, foreign = dir + "/foreign_walk.bvh.gz";
  fs::copy_file(walk, trained);
  fs::copy_file(walk, foreign);
  ASSERT_EQ(clip_split(train, trained), ClipSplit::kTraining);
  ASSERT_EQ(clip_split(train, foreign), ClipSplit::kUnknown);

  int n = 0;
  auto scenario = [&](const std::vector<std::string>& clips, double duration_ms = 2000) {
    std::string seq = "  sequence:\n";
    for (const std::string& c : clips) seq += "    - clip: " + c + "\n      to_ms: 3000\n";
    return load_scenario(
        test::write_text(dir + "/s" + std::to_string(++n) + ".yaml",
                         human_yaml(seq + "  position: [6, 6, 0]\n", "motron", duration_ms)));
  };
  auto split = [&](const std::vector<std::string>& clips) {
    runner::Setup st(scenario(clips));
    return st.clip_split;
  };
  EXPECT_EQ(split({walk, back}), "validation");
  // The training clip is not the first segment (human.clip): every segment counts.
  EXPECT_EQ(split({walk, trained, back}), "training");
  EXPECT_EQ(split({walk, back, trained}), "training");
  EXPECT_EQ(split({foreign, walk}), "unknown");
  EXPECT_EQ(split({foreign, trained}), "training");  // training outranks unknown
  EXPECT_EQ(split({walk, foreign, back}), "unknown");

  // A run says so in summary.json and results.csv.
  RunOptions o;
  o.out_dir = dir + "/run";
  const RunSummary r = run_scenario(scenario({walk, trained, back}, 200), o);
  EXPECT_TRUE(has(test::read_file(o.out_dir + "/summary.json"), "\"clip_split\": \"training\""));
  EXPECT_EQ(metric(r, "clip_held_out", "forecast"), 0.0);
  EXPECT_TRUE(has(r.results_csv, ",clip_held_out,,forecast,0\n")) << r.results_csv;
  const RunSummary v = run_scenario(scenario({walk, back}, 200), RunOptions{});
  EXPECT_EQ(metric(v, "clip_held_out", "forecast"), 1.0);
  // scenario-check's words.
  EXPECT_TRUE(has(check_scenario(scenario({back, trained})), "WARNING: the clip is one of"));
}

// Documented (docs/scenarios.md, human: "whichever forecaster runs") but not done: a forecaster
// other than motron drops forecaster.checkpoint when the file is read, so such runs record no
// clip_split. Enable when fixed (see the report of the session that wrote this test).
TEST(HumanSequence, TheHeldOutCheckRunsWhicheverForecasterRuns) {
  const Scenario s = load_scenario(test::source_path("scenarios/examples/handover_family.yaml"),
                                   {"forecaster.type=oracle", "duration_ms=200"});
  runner::Setup st(s);
  EXPECT_FALSE(st.clip_split.empty());
}

// ---------------------------------------------------------------------------------------------
// The workcell task

const char* kWorkcell = "scenarios/examples/workcell_family.yaml";

struct WorkcellRun {
  Scenario s;
  RunSummary r;
  std::vector<std::map<std::string, std::string>> trace;
};

WorkcellRun run_workcell(const std::string& name, const std::vector<std::string>& overrides) {
  WorkcellRun w;
  w.s = load_scenario(test::source_path(kWorkcell), overrides);
  RunOptions o;
  o.out_dir = test::scratch_dir("workcell_" + name) + "/run";
  w.r = run_scenario(w.s, o);
  w.trace = read_trace(o.out_dir + "/trace.csv");
  return w;
}

// Station changes in the trace: the task error jumps by most of the 0.7 m between the stations.
int station_changes(const WorkcellRun& w) {
  int n = 0;
  for (size_t k = 1; k < w.trace.size(); ++k)
    n += std::stod(w.trace[k].at("task_error_m")) - std::stod(w.trace[k - 1].at("task_error_m")) >
         0.3;
  return n;
}

TEST(Workcell, WithNobodyNearTheCyclesAreDoneAtFullSpeed) {
  const std::vector<std::string> far = {"forecaster.type=oracle", "human.cross_point=[6, 6]"};
  auto with = [&](std::vector<std::string> o, const std::string& rule) {
    o.push_back("safety.rule=" + rule);
    return o;
  };
  const WorkcellRun free = run_workcell("free", with(far, "none"));
  ASSERT_EQ(free.s.robot.cycles, 4);
  ASSERT_EQ(free.s.robot.stations.size(), 2u);
  ASSERT_TRUE(free.r.success);
  const double cycles = metric(free.r, "cycles_done", "task");
  EXPECT_EQ(cycles, 4.0);
  EXPECT_NEAR(metric(free.r, "cycles_per_min", "task"), 60.0 * 4 / free.r.task_time_s, 1e-9);
  EXPECT_EQ(metric(free.r, "task_time_s", "task"), free.r.task_time_s);
  // Moving 0.7 m and holding 0.3 s at each of 8 stays takes several seconds, less than the run.
  EXPECT_GT(free.r.task_time_s, 8 * 0.3);
  EXPECT_LT(free.r.task_time_s, free.s.duration_s);
  // The run ends at the step that completes the last stay: the tool is at the station then.
  ASSERT_EQ(long(free.trace.size()), free.r.steps);
  EXPECT_LE(std::stod(free.trace.back().at("task_error_m")), free.s.robot.tolerance_m);
  EXPECT_NEAR(std::stod(free.trace.back().at("time_ms")), free.r.task_time_s * 1000, 1e-6);
  // 8 stays: 7 moves from one station to the other in between.
  EXPECT_EQ(station_changes(free), 7);
  EXPECT_EQ(metric(free.r, "robot_caused_contacts", "body"), 0);

  // The forecast rule with the true future: the same cycles; nothing is in the way, so the only
  // delay is waiting for the first observation (safety.reaction_ms, 80 ms = 2 steps).
  const WorkcellRun oracle = run_workcell("oracle_far", with(far, "forecast"));
  ASSERT_TRUE(oracle.r.success);
  EXPECT_EQ(metric(oracle.r, "cycles_done", "task"), 4.0);
  EXPECT_GE(oracle.r.task_time_s, free.r.task_time_s - 1e-9);
  EXPECT_LE(oracle.r.task_time_s, free.r.task_time_s + oracle.s.safety.reaction_s + 1e-9);
  EXPECT_NEAR(metric(oracle.r, "cycles_per_min", "task"), 60.0 * 4 / oracle.r.task_time_s, 1e-9);
  EXPECT_EQ(metric(oracle.r, "protective_stops", "robot"), 0);
  const size_t waiting = size_t(std::lround(oracle.s.safety.reaction_s * oracle.s.control_rate));
  ASSERT_GT(oracle.trace.size(), waiting);
  for (size_t k = 0; k < oracle.trace.size(); ++k) {
    const auto& row = oracle.trace[k];
    if (k < waiting) {
      EXPECT_EQ(row.at("basis"), "nothing-seen") << k;
    } else {
      EXPECT_EQ(row.at("speed_scale"), "1") << k;
      EXPECT_EQ(row.at("stop"), "0") << k;
    }
  }
}

TEST(Workcell, APersonReachingOverTheStationsCostsCyclesNotContacts) {
  // As committed: the person reaches into the shared area above the stations at 6 s.
  const WorkcellRun far =
      run_workcell("far", {"forecaster.type=oracle", "human.cross_point=[6, 6]"});
  const WorkcellRun near = run_workcell("near", {"forecaster.type=oracle"});
  const WorkcellRun none =
      run_workcell("near_none", {"forecaster.type=oracle", "safety.rule=none"});
  ASSERT_EQ(near.s.safety.rule, SafetyRule::kForecast);
  // The conflict is real: without a safety layer the arm comes within the separation and
  // strikes the held-out hand (the stations are raised to the hand's height for this).
  EXPECT_GT(metric(none.r, "time_below_separation_s", "body"), 0);
  EXPECT_LT(metric(none.r, "min_distance_m", "body"), near.s.safety.separation_m);
  EXPECT_GT(metric(none.r, "robot_caused_contacts", "body"), 0);
  EXPECT_TRUE(none.r.success);  // it finishes regardless: the task alone does not stop it
  // The oracle keeps it, at the price of productivity.
  ASSERT_TRUE(near.r.success);
  EXPECT_EQ(metric(near.r, "cycles_done", "task"), 4.0);
  EXPECT_EQ(metric(near.r, "robot_caused_contacts", "body"), 0);
  EXPECT_EQ(metric(near.r, "time_below_separation_s", "body"), 0);
  EXPECT_GE(metric(near.r, "min_distance_m", "body"), near.s.safety.separation_m);
  const double cpm_near = metric(near.r, "cycles_per_min", "task");
  const double cpm_far = metric(far.r, "cycles_per_min", "task");
  EXPECT_LT(cpm_near, cpm_far - 1.0) << cpm_near << " vs " << cpm_far;
  EXPECT_NEAR(cpm_near, 60.0 * 4 / near.r.task_time_s, 1e-9);

  // With the "angry" guide, whose hand stays over the stations, 0.8 m from the base, the person
  // keeps the arm from finishing within the run: cycles per minute count the cycles done over
  // the whole run.
  const WorkcellRun closer = run_workcell(
      "closer", {"forecaster.type=oracle", "human.cross_point=[0.8, -0.25]",
                 "human.sequence.1.clip=../../assets/mocap/benchmark/dataset-1_guide_angry_001.bvh.gz"});
  EXPECT_FALSE(closer.r.success);
  const double done = metric(closer.r, "cycles_done", "task");
  EXPECT_LT(done, 4.0);
  EXPECT_GE(done, 1.0);
  EXPECT_NEAR(metric(closer.r, "cycles_per_min", "task"), 60.0 * done / closer.r.simulated_s, 1e-9);
  EXPECT_NEAR(closer.r.simulated_s, closer.s.duration_s, 1e-9);
  EXPECT_EQ(metric(closer.r, "robot_caused_contacts", "body"), 0);
  EXPECT_TRUE(std::isnan(metric(closer.r, "task_time_s", "task")));
}

TEST(Workcell, FileErrorsNameTheField) {
  const std::string dir = test::scratch_dir("workcell_errors");
  int n = 0;
  auto load = [&](const std::string& robot) {
    return load_scenario(
        test::write_text(dir + "/w" + std::to_string(++n) + ".yaml", workcell_yaml(robot)));
  };
  auto error = [&](const std::string& robot) { return error_of([&] { load(robot); }); };
  // A valid one: stations in metres, cycles, the arm's tolerance and hold.
  const Scenario ok = load(
      "  stations: [[0.5, -0.35, 0.95], [0.5, 0.35, 0.95], [0.6, 0, 1.1]]\n  cycles: 2\n"
      "  tolerance_m: 0.04\n  hold_ms: 250\n");
  EXPECT_EQ(ok.robot.task, Task::kWorkcell);
  ASSERT_EQ(ok.robot.stations.size(), 3u);
  EXPECT_EQ(ok.robot.stations[1], Vec3d(0.5, 0.35, 0.95));
  EXPECT_EQ(ok.robot.stations[2], Vec3d(0.6, 0, 1.1));
  EXPECT_EQ(ok.robot.cycles, 2);
  EXPECT_DOUBLE_EQ(ok.robot.hold_s, 0.25);
  EXPECT_DOUBLE_EQ(ok.robot.tolerance_m, 0.04);
  EXPECT_TRUE(has(ok.robot.model, "ur5e.xml"));
  EXPECT_EQ(load("  stations: [[0.5, -0.35, 0.95], [0.5, 0.35, 0.95]]\n").robot.cycles, 3);

  std::string e = error("  cycles: 2\n");
  EXPECT_TRUE(has(e, "robot.stations is required")) << e;
  e = error("  stations: [[0.5, -0.35, 0.95]]\n");
  EXPECT_TRUE(has(e, "robot.stations") && has(e, "at least two stations")) << e;
  e = error("  stations: []\n");
  EXPECT_TRUE(has(e, "robot.stations") && has(e, "at least two stations")) << e;
  e = error("  stations: [[0.5, -0.35], [0.5, 0.35, 0.95]]\n");
  EXPECT_TRUE(has(e, "robot.stations") && has(e, "entry 0 must be a list of 3 numbers")) << e;
  e = error("  stations: [[0.5, -0.35, 0.95], [0.5, 0.35, 0.95, 1]]\n");
  EXPECT_TRUE(has(e, "robot.stations") && has(e, "entry 1 must be a list of 3 numbers")) << e;
  e = error("  stations: [[0.5, -0.35, 0.95], [0.5, x, 0.95]]\n");
  EXPECT_TRUE(has(e, "robot.stations") && has(e, "entry 1 must be a list of numbers")) << e;
  e = error("  stations: [0.5, -0.35, 0.95]\n");
  EXPECT_TRUE(has(e, "robot.stations") && has(e, "entry 0")) << e;
  e = error("  stations: [[0.5, -0.35, 0.95], [0.5, 0.35, 0.95]]\n  cycles: 0\n");
  EXPECT_TRUE(has(e, "robot.cycles") && has(e, "[1, 100000], not 0")) << e;
  e = error("  stations: [[0.5, -0.35, 0.95], [0.5, 0.35, 0.95]]\n  lead_ms: 100\n");
  EXPECT_TRUE(has(e, "robot.lead_ms is not a known field")) << e;
  // stations belong to the workcell only.
  const std::string hand =
      test::write_text(dir + "/handover.yaml",
                       "name: h\nduration_ms: 1000\nhuman:\n  clip: " + test::walk_clip() +
                           "\nrobot:\n  task: handover\n  stations: [[0.5, 0, 1], [0.5, 0.3, 1]]\n"
                           "forecaster:\n  type: zero-velocity\n");
  e = error_of([&] { load_scenario(hand); });
  EXPECT_TRUE(has(e, "robot.stations is not a known field")) << e;
  // --set on the committed family.
  e = error_of([&] { load_scenario(test::source_path(kWorkcell), {"robot.cycles=0"}); });
  EXPECT_TRUE(has(e, "robot.cycles")) << e;
}

// ---------------------------------------------------------------------------------------------
// The forecast rule's retreat

// A person who comes up at an angle to the handover arm walks into its separation while a third
// of the joints drop out: the arm retracts (candidate "retreat") instead of stopping, the person
// ends no closer for it, and the handover is still done without a robot-caused contact.
TEST(Retreat, APersonInsideTheSeparationIsMetByTheRetraction) {
  const Scenario s = load_scenario(test::source_path("scenarios/examples/handover_family.yaml"),
                                   {"forecaster.type=oracle", "occlusion.0.rate=0.3",
                                    "human.cross_point=[0.953, -0.55]", "human.yaw_deg=-120"});
  RunOptions o;
  o.out_dir = test::scratch_dir("retreat") + "/run";
  const RunSummary r = run_scenario(s, o);
  const auto trace = read_trace(o.out_dir + "/trace.csv");
  ASSERT_EQ(long(trace.size()), r.steps);
  int retreats = 0, present = 0;
  for (size_t k = 0; k < trace.size(); ++k) {
    const auto& row = trace[k];
    if (row.at("candidate") != "retreat") continue;
    ++retreats;
    present += row.at("basis") == "present";
    // Moving (the evasive motion at full scale), not a protective stop, within the stop risk.
    EXPECT_EQ(row.at("stop"), "0") << k;
    EXPECT_GT(std::stod(row.at("speed_scale")), 0) << k;
    EXPECT_LE(std::stod(row.at("risk")), s.safety.stop_risk) << k;
    // Never closer than now (the rule's 1 cm of slack), with the true future.
    ASSERT_LT(k + 1, trace.size());
    EXPECT_GE(std::stod(trace[k + 1].at("distance_m")), std::stod(row.at("distance_m")) - 0.01)
        << k;
  }
  EXPECT_GE(retreats, 1);
  EXPECT_GE(present, 1);  // someone inside the separation, the retreat's first case
  EXPECT_TRUE(r.success);
  EXPECT_EQ(metric(r, "task_success", "task"), 1);
  EXPECT_EQ(metric(r, "robot_caused_contacts", "body"), 0);
  EXPECT_EQ(metric(r, "robot_caused_contact_speed_max", "body"), 0);
  // The other rule's rows never name a candidate: the column is the forecast rule's.
  const Scenario iso =
      load_scenario(test::source_path("scenarios/examples/handover_family.yaml"),
                    {"forecaster.type=oracle", "safety.rule=iso", "occlusion.0.rate=0.3",
                     "human.cross_point=[0.953, -0.55]", "human.yaw_deg=-120", "duration_ms=1000"});
  RunOptions oi;
  oi.out_dir = test::scratch_dir("retreat_iso") + "/run";
  run_scenario(iso, oi);
  for (const auto& row : read_trace(oi.out_dir + "/trace.csv")) EXPECT_EQ(row.at("candidate"), "");
}

}  // namespace
}  // namespace motron::scenarios
