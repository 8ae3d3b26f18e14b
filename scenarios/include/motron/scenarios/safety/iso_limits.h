// The ISO figures the safety rules derive from the scenario instead of taking as free numbers:
// ISO 13855's intrusion distance C from the sensor's detection capability, and ISO/TS 15066's
// power-and-force-limiting speed for a transient contact with the hand from the robot's mass.
// SI units throughout (m, kg, N, N/m, m/s); the standards' tables are in mm and N/mm.
#pragma once

#include <mujoco/mujoco.h>

namespace motron::scenarios {

// ISO 13855 intrusion distance C (m) for a sensor of detection capability d (m): how far a
// body part reaches towards the hazard before the sensor can see it.
//   d <= 40 mm:       C = 8 (d - 14 mm), not less than 0 (the hand and arm are detected)
//   40 < d <= 70 mm:  C = 850 mm (only the arm is detected: its full reach)
//   d > 70 mm:        C = 1200 mm, the standard's largest intrusion distance, which it gives
//                     for whole-body detection by a single beam. Multi-beam curtains may use
//                     850 mm; a point sensor of a person is closer to the single beam, so the
//                     larger figure is taken rather than refusing the scenario.
// Throws motron::Error unless d is finite and positive.
double iso13855_intrusion_distance(double detection_capability_m);

// ISO/TS 15066 Annex A figures for the hands and fingers (transient contact).
constexpr double kHandEffectiveMassKg = 0.6;    // m_H (Table A.3)
constexpr double kHandSpringConstant = 75e3;    // k: 75 N/mm (Table A.3), in N/m
constexpr double kHandTransientForceN = 280.0;  // 2 x the quasi-static 140 N (Table A.2)

// The highest relative speed (m/s) at which a transient contact of the robot with a free body
// region stays within its force limit, ISO/TS 15066 A.3 / A.5 (the energy form):
//   The contact is a spring k between the two masses; all the kinetic energy of the relative
//   motion, E = mu v^2 / 2 with the reduced mass mu = (1/m_H + 1/m_R)^-1, is stored in the
//   spring at peak compression x: E = k x^2 / 2, and the peak force is F = k x. So
//   F = v sqrt(mu k), and F <= F_max gives v_rel,max = F_max / sqrt(mu k).
// Defaults are the hand's figures above. Throws motron::Error unless every argument is positive.
double iso15066_transient_speed_limit(double robot_effective_mass_kg,
                                      double body_effective_mass_kg = kHandEffectiveMassKg,
                                      double spring_constant_n_per_m = kHandSpringConstant,
                                      double max_force_n = kHandTransientForceN);

// ISO/TS 15066 A.3 effective robot mass m_R = M / 2 + m_L (kg). M is the total mass of the
// moving parts: every body of the subtree rooted at `root_body` that at least one joint of the
// subtree moves (a fixed base bolted to the root carries no joint and is left out; a mobile
// base's own slide joints move it, so it counts). m_L is `payload_kg`, the effective payload
// (workpiece, and tooling that the model does not carry as a body; a gripper modelled as a body
// is counted in M). Throws motron::Error for a bad body id, a negative payload or M = 0.
double robot_effective_mass(const mjModel* m, int root_body, double payload_kg = 0);

}  // namespace motron::scenarios
