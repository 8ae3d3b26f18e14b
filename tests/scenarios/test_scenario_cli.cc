// motron-sim run / scenario-check as a user meets them: the committed examples check, a run
// writes its outputs, and each kind of bad input is a clear error with exit code 2 and nothing
// written.
#include <gtest/gtest.h>

#include <filesystem>

#include "scenario_test_util.h"

namespace motron::test {
namespace {

TEST(ScenarioCli, CommittedExamplesCheck) {
  MOTRON_REQUIRE_CLI();
  for (const char* name : {"handover_walk.yaml", "crossing_walk.yaml"}) {
    const CliRun r =
        run_cli("scenario-check " + source_path(std::string("scenarios/examples/") + name));
    EXPECT_EQ(r.status, 0) << r.out;
    EXPECT_NE(r.out.find(": ok ("), std::string::npos) << r.out;
  }
}

TEST(ScenarioCli, RunWritesOutputsAndSetOverrides) {
  MOTRON_REQUIRE_CLI();
  const std::string dir = scratch_dir("scenario_cli_run");
  const CliRun r =
      run_cli("run " + source_path("scenarios/examples/crossing_walk.yaml") + " --out " + dir +
              "/out --set duration_ms=2400 --set forecaster.type=zero-velocity");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("60 steps"), std::string::npos) << r.out;  // 2.4 s at 25 Hz
  const std::string csv = read_file(dir + "/out/results.csv");
  EXPECT_NE(csv.find("crossing_walk,simulated_s,,task,2.4\n"), std::string::npos) << csv;
}

struct BadCase {
  std::string name, set, expect;
};

TEST(ScenarioCli, BadInputIsAClearErrorAndWritesNothing) {
  MOTRON_REQUIRE_CLI();
  const std::string dir = scratch_dir("scenario_cli_bad");
  const std::string handover = source_path("scenarios/examples/handover_walk.yaml");
  const std::vector<BadCase> cases = {
      {"skeleton", "--set forecaster.checkpoint=" + source_path("models/motron_h36m.ckpt"),
       "forecaster.checkpoint does not fit human.clip"},
      {"short_clip", "--set human.time_offset_ms=8000",
       "human.clip is shorter than the forecaster's history"},
      {"no_site", "--set robot.model=" + source_path("scenarios/robots/mobile_base.xml"),
       "need a site named '<robot>/tool'"},
      {"sensor_inside",
       "--set 'obstacles=[{name: pillar, position: [3, 3, 1], size: [0.3, 0.3, 1]}]' "
       "--set 'occlusion=[{type: line_of_sight, position: [3, 3, 1], look_at: [0, 0, 1]}]'",
       "occlusion.0.position: sensor at (3.000, 3.000, 1.000) is inside geom 'obstacle/pillar'"},
      {"unknown_field", "--set robot.speed=3", "robot.speed is not a known field"},
      {"bad_value", "--set safety.samples=0", "safety.samples must be an integer in [1, 4096]"},
  };
  for (const BadCase& c : cases) {
    for (const char* verb : {"run", "scenario-check"}) {
      const std::string out = dir + "/" + c.name;
      const CliRun r = run_cli(std::string(verb) + " " + handover +
                               (std::string(verb) == "run" ? " --out " + out : "") + " " + c.set);
      EXPECT_EQ(r.status, 2) << c.name << ": " << r.out;
      EXPECT_NE(r.out.find(c.expect), std::string::npos) << c.name << ": " << r.out;
      EXPECT_NE(r.out.find("handover_walk.yaml"), std::string::npos) << c.name << ": " << r.out;
      EXPECT_FALSE(std::filesystem::exists(out)) << c.name << ": output written";
    }
  }
}

}  // namespace
}  // namespace motron::test
