// Sources for the figures (looked up for issue 15; the standards themselves are not public):
//  * ISO 13855 (EN ISO 13855:2010, 6.2, detection zone orthogonal to the approach):
//    S = K T + C, "C: 8(d-14), but not less than 0", d the detection capability in mm
//    (gt-engineering.it, "EN ISO 13855 / 6.2 - Detection zone orthogonal to the direction of
//    approach"); 850 mm for 40 < d <= 70 mm and 1200 mm for a single beam are the same
//    standard's values for arm and whole-body detection.
//  * ISO/TS 15066:2016 Annex A (now ISO 10218-2:2025 Annex A): m_R = M/2 + m_L (A.3/A.4),
//    mu = m_H m_R / (m_H + m_R), F_T = 2 x quasi-static (hand/fingers 2 x 140 = 280 N),
//    v = F_T / sqrt(mu k) (safety.stimba.sk/en/pfl, "PFL calculator - transient contact", its
//    calculation trace); k = 75 N/mm and m_H = 0.6 kg for hands and fingers (Table A.3; the
//    body-region spring constants also in inmotion's "ISO/TS 15066 body region force limits").
#include "motron/scenarios/safety/iso_limits.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "motron/error.h"

namespace motron::scenarios {

double iso13855_intrusion_distance(double d) {
  if (!(d > 0) || !std::isfinite(d))
    throw Error("ISO 13855: the detection capability must be a positive length, got " +
                std::to_string(d) + " m");
  if (d <= 0.040) return std::max(0.0, 8 * (d - 0.014));
  if (d <= 0.070) return 0.850;
  return 1.200;
}

double iso15066_transient_speed_limit(double m_r, double m_h, double k, double f_max) {
  if (!(m_r > 0) || !(m_h > 0) || !(k > 0) || !(f_max > 0) || !std::isfinite(m_r))
    throw Error("ISO/TS 15066: masses, spring constant and force limit must be positive");
  const double mu = 1 / (1 / m_h + 1 / m_r);
  return f_max / std::sqrt(mu * k);
}

double robot_effective_mass(const mjModel* m, int root, double payload_kg) {
  if (root < 0 || root >= m->nbody) throw Error("ISO/TS 15066: no body #" + std::to_string(root));
  if (!(payload_kg >= 0)) throw Error("ISO/TS 15066: the payload must not be negative");
  double moving = 0;
  for (int b = 0; b < m->nbody; ++b) {
    // b is in the subtree and moves if some body on its path up to the root has a joint.
    bool in_subtree = false, moves = false;
    for (int a = b;; a = m->body_parentid[a]) {
      if (m->body_jntnum[a] > 0) moves = true;
      if (a == root) {
        in_subtree = true;
        break;
      }
      if (a == 0) break;
    }
    if (in_subtree && moves) moving += m->body_mass[b];
  }
  if (!(moving > 0))
    throw Error("ISO/TS 15066: body #" + std::to_string(root) +
                " has no moving mass (no joint moves it or its children, or they weigh nothing)");
  return moving / 2 + payload_kg;
}

}  // namespace motron::scenarios
