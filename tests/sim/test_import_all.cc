// Every mocap file of the shared data imports (labelled no_sanitize: it reads all of it).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>

#include "../test_util.h"
#include "motron/kinematics.h"
#include "motron/sim/file_list.h"
#include "motron/sim/mocap_import.h"

namespace motron::sim {
namespace {

TEST(ImportAll, EveryBandaiFile) {
  MOTRON_REQUIRE_SHARED(dir, "bandai");
  const std::vector<std::string> files = files_with_suffix(dir, {".bvh.gz"});
  EXPECT_GE(files.size(), 1600u);
  long frames = 0;
  for (const std::string& f : files) {
    SCOPED_TRACE(f);
    Clip c;
    ASSERT_NO_THROW(c = import_clip(f));
    EXPECT_EQ(c.fps, 30.0);
    EXPECT_EQ(c.skeleton.joints[0], "Hips");
    EXPECT_TRUE(c.num_joints() == 21 || c.num_joints() == 26);
    EXPECT_GT(c.num_frames(), 10);
    // Upright: the head is above the hips in the first frame.
    const std::vector<Vec3d> p = clip_frame_positions(c, 0);
    EXPECT_GT(p[c.skeleton.index_of("Head")].z(), p[0].z() + 0.3);
    frames += c.num_frames();
  }
  std::printf("imported %zu Bandai files, %ld frames\n", files.size(), frames);
}

TEST(ImportAll, EveryH36mFile) {
  MOTRON_REQUIRE_SHARED(dir, "h36m");
  const std::vector<std::string> files = files_with_suffix(dir, {".txt.gz"});
  EXPECT_GE(files.size(), 150u);
  std::map<std::string, int> methods;
  long frames = 0;
  for (const std::string& f : files) {
    SCOPED_TRACE(f);
    Clip c;
    H36mLevelling lev;
    ASSERT_NO_THROW(c = import_h36m(f, &lev));
    ++methods[to_string(lev.method)];
    EXPECT_EQ(c.fps, 50.0);
    EXPECT_EQ(c.num_joints(), 32);
    EXPECT_LT(lev.tilt_deg, 45.0);
    // Floor at z = 0: the median lowest foot point is on it, the head is above the hips
    // (H3.6M actions include sitting and lying on the floor, so only loosely).
    std::vector<double> low;
    double head_above = 0;
    for (int fr = 0; fr < c.num_frames(); fr += 25) {
      const std::vector<Vec3d> p = clip_frame_positions(c, fr);
      low.push_back(std::min({p[3].z(), p[4].z(), p[5].z(), p[8].z(), p[9].z(), p[10].z()}));
      head_above += p[15].z() > p[0].z() ? 1 : 0;
    }
    std::sort(low.begin(), low.end());
    EXPECT_NEAR(low[low.size() / 2], 0.0, 0.03);
    EXPECT_GT(head_above / low.size(), 0.7);
    std::printf("%s: %d frames, levelling %s, tilt %.1f deg, rms %.1f mm\n", f.c_str(),
                c.num_frames(), to_string(lev.method), lev.tilt_deg, lev.fit_rms * 1e3);
    frames += c.num_frames();
  }
  std::printf("imported %zu H3.6M files, %ld frames;", files.size(), frames);
  for (const auto& [m, n] : methods) std::printf(" %s: %d", m.c_str(), n);
  std::printf("\n");
}

}  // namespace
}  // namespace motron::sim
