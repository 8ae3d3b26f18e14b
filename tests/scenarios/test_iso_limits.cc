// ISO figures (scenarios/src/safety/iso_limits.cc) against hand-computed values, and the shipped
// UR5e's effective mass and power-and-force-limiting speed (printed; docs/scenarios.md quotes
// them in "Collaborative zone and ISO figures").
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <string>

#include "motron/error.h"
#include "motron/scenarios/safety/iso_limits.h"
#include "test_util.h"

namespace motron::scenarios {
namespace {

mjModel* load(const std::string& path) {
  char err[1000] = "";
  mjModel* m = mj_loadXML(path.c_str(), nullptr, err, sizeof(err));
  if (!m) throw std::runtime_error(path + ": " + err);
  return m;
}

mjModel* load_text(const std::string& name, const std::string& xml) {
  const std::string path = test::scratch_dir(name) + "/model.xml";
  std::ofstream(path) << xml;
  return load(path);
}

TEST(Iso13855, IntrusionDistance) {
  // C = 8 (d - 14 mm), never negative, up to 40 mm.
  EXPECT_NEAR(iso13855_intrusion_distance(0.014), 0.0, 1e-12);
  EXPECT_NEAR(iso13855_intrusion_distance(0.010), 0.0, 1e-12);
  EXPECT_NEAR(iso13855_intrusion_distance(0.030), 0.128, 1e-12);
  EXPECT_NEAR(iso13855_intrusion_distance(0.040), 0.208, 1e-12);
  // Arm detection, then whole-body detection.
  EXPECT_NEAR(iso13855_intrusion_distance(0.041), 0.850, 1e-12);
  EXPECT_NEAR(iso13855_intrusion_distance(0.070), 0.850, 1e-12);
  EXPECT_NEAR(iso13855_intrusion_distance(0.071), 1.200, 1e-12);
  EXPECT_NEAR(iso13855_intrusion_distance(0.300), 1.200, 1e-12);
  EXPECT_THROW(iso13855_intrusion_distance(0), Error);
  EXPECT_THROW(iso13855_intrusion_distance(-0.02), Error);
  EXPECT_THROW(iso13855_intrusion_distance(std::numeric_limits<double>::quiet_NaN()), Error);
  EXPECT_THROW(iso13855_intrusion_distance(std::numeric_limits<double>::infinity()), Error);
}

TEST(Iso15066, TransientSpeedLimitForTheHand) {
  // m_R = m_H = 0.6 kg: mu = 0.3 kg, sqrt(mu k) = sqrt(0.3 * 75000) = 150, v = 280 / 150.
  EXPECT_NEAR(iso15066_transient_speed_limit(0.6), 280.0 / 150.0, 1e-12);
  // m_R = 9.1 kg: mu = 0.6 * 9.1 / 9.7 = 0.562887 kg, v = 280 / sqrt(42216.5) = 1.36275 m/s.
  EXPECT_NEAR(iso15066_transient_speed_limit(9.1), 1.3627524, 1e-6);
  // A very heavy robot: mu -> m_H, v -> 280 / sqrt(0.6 * 75000) = 1.31993 m/s, from above.
  EXPECT_NEAR(iso15066_transient_speed_limit(1e9), 1.3199327, 1e-6);
  EXPECT_GT(iso15066_transient_speed_limit(100), iso15066_transient_speed_limit(1e9));
  // Other body regions through the parameters: forearm figures m_H = 2 kg, k = 40 N/mm,
  // F = 320 N against m_R = 2 kg: mu = 1 kg, v = 320 / sqrt(40000) = 1.6 m/s.
  EXPECT_NEAR(iso15066_transient_speed_limit(2, 2, 40e3, 320), 1.6, 1e-12);
  EXPECT_THROW(iso15066_transient_speed_limit(0), Error);
  EXPECT_THROW(iso15066_transient_speed_limit(1, 0.6, -1), Error);
}

TEST(Iso15066, EffectiveMassCountsOnlyMovingParts) {
  mjModel* m = load_text("iso_mass", R"(<mujoco><worldbody>
    <body name="base" pos="0 0 0">
      <geom type="sphere" size="0.1" mass="4"/>
      <body name="link1"><joint type="hinge"/><geom type="sphere" size="0.1" mass="2"/>
        <body name="link2"><joint type="hinge"/><geom type="sphere" size="0.1" mass="1"/></body>
      </body>
    </body>
    <body name="cart"><joint type="slide" axis="1 0 0"/><geom type="box" size="0.2 0.2 0.1" mass="10"/>
      <body name="arm"><geom type="sphere" size="0.1" mass="2"/></body>
    </body>
    <body name="post" pos="3 0 0"><geom type="box" size="0.1 0.1 0.5" mass="3"/></body>
  </worldbody></mujoco>)");
  const int base = mj_name2id(m, mjOBJ_BODY, "base"), cart = mj_name2id(m, mjOBJ_BODY, "cart");
  // Fixed base left out: M = 2 + 1 = 3 kg, m_R = 1.5 kg (+ payload).
  EXPECT_NEAR(robot_effective_mass(m, base), 1.5, 1e-12);
  EXPECT_NEAR(robot_effective_mass(m, base, 0.5), 2.0, 1e-12);
  // A mobile base moves itself and everything on it: M = 12 kg.
  EXPECT_NEAR(robot_effective_mass(m, cart), 6.0, 1e-12);
  EXPECT_THROW(robot_effective_mass(m, base, -1), Error);
  EXPECT_THROW(robot_effective_mass(m, m->nbody), Error);
  // A sub-chain that carries its own joint counts; a fixed post moves nothing.
  EXPECT_NEAR(robot_effective_mass(m, mj_name2id(m, mjOBJ_BODY, "link2")), 0.5, 1e-12);
  EXPECT_THROW(robot_effective_mass(m, mj_name2id(m, mjOBJ_BODY, "post")), Error);
  mj_deleteModel(m);
}

// The shipped UR5e: moving links 3.761 + 8.058 + 2.846 + 1.37 + 1.3 + 0.365 kg and the 0.5 kg
// gripper body, M = 18.2 kg (the 4 kg base is bolted down), m_R = 9.1 kg, and the hand's
// transient PFL speed 1.363 m/s.
TEST(Iso15066, ShippedUr5eFigures) {
  mjModel* m = load(test::source_path("scenarios/robots/ur5e.xml"));
  const double m_r = robot_effective_mass(m, mj_name2id(m, mjOBJ_BODY, "ur5e/base"));
  const double v = iso15066_transient_speed_limit(m_r);
  std::printf("UR5e: m_R = %.4f kg, hand transient PFL speed = %.4f m/s, C(40 mm) = %.3f m\n", m_r,
              v, iso13855_intrusion_distance(0.040));
  EXPECT_NEAR(m_r, 9.1, 1e-9);
  EXPECT_NEAR(v, 1.3627524, 1e-6);
  mj_deleteModel(m);
}

}  // namespace
}  // namespace motron::scenarios
