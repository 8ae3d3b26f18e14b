// The humanoid, replay and demo verbs, run as the user would run them.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "../test_util.h"

namespace motron::test {
namespace {

struct CliRun {
  int status = -1;
  std::string out;
};

CliRun run_cli(const std::string& args) {
  const std::string cmd = std::string(MOTRON_BINARY_DIR) + "/motron-sim " + args + " 2>&1";
  CliRun r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof(buf), p)) > 0) r.out.append(buf, n);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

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

TEST(CliDemo, ReplaysEveryShippedClip) {
  const CliRun r = run_cli("demo");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("kinematic replay (3 clips)"), std::string::npos) << r.out;
  size_t clips = 0;
  for (size_t at = r.out.find("clip:"); at != std::string::npos; at = r.out.find("clip:", at + 1))
    ++clips;
  EXPECT_EQ(clips, 3u) << r.out;
  EXPECT_NE(r.out.find("humanoid_models/bandai_end_sites.xml"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace motron::test
