// The info and convert verbs, run as the user would run them.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "../test_util.h"
#include "motron/clip_io.h"

namespace motron::test {
namespace {

const std::string kWalk = "assets/mocap/dataset-2_walk_normal_001.bvh.gz";

TEST(CliImport, InfoDescribesAClip) {
  MOTRON_REQUIRE_CLI();
  const CliRun r = run_cli("info " + source_path(kWalk));
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("skeleton: bandai"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("joints: 21 (21 dynamic, 0 static), root 'Hips' dynamic"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("rate: 30 Hz"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("frames: 273"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("duration: 9.100 s"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Shoulder_L[Shoulder]"), std::string::npos) << r.out;
}

TEST(CliImport, ConvertWritesAnMclip) {
  MOTRON_REQUIRE_CLI();
  const std::string out = scratch_dir("cli_convert") + "/walk25.mclip";
  const CliRun r = run_cli("convert " + source_path(kWalk) + " " + out + " --fps 25 --mirror");
  ASSERT_EQ(r.status, 0) << r.out;
  const Clip c = load_clip(out);
  EXPECT_EQ(c.fps, 25.0);
  EXPECT_EQ(c.num_frames(), 227);  // t = 0 .. 9.04 s at 25 Hz within the 9.067 s span
  EXPECT_EQ(c.num_joints(), 21);
  // And info reads the result back.
  const CliRun i = run_cli("info " + out);
  ASSERT_EQ(i.status, 0) << i.out;
  EXPECT_NE(i.out.find("frames: 227"), std::string::npos) << i.out;
}

TEST(CliImport, MalformedFileExitsWithCode2NamingTheFile) {
  MOTRON_REQUIRE_CLI();
  const std::string dir = scratch_dir("cli_malformed");
  const std::string bad = dir + "/bad_columns.txt";
  std::ofstream(bad) << "0,1,2\n";
  for (const std::string verb : {"info " + bad, "convert " + bad + " " + dir + "/x.mclip"}) {
    const CliRun r = run_cli(verb);
    EXPECT_EQ(r.status, 2) << r.out;
    EXPECT_NE(r.out.find(bad + ":1:"), std::string::npos) << r.out;
  }
  const CliRun missing = run_cli("info " + dir + "/missing.bvh");
  EXPECT_EQ(missing.status, 2) << missing.out;
  EXPECT_NE(missing.out.find(dir + "/missing.bvh"), std::string::npos) << missing.out;
  EXPECT_FALSE(std::ifstream(dir + "/x.mclip").good());  // nothing written on failure
}

}  // namespace
}  // namespace motron::test
