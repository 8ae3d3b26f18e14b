#include <gtest/gtest.h>

#include "motron/error.h"
#include "motron/kinematics.h"
#include "motron/skeleton.h"

namespace motron {
namespace {

TEST(Skeleton, SideStripping) {
  EXPECT_EQ(strip_side("LeftArm"), "Arm");
  EXPECT_EQ(strip_side("RightUpLeg"), "UpLeg");
  EXPECT_EQ(strip_side("Shoulder_L"), "Shoulder");
  EXPECT_EQ(strip_side("UpperArm_R"), "UpperArm");
  EXPECT_EQ(strip_side("Hips"), "Hips");
  EXPECT_EQ(strip_side("Leftover"), "Leftover");
  EXPECT_EQ(side_of("LeftArm"), 1);
  EXPECT_EQ(side_of("Hand_R"), -1);
  EXPECT_EQ(side_of("Spine"), 0);
}

TEST(Skeleton, H36mMatchesSpecTable) {
  const Skeleton s = h36m_skeleton();
  s.validate();
  EXPECT_EQ(s.num_joints(), 32);
  const std::vector<int> dyn = s.dynamic_joints();
  const std::vector<int> expect_dyn = {1, 2, 3, 4, 6, 7, 8, 9, 11, 12,
                                       13, 14, 16, 17, 18, 19, 24, 25, 26, 27};
  EXPECT_EQ(dyn, expect_dyn);
  const std::vector<int> expect_types = {0, 1, 2, 3, 0, 1, 2, 3, 4, 5,
                                         6, 7, 8, 9, 10, 11, 8, 9, 10, 11};
  EXPECT_EQ(s.node_types(), expect_types);
  EXPECT_EQ(s.num_node_types(), 12);
  EXPECT_NEAR(s.offsets[2][1], -0.442894612, 1e-12);
  EXPECT_EQ(s.mirror[1], 6);
  EXPECT_EQ(s.mirror[27], 19);
  EXPECT_EQ(s.mirror[13], 13);
}

TEST(Skeleton, H36mDynamicRootHasThirteenTypes) {
  const Skeleton s = h36m_skeleton(true);
  EXPECT_EQ(s.dynamic_joints().size(), 21u);
  EXPECT_EQ(s.num_node_types(), 13);
  EXPECT_EQ(s.node_types()[0], 0);
  EXPECT_EQ(s.node_types()[1], 1);
  EXPECT_NE(s.signature(), h36m_skeleton(false).signature());
}

TEST(Skeleton, ValidateRejectsBadParents) {
  Skeleton s = h36m_skeleton();
  s.parents[3] = 5;
  EXPECT_THROW(s.validate(), Error);
  s = h36m_skeleton();
  s.mirror[1] = 2;
  EXPECT_THROW(s.validate(), Error);
}

TEST(Kinematics, RestPoseOffsetsAccumulate) {
  const Skeleton s = h36m_skeleton();
  std::vector<Quatd> local(32, quat_identity<double>());
  std::vector<Vec3d> pos(32);
  std::vector<Quatd> rot(32);
  forward_kinematics<double>(s, local.data(), Vec3d(1, 2, 3), false, pos.data(), rot.data());
  EXPECT_LT((pos[0] - Vec3d(1, 2, 3)).norm(), 1e-15);
  EXPECT_NEAR(pos[3][1], 2 - 0.442894612 - 0.454206447, 1e-12);
  // Bending the right hip by 90 degrees about x swings the knee offset from -y to -z.
  local[1] = quat_exp(Vec3d(M_PI / 2, 0, 0));
  forward_kinematics<double>(s, local.data(), Vec3d::Zero(), false, pos.data(), rot.data());
  EXPECT_LT((pos[2] - pos[1] - Vec3d(0, 0, -0.442894612)).norm(), 1e-12);
}

}  // namespace
}  // namespace motron
