// Scenario files: every field is checked, and every error names the file, the line and the
// field; --set overrides apply and are named when wrong.
#include <gtest/gtest.h>

#include "motron/error.h"
#include "motron/scenarios/runner/forecaster_setup.h"
#include "motron/scenarios/scenario/scenario_yaml.h"
#include "motron/sim/mocap_import.h"
#include "scenario_test_util.h"

namespace motron::scenarios {
namespace {

std::string error_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
  const std::string dir = test::scratch_dir("scenario_file");
  const std::string path = test::write_text(dir + "/s.yaml", text);
  try {
    load_scenario(path, overrides);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

const std::string kGood = test::crossing_yaml(test::walk_clip(), "");

TEST(ScenarioFile, ReadsTheCommittedExamples) {
  for (const char* name : {"handover_walk.yaml", "crossing_walk.yaml"}) {
    const Scenario s = load_scenario(test::source_path(std::string("scenarios/examples/") + name));
    EXPECT_GT(s.duration_s, 1.0);
    EXPECT_EQ(s.forecaster.kind, ForecasterKind::kMotron);
    EXPECT_EQ(s.control_rate, 25);
  }
  const Scenario h = load_scenario(test::source_path("scenarios/examples/handover_walk.yaml"));
  EXPECT_EQ(h.robot.task, Task::kHandover);
  EXPECT_NEAR(h.robot.lead_s, 0.4, 1e-12);    // lead_ms: 400
  EXPECT_NEAR(h.human.yaw, M_PI / 2, 1e-12);  // yaw_deg: 90
  EXPECT_NEAR(h.robot.base_yaw, -M_PI / 2, 1e-12);
}

TEST(ScenarioFile, DefaultsAndUnits) {
  const std::string dir = test::scratch_dir("scenario_defaults");
  const Scenario s = load_scenario(test::write_text(dir + "/s.yaml", kGood));
  EXPECT_EQ(s.safety.rule, SafetyRule::kForecast);
  EXPECT_EQ(s.safety.samples, 32);
  EXPECT_DOUBLE_EQ(s.safety.separation_m, 0.3);
  EXPECT_DOUBLE_EQ(s.safety.stop_risk, 0.2);
  EXPECT_DOUBLE_EQ(s.safety.human_speed, 1.6);
  EXPECT_EQ(s.forecast_every, 1);
  EXPECT_DOUBLE_EQ(s.duration_s, 3.0);
  EXPECT_FALSE(s.render.enabled);
  EXPECT_EQ(s.forecaster.occluded_input, OccludedInput::kIdentity);
}

// forecaster.occluded_input reaches Motron's adapter; the baselines keep holding the last value.
TEST(ScenarioFile, OccludedInputReachesTheForecaster) {
  const std::string dir = test::scratch_dir("scenario_occluded_input");
  const std::string path =
      test::write_text(dir + "/s.yaml", test::crossing_yaml(test::walk_clip(), "", "motron"));
  const Clip clip = sim::import_clip(test::walk_clip());
  const Scenario identity = load_scenario(path);
  EXPECT_EQ(make_scenario_forecaster(identity, clip, nullptr).forecaster->occluded_input(),
            OccludedInput::kIdentity);
  const Scenario seen = load_scenario(path, {"forecaster.occluded_input=last-seen"});
  EXPECT_EQ(seen.forecaster.occluded_input, OccludedInput::kHoldLastVisible);
  const ScenarioForecaster fc = make_scenario_forecaster(seen, clip, nullptr);
  EXPECT_EQ(fc.forecaster->occluded_input(), OccludedInput::kHoldLastVisible);
  EXPECT_EQ(fc.occluded, OccludedInput::kHoldLastVisible);
  const Scenario zv = load_scenario(path, {"forecaster.type=zero-velocity"});
  EXPECT_EQ(make_scenario_forecaster(zv, clip, nullptr).occluded, OccludedInput::kHoldLastVisible);
  const std::string e = error_of(kGood, {"forecaster.occluded_input=zero"});
  EXPECT_NE(e.find("forecaster.occluded_input must be one of"), std::string::npos) << e;
}

TEST(ScenarioFile, OverridesApplyAndAreNamedWhenWrong) {
  const std::string dir = test::scratch_dir("scenario_set");
  const std::string path = test::write_text(dir + "/s.yaml", kGood);
  const Scenario s = load_scenario(
      path, {"safety.rule=iso", "safety.samples=64", "seed=7", "robot.start=[0, -2]"});
  EXPECT_EQ(s.safety.rule, SafetyRule::kIso);
  EXPECT_EQ(s.safety.samples, 64);
  EXPECT_EQ(s.seed, 7u);
  EXPECT_DOUBLE_EQ(s.robot.start.y(), -2);
  const std::string e = error_of(kGood, {"safety.samples=-3"});
  EXPECT_NE(e.find("--set safety.samples"), std::string::npos) << e;
  EXPECT_NE(error_of(kGood, {"nonsense"}).find("FIELD=VALUE"), std::string::npos);
  // A field below a scalar threw YAML::BadSubscript (found by fuzz/fuzz_study_yaml).
  EXPECT_NE(error_of(kGood, {"duration_ms.rule=iso"})
                .find("--set duration_ms.rule=iso: rule is not inside a mapping"),
            std::string::npos)
      << error_of(kGood, {"duration_ms.rule=iso"});
  EXPECT_NE(error_of(kGood, {"safety.bogus=1"}).find("safety.bogus is not a known field"),
            std::string::npos);
}

TEST(ScenarioFile, ErrorsNameFileLineAndField) {
  struct Case {
    std::string text, expect;
  };
  const std::vector<Case> cases = {
      {kGood + "colour: red\n", "s.yaml:14: colour is not a known field"},
      {kGood + "safety:\n  samples: many\n", "s.yaml:15: safety.samples must be an integer"},
      {kGood + "safety:\n  stop_risk: 2\n", "s.yaml:15: safety.stop_risk must be in [0, 1]"},
      {kGood + "safety:\n  seperation_m: 0.3\n",
       "s.yaml:15: safety.seperation_m is not a known field"},
      {kGood + "occlusion:\n  - type: random_dropout\n    rate: 1.5\n",
       "s.yaml:16: occlusion.0.rate must be in [0, 0.99]"},
      {kGood + "occlusion:\n  - type: x-ray\n", "s.yaml:15: occlusion.0.type must be one of"},
      {kGood + "occlusion:\n  - type: limbs\n    windows:\n      - group: tail\n",
       "occlusion.0.windows.0.group must be one of"},
      {test::crossing_yaml("/nonexistent/clip.bvh", ""),
       "human.clip names a file that does not exist"},
      {test::crossing_yaml(test::walk_clip(), "", "motron").substr(0, 0) +
           "duration_ms: 1000\nhuman:\n  clip: " + test::walk_clip() +
           "\nrobot:\n  task: crossing\nforecaster:\n  type: motron\n",
       "forecaster.checkpoint is required"},
      // A name the system cannot look up (ENAMETOOLONG) threw std::filesystem_error (found
      // while writing fuzz/fuzz_scenario_yaml, docs/FUZZING.md).
      {test::crossing_yaml(std::string(300, 'a') + ".bvh", ""),
       "human.clip names a file that cannot be looked up (File name too long)"},
      {"duration_ms: 1000\n", "human is required"},
      {kGood + "control_rate_hz: 30\n", "timestep_ms must divide the control period"},
      {"duration_ms: [1\n", "s.yaml:2: YAML"},
      {kGood + "human:\n  clip: x\n", "s.yaml:14: human is given twice"},
  };
  for (const Case& c : cases) {
    const std::string e = error_of(c.text);
    EXPECT_NE(e.find(c.expect), std::string::npos)
        << "expected '" << c.expect << "' in '" << e << "'";
  }
}

// read_obstacles (scenario_yaml.h), shared with the augmentation spec: an unnamed obstacle of a
// scenario is "obstacle" + its index (docs/scenarios.md), a named one keeps its name.
TEST(ScenarioFile, UnnamedObstaclesAreNumberedFromObstacle) {
  const std::string dir = test::scratch_dir("scenario_obstacle_names");
  const Scenario s = load_scenario(test::write_text(
      dir + "/s.yaml", kGood + "obstacles:\n  - {position: [4, 4], size: [0.2, 0.2, 1]}\n"
                               "  - {name: pillar, position: [5, 5], size: [0.2, 0.2, 1]}\n"
                               "  - {shape: sphere, position: [6, 6, 1], size: [0.3, 0, 0]}\n"));
  ASSERT_EQ(s.obstacles.size(), 3u);
  EXPECT_EQ(s.obstacles[0].name, "obstacle0");
  EXPECT_EQ(s.obstacles[1].name, "pillar");
  EXPECT_EQ(s.obstacles[2].name, "obstacle2");
  EXPECT_EQ(s.obstacles[2].shape, "sphere");
}

}  // namespace
}  // namespace motron::scenarios
