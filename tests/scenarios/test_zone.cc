// The collaborative zone per extent (scenarios/src/scene/zone.cc) on the two rigs the project ships:
// the Bandai BVH skeleton (assets/mocap) and the Human3.6M skeleton (forecasting/).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "motron/scenarios/scene/zone.h"
#include "motron/sim/mocap_import.h"
#include "scenario_test_util.h"

namespace motron::scenarios {
namespace {

std::vector<std::string> names(const Skeleton& s, const std::vector<int>& joints) {
  std::vector<std::string> out;
  for (int j : joints) out.push_back(s.joints[size_t(j)]);
  return out;
}

std::vector<std::string> zone(const Skeleton& s, const std::string& hand, ZoneExtent e) {
  const int j = s.index_of(hand);
  EXPECT_GE(j, 0) << hand;
  return names(s, handover_zone(s, j, e));
}

// Bandai: ... Chest > Shoulder_R > UpperArm_R > LowerArm_R > Hand_R. The BVH Hand_R joint sits
// at the wrist, and the rig's end sites have zero offset, so the importer drops them: the hand
// zone is that one point (its body_radius_m sphere covers the palm).
TEST(HandoverZone, BandaiSkeleton) {
  const Skeleton s = sim::import_clip(test::walk_clip()).skeleton;
  EXPECT_EQ(zone(s, "Hand_R", ZoneExtent::kHand), (std::vector<std::string>{"Hand_R"}));
  EXPECT_EQ(zone(s, "Hand_R", ZoneExtent::kForearm),
            (std::vector<std::string>{"LowerArm_R", "Hand_R"}));
  EXPECT_EQ(zone(s, "Hand_R", ZoneExtent::kArm),
            (std::vector<std::string>{"Shoulder_R", "UpperArm_R", "LowerArm_R", "Hand_R"}));
  EXPECT_TRUE(zone(s, "Hand_R", ZoneExtent::kNone).empty());
  // The left hand's zones stay on the left.
  EXPECT_EQ(zone(s, "Hand_L", ZoneExtent::kArm),
            (std::vector<std::string>{"Shoulder_L", "UpperArm_L", "LowerArm_L", "Hand_L"}));
}

// H3.6M: Spine1 > RightShoulder > RightArm > RightForeArm > RightHand > {RightHandThumb > Site,
// RightWristEnd > Site}. RightHand is the wrist point; the hand zone covers thumb and wrist end.
TEST(HandoverZone, H36mSkeleton) {
  const Skeleton s = h36m_skeleton();
  EXPECT_EQ(
      zone(s, "RightHand", ZoneExtent::kHand),
      (std::vector<std::string>{"RightHand", "RightHandThumb", "Site", "RightWristEnd", "Site"}));
  EXPECT_EQ(handover_zone(s, s.index_of("RightHand"), ZoneExtent::kHand),
            (std::vector<int>{27, 28, 29, 30, 31}));
  EXPECT_EQ(zone(s, "RightHand", ZoneExtent::kForearm),
            (std::vector<std::string>{"RightForeArm", "RightHand", "RightHandThumb", "Site",
                                      "RightWristEnd", "Site"}));
  EXPECT_EQ(zone(s, "RightHand", ZoneExtent::kArm),
            (std::vector<std::string>{"RightShoulder", "RightArm", "RightForeArm", "RightHand",
                                      "RightHandThumb", "Site", "RightWristEnd", "Site"}));
  EXPECT_TRUE(zone(s, "RightHand", ZoneExtent::kNone).empty());
  EXPECT_EQ(handover_zone(s, s.index_of("LeftHand"), ZoneExtent::kForearm),
            (std::vector<int>{18, 19, 20, 21, 22, 23}));
}

// A hand hung directly on an unsided joint: the forearm zone does not climb into the trunk.
TEST(HandoverZone, ForearmStopsAtTheMidline) {
  Skeleton s = h36m_skeleton();
  const int head = s.index_of("Head");
  EXPECT_EQ(handover_zone(s, head, ZoneExtent::kForearm),
            handover_zone(s, head, ZoneExtent::kHand));
  EXPECT_EQ(handover_zone(s, head, ZoneExtent::kArm), handover_zone(s, head, ZoneExtent::kHand));
}

}  // namespace
}  // namespace motron::scenarios
