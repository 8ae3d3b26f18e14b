// Closed-loop runs: reproducibility, the oracle's zero error, the safety layer's stop and
// no-stop cases under both rules, line of sight through the scene, and the recorded masks.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "motron/error.h"
#include "motron/scenarios/runner/runner.h"
#include "motron/scenarios/scenario/scenario_yaml.h"
#include "scenario_test_util.h"

namespace motron::scenarios {
namespace {

Scenario scenario(const std::string& name, const std::string& text,
                  const std::vector<std::string>& overrides = {}) {
  const std::string dir = test::scratch_dir("scenario_run_" + name);
  return load_scenario(test::write_text(dir + "/s.yaml", text), overrides);
}

double metric(const RunSummary& r, const std::string& m, int h, const std::string& g) {
  return r.metrics.value(m, h, g);
}

// The cells of each line of a CSV file without quoted cells (the run outputs have none).
std::vector<std::vector<std::string>> csv_rows(const std::string& path) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(test::read_file(path));
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::istringstream l(line);
    for (std::string cell; std::getline(l, cell, ',');) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    rows.push_back(cells);
  }
  return rows;
}

TEST(ScenarioRun, SameSeedGivesByteIdenticalResults) {
  const std::string occ =
      "occlusion:\n  - type: random_dropout\n    rate: 0.3\n    max_ms: 600\n"
      "  - type: rotation_noise\n    sigma_deg: 3\n  - type: dropped_frames\n    rate: 0.1\n";
  const Scenario s = scenario("repro", test::crossing_yaml(test::walk_clip(), occ, "motron", 2800));
  const std::string dir = test::scratch_dir("scenario_repro_out");
  RunOptions o;
  o.out_dir = dir + "/a";
  const RunSummary a = run_scenario(s, o);
  o.out_dir = dir + "/b";
  const RunSummary b = run_scenario(s, o);
  EXPECT_EQ(a.results_csv, b.results_csv);
  EXPECT_EQ(test::read_file(dir + "/a/results.csv"), test::read_file(dir + "/b/results.csv"));
  EXPECT_EQ(test::read_file(dir + "/a/masks.csv"), test::read_file(dir + "/b/masks.csv"));
  EXPECT_EQ(test::read_file(dir + "/a/trace.csv"), test::read_file(dir + "/b/trace.csv"));
  Scenario s2 = s;
  s2.seed = 2;
  o.out_dir = "";
  EXPECT_NE(run_scenario(s2, o).results_csv, a.results_csv);
  // The masks really are degraded: about 30 % dropout plus 10 % dropped frames.
  const double visible = metric(a, "visible_fraction", -1, "observation");
  EXPECT_GT(visible, 0.5);
  EXPECT_LT(visible, 0.9);
  EXPECT_GT(metric(a, "forecast_queries", -1, "forecast"), 60);
}

TEST(ScenarioRun, OracleForecastHasZeroError) {
  const Scenario s = scenario("oracle", test::crossing_yaml(test::walk_clip(), "", "oracle", 4000));
  const RunSummary r = run_scenario(s, RunOptions{});
  int scored = 0;
  for (const MetricAccumulator::Row& row : r.metrics.rows()) {
    if (row.metric == "mae_l2" || row.metric == "mpjpe_mm" ||
        row.metric == "root_position_error_m" || row.metric == "joint_angle_error_rad") {
      EXPECT_LT(std::fabs(row.value), 1e-6) << row.metric << " at " << row.horizon_ms;
      ++scored;
    }
  }
  EXPECT_GE(scored, 8 * 4);  // every horizon of every error metric was scored
  // A baseline on the same run is not perfect, so the scoring can tell.
  const Scenario z =
      scenario("zero", test::crossing_yaml(test::walk_clip(), "", "zero-velocity", 4000));
  EXPECT_GT(metric(run_scenario(z, RunOptions{}), "mpjpe_mm", 400, "all"), 20);
}

TEST(ScenarioRun, HumanStandingInThePathStopsTheRobot) {
  const std::string dir = test::scratch_dir("scenario_standing");
  const std::string clip = test::standing_clip(dir, 8);
  for (const char* rule : {"forecast", "iso"}) {
    // The person stands at (1.5, 0), on the base's straight path from y = -3 to y = 3.
    std::string text = test::crossing_yaml(clip, std::string("safety:\n  rule: ") + rule + "\n",
                                           "zero-velocity", 7000);
    const Scenario s =
        scenario(std::string("standing_") + rule, text, {"human.position=[1.5, 0, 0]"});
    const RunSummary r = run_scenario(s, RunOptions{});
    EXPECT_FALSE(r.success) << rule;
    // The forecast rule makes a protective stop; the ISO rule's allowed speed falls to zero as
    // the separation shrinks to S_p(0), so it creeps to a halt without one.
    if (std::string(rule) == "forecast") {
      EXPECT_GE(metric(r, "protective_stops", -1, "robot"), 1);
      EXPECT_GT(metric(r, "protective_stop_s", -1, "robot"), 3.0);
    }
    EXPECT_LT(metric(r, "mean_speed_scale", -1, "robot"), 0.6) << rule;
    EXPECT_GT(metric(r, "task_error_m", -1, "all"), 2.0) << rule;  // never got past the person
    // It stopped before touching the person.
    EXPECT_GT(metric(r, "min_distance_m", -1, "body"), 0.05) << rule;
    EXPECT_EQ(metric(r, "contact_steps", -1, "body"), 0) << rule;
  }
}

TEST(ScenarioRun, HumanFarAwayDoesNotSlowTheRobot) {
  const std::string dir = test::scratch_dir("scenario_far");
  const std::string clip = test::standing_clip(dir, 8);
  auto run = [&](const char* rule) {
    const Scenario s =
        scenario(std::string("far_") + rule,
                 test::crossing_yaml(clip, std::string("safety:\n  rule: ") + rule + "\n",
                                     "zero-velocity", 8000),
                 {"human.position=[12, 12, 0]"});
    return run_scenario(s, RunOptions{});
  };
  const RunSummary free = run("none");
  ASSERT_TRUE(free.success);
  // 6 m at 1 m/s less the goal tolerance, 0.2 s lost to the 2.5 m/s^2 ramp, the slow-down
  // near the goal and the servo's lag.
  EXPECT_NEAR(free.task_time_s, 6.4, 0.2);
  for (const char* rule : {"forecast", "iso"}) {
    const RunSummary r = run(rule);
    EXPECT_TRUE(r.success) << rule;
    EXPECT_EQ(metric(r, "protective_stops", -1, "robot"), 0) << rule;
    // The first T_r (2 control periods) brings no observation, so the robot waits for it;
    // after that nothing slows it down.
    const double steps = std::round(r.task_time_s * 25) + 1;
    EXPECT_NEAR(metric(r, "mean_speed_scale", -1, "robot"), (steps - 2) / steps, 1e-9) << rule;
    EXPECT_NEAR(r.task_time_s, free.task_time_s + 0.08, 1e-9) << rule;
  }
}

TEST(ScenarioRun, AnObstacleBetweenSensorAndHumanHidesEveryJoint) {
  const std::string dir = test::scratch_dir("scenario_los");
  const std::string clip = test::standing_clip(dir, 3);
  const std::string sensor =
      "occlusion:\n  - type: line_of_sight\n    position: [0, -6, 1.2]\n    look_at: [0, 0, 1]\n";
  const std::string wall =
      "obstacles:\n  - name: wall\n    position: [0, -3, 1]\n    size: [2, 0.05, 1]\n";
  auto run = [&](const std::string& extra, const std::string& name) {
    const Scenario s =
        scenario(name, test::crossing_yaml(clip, sensor + extra, "zero-velocity", 2200),
                 {"human.position=[0, 0, 0]", "robot.start=[5, -3]", "robot.goal=[5, 3]"});
    return metric(run_scenario(s, RunOptions{}), "visible_fraction", -1, "observation");
  };
  EXPECT_DOUBLE_EQ(run("", "los_clear"), 1.0);
  EXPECT_DOUBLE_EQ(run(wall, "los_wall"), 0.0);
}

TEST(ScenarioRun, WritesEveryOutputAndNothingOnBadInput) {
  const std::string dir = test::scratch_dir("scenario_outputs");
  const Scenario s =
      scenario("outputs", test::crossing_yaml(test::walk_clip(), "", "zero-velocity", 2200));
  RunOptions o;
  o.out_dir = dir + "/run";
  run_scenario(s, o);
  for (const char* f : {"results.csv", "summary.json", "masks.csv", "trace.csv", "timings.csv"})
    EXPECT_TRUE(std::filesystem::exists(dir + "/run/" + f)) << f;
  const std::string results = test::read_file(dir + "/run/results.csv");
  EXPECT_EQ(results.rfind("run,metric,horizon_ms,joint_group,value\n", 0), 0u);
  // 2.2 s at the 25 Hz control rate: steps at 0, 40, ..., 2160 ms.
  const int steps = 55;
  const std::vector<std::vector<std::string>> masks = csv_rows(dir + "/run/masks.csv");
  ASSERT_EQ(masks.size(), size_t(1 + steps));
  EXPECT_EQ(masks[0], (std::vector<std::string>{"step", "time_ms", "dropped", "mask"}));
  const std::vector<std::vector<std::string>> trace = csv_rows(dir + "/run/trace.csv");
  ASSERT_EQ(trace.size(), size_t(1 + steps));
  EXPECT_EQ(trace[0][0] + "," + trace[0][1] + "," + trace[0][2], "step,time_ms,speed_scale");
  for (int i = 1; i <= steps; ++i) {
    // No occlusion model: every frame arrives with all 21 joints seen.
    EXPECT_EQ(masks[size_t(i)],
              (std::vector<std::string>{std::to_string(i - 1), std::to_string(40 * (i - 1)), "0",
                                        std::string(21, '1')}));
    ASSERT_EQ(trace[size_t(i)].size(), trace[0].size()) << "trace row " << i;
    EXPECT_EQ(trace[size_t(i)][0], std::to_string(i - 1));
    EXPECT_EQ(trace[size_t(i)][1], std::to_string(40 * (i - 1)));
    const double scale = std::stod(trace[size_t(i)][2]);
    EXPECT_GE(scale, 0.0);
    EXPECT_LE(scale, 1.0);
  }
  // timings.csv: each stage's milliseconds per call is its seconds over its calls, the whole
  // step ran 55 times, and the real-time factor is 2.2 s simulated over the total.
  std::map<std::string, std::vector<std::string>> stage;
  for (const auto& row : csv_rows(dir + "/run/timings.csv")) stage[row[0]] = row;
  ASSERT_EQ(stage["stage"], (std::vector<std::string>{"stage", "seconds", "calls", "ms_per_call"}));
  for (const char* st : {"physics", "replay", "safety", "occlusion", "total"}) {
    ASSERT_EQ(stage[st].size(), 4u) << st;
    EXPECT_EQ(stage[st][2], std::to_string(steps)) << st;
    const double sec = std::stod(stage[st][1]), ms = std::stod(stage[st][3]);
    EXPECT_NEAR(ms, 1000 * sec / steps, 1e-6 * ms + 1e-9) << st;
  }
  ASSERT_GE(stage["real_time_factor"].size(), 2u);
  EXPECT_NEAR(std::stod(stage["real_time_factor"][1]), 2.2 / std::stod(stage["total"][1]),
              1e-6 * std::stod(stage["real_time_factor"][1]));
  // summary.json: the run's identity, its step count, and every row of results.csv.
  const std::string summary = test::read_file(dir + "/run/summary.json");
  for (const char* field : {"\"run\": \"test_crossing\"", "\"task\": \"crossing\"",
                            "\"forecaster\": \"zero-velocity\"", "\"seed\": 1,", "\"steps\": 55,"})
    EXPECT_NE(summary.find(field), std::string::npos) << field << "\n" << summary;
  const std::vector<std::vector<std::string>> rows = csv_rows(dir + "/run/results.csv");
  ASSERT_GT(rows.size(), 10u);
  for (size_t i = 1; i < rows.size(); ++i) {
    const auto& r = rows[i];
    ASSERT_EQ(r.size(), 5u) << i;
    EXPECT_EQ(r[0], "test_crossing");
    // (JSON has no NaN: summary.json writes null.)
    const std::string entry =
        "{\"metric\": \"" + r[1] + "\", \"horizon_ms\": " + (r[2].empty() ? "null" : r[2]) +
        ", \"joint_group\": \"" + r[3] + "\", \"value\": " + (r[4] == "nan" ? "null" : r[4]) + ",";
    EXPECT_NE(summary.find(entry), std::string::npos) << entry;
  }
  // A checkpoint of another skeleton fails at setup: no output folder at all.
  Scenario bad = s;
  bad.forecaster.kind = ForecasterKind::kMotron;
  bad.forecaster.checkpoint = test::source_path("models/motron_h36m.ckpt");
  o.out_dir = dir + "/bad";
  try {
    run_scenario(bad, o);
    ADD_FAILURE() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("forecaster.checkpoint"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(dir + "/bad"));
}

}  // namespace
}  // namespace motron::scenarios
