// The info and convert verbs, run as the user would run them.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include <Eigen/Geometry>

#include "../test_util.h"
#include "motron/clip_io.h"
#include "motron/clip_ops.h"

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

double det3(const Vec3d& a, const Vec3d& b, const Vec3d& c) {
  return a.dot(b.cross(c));
}

TEST(CliImport, ConvertWritesAnMclip) {
  MOTRON_REQUIRE_CLI();
  const std::string dir = scratch_dir("cli_convert");
  const std::string out = dir + "/walk25.mclip", plain_out = dir + "/walk25_plain.mclip";
  const CliRun r = run_cli("convert " + source_path(kWalk) + " " + out + " --fps 25 --mirror");
  ASSERT_EQ(r.status, 0) << r.out;
  const CliRun p = run_cli("convert " + source_path(kWalk) + " " + plain_out + " --fps 25");
  ASSERT_EQ(p.status, 0) << p.out;
  const Clip c = load_clip(out), plain = load_clip(plain_out);
  EXPECT_EQ(c.fps, 25.0);
  EXPECT_EQ(c.num_frames(), 227);  // t = 0 .. 9.04 s at 25 Hz within the 9.067 s span
  EXPECT_EQ(c.num_joints(), 21);
  ASSERT_EQ(plain.num_frames(), c.num_frames());

  // Mirrored: every frame's joints are those of the unmirrored clip's partner joints (names
  // _L <-> _R) reflected in a vertical plane. A reflection keeps heights and distances and
  // reverses handedness; the unmirrored clip (a walk's left and right limbs are half a stride
  // apart) keeps neither heights nor distances.
  const Skeleton& s = plain.skeleton;
  std::vector<int> partner(size_t(s.num_joints()));
  int pairs = 0;
  for (int j = 0; j < s.num_joints(); ++j) {
    std::string name = s.joints[size_t(j)];
    const size_t n = name.size();
    if (n > 2 && (name.substr(n - 2) == "_L" || name.substr(n - 2) == "_R")) {
      name[n - 1] = name[n - 1] == 'L' ? 'R' : 'L';
      ++pairs;
    }
    const auto it = std::find(s.joints.begin(), s.joints.end(), name);
    ASSERT_NE(it, s.joints.end()) << s.joints[size_t(j)];
    partner[size_t(j)] = int(it - s.joints.begin());
  }
  EXPECT_EQ(pairs, 16);  // 4 per limb
  const int hips = 0;
  const auto joint = [&](const char* name) {
    return int(std::find(s.joints.begin(), s.joints.end(), name) - s.joints.begin());
  };
  const int head = joint("Head"), hand_l = joint("Hand_L"), hand_r = joint("Hand_R");
  const int foot_l = joint("Foot_L"), foot_r = joint("Foot_R");
  ASSERT_LT(foot_r, s.num_joints());
  ASSERT_LT(head, s.num_joints());
  ASSERT_LT(hand_l, s.num_joints());
  double max_height = 0, max_distance = 0, max_moved = 0, max_volume = 0;
  for (int f = 0; f < c.num_frames(); ++f) {
    std::vector<Vec3d> q, w;
    clip_frame_world(c, f, &q, nullptr);
    clip_frame_world(plain, f, &w, nullptr);
    for (int j = 0; j < s.num_joints(); ++j) {
      const Vec3d& pj = w[size_t(partner[size_t(j)])];
      max_height = std::max(max_height, std::abs(q[size_t(j)].z() - pj.z()));
      max_moved = std::max(max_moved, (q[size_t(j)] - w[size_t(j)]).norm());
      for (int k = 0; k < j; ++k)
        max_distance =
            std::max(max_distance, std::abs((q[size_t(j)] - q[size_t(k)]).norm() -
                                            (pj - w[size_t(partner[size_t(k)])]).norm()));
    }
    // Reversed handedness: the one-sided triple hips -> hand, foot, head of the mirrored clip
    // is the reflection of the partner side's (a relabelling without the reflection, or any
    // rotation, keeps the sign).
    const double dm =
        det3(q[size_t(hand_l)] - q[hips], q[size_t(foot_l)] - q[hips], q[size_t(head)] - q[hips]);
    const double dp =
        det3(w[size_t(hand_r)] - w[hips], w[size_t(foot_r)] - w[hips], w[size_t(head)] - w[hips]);
    // (Bandai's unequal left and right bones move dm by up to about 5e-5 m^3.)
    EXPECT_NEAR(dm, -dp, 1.5e-4 + 0.02 * std::abs(dp)) << "frame " << f;
    max_volume = std::max(max_volume, std::abs(dp));
  }
  // Bandai's left and right bones differ in length by under a millimetre (the mirror keeps
  // each bone's own length).
  EXPECT_LT(max_height, 2e-3) << "a joint's height is not its partner's";
  EXPECT_LT(max_distance, 2e-3) << "the mirror is not an isometry";
  EXPECT_GT(max_moved, 0.2) << "the mirrored clip is the unmirrored one";
  std::printf("largest hand-foot-head volume %.4f m^3\n", max_volume);
  EXPECT_GT(max_volume, 20 * 1.5e-4) << "the handedness check needs frames of clear volume";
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
