// The scenario robots (scenarios/robots/*.xml): names a scenario relies on, UR5e kinematics
// against an independent DH chain, datasheet limits, control authority, base velocity tracking.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "motron/sim/mujoco_util.h"

namespace motron::sim {
namespace {

constexpr double kPi = 3.141592653589793;

// UR5e standard DH parameters as published by Universal Robots (theta offsets are zero).
constexpr std::array<double, 6> kDhD = {0.1625, 0.0, 0.0, 0.1333, 0.0997, 0.0996};
constexpr std::array<double, 6> kDhA = {0.0, -0.425, -0.3922, 0.0, 0.0, 0.0};
constexpr std::array<double, 6> kDhAlpha = {kPi / 2, 0.0, 0.0, kPi / 2, -kPi / 2, 0.0};
// UR5e datasheet: working range +-360 deg (elbow: the cable routing limits it to +-180 deg),
// 180 deg/s on every joint, 150/150/150/28/28/28 N m.
const std::array<const char*, 6> kArmJoints = {"ur5e/shoulder_pan", "ur5e/shoulder_lift",
                                               "ur5e/elbow",        "ur5e/wrist_1",
                                               "ur5e/wrist_2",      "ur5e/wrist_3"};
constexpr std::array<double, 6> kArmRange = {2 * kPi, 2 * kPi, kPi, 2 * kPi, 2 * kPi, 2 * kPi};
constexpr std::array<double, 6> kArmTorque = {150, 150, 150, 28, 28, 28};
constexpr double kArmVelocityLimit = kPi;

std::string robot_path(const std::string& file) {
  return std::string(MOTRON_SOURCE_DIR) + "/scenarios/robots/" + file;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in) << path;
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string strip_comments(std::string xml) {
  for (std::size_t at = xml.find("<!--"); at != std::string::npos; at = xml.find("<!--", at)) {
    const std::size_t end = xml.find("-->", at);
    xml.erase(at, end == std::string::npos ? std::string::npos : end + 3 - at);
  }
  return xml;
}

// Inner text of the top-level <tag>...</tag>. The robot files have at most one of each section,
// and <default> nests named classes, hence the last closing tag.
std::string section(const std::string& xml, const std::string& tag) {
  const std::size_t open = xml.find("<" + tag + ">");
  if (open == std::string::npos) return "";
  const std::size_t begin = open + tag.size() + 2;
  const std::size_t end = xml.rfind("</" + tag + ">");
  return end == std::string::npos || end < begin ? "" : xml.substr(begin, end - begin);
}

// A scene built the way the scenario composer builds one: only the children of these sections
// survive, under the humanoid's compiler settings, next to a floor plane with MuJoCo's default
// collision bits (what the generated humanoid's floor uses).
std::string compose_scene(const std::vector<std::string>& files) {
  std::string out = "<mujoco model=\"scene\"><compiler angle=\"radian\" inertiafromgeom=\"true\"/>";
  for (const char* tag : {"default", "asset", "custom", "worldbody", "contact", "actuator"}) {
    out += std::string("<") + tag + ">";
    if (std::string(tag) == "worldbody")
      out += "<geom name=\"floor\" type=\"plane\" size=\"20 20 0.1\"/>";
    for (const std::string& f : files)
      out += section(strip_comments(read_text(robot_path(f))), tag);
    out += std::string("</") + tag + ">";
  }
  return out + "</mujoco>";
}

int id_of(const mjModel* m, mjtObj type, const std::string& name) {
  return mj_name2id(m, type, name.c_str());
}

bool has_prefix(const char* name, const std::string& prefix) {
  return std::string(name).rfind(prefix, 0) == 0;
}

// --- independent DH forward kinematics ---------------------------------------------------------

using Mat4 = std::array<double, 16>;  // row-major homogeneous transform

Mat4 mul(const Mat4& a, const Mat4& b) {
  Mat4 c{};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k) c[4 * i + j] += a[4 * i + k] * b[4 * k + j];
  return c;
}

// Rot_z(theta) Trans_z(d) Trans_x(a) Rot_x(alpha).
Mat4 dh(double theta, double d, double a, double alpha) {
  const double ct = std::cos(theta), st = std::sin(theta);
  const double ca = std::cos(alpha), sa = std::sin(alpha);
  return {ct, -st * ca, st * sa, a * ct, st, ct * ca, -ct * sa, a * st, 0, sa, ca, d, 0, 0, 0, 1};
}

Mat4 ur5e_flange(const std::array<double, 6>& q) {
  Mat4 t = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  for (int i = 0; i < 6; ++i) t = mul(t, dh(q[i], kDhD[i], kDhA[i], kDhAlpha[i]));
  return t;
}

// --- UR5e ---------------------------------------------------------------------------------------

class Ur5eTest : public ::testing::Test {
 protected:
  void SetUp() override {
    m_ = load_model_file(robot_path("ur5e.xml"));
    d_.reset(mj_makeData(m_.get()));
    for (int i = 0; i < 6; ++i) {
      joint_[i] = id_of(m_.get(), mjOBJ_JOINT, kArmJoints[i]);
      ASSERT_GE(joint_[i], 0) << kArmJoints[i];
    }
  }
  void set_q(const std::array<double, 6>& q) {
    for (int i = 0; i < 6; ++i) d_->qpos[m_->jnt_qposadr[joint_[i]]] = q[i];
  }
  ModelPtr m_;
  DataPtr d_;
  std::array<int, 6> joint_{};
};

TEST_F(Ur5eTest, HasTheNamedJointsActuatorsSitesAndAFixedBase) {
  EXPECT_EQ(m_->njnt, 6);
  EXPECT_EQ(m_->nq, 6);
  EXPECT_EQ(m_->nu, 6);
  for (int i = 0; i < 6; ++i) {
    const int j = joint_[i];
    EXPECT_EQ(m_->jnt_type[j], mjJNT_HINGE) << kArmJoints[i];
    // The joints come in chain order, so qpos follows shoulder_pan .. wrist_3.
    EXPECT_EQ(m_->jnt_qposadr[j], i) << kArmJoints[i];
    const std::string act = "ur5e/act_" + std::string(kArmJoints[i]).substr(5);
    const int a = id_of(m_.get(), mjOBJ_ACTUATOR, act);
    ASSERT_GE(a, 0) << act;
    EXPECT_EQ(m_->actuator_trntype[a], mjTRN_JOINT) << act;
    EXPECT_EQ(m_->actuator_trnid[2 * a], j) << act;
    // A position servo: force = kp * ctrl - kp * qpos (gain fixed, bias affine in qpos only).
    EXPECT_EQ(m_->actuator_dyntype[a], mjDYN_NONE) << act;
    EXPECT_EQ(m_->actuator_gaintype[a], mjGAIN_FIXED) << act;
    EXPECT_EQ(m_->actuator_biastype[a], mjBIAS_AFFINE) << act;
    const double kp = m_->actuator_gainprm[mjNGAIN * a];
    EXPECT_GT(kp, 0.0) << act;
    EXPECT_DOUBLE_EQ(m_->actuator_biasprm[mjNBIAS * a + 1], -kp) << act;
    EXPECT_GT(m_->dof_damping[m_->jnt_dofadr[j]], 0.0) << kArmJoints[i];
    if (i < 3)
      EXPECT_GE(kp, 2000.0) << act;
    else
      EXPECT_LT(kp, 2000.0) << act;
  }
  const int base = id_of(m_.get(), mjOBJ_BODY, "ur5e/base");
  ASSERT_GE(base, 0);
  EXPECT_EQ(m_->body_parentid[base], 0) << "ur5e/base must be a direct child of worldbody";
  EXPECT_EQ(m_->body_jntnum[base], 0) << "the base is fixed";
  for (const char* site : {"ur5e/tool", "ur5e/flange"})
    EXPECT_GE(id_of(m_.get(), mjOBJ_SITE, site), 0) << site;
  const int gripper = id_of(m_.get(), mjOBJ_BODY, "ur5e/gripper");
  ASSERT_GE(gripper, 0);
  EXPECT_EQ(m_->site_bodyid[id_of(m_.get(), mjOBJ_SITE, "ur5e/tool")], gripper);
  for (int b = 1; b < m_->nbody; ++b)
    EXPECT_TRUE(has_prefix(mj_id2name(m_.get(), mjOBJ_BODY, b), "ur5e/"))
        << mj_id2name(m_.get(), mjOBJ_BODY, b);
}

TEST_F(Ur5eTest, JointLimitsAndVelocityLimitsAreTheDatasheetValues) {
  for (int i = 0; i < 6; ++i) {
    const int j = joint_[i];
    EXPECT_TRUE(m_->jnt_limited[j]) << kArmJoints[i];
    EXPECT_NEAR(m_->jnt_range[2 * j], -kArmRange[i], 1e-12) << kArmJoints[i];
    EXPECT_NEAR(m_->jnt_range[2 * j + 1], kArmRange[i], 1e-12) << kArmJoints[i];
    const int a = i;  // actuators are declared in joint order (checked above)
    EXPECT_EQ(m_->actuator_trnid[2 * a], j);
    EXPECT_TRUE(m_->actuator_ctrllimited[a]);
    EXPECT_NEAR(m_->actuator_ctrlrange[2 * a], -kArmRange[i], 1e-12);
    EXPECT_NEAR(m_->actuator_ctrlrange[2 * a + 1], kArmRange[i], 1e-12);
    EXPECT_TRUE(m_->actuator_forcelimited[a]);
    EXPECT_DOUBLE_EQ(m_->actuator_forcerange[2 * a], -kArmTorque[i]);
    EXPECT_DOUBLE_EQ(m_->actuator_forcerange[2 * a + 1], kArmTorque[i]);
  }
  const int vel = id_of(m_.get(), mjOBJ_NUMERIC, "ur5e/velocity_limit");
  ASSERT_GE(vel, 0);
  ASSERT_EQ(m_->numeric_size[vel], 6);
  for (int i = 0; i < 6; ++i)
    EXPECT_NEAR(m_->numeric_data[m_->numeric_adr[vel] + i], kArmVelocityLimit, 1e-12) << i;
}

TEST_F(Ur5eTest, ForwardKinematicsEqualsTheDhChain) {
  const int flange = id_of(m_.get(), mjOBJ_SITE, "ur5e/flange");
  const int tool = id_of(m_.get(), mjOBJ_SITE, "ur5e/tool");
  const int offset_id = id_of(m_.get(), mjOBJ_NUMERIC, "ur5e/tool_offset");
  ASSERT_GE(offset_id, 0);
  const double tool_offset = m_->numeric_data[m_->numeric_adr[offset_id]];
  EXPECT_NEAR(tool_offset, 0.15, 1e-12);

  std::mt19937 rng(20220622);
  std::vector<std::array<double, 6>> configs(1, std::array<double, 6>{});  // the zero pose too
  for (int n = 0; n < 50; ++n) {
    std::array<double, 6> q{};
    for (int i = 0; i < 6; ++i)
      q[i] = std::uniform_real_distribution<double>(-kArmRange[i], kArmRange[i])(rng);
    configs.push_back(q);
  }
  double worst_pos = 0.0, worst_rot = 0.0;
  for (const auto& q : configs) {
    set_q(q);
    mj_kinematics(m_.get(), d_.get());
    const Mat4 t = ur5e_flange(q);
    const mjtNum* tm = d_->site_xmat + 9 * tool;
    for (int r = 0; r < 3; ++r) {
      // The flange point recovered from the tool site (tool offset along flange z) and the flange
      // site itself.
      const double from_tool = d_->site_xpos[3 * tool + r] - tool_offset * tm[3 * r + 2];
      worst_pos = std::max(worst_pos, std::abs(from_tool - t[4 * r + 3]));
      worst_pos = std::max(worst_pos, std::abs(d_->site_xpos[3 * flange + r] - t[4 * r + 3]));
      for (int c = 0; c < 3; ++c)
        worst_rot = std::max(worst_rot, std::abs(tm[3 * r + c] - t[4 * r + c]));
    }
  }
  std::printf(
      "UR5e FK vs DH over %zu configurations: max flange error %.3g m, max rotation "
      "matrix error %.3g\n",
      configs.size(), worst_pos, worst_rot);
  EXPECT_LT(worst_pos, 1e-6);
  EXPECT_LT(worst_rot, 1e-6);

  // The zero pose as UR documents it: arm stretched along -x, tool pointing along -y.
  set_q({});
  mj_kinematics(m_.get(), d_.get());
  EXPECT_NEAR(d_->site_xpos[3 * flange + 0], -0.425 - 0.3922, 1e-9);
  EXPECT_NEAR(d_->site_xpos[3 * flange + 1], -0.1333 - 0.0996, 1e-9);
  EXPECT_NEAR(d_->site_xpos[3 * flange + 2], 0.1625 - 0.0997, 1e-9);
}

// The link masses Universal Robots publishes with the UR5e DH parameters (kg, 3 decimals, cited
// in scenarios/robots/README.md) and the 0.5 kg gripper stand-in.
TEST_F(Ur5eTest, MassIsThatOfAUr5e) {
  const std::vector<std::pair<const char*, double>> published = {
      {"ur5e/base", 4.0},           {"ur5e/shoulder_link", 3.761}, {"ur5e/upper_arm_link", 8.058},
      {"ur5e/forearm_link", 2.846}, {"ur5e/wrist_1_link", 1.37},   {"ur5e/wrist_2_link", 1.3},
      {"ur5e/wrist_3_link", 0.365}, {"ur5e/gripper", 0.5}};
  double total = 0.0, arm = 0.0;
  for (int b = 1; b < m_->nbody; ++b) total += m_->body_mass[b];
  for (const auto& [name, kg] : published) {
    const int b = mj_name2id(m_.get(), mjOBJ_BODY, name);
    ASSERT_GE(b, 0) << name;
    EXPECT_NEAR(m_->body_mass[b], kg, 5e-4) << name;  // the published rounding
    if (std::string(name) != "ur5e/gripper") arm += m_->body_mass[b];
  }
  std::printf("UR5e total mass %.3f kg (arm %.3f kg)\n", total, arm);
  EXPECT_NEAR(total, 22.2, 8 * 5e-4);  // no other body carries mass
  // The datasheet's 20.6 kg (without a tool) is 1.1 kg below the sum of UR's published link
  // masses (21.700 kg); the model follows the link table, so allow that difference and no more.
  EXPECT_NEAR(arm, 21.7, 7 * 5e-4);
  EXPECT_NEAR(arm, 20.6, 1.1 + 7 * 5e-4);
}

TEST_F(Ur5eTest, GeomsCollideWithFloorHumanoidAndRobotsButNotThemselvesAtRest) {
  for (int g = 0; g < m_->ngeom; ++g) {
    const char* name = mj_id2name(m_.get(), mjOBJ_GEOM, g);
    ASSERT_NE(name, nullptr) << "geom " << g << " is unnamed";
    EXPECT_TRUE(has_prefix(name, "ur5e/")) << name;
    EXPECT_EQ(m_->geom_contype[g], 1) << name;
    EXPECT_EQ(m_->geom_conaffinity[g], 3) << name;
    EXPECT_EQ(m_->geom_group[g], 2) << name;
  }
  // On a floor, in the zero pose (the lowest a stretched arm hangs), nothing touches anything.
  ModelPtr scene = load_model_string(compose_scene({"ur5e.xml"}), "ur5e scene");
  DataPtr d(mj_makeData(scene.get()));
  mj_forward(scene.get(), d.get());
  EXPECT_EQ(d->ncon, 0);
}

TEST_F(Ur5eTest, PositionServosHoldTheZeroPoseUnderGravity) {
  // The stretched zero pose needs the largest shoulder torque (about 60 N m).
  ASSERT_LT(m_->opt.gravity[2], -9.0);
  mj_resetData(m_.get(), d_.get());
  for (int i = 0; i < 6; ++i) d_->ctrl[i] = m_->qpos0[m_->jnt_qposadr[joint_[i]]];
  double worst = 0.0;
  const int steps = static_cast<int>(std::lround(2.0 / m_->opt.timestep));
  for (int s = 0; s < steps; ++s) {
    mj_step(m_.get(), d_.get());
    for (int i = 0; i < 6; ++i) {
      const int adr = m_->jnt_qposadr[joint_[i]];
      worst = std::max(worst, std::abs(d_->qpos[adr] - m_->qpos0[adr]));
    }
  }
  double speed = 0.0;
  for (int v = 0; v < m_->nv; ++v) speed = std::max(speed, std::abs(d_->qvel[v]));
  std::printf(
      "UR5e gravity hold over 2 s: max joint deviation %.4f rad, final max speed %.2g "
      "rad/s\n",
      worst, speed);
  EXPECT_LT(worst, 0.05);
  EXPECT_LT(speed, 1e-2) << "the servos should have settled, not oscillate";
}

// --- mobile base --------------------------------------------------------------------------------

TEST(MobileBase, HasTheNamedJointsActuatorsAndSites) {
  ModelPtr m = load_model_file(robot_path("mobile_base.xml"));
  const int chassis = id_of(m.get(), mjOBJ_BODY, "base/chassis");
  ASSERT_GE(chassis, 0);
  EXPECT_EQ(m->body_parentid[chassis], 0);
  EXPECT_EQ(m->njnt, 3);
  struct Axis {
    const char* joint;
    const char* act;
    int type;
    std::array<double, 3> axis;
    double ctrl_max;
  };
  const Axis axes[] = {{"base/x", "base/act_x", mjJNT_SLIDE, {1, 0, 0}, 1.5},
                       {"base/y", "base/act_y", mjJNT_SLIDE, {0, 1, 0}, 1.5},
                       {"base/yaw", "base/act_yaw", mjJNT_HINGE, {0, 0, 1}, 2.0}};
  const int vel = id_of(m.get(), mjOBJ_NUMERIC, "base/velocity_limit");
  ASSERT_GE(vel, 0);
  ASSERT_EQ(m->numeric_size[vel], 3);
  for (int k = 0; k < 3; ++k) {
    const Axis& ax = axes[k];
    const int j = id_of(m.get(), mjOBJ_JOINT, ax.joint);
    ASSERT_GE(j, 0) << ax.joint;
    EXPECT_EQ(m->jnt_bodyid[j], chassis) << ax.joint;
    EXPECT_EQ(m->jnt_type[j], ax.type) << ax.joint;
    EXPECT_EQ(m->jnt_qposadr[j], k) << ax.joint;
    for (int c = 0; c < 3; ++c) EXPECT_DOUBLE_EQ(m->jnt_axis[3 * j + c], ax.axis[c]) << ax.joint;
    const int a = id_of(m.get(), mjOBJ_ACTUATOR, ax.act);
    ASSERT_GE(a, 0) << ax.act;
    EXPECT_EQ(a, k) << "actuators in x, y, yaw order";
    EXPECT_EQ(m->actuator_trnid[2 * a], j) << ax.act;
    // A velocity servo: force = kv * ctrl - kv * qvel.
    const double kv = m->actuator_gainprm[mjNGAIN * a];
    EXPECT_GT(kv, 0.0) << ax.act;
    EXPECT_EQ(m->actuator_biastype[a], mjBIAS_AFFINE) << ax.act;
    EXPECT_DOUBLE_EQ(m->actuator_biasprm[mjNBIAS * a + 1], 0.0) << ax.act;
    EXPECT_DOUBLE_EQ(m->actuator_biasprm[mjNBIAS * a + 2], -kv) << ax.act;
    EXPECT_TRUE(m->actuator_ctrllimited[a]) << ax.act;
    EXPECT_DOUBLE_EQ(m->actuator_ctrlrange[2 * a], -ax.ctrl_max) << ax.act;
    EXPECT_DOUBLE_EQ(m->actuator_ctrlrange[2 * a + 1], ax.ctrl_max) << ax.act;
    EXPECT_DOUBLE_EQ(m->numeric_data[m->numeric_adr[vel] + k], ax.ctrl_max) << ax.act;
  }
  const int center = id_of(m.get(), mjOBJ_SITE, "base/center");
  const int sensor = id_of(m.get(), mjOBJ_SITE, "base/sensor");
  ASSERT_GE(center, 0);
  ASSERT_GE(sensor, 0);
  DataPtr d(mj_makeData(m.get()));
  mj_forward(m.get(), d.get());
  EXPECT_NEAR(d->site_xpos[3 * center + 0], 0.0, 1e-12);
  EXPECT_NEAR(d->site_xpos[3 * center + 2], 0.35, 1e-12);
  EXPECT_GT(d->site_xpos[3 * sensor + 0], 0.25) << "the sensor is at the front (+x)";
  EXPECT_NEAR(d->site_xpos[3 * sensor + 2], 0.35, 1e-12);
}

TEST(MobileBase, MassAndCollisionBits) {
  ModelPtr m = load_model_file(robot_path("mobile_base.xml"));
  double total = 0.0;
  for (int b = 1; b < m->nbody; ++b) total += m->body_mass[b];
  // The README's figure: a 36 kg chassis and four 1 kg wheels, given in whole kilograms.
  EXPECT_NEAR(total, 36.0 + 4 * 1.0, 1e-9);
  int colliding = 0;
  for (int g = 0; g < m->ngeom; ++g) {
    const char* name = mj_id2name(m.get(), mjOBJ_GEOM, g);
    ASSERT_NE(name, nullptr) << "geom " << g << " is unnamed";
    EXPECT_TRUE(has_prefix(name, "base/")) << name;
    EXPECT_EQ(m->geom_group[g], 2) << name;
    const bool visual = m->geom_contype[g] == 0 && m->geom_conaffinity[g] == 0;
    const bool solid = m->geom_contype[g] == 1 && m->geom_conaffinity[g] == 3;
    EXPECT_TRUE(visual || solid) << name;
    colliding += solid;
  }
  EXPECT_GE(colliding, 1);
  const int chassis = id_of(m.get(), mjOBJ_GEOM, "base/chassis_geom");
  ASSERT_GE(chassis, 0);
  EXPECT_EQ(m->geom_contype[chassis], 1);
}

TEST(MobileBase, TracksACommandedVelocityLevelAndClearOfTheFloor) {
  ModelPtr m = load_model_string(compose_scene({"mobile_base.xml"}), "base scene");
  DataPtr d(mj_makeData(m.get()));
  const int chassis = id_of(m.get(), mjOBJ_BODY, "base/chassis");
  const int vx = m->jnt_dofadr[id_of(m.get(), mjOBJ_JOINT, "base/x")];
  d->ctrl[0] = 0.5;
  d->ctrl[1] = 0.0;
  d->ctrl[2] = 0.0;
  const double dt = m->opt.timestep;
  const int steps = static_cast<int>(std::lround(2.0 / dt));
  double reached_at = -1.0, worst_tilt = 0.0, worst_z = 0.0;
  int contacts = 0;
  for (int s = 0; s < steps; ++s) {
    mj_step(m.get(), d.get());
    if (reached_at < 0 && std::abs(d->qvel[vx] - 0.5) < 0.025) reached_at = (s + 1) * dt;
    worst_tilt = std::max(worst_tilt, 1.0 - d->xmat[9 * chassis + 8]);
    worst_z = std::max(worst_z, std::abs(d->xpos[3 * chassis + 2]));
    contacts += d->ncon;
  }
  const double x = d->xpos[3 * chassis + 0];
  std::printf("Base at 0.5 m/s for 2 s: travelled %.4f m, within 5%% of the speed after %.3f s\n",
              x, reached_at);
  EXPECT_NEAR(x, 1.0, 0.1);
  EXPECT_NEAR(d->xpos[3 * chassis + 1], 0.0, 1e-9);
  EXPECT_GT(reached_at, 0.0);
  EXPECT_LT(reached_at, 0.1) << "tracks a velocity step within a few control steps";
  EXPECT_LT(worst_tilt, 1e-12) << "stays level";
  EXPECT_LT(worst_z, 1e-12) << "stays at floor height";
  EXPECT_EQ(contacts, 0) << "the chassis must not touch the floor";
}

// --- both
// -----------------------------------------------------------------------------------------

TEST(RobotModels, ComposeIntoOneSceneWithoutNameClashes) {
  ModelPtr m = load_model_string(compose_scene({"ur5e.xml", "mobile_base.xml"}), "both");
  EXPECT_EQ(m->nu, 9);
  EXPECT_EQ(m->nq, 9);
  EXPECT_GE(id_of(m.get(), mjOBJ_SITE, "ur5e/tool"), 0);
  EXPECT_GE(id_of(m.get(), mjOBJ_SITE, "base/sensor"), 0);
  EXPECT_GE(id_of(m.get(), mjOBJ_NUMERIC, "ur5e/velocity_limit"), 0);
}

}  // namespace
}  // namespace motron::sim
