#include "motron/sim/replay.h"

#include <gtest/gtest.h>

#include <random>

#include "../test_util.h"
#include "motron/error.h"
#include "motron/kinematics.h"
#include "motron/sim/mjcf_humanoid.h"
#include "motron/sim/mocap_import.h"
#include "motron/sim/mujoco_util.h"
#include "replay_test_util.h"

namespace motron::sim {
namespace {

// Replays every frame and returns the largest distance between MuJoCo's world joint positions
// (body origins and sites) and the skeleton's own forward kinematics.
double max_replay_error(const Clip& clip, const std::string& prefix = "",
                        double* worst_rotation_out = nullptr) {
  double unused = 0.0;
  double* worst_rotation = worst_rotation_out ? worst_rotation_out : &unused;
  HumanoidOptions opt;
  opt.prefix = prefix;
  ModelPtr m = load_model_string(humanoid_mjcf(clip.skeleton, opt), clip.source);
  HumanoidReplay replay(m.get(), clip.skeleton, prefix);
  EXPECT_LT(replay.offset_mismatch(), 1e-8);
  DataPtr d(mj_makeData(m.get()));
  double worst = 0.0;
  for (int f = 0; f < clip.num_frames(); ++f) {
    replay.apply(clip, f, d.get());
    const std::vector<Vec3d> fk = clip_frame_positions(clip, f);
    worst = std::max(worst, replay.max_deviation(d.get(), fk));
    std::vector<Vec3d> pos(clip.num_joints());
    std::vector<Quatd> rot(clip.num_joints());
    forward_kinematics<double>(clip.skeleton, &clip.rotation(f, 0), clip.root_translation[f], true,
                               pos.data(), rot.data());
    for (int j = 0; j < clip.num_joints(); ++j) {
      const mjtNum* s = d->site_xpos + 3 * replay.site_id(j);
      worst = std::max(worst, (Vec3d(s[0], s[1], s[2]) - fk[j]).norm());
      // Orientation of every driven joint (quaternion distance, sign-invariant).
      if (replay.qpos_address(j) >= 0) {
        const mjtNum* q = d->xquat + 4 * replay.body_id(j);
        const double dot = std::abs(Quatd(q[0], q[1], q[2], q[3]).dot(rot[j]));
        *worst_rotation = std::max(*worst_rotation, 1.0 - dot);
      }
    }
  }
  return worst;
}

// A random tree with some zero offsets and repeated names, to exercise the general rules.
Skeleton random_skeleton(int joints, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  Skeleton s;
  s.name = "random";
  for (int j = 0; j < joints; ++j) {
    s.joints.push_back(j % 4 == 3 ? "Site" : "J" + std::to_string(j));
    s.parents.push_back(j == 0 ? -1 : int(rng() % j));
    s.offsets.push_back(j % 5 == 2 ? Vec3d::Zero() : Vec3d(u(rng), u(rng), u(rng)));
    s.is_static.push_back(rng() % 2 == 0);
    s.mirror.push_back(j);
  }
  return s;
}

TEST(Replay, SyntheticH36mClipMatchesForwardKinematics) {
  const Clip clip = test::random_clip(h36m_skeleton(), 200, 7);
  double worst_rotation = 0.0;
  EXPECT_LT(max_replay_error(clip, "", &worst_rotation), 1e-5);
  EXPECT_LT(worst_rotation, 1e-10);
}

TEST(Replay, RandomSkeletonWithPrefixMatchesForwardKinematics) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const Clip clip = test::random_clip(random_skeleton(25, seed), 50, seed);
    double worst_rotation = 0.0;
    EXPECT_LT(max_replay_error(clip, "p/", &worst_rotation), 1e-5) << "seed " << seed;
    EXPECT_LT(worst_rotation, 1e-10) << "seed " << seed;
  }
}

// Real clips, every frame: the generated humanoid reproduces the skeleton's FK.
TEST(Replay, ShippedBandaiClipsMatchForwardKinematics) {
  for (const char* name : {"dataset-1_bow_normal_001.bvh.gz", "dataset-1_bye_normal_001.bvh.gz",
                           "dataset-2_walk_normal_001.bvh.gz"}) {
    const Clip clip = import_clip(test::source_path(std::string("assets/mocap/") + name));
    ASSERT_GT(clip.num_frames(), 100) << name;
    EXPECT_LT(max_replay_error(clip), 1e-5) << name;
  }
}

TEST(Replay, H36mWalkingMatchesForwardKinematics) {
  MOTRON_REQUIRE_SHARED(path, "h36m/S1/walking_1.txt.gz");
  const Clip clip = import_clip(path);
  ASSERT_GT(clip.num_frames(), 1000);
  EXPECT_LT(max_replay_error(clip), 1e-5);
}

// The committed humanoid_models/ files, on clips from the shared data set.
double max_replay_error_on_file(const Clip& clip, const std::string& model) {
  ModelPtr m = load_model_file(test::source_path("humanoid_models/" + model));
  HumanoidReplay replay(m.get(), clip.skeleton);
  EXPECT_LT(replay.offset_mismatch(), 1e-6) << model;
  DataPtr d(mj_makeData(m.get()));
  const ReplayStats stats = replay_clip(replay, clip, d.get());
  EXPECT_EQ(stats.frames, clip.num_frames());
  return stats.max_deviation;
}

TEST(Replay, CommittedModelsReplaySharedClips) {
  MOTRON_REQUIRE_SHARED(h36m, "h36m/S1/walking_1.txt.gz");
  EXPECT_LT(max_replay_error_on_file(import_clip(h36m), "h36m.xml"), 1e-5);
  MOTRON_REQUIRE_SHARED(set1, "bandai/set1/data/dataset-1_walk_musical_001.bvh.gz");
  EXPECT_LT(max_replay_error_on_file(import_clip(set1), "bandai.xml"), 1e-5);
  MOTRON_REQUIRE_SHARED(set2, "bandai/set2/data/dataset-2_run_active_026.bvh.gz");
  EXPECT_LT(max_replay_error_on_file(import_clip(set2), "bandai.xml"), 1e-5);
}

TEST(Replay, WritesQposInMujocoLayout) {
  const Clip clip = test::random_clip(h36m_skeleton(), 3, 11);
  ModelPtr m = load_model_string(humanoid_mjcf(clip.skeleton));
  HumanoidReplay replay(m.get(), clip.skeleton);
  DataPtr d(mj_makeData(m.get()));
  replay.set_qpos(clip, 2, d.get());
  const int a = replay.qpos_address(0);
  ASSERT_GE(a, 0);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(d->qpos[a + k], clip.root_translation[2][k]);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(d->qpos[a + 3 + k], clip.rotation(2, 0)[k]);
  const int arm = clip.skeleton.index_of("LeftArm");
  for (int k = 0; k < 4; ++k)
    EXPECT_EQ(d->qpos[replay.qpos_address(arm) + k], clip.rotation(2, arm)[k]);
  EXPECT_EQ(replay.qpos_address(5), -1);  // an end site has no DOF
}

TEST(Replay, ThrowsWhenTheModelLacksAJoint) {
  const Skeleton s = h36m_skeleton();
  std::string xml = humanoid_mjcf(s);
  const std::string ball = "<joint name=\"LeftForeArm\" type=\"ball\"/>";
  const size_t at = xml.find(ball);
  ASSERT_NE(at, std::string::npos);
  xml.erase(at, ball.size());
  ModelPtr m = load_model_string(xml);
  try {
    HumanoidReplay replay(m.get(), s);
    FAIL() << "expected motron::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("LeftForeArm"), std::string::npos) << e.what();
  }
  // A skeleton with a joint the model has no body for.
  Skeleton renamed = s;
  renamed.joints[7] = "LeftKnee";
  ModelPtr full = load_model_string(humanoid_mjcf(s));
  EXPECT_THROW(HumanoidReplay(full.get(), renamed), Error);
  // The wrong prefix.
  EXPECT_THROW(HumanoidReplay(full.get(), s, "h1/"), Error);
}

TEST(Replay, RejectsClipOfAnotherSkeleton) {
  const Skeleton s = h36m_skeleton();
  ModelPtr m = load_model_string(humanoid_mjcf(s));
  HumanoidReplay replay(m.get(), s);
  DataPtr d(mj_makeData(m.get()));
  const Clip other = test::random_clip(random_skeleton(10, 3), 2, 3);
  EXPECT_THROW(replay.apply(other, 0, d.get()), Error);
  const Clip clip = test::random_clip(s, 2, 3);
  EXPECT_THROW(replay.apply(clip, 2, d.get()), Error);
}

}  // namespace
}  // namespace motron::sim
