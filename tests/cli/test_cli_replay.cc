// The humanoid, replay and demo verbs, run as the user would run them.
#include <gtest/gtest.h>

#include <filesystem>
#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "../test_util.h"

namespace motron::test {
namespace {

// The number after `key` on its line of the summary.
double field(const std::string& out, const std::string& key) {
  const size_t at = out.find(key);
  if (at == std::string::npos) return -1.0;
  return std::stod(out.substr(at + key.size()));
}

TEST(CliHumanoid, RegeneratesTheCommittedH36mModel) {
  const std::string path = scratch_dir("cli_humanoid") + "/h36m.xml";
  const CliRun r = run_cli("humanoid h36m --out " + path);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("nq 95"), std::string::npos) << r.out;
  EXPECT_EQ(read_file(path), read_file(source_path("humanoid_models/h36m.xml")));
}

TEST(CliReplay, ReplaysAShippedClipOnTheCommittedHumanoid) {
  const CliRun r =
      run_cli("replay " + source_path("assets/mocap/dataset-2_walk_normal_001.bvh.gz"));
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("humanoid_models/bandai.xml"), std::string::npos) << r.out;
  EXPECT_EQ(field(r.out, "frames:"), 273) << r.out;
  EXPECT_EQ(field(r.out, "fps:"), 30) << r.out;
  EXPECT_NEAR(field(r.out, "duration:"), 9.1, 1e-9) << r.out;
  EXPECT_NEAR(field(r.out, "total mass:"), 61.38, 0.01) << r.out;
  EXPECT_LT(field(r.out, "max FK-vs-MuJoCo deviation:"), 1e-5) << r.out;
  EXPECT_GT(field(r.out, "real-time factor:"), 0.0) << r.out;
}

TEST(CliReplay, ExplicitHumanoidOfAnotherSkeletonIsAnError) {
  const CliRun r =
      run_cli("replay " + source_path("assets/mocap/dataset-2_walk_normal_001.bvh.gz") +
              " --humanoid " + source_path("humanoid_models/h36m.xml"));
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("has no body"), std::string::npos) << r.out;
  EXPECT_EQ(run_cli("replay /no/such/clip.bvh").status, 2);
}

TEST(CliDemo, ReplaysEveryShippedClipAndRendersTheForecast) {
  const std::string out = scratch_dir("cli_demo");
  const CliRun r = run_cli("demo --out " + out);
  ASSERT_EQ(r.status, 0) << r.out;
  // The forecast stage renders the clip the shipped model was trained for (the set-2 walk) and
  // skips the two 26-joint set-1 clips.
  EXPECT_NE(r.out.find("forecast video (3 clips)"), std::string::npos) << r.out;
  const std::string video = out + "/dataset-2_walk_normal_001/forecast.mp4";
  const std::string sheet = out + "/dataset-2_walk_normal_001/contact_sheet.png";
  ASSERT_TRUE(std::filesystem::exists(video)) << r.out;
  ASSERT_TRUE(std::filesystem::exists(sheet)) << r.out;
  EXPECT_GT(std::filesystem::file_size(video), 10000u);
  EXPECT_GT(std::filesystem::file_size(sheet), 10000u);
  EXPECT_EQ(r.out.find("skip dataset-2_walk"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("kinematic replay (3 clips)"), std::string::npos) << r.out;
  size_t clips = 0;
  for (size_t at = r.out.find("clip:"); at != std::string::npos; at = r.out.find("clip:", at + 1))
    ++clips;
  EXPECT_EQ(clips, 3u) << r.out;
  EXPECT_NE(r.out.find("humanoid_models/bandai_end_sites.xml"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace motron::test
