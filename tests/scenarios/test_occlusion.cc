// Occlusion and sensor models. Statistical tests use many steps and tolerances of several
// standard deviations; line-of-sight tests use a hand-built scene in which the blocked joints
// are known by construction.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "../test_util.h"
#include "motron/error.h"
#include "motron/scenarios/occlusion/occlusion.h"
#include "motron/sim/mocap_import.h"
#include "motron/sim/mujoco_util.h"

namespace motron::scenarios {
namespace {

using Mask = std::vector<uint8_t>;

Observation full_obs(const Skeleton& sk) {
  Observation o;
  o.local.assign(sk.num_joints(), quat_identity<double>());
  o.visible.assign(sk.num_joints(), 1);
  return o;
}

SensorContext ctx_at(const Skeleton& sk, int step, double dt = 0.04) {
  SensorContext c;
  c.skeleton = &sk;
  c.step = step;
  c.dt_s = dt;
  c.time_s = step * dt;
  return c;
}

// The masks a model (fresh observation every step) produces over `steps` steps.
std::vector<Mask> run_masks(OcclusionModel& m, const Skeleton& sk, int steps, double dt = 0.04) {
  std::vector<Mask> out;
  for (int t = 0; t < steps; ++t) {
    Observation o = full_obs(sk);
    m.apply(ctx_at(sk, t, dt), &o);
    out.push_back(o.visible);
  }
  return out;
}

std::vector<std::string> names_of(const Skeleton& sk, const std::vector<int>& joints) {
  std::vector<std::string> n;
  for (int j : joints) n.push_back(sk.joints[j]);
  return n;
}

// ---------------------------------------------------------------------------------------------
// Random dropout

TEST(RandomDropout, LongRunFractionMatchesRate) {
  const Skeleton sk = h36m_skeleton();
  const std::vector<int> dyn = sk.dynamic_joints();
  ASSERT_GT(dyn.size(), 10u);
  for (double rate : {0.1, 0.3, 0.5}) {
    RandomDropoutParams p;
    p.rate = rate;  // stretches 1..50 steps at 25 Hz
    auto m = make_random_dropout(p, 7);
    const std::vector<Mask> masks = run_masks(*m, sk, 20000);
    long hidden = 0, total = 0;
    for (const Mask& mask : masks)
      for (int j : dyn) hidden += mask[j] == 0, ++total;
    EXPECT_NEAR(static_cast<double>(hidden) / total, rate, 0.02) << "rate " << rate;
  }
}

TEST(RandomDropout, ShortStretchesStillReachTheRate) {
  // Every stretch one step long: the start probability is rate / (1 - rate), 1 at rate 0.5.
  const Skeleton sk = h36m_skeleton();
  for (double rate : {0.2, 0.5}) {
    RandomDropoutParams p;
    p.rate = rate;
    p.min_ms = p.max_ms = 40;
    auto m = make_random_dropout(p, 3);
    long hidden = 0, total = 0;
    for (const Mask& mask : run_masks(*m, sk, 5000))
      for (int j : sk.dynamic_joints()) hidden += mask[j] == 0, ++total;
    EXPECT_NEAR(static_cast<double>(hidden) / total, rate, 0.02) << "rate " << rate;
  }
}

TEST(RandomDropout, StretchesStayWithinBoundsAndCoverThem) {
  const Skeleton sk = h36m_skeleton();
  RandomDropoutParams p;
  p.rate = 0.4;
  p.min_ms = 120;  // 3 steps at 25 Hz
  p.max_ms = 400;  // 10 steps
  auto m = make_random_dropout(p, 99);
  const std::vector<Mask> masks = run_masks(*m, sk, 20000);
  int shortest = 1 << 30, longest = 0, stretches = 0;
  for (int j : sk.dynamic_joints()) {
    int run = 0;
    for (size_t t = 0; t < masks.size(); ++t) {
      if (masks[t][j] == 0) {
        ++run;
      } else if (run > 0) {
        shortest = std::min(shortest, run);
        longest = std::max(longest, run);
        ++stretches;
        run = 0;
      }
    }
  }
  EXPECT_GT(stretches, 10000);
  EXPECT_EQ(shortest, 3);
  EXPECT_EQ(longest, 10);
}

TEST(RandomDropout, ActsOnDynamicJointsAndTheRootOnlyWhenAsked) {
  const Skeleton sk = h36m_skeleton();  // the root (Hips) and the end joints are static
  ASSERT_TRUE(sk.is_static[0]);
  RandomDropoutParams p;
  p.rate = 0.5;
  for (bool include_root : {false, true}) {
    p.include_root = include_root;
    auto m = make_random_dropout(p, 1);
    std::vector<long> hidden(sk.num_joints(), 0);
    for (const Mask& mask : run_masks(*m, sk, 2000))
      for (int j = 0; j < sk.num_joints(); ++j) hidden[j] += mask[j] == 0;
    for (int j = 1; j < sk.num_joints(); ++j) {
      if (sk.is_static[j])
        EXPECT_EQ(hidden[j], 0) << sk.joints[j];
      else
        EXPECT_GT(hidden[j], 500) << sk.joints[j];
    }
    if (include_root)
      EXPECT_GT(hidden[0], 500);
    else
      EXPECT_EQ(hidden[0], 0);
  }
}

TEST(RandomDropout, SameSeedSameMasksOtherSeedOther) {
  const Skeleton sk = h36m_skeleton();
  RandomDropoutParams p;
  auto a = make_random_dropout(p, 42), b = make_random_dropout(p, 42),
       c = make_random_dropout(p, 43);
  const auto ma = run_masks(*a, sk, 500), mb = run_masks(*b, sk, 500), mc = run_masks(*c, sk, 500);
  EXPECT_EQ(ma, mb);
  EXPECT_NE(ma, mc);
}

TEST(RandomDropout, RejectsBadParameters) {
  RandomDropoutParams p;
  p.rate = 1.0;
  EXPECT_THROW(make_random_dropout(p, 0), Error);
  p.rate = -0.1;
  EXPECT_THROW(make_random_dropout(p, 0), Error);
  p.rate = 0.2;
  p.min_ms = 500;
  p.max_ms = 100;
  EXPECT_THROW(make_random_dropout(p, 0), Error);
}

// ---------------------------------------------------------------------------------------------
// Limb groups

void expect_group(const Skeleton& sk, const std::string& group,
                  const std::vector<std::string>& expected) {
  EXPECT_EQ(names_of(sk, limb_group_joints(sk, group)), expected) << group << " on " << sk.name;
}

// The six single groups partition the non-root joints, and arms/legs are the unions.
void expect_partition(const Skeleton& sk) {
  std::vector<int> count(sk.num_joints(), 0);
  for (const char* g : {"left_arm", "right_arm", "left_leg", "right_leg", "head", "torso"})
    for (int j : limb_group_joints(sk, g)) ++count[j];
  EXPECT_EQ(count[0], 0) << sk.name;
  for (int j = 1; j < sk.num_joints(); ++j)
    EXPECT_EQ(count[j], 1) << sk.name << " " << sk.joints[j];
  for (auto [both, l, r] :
       {std::tuple{"arms", "left_arm", "right_arm"}, std::tuple{"legs", "left_leg", "right_leg"}}) {
    std::vector<int> u = limb_group_joints(sk, l);
    for (int j : limb_group_joints(sk, r)) u.push_back(j);
    std::sort(u.begin(), u.end());
    EXPECT_EQ(limb_group_joints(sk, both), u) << both;
  }
}

TEST(LimbGroups, H36m) {
  const Skeleton sk = h36m_skeleton();
  expect_group(sk, "left_arm",
               {"LeftShoulder", "LeftArm", "LeftForeArm", "LeftHand", "LeftHandThumb", "Site",
                "LeftWristEnd", "Site"});
  expect_group(sk, "right_arm",
               {"RightShoulder", "RightArm", "RightForeArm", "RightHand", "RightHandThumb", "Site",
                "RightWristEnd", "Site"});
  expect_group(sk, "left_leg", {"LeftUpLeg", "LeftLeg", "LeftFoot", "LeftToeBase", "Site"});
  expect_group(sk, "right_leg", {"RightUpLeg", "RightLeg", "RightFoot", "RightToeBase", "Site"});
  expect_group(sk, "head", {"Neck", "Head", "Site"});
  expect_group(sk, "torso", {"Spine", "Spine1"});
  // The "Site" entries above are the right ones: the groups are whole subtrees.
  EXPECT_EQ(limb_group_joints(sk, "left_arm"), (std::vector<int>{16, 17, 18, 19, 20, 21, 22, 23}));
  EXPECT_EQ(limb_group_joints(sk, "head"), (std::vector<int>{13, 14, 15}));
  expect_partition(sk);
}

TEST(LimbGroups, BandaiWalkClip) {
  const Clip clip =
      sim::import_clip(test::source_path("assets/mocap/dataset-2_walk_normal_001.bvh.gz"));
  const Skeleton& sk = clip.skeleton;
  // joint_Root is folded into Hips, the zero-offset end sites are dropped: 21 joints.
  ASSERT_EQ(sk.num_joints(), 21);
  expect_group(sk, "left_arm", {"Shoulder_L", "UpperArm_L", "LowerArm_L", "Hand_L"});
  expect_group(sk, "right_arm", {"Shoulder_R", "UpperArm_R", "LowerArm_R", "Hand_R"});
  expect_group(sk, "left_leg", {"UpperLeg_L", "LowerLeg_L", "Foot_L", "Toes_L"});
  expect_group(sk, "right_leg", {"UpperLeg_R", "LowerLeg_R", "Foot_R", "Toes_R"});
  expect_group(sk, "head", {"Neck", "Head"});
  expect_group(sk, "torso", {"Spine", "Chest"});
  expect_partition(sk);
}

TEST(LimbGroups, BandaiClipWithEndSites) {
  const Clip clip =
      sim::import_clip(test::source_path("assets/mocap/dataset-1_bow_normal_001.bvh.gz"));
  const Skeleton& sk = clip.skeleton;
  ASSERT_EQ(sk.num_joints(), 26);
  expect_group(sk, "left_arm",
               {"Shoulder_L", "UpperArm_L", "LowerArm_L", "Hand_L", "EndSite_Hand_L"});
  expect_group(sk, "head", {"Neck", "Head", "EndSite_Head"});
  expect_group(sk, "right_leg", {"UpperLeg_R", "LowerLeg_R", "Foot_R", "Toes_R", "EndSite_Toes_R"});
  expect_partition(sk);
}

TEST(LimbGroups, ClaviclesOnTheNeckBelongToTheArms) {
  Skeleton sk;
  sk.name = "neck-clavicles";
  sk.joints = {"pelvis",     "spine",      "neck",       "head",
               "l_clavicle", "l_upperarm", "r_clavicle", "r_upperarm"};
  sk.parents = {-1, 0, 1, 2, 2, 4, 2, 6};
  sk.offsets.assign(8, Vec3d(0, 0, 0.1));
  sk.is_static.assign(8, false);
  sk.infer_mirror_from_names();
  expect_group(sk, "head", {"neck", "head"});
  expect_group(sk, "left_arm", {"l_clavicle", "l_upperarm"});
  expect_group(sk, "torso", {"spine"});
}

TEST(LimbGroups, UnknownGroupOrMissingLimbListsValidNames) {
  const Skeleton sk = h36m_skeleton();
  auto expect_lists_names = [](const Error& e) {
    const std::string msg = e.what();
    for (const std::string& n : limb_group_names())
      EXPECT_NE(msg.find(n), std::string::npos) << "'" << n << "' missing from: " << msg;
  };
  try {
    limb_group_joints(sk, "tail");
    FAIL() << "no exception";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'tail'"), std::string::npos) << e.what();
    expect_lists_names(e);
  }
  EXPECT_THROW(make_limb_occlusion(sk, {{"left_arm", 0, 100}, {"wing", 0, 100}}), Error);

  Skeleton chain;
  chain.name = "chain";
  chain.joints = {"base", "link1", "link2"};
  chain.parents = {-1, 0, 1};
  chain.offsets.assign(3, Vec3d(0, 0, 0.2));
  chain.is_static.assign(3, false);
  chain.mirror = {0, 1, 2};
  try {
    limb_group_joints(chain, "left_arm");
    FAIL() << "no exception";
  } catch (const Error& e) {
    expect_lists_names(e);
  }
  EXPECT_THROW(limb_group_joints(chain, "head"), Error);
}

TEST(LimbOcclusion, WindowsApplyForStartInclusiveEndExclusive) {
  // At 1/0.03 Hz, step * dt falls just below the exact time at steps 11, 30 and 45 (30 * 0.03 =
  // 0.8999999999999999): the boundaries there must still fall on those steps.
  const double dt = 0.03;
  const Skeleton sk = h36m_skeleton();
  auto m = make_limb_occlusion(sk, {{"left_arm", 900, 1350},
                                    {"head", 330},         // open-ended
                                    {"legs", 800, 800}});  // empty
  const std::vector<int> arm = limb_group_joints(sk, "left_arm");
  const std::vector<int> head = limb_group_joints(sk, "head");
  ASSERT_LT(30 * dt, 0.9);
  for (int k = 0; k < 60; ++k) {
    Observation o = full_obs(sk);
    m->apply(ctx_at(sk, k, dt), &o);
    const int t_ms = 30 * k;
    std::set<int> expected;
    if (900 <= t_ms && t_ms < 1350) expected.insert(arm.begin(), arm.end());
    if (t_ms >= 330) expected.insert(head.begin(), head.end());
    std::set<int> hidden;
    for (int j = 0; j < sk.num_joints(); ++j)
      if (!o.visible[j]) hidden.insert(j);
    EXPECT_EQ(hidden, expected) << "t = " << t_ms << " ms";
  }
}

// ---------------------------------------------------------------------------------------------
// Line of sight

// A vertical three-body "human" (joints at z = 1.0, 1.3, 1.6 on the z axis) with a hand sphere
// in front of it, a mocap box obstacle, a mocap robot whose arm slides along its y axis, and a
// floor. The default sensor sits at (3, 0, 1.3) and looks along -x at the chain.
const char* kScene = R"(
<mujoco model="los">
  <worldbody>
    <geom name="floor" type="plane" size="5 5 0.1"/>
    <body name="human" pos="0 0 1">
      <geom name="root_capsule" type="capsule" fromto="0 0 0 0 0 0.3" size="0.05"/>
      <body name="mid" pos="0 0 0.3">
        <geom name="mid_capsule" type="capsule" fromto="0 0 0 0 0 0.3" size="0.05"/>
        <body name="top" pos="0 0 0.3">
          <geom name="top_sphere" type="sphere" size="0.05"/>
          <body name="hand" pos="0.6 0 -0.55">
            <geom name="hand_sphere" type="sphere" size="0.08"/>
          </body>
        </body>
      </body>
    </body>
    <body name="box" mocap="true" pos="1.5 3 1.3">
      <geom name="box_geom" type="box" size="0.05 0.2 0.05"/>
    </body>
    <body name="robot" mocap="true" pos="-3 0 1.3">
      <geom name="robot_base" type="box" size="0.1 0.1 0.1"/>
      <body name="robot_arm" pos="1 0 0">
        <joint name="arm_slide" type="slide" axis="0 1 0"/>
        <geom name="arm_plate" type="box" size="0.05 0.3 0.4"/>
      </body>
    </body>
  </worldbody>
</mujoco>)";

class LineOfSightTest : public ::testing::Test {
 protected:
  void SetUp() override {
    model_ = sim::load_model_string(kScene, "los");
    data_.reset(mj_makeData(model_.get()));
    const mjModel* m = model_.get();
    skeleton_.name = "chain";
    skeleton_.joints = {"root", "mid", "top", "hand"};
    skeleton_.parents = {-1, 0, 1, 2};
    skeleton_.offsets = {Vec3d(0, 0, 1), Vec3d(0, 0, 0.3), Vec3d(0, 0, 0.3), Vec3d(0.6, 0, -0.55)};
    skeleton_.is_static.assign(4, false);
    skeleton_.mirror = {0, 1, 2, 3};
    for (const char* b : {"human", "mid", "top", "hand"})
      joint_body_.push_back(mj_name2id(m, mjOBJ_BODY, b));
    box_mocap_ = m->body_mocapid[mj_name2id(m, mjOBJ_BODY, "box")];
    robot_mocap_ = m->body_mocapid[mj_name2id(m, mjOBJ_BODY, "robot")];
    arm_qpos_ = m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, "arm_slide")];
    data_->qpos[arm_qpos_] = 2;  // arm out of the way unless a test moves it in
    forward();
  }

  void forward() {
    mj_forward(model_.get(), data_.get());
    joint_world_.clear();
    for (int b : joint_body_)
      joint_world_.emplace_back(data_->xpos[3 * b], data_->xpos[3 * b + 1], data_->xpos[3 * b + 2]);
  }

  void place_box(const Vec3d& pos, const Vec3d& half) {
    for (int i = 0; i < 3; ++i) data_->mocap_pos[3 * box_mocap_ + i] = pos[i];
    const int g = mj_name2id(model_.get(), mjOBJ_GEOM, "box_geom");
    for (int i = 0; i < 3; ++i) model_->geom_size[3 * g + i] = half[i];
    forward();
  }

  void place_robot(const Vec3d& pos, double yaw_deg) {
    const Quatd q = quat_axis_angle<double>(Vec3d::UnitZ(), yaw_deg * M_PI / 180);
    for (int i = 0; i < 3; ++i) data_->mocap_pos[3 * robot_mocap_ + i] = pos[i];
    for (int i = 0; i < 4; ++i) data_->mocap_quat[4 * robot_mocap_ + i] = q[i];
    forward();
  }

  SensorContext ctx() const {
    SensorContext c;
    c.skeleton = &skeleton_;
    c.model = model_.get();
    c.data = data_.get();
    c.joint_world = &joint_world_;
    c.joint_body = &joint_body_;
    c.human_root_body = joint_body_[0];
    c.robot_root_body = mj_name2id(model_.get(), mjOBJ_BODY, "robot");
    return c;
  }

  static LineOfSightParams fixed_sensor() {
    LineOfSightParams p;
    p.position = Vec3d(3, 0, 1.3);
    p.look_at = Vec3d(0, 0, 1.3);
    return p;
  }

  // Names of the joints the model hides, starting from an all-visible observation.
  std::set<std::string> hidden(const LineOfSightParams& p, Observation* start = nullptr) {
    auto m = make_line_of_sight(p);
    Observation o = start ? *start : full_obs(skeleton_);
    m->apply(ctx(), &o);
    std::set<std::string> out;
    for (int j = 0; j < skeleton_.num_joints(); ++j)
      if (!o.visible[j]) out.insert(skeleton_.joints[j]);
    return out;
  }

  using Names = std::set<std::string>;
  sim::ModelPtr model_;
  sim::DataPtr data_;
  Skeleton skeleton_;
  std::vector<int> joint_body_;
  std::vector<Vec3d> joint_world_;
  int box_mocap_ = -1, robot_mocap_ = -1, arm_qpos_ = -1;
};

TEST_F(LineOfSightTest, SceneIsAsConstructed) {
  EXPECT_NEAR((joint_world_[0] - Vec3d(0, 0, 1.0)).norm(), 0, 1e-12);
  EXPECT_NEAR((joint_world_[2] - Vec3d(0, 0, 1.6)).norm(), 0, 1e-12);
  EXPECT_NEAR((joint_world_[3] - Vec3d(0.6, 0, 1.05)).norm(), 0, 1e-12);
}

TEST_F(LineOfSightTest, BoxHidesExactlyTheJointsBehindIt) {
  // Heights of the rays at x = 1.5: root 1.15, mid 1.3, top 1.45, hand 1.144.
  EXPECT_EQ(hidden(fixed_sensor()), Names{});
  place_box(Vec3d(1.5, 0, 1.45), Vec3d(0.05, 0.2, 0.05));
  EXPECT_EQ(hidden(fixed_sensor()), Names{"top"});
  // Between the hand (x = 0.6) and the root only the root's ray passes at x = 0.3 (z = 1.03).
  place_box(Vec3d(0.3, 0, 1.03), Vec3d(0.05, 0.2, 0.05));
  EXPECT_EQ(hidden(fixed_sensor()), Names{"root"});
  place_box(Vec3d(1.5, 0, 1.3), Vec3d(0.05, 0.2, 0.2));
  EXPECT_EQ(hidden(fixed_sensor()), (Names{"root", "mid", "top", "hand"}));
  place_box(Vec3d(1.5, 3, 1.3), Vec3d(0.05, 0.2, 0.2));
  EXPECT_EQ(hidden(fixed_sensor()), Names{});
}

TEST_F(LineOfSightTest, OnlyHitsMoreThanTwoCentimetresBeforeTheJointCount) {
  // A thin plate in front of the top joint: its near face 1.8 cm before the joint along the
  // ray does not hide it (the joint touches the plate), 3.8 cm does.
  place_box(Vec3d(0.014, 0, 1.6), Vec3d(0.004, 0.2, 0.05));
  EXPECT_EQ(hidden(fixed_sensor()), Names{});
  place_box(Vec3d(0.034, 0, 1.6), Vec3d(0.004, 0.2, 0.05));
  EXPECT_EQ(hidden(fixed_sensor()), Names{"top"});
  place_box(Vec3d(-0.06, 0, 1.6), Vec3d(0.05, 0.2, 0.05));  // behind the joint
  EXPECT_EQ(hidden(fixed_sensor()), Names{});
}

TEST_F(LineOfSightTest, AlreadyOccludedJointsStayOccluded) {
  Observation o = full_obs(skeleton_);
  o.visible[1] = 0;
  EXPECT_EQ(hidden(fixed_sensor(), &o), Names{"mid"});
}

TEST_F(LineOfSightTest, FieldOfView) {
  LineOfSightParams p = fixed_sensor();
  p.look_at = Vec3d(6, 0, 1.3);  // facing away: everything behind
  EXPECT_EQ(hidden(p), (Names{"root", "mid", "top", "hand"}));
  p.fov_deg = 360;  // no limit
  EXPECT_EQ(hidden(p), Names{});
  // Facing the mid joint: root and top are atan(0.1) = 5.71 deg off axis, the hand 5.95 deg.
  p = fixed_sensor();
  p.fov_deg = 11;
  EXPECT_EQ(hidden(p), (Names{"root", "top", "hand"}));
  p.fov_deg = 11.6;
  EXPECT_EQ(hidden(p), Names{"hand"});
  p.fov_deg = 12;
  EXPECT_EQ(hidden(p), Names{});
}

TEST_F(LineOfSightTest, Range) {
  // Distances from the sensor: hand 2.413, mid 3.000, root and top 3.015.
  LineOfSightParams p = fixed_sensor();
  p.range_m = 3.01;
  EXPECT_EQ(hidden(p), (Names{"root", "top"}));
  p.range_m = 2.9;
  EXPECT_EQ(hidden(p), (Names{"root", "mid", "top"}));
  p.range_m = 2.4;
  EXPECT_EQ(hidden(p), (Names{"root", "mid", "top", "hand"}));
}

TEST_F(LineOfSightTest, SelfOcclusionOnlyWhenEnabled) {
  // The hand sphere lies on the root's ray; each joint's own and parent capsules never count.
  LineOfSightParams p = fixed_sensor();
  EXPECT_EQ(hidden(p), Names{});
  p.self_occlusion = true;
  EXPECT_EQ(hidden(p), Names{"root"});
  // Seen from the other side, the ray to the hand crosses the root capsule (z 1.09 at x = 0).
  p.position = Vec3d(-2.85, 0, 1.3);
  p.look_at = Vec3d(0, 0, 1.3);
  EXPECT_EQ(hidden(p), Names{"hand"});
  p.self_occlusion = false;
  EXPECT_EQ(hidden(p), Names{});
}

TEST_F(LineOfSightTest, FloorHidesOnlyWhatIsBelowIt) {
  LineOfSightParams p = fixed_sensor();
  joint_world_[0] = Vec3d(0, 0, -0.3);  // pretend the root sank through the floor
  joint_world_[1] = Vec3d(0, 0, 0.05);  // and the mid joint sits just above it
  EXPECT_EQ(hidden(p), Names{"root"});
}

TEST_F(LineOfSightTest, MountedSensorFollowsItsBody) {
  LineOfSightParams p;
  p.mount_body = "robot";
  p.position = Vec3d(0.15, 0, 0);  // just in front of the base box
  p.forward_local = Vec3d(1, 0, 0);

  place_robot(Vec3d(-3, 0, 1.3), 0);  // facing +x, towards the chain
  SensorPose pose = sensor_pose(p, model_.get(), data_.get());
  EXPECT_NEAR((pose.position - Vec3d(-2.85, 0, 1.3)).norm(), 0, 1e-9);
  EXPECT_NEAR((pose.axis - Vec3d(1, 0, 0)).norm(), 0, 1e-9);
  EXPECT_EQ(hidden(p), Names{});

  place_robot(Vec3d(-3, 0, 1.3), 180);  // turned away
  EXPECT_EQ(hidden(p), (Names{"root", "mid", "top", "hand"}));

  place_robot(Vec3d(0, -3, 1.3), 90);  // moved and facing +y
  pose = sensor_pose(p, model_.get(), data_.get());
  EXPECT_NEAR((pose.position - Vec3d(0, -2.85, 1.3)).norm(), 0, 1e-9);
  EXPECT_NEAR((pose.axis - Vec3d(0, 1, 0)).norm(), 0, 1e-9);
  EXPECT_EQ(hidden(p), Names{});
}

TEST_F(LineOfSightTest, RobotGeomsBlockButTheMountBodyDoesNot) {
  LineOfSightParams p;
  p.mount_body = "robot";
  p.position = Vec3d(0, 0, 0);  // inside the base box, which the rays ignore
  place_robot(Vec3d(-3, 0, 1.3), 0);
  EXPECT_EQ(hidden(p), Names{});
  data_->qpos[arm_qpos_] = 0;  // the arm plate slides in front of the sensor
  forward();
  EXPECT_EQ(hidden(p), (Names{"root", "mid", "top", "hand"}));
}

TEST_F(LineOfSightTest, SensorInsideAGeomIsReported) {
  const mjModel* m = model_.get();
  const mjData* d = data_.get();
  const int robot = mj_name2id(m, mjOBJ_BODY, "robot");
  auto message = [&](const Vec3d& pos, int mount) -> std::string {
    try {
      check_sensor_clear(m, d, pos, mount);
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(message(Vec3d(3, 0, 1.3), -1), "");
  EXPECT_EQ(message(Vec3d(-3, 0, 1.3), robot), "");  // own body excluded
  EXPECT_EQ(message(Vec3d(-3, 0, 1.3), -1),
            "sensor at (-3.000, 0.000, 1.300) is inside geom 'robot_base'");
  EXPECT_NE(message(Vec3d(0.02, 0, 1.45), -1).find("'mid_capsule'"), std::string::npos);
  EXPECT_NE(message(Vec3d(1.5, 3.1, 1.3), -1).find("'box_geom'"), std::string::npos);
  EXPECT_NE(message(Vec3d(2, 0, -0.1), -1).find("'floor'"), std::string::npos);
  EXPECT_EQ(message(Vec3d(2, 0, 0.01), -1), "");
}

TEST_F(LineOfSightTest, ErrorsNameTheProblem) {
  LineOfSightParams p = fixed_sensor();
  p.mount_body = "no_such_body";
  auto m = make_line_of_sight(p);
  Observation o = full_obs(skeleton_);
  EXPECT_THROW(m->apply(ctx(), &o), Error);
  SensorContext bare;
  bare.skeleton = &skeleton_;
  EXPECT_THROW(make_line_of_sight(fixed_sensor())->apply(bare, &o), Error);
  p = fixed_sensor();
  p.fov_deg = 0;
  EXPECT_THROW(make_line_of_sight(p), Error);
}

// ---------------------------------------------------------------------------------------------
// Rotation noise

std::vector<Quatd> some_rotations(int n) {
  std::vector<Quatd> q;
  for (int j = 0; j < n; ++j) q.push_back(quat_axis_angle<double>(Vec3d(1, 2, 3 - j), 0.1 * j));
  return q;
}

TEST(RotationNoise, PerturbationIsIsotropicWithVarianceSigmaSquared) {
  const Skeleton sk = h36m_skeleton();
  const double sigma = 0.05;
  auto m = make_rotation_noise(sigma, 5);
  const std::vector<Quatd> base = some_rotations(sk.num_joints());
  double sum_sq_angle = 0;
  Vec3d sum = Vec3d::Zero(), sum_sq = Vec3d::Zero();
  long n = 0;
  for (int t = 0; t < 2000; ++t) {
    Observation o = full_obs(sk);
    o.local = base;
    m->apply(ctx_at(sk, t), &o);
    for (int j = 0; j < sk.num_joints(); ++j) {
      // Left-multiplied: the perturbation is local * base^-1.
      const Vec3d e = quat_log(quat_mul(o.local[j], quat_conj(base[j])));
      sum_sq_angle += e.squaredNorm();
      sum += e;
      sum_sq += e.cwiseProduct(e);
      ++n;
    }
  }
  EXPECT_NEAR(sum_sq_angle / n, 3 * sigma * sigma, 0.05 * 3 * sigma * sigma);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(sum_sq[i] / n, sigma * sigma, 0.05 * sigma * sigma) << "axis " << i;
    EXPECT_NEAR(sum[i] / n, 0, 5 * sigma / std::sqrt(static_cast<double>(n))) << "axis " << i;
  }
}

TEST(RotationNoise, OccludedJointsAndZeroSigmaAreUntouched) {
  const Skeleton sk = h36m_skeleton();
  const std::vector<Quatd> base = some_rotations(sk.num_joints());
  auto noisy = make_rotation_noise(0.1, 9);
  Observation o = full_obs(sk);
  o.local = base;
  for (int j = 0; j < sk.num_joints(); j += 3) o.visible[j] = 0;
  noisy->apply(ctx_at(sk, 0), &o);
  for (int j = 0; j < sk.num_joints(); ++j) {
    if (!o.visible[j])
      EXPECT_EQ(o.local[j], base[j]) << j;
    else
      EXPECT_GT((o.local[j] - base[j]).norm(), 1e-6) << j;
  }
  auto zero = make_rotation_noise(0.0, 9);
  Observation z = full_obs(sk);
  z.local = base;
  zero->apply(ctx_at(sk, 0), &z);
  EXPECT_EQ(z.local, base);
  EXPECT_THROW(make_rotation_noise(-0.1, 0), Error);
}

TEST(RotationNoise, DrawsDoNotDependOnVisibility) {
  // Joint 5 gets the same noise whether or not other joints were hidden on earlier steps.
  const Skeleton sk = h36m_skeleton();
  auto a = make_rotation_noise(0.1, 21), b = make_rotation_noise(0.1, 21),
       c = make_rotation_noise(0.1, 22);
  for (int t = 0; t < 50; ++t) {
    Observation oa = full_obs(sk), ob = full_obs(sk), oc = full_obs(sk);
    for (int j = 0; j < sk.num_joints(); ++j) ob.visible[j] = j == 5 || (t + j) % 2;
    a->apply(ctx_at(sk, t), &oa);
    b->apply(ctx_at(sk, t), &ob);
    c->apply(ctx_at(sk, t), &oc);
    EXPECT_EQ(oa.local[5], ob.local[5]) << t;
    EXPECT_NE(oa.local[5], oc.local[5]) << t;
  }
}

// ---------------------------------------------------------------------------------------------
// Dropped frames

std::vector<bool> dropped_sequence(double rate, uint64_t seed, int steps) {
  const Skeleton sk = h36m_skeleton();
  auto m = make_dropped_frames(rate, seed);
  std::vector<bool> out;
  for (int t = 0; t < steps; ++t) {
    Observation o = full_obs(sk);
    m->apply(ctx_at(sk, t), &o);
    EXPECT_EQ(o.visible_count(), sk.num_joints());  // the mask is not its business
    out.push_back(o.dropped);
  }
  return out;
}

TEST(DroppedFrames, FractionAndReproducibility) {
  const std::vector<bool> a = dropped_sequence(0.25, 4, 20000);
  const double frac = std::count(a.begin(), a.end(), true) / 20000.0;
  EXPECT_NEAR(frac, 0.25, 0.015);  // 5 standard deviations
  EXPECT_EQ(a, dropped_sequence(0.25, 4, 20000));
  EXPECT_NE(a, dropped_sequence(0.25, 5, 20000));
  const std::vector<bool> none = dropped_sequence(0.0, 4, 1000);
  EXPECT_EQ(std::count(none.begin(), none.end(), true), 0);
  const std::vector<bool> all = dropped_sequence(1.0, 4, 1000);
  EXPECT_EQ(std::count(all.begin(), all.end(), true), 1000);
  EXPECT_THROW(make_dropped_frames(1.5, 0), Error);
}

// ---------------------------------------------------------------------------------------------
// Composition

std::vector<Mask> run_stack(OcclusionStack& s, const Skeleton& sk, int steps,
                            std::vector<bool>* dropped = nullptr) {
  std::vector<Mask> out;
  for (int t = 0; t < steps; ++t) {
    Observation o = full_obs(sk);
    s.apply(ctx_at(sk, t), &o);
    out.push_back(o.visible);
    if (dropped) dropped->push_back(o.dropped);
  }
  return out;
}

TEST(OcclusionStack, ComposesReproduciblyAndIndependently) {
  const Skeleton sk = h36m_skeleton();
  RandomDropoutParams p;
  p.rate = 0.3;
  const std::vector<LimbWindow> windows = {{"right_arm", 2000, 6000}};

  auto dropout_and_limbs = [&] {
    OcclusionStack s;
    s.add(make_random_dropout(p, 11));
    s.add(make_limb_occlusion(sk, windows));
    return s;
  };
  OcclusionStack a = dropout_and_limbs(), b = dropout_and_limbs();
  const std::vector<Mask> ma = run_stack(a, sk, 400);
  EXPECT_EQ(ma, run_stack(b, sk, 400));

  // A dropped-frames model after dropout changes no mask, and does drop frames.
  OcclusionStack c;
  c.add(make_random_dropout(p, 11));
  c.add(make_dropped_frames(0.5, 12));
  c.add(make_limb_occlusion(sk, windows));
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c.at(1).name(), "dropped_frames");
  std::vector<bool> dropped;
  EXPECT_EQ(run_stack(c, sk, 400, &dropped), ma);
  EXPECT_GT(std::count(dropped.begin(), dropped.end(), true), 100);

  // Dropout placed after the limb model still hides exactly what it hides alone.
  OcclusionStack limbs_only, dropout_only, limbs_then_dropout;
  limbs_only.add(make_limb_occlusion(sk, windows));
  dropout_only.add(make_random_dropout(p, 11));
  limbs_then_dropout.add(make_limb_occlusion(sk, windows));
  limbs_then_dropout.add(make_random_dropout(p, 11));
  const auto ml = run_stack(limbs_only, sk, 400), md = run_stack(dropout_only, sk, 400),
             mld = run_stack(limbs_then_dropout, sk, 400);
  for (int t = 0; t < 400; ++t)
    for (int j = 0; j < sk.num_joints(); ++j)
      ASSERT_EQ(mld[t][j], ml[t][j] && md[t][j]) << "step " << t << " joint " << j;
  EXPECT_NE(ml, mld);
}

}  // namespace
}  // namespace motron::scenarios
