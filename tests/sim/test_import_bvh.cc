// BVH import through assimp. The first test proves the rotation order, the axes and the
// position-channel semantics with an independent parse of the MOTION section of a real Bandai
// file, not through assimp.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "../test_util.h"
#include "motron/error.h"
#include "motron/kinematics.h"
#include "motron/sim/file_reader.h"
#include "motron/sim/mocap_import.h"

namespace motron::sim {
namespace {

const std::string kWalk = "assets/mocap/dataset-2_walk_normal_001.bvh.gz";
const std::string kBow = "assets/mocap/dataset-1_bow_normal_001.bvh.gz";

// A minimal independent BVH reader: hierarchy (names, parents, offsets, channel names) and the
// frame values, in file order. End sites are named like assimp does ("EndSite_<parent>").
struct RawBvh {
  std::vector<std::string> names;
  std::vector<int> parents;
  std::vector<Eigen::Vector3d> offsets;
  std::vector<std::vector<std::string>> channels;
  std::vector<std::vector<double>> frames;
};

RawBvh parse_raw(const std::string& text) {
  RawBvh b;
  std::istringstream in(text);
  std::string tok;
  std::vector<int> stack;
  int pending = -1;
  while (in >> tok && tok != "MOTION") {
    if (tok == "ROOT" || tok == "JOINT" || tok == "End") {
      std::string name;
      in >> name;
      if (tok == "End") name = "EndSite_" + b.names[stack.back()];
      b.names.push_back(name);
      b.parents.push_back(stack.empty() ? -1 : stack.back());
      b.offsets.push_back(Eigen::Vector3d::Zero());
      b.channels.emplace_back();
      pending = static_cast<int>(b.names.size()) - 1;
    } else if (tok == "{") {
      stack.push_back(pending);
    } else if (tok == "}") {
      stack.pop_back();
    } else if (tok == "OFFSET") {
      in >> b.offsets[stack.back()][0] >> b.offsets[stack.back()][1] >> b.offsets[stack.back()][2];
    } else if (tok == "CHANNELS") {
      int n;
      in >> n;
      for (int i = 0; i < n; ++i) {
        in >> tok;
        b.channels[stack.back()].push_back(tok);
      }
    }
  }
  size_t nvalues = 0;
  for (const auto& c : b.channels) nvalues += c.size();
  int frames;
  in >> tok >> frames >> tok >> tok >> tok;  // "Frames: N Frame Time: dt"
  for (int f = 0; f < frames; ++f) {
    std::vector<double> v(nvalues);
    for (double& x : v) in >> x;
    b.frames.push_back(v);
  }
  return b;
}

enum class Order { kListed, kReversed };

// World transforms (BVH frame, cm) of every raw joint at one frame. Position channels replace
// the OFFSET when `replace` is true, else they are added to it. Rotation channels compose as
// intrinsic rotations in the listed order (R = R1 R2 R3) or reversed.
void raw_world(const RawBvh& b, int frame, Order order, bool replace,
               std::vector<Eigen::Vector3d>* pos, std::vector<Eigen::Matrix3d>* rot) {
  const size_t J = b.names.size();
  pos->assign(J, Eigen::Vector3d::Zero());
  rot->assign(J, Eigen::Matrix3d::Identity());
  size_t k = 0;
  for (size_t j = 0; j < J; ++j) {
    Eigen::Vector3d t = b.offsets[j];
    bool has_pos = false;
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    std::vector<Eigen::Matrix3d> rs;
    for (const std::string& c : b.channels[j]) {
      const double v = b.frames[frame][k++];
      const double a = v * M_PI / 180.0;
      if (c == "Xposition") p.x() = v, has_pos = true;
      if (c == "Yposition") p.y() = v, has_pos = true;
      if (c == "Zposition") p.z() = v, has_pos = true;
      if (c == "Xrotation") rs.push_back(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).matrix());
      if (c == "Yrotation") rs.push_back(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).matrix());
      if (c == "Zrotation") rs.push_back(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).matrix());
    }
    if (has_pos) t = replace ? p : Eigen::Vector3d(t + p);
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    if (order == Order::kReversed) std::reverse(rs.begin(), rs.end());
    for (const auto& r : rs) R = R * r;
    const int par = b.parents[j];
    if (par < 0) {
      (*pos)[j] = t;
      (*rot)[j] = R;
    } else {
      (*pos)[j] = (*pos)[par] + (*rot)[par] * t;
      (*rot)[j] = (*rot)[par] * R;
    }
  }
}

// Largest distance between the clip's world joint positions and the raw parse's (converted to
// metres and Z-up), over the given frames.
double max_position_error(const Clip& clip, const RawBvh& raw, const std::vector<int>& frames,
                          Order order, bool replace) {
  const Mat3d A = y_up_to_z_up();
  double worst = 0;
  for (int f : frames) {
    std::vector<Eigen::Vector3d> pos;
    std::vector<Eigen::Matrix3d> rot;
    raw_world(raw, f, order, replace, &pos, &rot);
    const std::vector<Vec3d> cp = clip_frame_positions(clip, f);
    for (int j = 0; j < clip.num_joints(); ++j) {
      const auto it = std::find(raw.names.begin(), raw.names.end(), clip.skeleton.joints[j]);
      EXPECT_NE(it, raw.names.end()) << clip.skeleton.joints[j];
      if (it == raw.names.end()) continue;
      const Vec3d expect = A * pos[it - raw.names.begin()] * 0.01;
      worst = std::max(worst, (cp[j] - expect).norm());
    }
  }
  return worst;
}

TEST(ImportBvh, RotationOrderAxesAndPositionChannelsMatchIndependentParse) {
  for (const std::string rel : {kWalk, kBow}) {
    const std::string path = test::source_path(rel);
    const Clip clip = import_bvh(path);
    const RawBvh raw = parse_raw(read_file_contents(path));
    ASSERT_EQ(static_cast<int>(raw.frames.size()), clip.num_frames());
    const std::vector<int> frames = {0, 1, 17, clip.num_frames() / 2, clip.num_frames() - 1};

    // World joint positions agree to float precision (assimp parses 32-bit floats).
    EXPECT_LT(max_position_error(clip, raw, frames, Order::kListed, true), 1e-4) << rel;
    // The alternatives are clearly wrong, so the comparison above is discriminative.
    EXPECT_GT(max_position_error(clip, raw, frames, Order::kReversed, true), 0.02) << rel;
    EXPECT_GT(max_position_error(clip, raw, frames, Order::kListed, false), 0.5) << rel;

    // Local rotations: R = Rz(z) Rx(x) Ry(y) for "Zrotation Xrotation Yrotation"; the root's
    // rotation is y_up_to_z_up * R(joint_Root) * R(Hips).
    const Mat3d A = y_up_to_z_up();
    for (int f : frames) {
      std::vector<Eigen::Vector3d> pos;
      std::vector<Eigen::Matrix3d> rot;
      raw_world(raw, f, Order::kListed, true, &pos, &rot);
      for (int j = 0; j < clip.num_joints(); ++j) {
        const int r = static_cast<int>(
            std::find(raw.names.begin(), raw.names.end(), clip.skeleton.joints[j]) -
            raw.names.begin());
        const int rp = raw.parents[r];
        const Mat3d expect = j == 0 ? Mat3d(A * rot[r]) : Mat3d(rot[rp].transpose() * rot[r]);
        const Mat3d got = quat_to_matrix(clip.rotation(f, j));
        EXPECT_LT((got - expect).cwiseAbs().maxCoeff(), 2e-5)
            << rel << " frame " << f << " joint " << clip.skeleton.joints[j];
      }
    }
  }
}

TEST(ImportBvh, BandaiSkeletonStructure) {
  // Set 2: 22 BVH joints, zero-offset end sites -> 21 clip joints (joint_Root folded).
  const Clip walk = import_bvh(test::source_path(kWalk));
  EXPECT_EQ(walk.skeleton.name, "bandai");
  EXPECT_EQ(walk.fps, 30.0);
  EXPECT_EQ(walk.num_joints(), 21);
  EXPECT_EQ(walk.skeleton.joints[0], "Hips");
  EXPECT_EQ(walk.skeleton.index_of("joint_Root"), -1);
  EXPECT_EQ(walk.skeleton.dynamic_joints().size(), 21u);  // the root is dynamic too
  // Set 1: the five end sites have non-zero offsets and are kept as static joints.
  const Clip bow = import_bvh(test::source_path(kBow));
  EXPECT_EQ(bow.num_joints(), 26);
  const int head_end = bow.skeleton.index_of("EndSite_Head");
  ASSERT_GE(head_end, 0);
  EXPECT_TRUE(bow.skeleton.is_static[head_end]);
  EXPECT_NEAR(bow.skeleton.offsets[head_end].norm(), 0.10, 1e-9);  // 10 cm in the file
  EXPECT_EQ(bow.skeleton.dynamic_joints().size(), 21u);
  // Offsets in metres: Spine 15.7357 cm from Hips.
  EXPECT_NEAR(walk.skeleton.offsets[walk.skeleton.index_of("Spine")].x(), 0.157357, 1e-6);
  // Mirror pairs from the names; end sites pair through their parents' names.
  const Skeleton& s = bow.skeleton;
  EXPECT_EQ(s.mirror[s.index_of("Shoulder_L")], s.index_of("Shoulder_R"));
  EXPECT_EQ(s.mirror[s.index_of("Toes_R")], s.index_of("Toes_L"));
  EXPECT_EQ(s.mirror[s.index_of("EndSite_Hand_L")], s.index_of("EndSite_Hand_R"));
  EXPECT_EQ(s.mirror[0], 0);
  // Node types: left and right share a type (Shoulder_L, Shoulder_R -> "Shoulder").
  EXPECT_EQ(s.num_node_types(), 13);
}

TEST(ImportBvh, ZUpMetresAndFloor) {
  const Clip walk = import_bvh(test::source_path(kWalk));
  double min_toe = 1e9;
  for (int f = 0; f < walk.num_frames(); ++f) {
    const std::vector<Vec3d> p = clip_frame_positions(walk, f);
    min_toe = std::min({min_toe, p[walk.skeleton.index_of("Toes_L")].z(),
                        p[walk.skeleton.index_of("Toes_R")].z()});
    EXPECT_GT(p[walk.skeleton.index_of("Head")].z() - p[walk.skeleton.index_of("Foot_L")].z(), 1.0);
  }
  EXPECT_NEAR(walk.root_translation[0].z(), 0.93, 0.08);  // hip height, metres, up = +z
  EXPECT_NEAR(min_toe, 0.0, 0.06);                        // the data's floor is y = 0
  // Walking: the root travels horizontally, not vertically.
  const Vec3d travel = walk.root_translation.back() - walk.root_translation.front();
  EXPECT_GT(travel.head<2>().norm(), 1.0);
  EXPECT_LT(std::abs(travel.z()), 0.1);
}

TEST(ImportBvh, TranslatingJointRootIsFoldedIntoTheRoot) {
  // In this clip joint_Root carries the travel while Hips' horizontal channels stay put.
  MOTRON_REQUIRE_SHARED(path, "bandai/set1/data/dataset-1_walk_normal_002.bvh.gz");
  const Clip clip = import_bvh(path);
  const RawBvh raw = parse_raw(read_file_contents(path));
  double root_span = 0, hips_span = 0;
  for (const auto& fr : raw.frames) {
    root_span = std::max(root_span, std::hypot(fr[0] - raw.frames[0][0], fr[2] - raw.frames[0][2]));
    hips_span = std::max(hips_span, std::hypot(fr[6] - raw.frames[0][6], fr[8] - raw.frames[0][8]));
  }
  EXPECT_GT(root_span, 100.0);  // cm
  EXPECT_LT(hips_span, 5.0);
  const Vec3d travel = clip.root_translation.back() - clip.root_translation.front();
  EXPECT_GT(travel.head<2>().norm(), 1.0);
  EXPECT_LT(max_position_error(clip, raw, {0, clip.num_frames() / 3, clip.num_frames() - 1},
                               Order::kListed, true),
            1e-4);
}

// ---------------------------------------------------------------- the importer's stages, on
// small hand-written files: which joint becomes the clip root, which joints are kept, the bone
// offsets, the frame rate.

// A body under a translating top joint (as Bandai's joint_Root above Hips): Top -> Hips, which
// branches into Leg_L (end site 40 cm down) and Leg_R (end site of zero offset).
std::string branching_bvh(const std::string& frame_time) {
  return "HIERARCHY\n"
         "ROOT Top\n{\n  OFFSET 0 0 0\n"
         "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
         "  JOINT Hips\n  {\n    OFFSET 0 90 0\n    CHANNELS 3 Zrotation Xrotation Yrotation\n"
         "    JOINT Leg_L\n    {\n      OFFSET 10 0 0\n"
         "      CHANNELS 3 Zrotation Xrotation Yrotation\n"
         "      End Site\n      {\n        OFFSET 0 -40 0\n      }\n    }\n"
         "    JOINT Leg_R\n    {\n      OFFSET -10 0 0\n"
         "      CHANNELS 3 Zrotation Xrotation Yrotation\n"
         "      End Site\n      {\n        OFFSET 0 0 0\n      }\n    }\n  }\n}\n"
         "MOTION\nFrames: 2\nFrame Time: " +
         frame_time +
         "\n"
         "1 2 3 0 0 0 0 0 0 10 0 0 0 0 0\n"
         "5 2 3 0 0 0 0 0 0 20 0 0 0 0 0\n";
}

TEST(ImportBvh, SingleChildTopJointFoldsIntoTheBranchingRoot) {
  const Clip c = import_bvh_text(branching_bvh("0.0333333"), "mem.bvh");
  // Top is folded into the root; the zero-offset end site adds no joint, the other one does.
  EXPECT_EQ(c.skeleton.joints,
            (std::vector<std::string>{"Hips", "Leg_L", "EndSite_Leg_L", "Leg_R"}));
  EXPECT_EQ(c.skeleton.parents, (std::vector<int>{-1, 0, 1, 0}));
  EXPECT_EQ(c.skeleton.is_static, (std::vector<bool>{false, false, true, false}));
  EXPECT_EQ(c.skeleton.name, "bvh");
  // Offsets in metres in the parent's (BVH) frame; the root's is unused.
  EXPECT_LT((c.skeleton.offsets[1] - Vec3d(0.1, 0, 0)).norm(), 1e-7);
  EXPECT_LT((c.skeleton.offsets[2] - Vec3d(0, -0.4, 0)).norm(), 1e-7);
  EXPECT_LT((c.skeleton.offsets[3] - Vec3d(-0.1, 0, 0)).norm(), 1e-7);
  // The root's world position: Top's position channels plus Hips' offset, Z-up metres.
  ASSERT_EQ(c.num_frames(), 2);
  const Mat3d A = y_up_to_z_up();
  EXPECT_LT((c.root_translation[0] - A * Vec3d(0.01, 0.92, 0.03)).norm(), 1e-7);
  EXPECT_LT((c.root_translation[1] - A * Vec3d(0.05, 0.92, 0.03)).norm(), 1e-7);
  // Leg_L's Zrotation of 10 then 20 degrees.
  EXPECT_NEAR(std::abs(c.rotation(0, 1).dot(quat_axis_angle<double>(Vec3d::UnitZ(), M_PI / 18))),
              1.0, 1e-6);
  EXPECT_NEAR(std::abs(c.rotation(1, 1).dot(quat_axis_angle<double>(Vec3d::UnitZ(), M_PI / 9))),
              1.0, 1e-6);
  EXPECT_EQ(c.fps, 30.0);  // 0.0333333 s snapped to the integer rate
}

TEST(ImportBvh, UnbranchedChainKeepsItsRoot) {
  const std::string text =
      "HIERARCHY\nROOT A\n{\n  OFFSET 0 0 0\n"
      "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
      "  JOINT B\n  {\n    OFFSET 0 10 0\n    CHANNELS 3 Zrotation Xrotation Yrotation\n"
      "    JOINT C\n    {\n      OFFSET 0 10 0\n      CHANNELS 3 Zrotation Xrotation Yrotation\n"
      "      End Site\n      {\n        OFFSET 0 5 0\n      }\n    }\n  }\n}\n"
      "MOTION\nFrames: 1\nFrame Time: 0.13\n0 0 0 0 0 0 0 0 0 0 0 0\n";
  const Clip c = import_bvh_text(text, "chain.bvh");
  EXPECT_EQ(c.skeleton.joints, (std::vector<std::string>{"A", "B", "C", "EndSite_C"}));
  EXPECT_EQ(c.skeleton.parents, (std::vector<int>{-1, 0, 1, 2}));
  EXPECT_NEAR(c.fps, 1 / 0.13, 1e-4);  // not near an integer rate: kept
}

TEST(ImportBvh, NonPositiveFrameTimeNamesTheFile) {
  for (const std::string t : {"0", "-0.1"}) {
    try {
      import_bvh_text(branching_bvh(t), "mem.bvh");
      ADD_FAILURE() << "Frame Time: " << t << " imported";
    } catch (const Error& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("mem.bvh"), std::string::npos) << msg;
      EXPECT_NE(msg.find("frame time must be positive"), std::string::npos) << msg;
    }
  }
}

}  // namespace
}  // namespace motron::sim
