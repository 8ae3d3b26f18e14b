// ScenarioSession (session.h), the step-wise run behind the Python module's Scenario: stepped
// with the safety layer's decisions it writes run_scenario's files byte for byte; a replaced
// speed scale moves the robot accordingly; the run ends as run_scenario's does.
#include <gtest/gtest.h>

#include <cmath>

#include "motron/error.h"
#include "motron/scenarios/runner/runner.h"
#include "motron/scenarios/scenario/scenario_yaml.h"
#include "motron/scenarios/runner/session.h"
#include "scenario_test_util.h"

namespace motron::scenarios {
namespace {

Scenario scenario(const std::string& name, const std::string& text) {
  const std::string dir = test::scratch_dir("scenario_session_" + name);
  return load_scenario(test::write_text(dir + "/s.yaml", text));
}

TEST(ScenarioSession, LayerDecisionsReproduceRunScenario) {
  const std::string occ =
      "occlusion:\n  - type: random_dropout\n    rate: 0.3\n    max_ms: 600\n"
      "  - type: dropped_frames\n    rate: 0.1\n";
  const Scenario s = scenario("repro", test::crossing_yaml(test::walk_clip(), occ, "motron", 2000));
  const std::string dir = test::scratch_dir("scenario_session_repro_out");
  RunOptions o;
  o.out_dir = dir + "/run";
  const RunSummary ref = run_scenario(s, o);
  o.out_dir = dir + "/session";
  ScenarioSession session(s, o);
  EXPECT_EQ(session.max_steps(), 50);
  long k = 0;
  while (!session.finished()) {
    EXPECT_EQ(session.step_index(), k);
    EXPECT_DOUBLE_EQ(session.time_s(), k * session.control_period_s());
    session.step(nullptr);
    ++k;
  }
  EXPECT_EQ(k, 50);
  EXPECT_EQ(session.summary().results_csv, ref.results_csv);
  for (const char* f : {"results.csv", "masks.csv", "trace.csv"})
    EXPECT_EQ(test::read_file(dir + "/session/" + f), test::read_file(dir + "/run/" + f)) << f;
  EXPECT_THROW(session.step(nullptr), Error);
}

TEST(ScenarioSession, ReplacedScaleMovesTheRobot) {
  const Scenario s =
      scenario("scale", test::crossing_yaml(test::walk_clip(), "", "zero-velocity", 1000));
  std::vector<double> q0, v0, q1, v1;
  for (double scale : {0.0, 1.0}) {
    ScenarioSession session(s, RunOptions{});
    session.robot_state(&q0, &v0);
    ASSERT_FALSE(q0.empty());
    EXPECT_EQ(q0.size(), v0.size());
    EXPECT_THROW(session.summary(), Error);  // made at the end
    while (!session.finished()) session.step(&scale);
    session.robot_state(&q1, &v1);
    const double moved = std::hypot(q1[0] - q0[0], q1[1] - q0[1]);
    if (scale == 0)
      EXPECT_LT(moved, 1e-6);
    else
      EXPECT_GT(moved, 0.3);
    EXPECT_FALSE(session.success());
  }
}

TEST(ScenarioSession, EndsOnSuccessLikeRunScenario) {
  const Scenario s =
      scenario("success", test::crossing_yaml(test::walk_clip(), "", "zero-velocity", 12000));
  const RunSummary ref = run_scenario(s, RunOptions{});
  ASSERT_TRUE(ref.success);
  ScenarioSession session(s, RunOptions{});
  while (!session.finished()) {
    EXPECT_EQ(session.observation().joints(), session.skeleton().num_joints());
    EXPECT_GE(session.task_error_m(), 0);
    session.step(nullptr);
  }
  EXPECT_TRUE(session.success());
  EXPECT_EQ(session.summary().steps, ref.steps);
  EXPECT_DOUBLE_EQ(session.summary().task_time_s, ref.task_time_s);
  EXPECT_EQ(session.summary().results_csv, ref.results_csv);
}

}  // namespace
}  // namespace motron::scenarios
