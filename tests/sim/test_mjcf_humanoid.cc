#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "../test_util.h"
#include "motron/error.h"
#include "motron/sim/mjcf_humanoid.h"
#include "motron/sim/mocap_import.h"
#include "motron/sim/mujoco_util.h"

namespace motron::sim {
namespace {

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(HumanoidLayout, H36mNamesAreUniqueAndJointsCoverEverythingThatMoves) {
  const Skeleton s = h36m_skeleton();
  const HumanoidLayout layout = humanoid_layout(s);
  ASSERT_EQ(layout.names.size(), 32u);
  EXPECT_EQ(layout.names[0], "Hips");
  EXPECT_EQ(layout.names[5], "Site_5");
  EXPECT_EQ(layout.names[31], "Site_31");
  EXPECT_EQ(layout.names[20], "LeftHandThumb");
  EXPECT_EQ(std::set<std::string>(layout.names.begin(), layout.names.end()).size(), 32u);
  for (int j : s.dynamic_joints()) EXPECT_TRUE(layout.has_joint[j]) << s.joints[j];
  EXPECT_TRUE(layout.has_joint[0]);
  EXPECT_TRUE(layout.has_joint[20]);   // LeftHandThumb: static, but moves its Site
  EXPECT_TRUE(layout.has_joint[28]);   // RightHandThumb
  EXPECT_FALSE(layout.has_joint[22]);  // LeftWristEnd: its Site is at zero offset
  EXPECT_FALSE(layout.has_joint[5]);   // end sites never move anything
  int joints = 0;
  for (bool b : layout.has_joint) joints += b;
  EXPECT_EQ(s.dynamic_joints().size(), 20u);
  EXPECT_EQ(joints, 1 + 20 + 2);  // free root, 20 dynamic, 2 thumbs
  EXPECT_EQ(humanoid_layout(s, "h1/").names[5], "h1/Site_5");
}

TEST(HumanoidMjcf, H36mModelCompilesWithPlausibleMassAndRenderSize) {
  const Skeleton s = h36m_skeleton();
  ModelPtr m = load_model_string(humanoid_mjcf(s), "h36m humanoid");
  EXPECT_EQ(m->nbody, 33);  // world + one per joint
  EXPECT_EQ(m->njnt, 23);
  EXPECT_EQ(m->nq, 7 + 4 * 22);
  EXPECT_EQ(m->nv, 6 + 3 * 22);
  EXPECT_EQ(m->nsite, 32);
  EXPECT_EQ(m->vis.global.offwidth, 1280);
  EXPECT_EQ(m->vis.global.offheight, 720);
  EXPECT_EQ(mj_name2id(m.get(), mjOBJ_GEOM, "floor") >= 0, true);
  const double mass = mj_getTotalmass(m.get());
  EXPECT_GT(mass, 50.0);
  EXPECT_LT(mass, 80.0);
  for (int b = 1; b < m->nbody; ++b) {
    if (m->body_dofnum[b] > 0) {
      EXPECT_GT(m->body_mass[b], 0.0) << mj_id2name(m.get(), mjOBJ_BODY, b);
    }
  }
  // The default pose stands on the floor: no joint below z = 0, the lowest at z = 0.
  DataPtr d(mj_makeData(m.get()));
  mj_forward(m.get(), d.get());
  double zmin = 1e9;
  for (int b = 1; b < m->nbody; ++b) zmin = std::min(zmin, d->xpos[3 * b + 2]);
  EXPECT_NEAR(zmin, 0.0, 1e-9);
}

// A prefix renames, nothing else: the same bodies, joints, masses and default pose.
TEST(HumanoidMjcf, PrefixOnlyRenames) {
  const Skeleton s = h36m_skeleton();
  HumanoidOptions plain_opt;
  plain_opt.scene = false;
  HumanoidOptions opt = plain_opt;
  opt.prefix = "h1/";
  const std::string xml = humanoid_mjcf(s, opt);
  EXPECT_EQ(xml.find("floor"), std::string::npos);
  ModelPtr m = load_model_string(xml, "prefixed humanoid");
  ModelPtr plain = load_model_string(humanoid_mjcf(s, plain_opt), "unprefixed humanoid");
  EXPECT_GE(mj_name2id(m.get(), mjOBJ_BODY, "h1/Site_5"), 0);
  EXPECT_GE(mj_name2id(m.get(), mjOBJ_JOINT, "h1/Hips"), 0);
  EXPECT_LT(mj_name2id(m.get(), mjOBJ_BODY, "Hips"), 0);
  ASSERT_EQ(m->nbody, plain->nbody);
  EXPECT_EQ(m->njnt, plain->njnt);
  EXPECT_EQ(m->nq, plain->nq);
  EXPECT_EQ(m->ngeom, plain->ngeom);
  EXPECT_EQ(mj_getTotalmass(m.get()), mj_getTotalmass(plain.get()));
  DataPtr d(mj_makeData(m.get())), dp(mj_makeData(plain.get()));
  mj_kinematics(m.get(), d.get());
  mj_kinematics(plain.get(), dp.get());
  for (int b = 1; b < m->nbody; ++b) {
    const std::string name = mj_id2name(plain.get(), mjOBJ_BODY, b);
    const int pb = mj_name2id(m.get(), mjOBJ_BODY, ("h1/" + name).c_str());
    ASSERT_GE(pb, 0) << name;
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(d->xpos[3 * pb + c], dp->xpos[3 * b + c], 1e-12) << name;
  }
}

TEST(HumanoidMjcf, WritesAtomically) {
  const std::string dir = test::scratch_dir("humanoid_write");
  const std::string path = dir + "/h36m.xml";
  write_humanoid_mjcf(h36m_skeleton(), path);
  EXPECT_EQ(read_file(path), humanoid_mjcf(h36m_skeleton()));
  EXPECT_THROW(write_humanoid_mjcf(h36m_skeleton(), dir + "/no/such/dir/h.xml"), Error);
  // Atomic: only the final file is left (the temporary was renamed, none remains on failure).
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 1);
}

TEST(HumanoidMjcf, RejectsInvalidSkeleton) {
  Skeleton s = h36m_skeleton();
  s.parents[3] = 7;  // parent after child
  EXPECT_THROW(humanoid_mjcf(s), Error);
}

// Freshness of the committed h36m.xml (the one test of it): exactly what the generator produces
// today. (Its independent check: CommittedBandaiModelHasTheBvhOffsets below.)
TEST(HumanoidModels, CommittedH36mModelIsUpToDate) {
  const std::string path = test::source_path("humanoid_models/h36m.xml");
  EXPECT_TRUE(read_file(path) == humanoid_mjcf(h36m_skeleton()))
      << path << " is stale; regenerate with: build/motron-sim humanoid h36m --out " << path;
}

// Bandai: one hierarchy for 1618 of the 1629 clips (zero-offset end sites, dropped on import:
// 21 joints, bandai.xml) and one for 11 set-1 clips whose end sites have non-zero offsets (kept
// as static joints: 26 joints, bandai_end_sites.xml). Both are regenerated from shipped clips.
void expect_model_up_to_date(const std::string& model, const std::string& clip_rel) {
  const std::string path = test::source_path("humanoid_models/" + model);
  const std::string clip = test::source_path(clip_rel);
  const Skeleton s = import_bvh(clip).skeleton;
  EXPECT_TRUE(read_file(path) == humanoid_mjcf(s))
      << path << " is stale; regenerate with: build/motron-sim humanoid " << clip << " --out "
      << path;
}

TEST(HumanoidModels, CommittedBandaiModelsAreUpToDate) {
  expect_model_up_to_date("bandai.xml", "assets/mocap/dataset-2_walk_normal_001.bvh.gz");
  expect_model_up_to_date("bandai_end_sites.xml", "assets/mocap/dataset-1_bow_normal_001.bvh.gz");
}

// The JOINT names and OFFSETs (cm) of a gzipped BVH file, read as text (gzip -dc), not with the
// importer.
std::vector<std::pair<std::string, std::array<double, 3>>> bvh_offsets(const std::string& path) {
  std::vector<std::pair<std::string, std::array<double, 3>>> joints;
  FILE* p = popen(("gzip -dc '" + path + "'").c_str(), "r");
  if (!p) return joints;
  std::string text;
  char buf[4096];
  for (size_t n; (n = fread(buf, 1, sizeof(buf), p)) > 0;) text.append(buf, n);
  pclose(p);
  std::istringstream in(text.substr(0, text.find("MOTION")));
  std::string word, name;
  while (in >> word) {
    if (word == "JOINT") {
      in >> name;
    } else if (word == "OFFSET" && !name.empty()) {
      std::array<double, 3> o{};
      in >> o[0] >> o[1] >> o[2];
      joints.push_back({name, o});
      name.clear();  // an End Site's OFFSET follows no JOINT line
    }
  }
  return joints;
}

// The committed bandai.xml against the BVH file itself: one body per JOINT, each below the hips
// placed at its OFFSET in metres (the rig's axes are kept; the root's height is the model's).
TEST(HumanoidModels, CommittedBandaiModelHasTheBvhOffsets) {
  const auto joints =
      bvh_offsets(test::source_path("assets/mocap/dataset-2_walk_normal_001.bvh.gz"));
  ASSERT_EQ(joints.size(), 21u);
  EXPECT_EQ(joints[0].first, "Hips");
  const std::string xml = read_file(test::source_path("humanoid_models/bandai.xml"));
  size_t bodies = 0;
  for (size_t at = xml.find("<body "); at != std::string::npos; at = xml.find("<body ", at + 1))
    ++bodies;
  EXPECT_EQ(bodies, joints.size());
  for (size_t j = 1; j < joints.size(); ++j) {
    const std::string key = "<body name=\"" + joints[j].first + "\" pos=\"";
    const size_t at = xml.find(key);
    ASSERT_NE(at, std::string::npos) << joints[j].first;
    double pos[3];
    ASSERT_EQ(std::sscanf(xml.c_str() + at + key.size(), "%lf %lf %lf", &pos[0], &pos[1], &pos[2]),
              3)
        << joints[j].first;
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(pos[c], joints[j].second[size_t(c)] / 100, 1e-6) << joints[j].first << " " << c;
  }
}

TEST(HumanoidMjcf, BandaiModelHasAJointPerDynamicJointAndAHead) {
  const Skeleton s =
      import_bvh(test::source_path("assets/mocap/dataset-2_walk_normal_001.bvh.gz")).skeleton;
  ASSERT_EQ(s.num_joints(), 21);
  const HumanoidLayout layout = humanoid_layout(s);
  for (int j = 0; j < s.num_joints(); ++j)
    EXPECT_EQ(layout.has_joint[j], !s.is_static[j] || j == 0);
  ModelPtr m = load_model_string(humanoid_mjcf(s), "bandai humanoid");
  EXPECT_EQ(m->nq, 7 + 4 * 20);
  const double mass = mj_getTotalmass(m.get());
  EXPECT_GT(mass, 50.0);
  EXPECT_LT(mass, 80.0);
  // The head is a 10 cm sphere on the Head body.
  const int head = mj_name2id(m.get(), mjOBJ_BODY, "Head");
  ASSERT_GE(head, 0);
  bool sphere = false;
  for (int g = 0; g < m->ngeom; ++g)
    sphere |= m->geom_bodyid[g] == head && m->geom_type[g] == mjGEOM_SPHERE &&
              std::abs(m->geom_size[3 * g] - 0.1) < 1e-12;
  EXPECT_TRUE(sphere);
}

}  // namespace
}  // namespace motron::sim
