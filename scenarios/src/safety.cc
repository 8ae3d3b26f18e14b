#include "motron/scenarios/safety.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "motron/kinematics.h"
#include "motron/scenarios/geometry.h"

namespace motron::scenarios {

SafetyLayer::SafetyLayer(const SafetySpec& spec, const mjModel* model, const Skeleton& skeleton,
                         std::vector<int> robot_geoms, std::vector<int> exempt_joints)
    : spec_(spec), m_(model), skel_(skeleton), geoms_(std::move(robot_geoms)) {
  exempt_.assign(size_t(skel_.num_joints()), 0);
  for (int j : exempt_joints)
    if (j >= 0 && j < skel_.num_joints()) exempt_[size_t(j)] = 1;
  scratch_ = mj_makeData(m_);
  pos_.resize(size_t(skel_.num_joints()));
  rot_.resize(size_t(skel_.num_joints()));
  local_.resize(size_t(skel_.num_joints()));
}

SafetyLayer::~SafetyLayer() {
  mj_deleteData(scratch_);
}

double SafetyLayer::clearance(const mjData* d, const std::vector<Vec3d>& points,
                              const std::vector<uint8_t>* visible) const {
  double best = std::numeric_limits<double>::infinity();
  for (size_t j = 0; j < points.size(); ++j) {
    if (exempt_[j] || (visible && !(*visible)[j])) continue;
    for (int g : geoms_)
      best = std::min(best, point_geom_distance(m_, d, g, points[j]) - spec_.body_radius_m);
  }
  return best;
}

bool SafetyLayer::any_within(const mjData* d, const std::vector<Vec3d>& points,
                             const std::vector<uint8_t>* visible, double limit) const {
  const double reach = limit + spec_.body_radius_m;
  for (size_t j = 0; j < points.size(); ++j) {
    if (exempt_[j] || (visible && !(*visible)[j])) continue;
    for (int g : geoms_) {
      const Vec3d c(d->geom_xpos[3 * g], d->geom_xpos[3 * g + 1], d->geom_xpos[3 * g + 2]);
      const double r = m_->geom_rbound[g];
      if (r > 0 && (points[j] - c).squaredNorm() >= (reach + r) * (reach + r)) continue;
      if (point_geom_distance(m_, d, g, points[j]) - spec_.body_radius_m < limit) return true;
    }
  }
  return false;
}

SafetyDecision SafetyLayer::finish(double t, double value, bool by_risk) {
  SafetyDecision out;
  if (by_risk) {
    out.risk = value;
    if (value >= spec_.stop_risk) {
      out.stop = true;
    } else if (value > spec_.slow_risk) {
      out.scale = 1 - (value - spec_.slow_risk) / (spec_.stop_risk - spec_.slow_risk);
    }
  } else {
    out.scale = std::clamp(value, 0.0, 1.0);
    out.stop = value <= 0;
  }
  // A protective stop holds for resume_s before motion may resume.
  if (out.stop) stop_until_ = t + spec_.resume_s;
  if (t < stop_until_) out.stop = true;
  if (out.stop) out.scale = 0;
  return out;
}

SafetyDecision SafetyLayer::forecast_rule(double t, const Forecast* f, double present_s,
                                          double step_s, const Observation& obs,
                                          const std::vector<Vec3d>& observed_world,
                                          const RobotPlan& plan, uint64_t seed) {
  const double limit = spec_.separation_m;
  // Step 0: the present as observed (certain).
  plan(0.0, scratch_);
  if (any_within(scratch_, observed_world, &obs.visible, limit)) return finish(t, 1.0, true);
  if (!f || f->point.frames() == 0) return finish(t, 0.0, true);

  // The futures: samples of the distribution, or the point forecast as one certain sample.
  // Forecast step k lies at present + (k + 1) step_s; the robot's plan is relative to now, so
  // a forecast made a few control steps ago is compared at the right instants.
  const int first = std::max(0, int(std::ceil((t - present_s) / step_s - 1 - 1e-9)));
  const int last = std::min(f->point.frames(),
                            int(std::floor((t + spec_.horizon_s - present_s) / step_s - 1e-9)));
  const PoseSequence* futures = &f->point;
  int count = 1;
  if (f->distribution) {
    f->distribution->sample_into(spec_.samples, seed, &samples_, &modes_, last);
    futures = samples_.data();
    count = spec_.samples;
  }
  const int J = skel_.num_joints();
  double risk = 0;
  for (int k = first; k < last; ++k) {
    plan(present_s + (k + 1) * step_s - t, scratch_);
    int hits_here = 0;
    for (int s = 0; s < count; ++s) {
      const PoseSequence& seq = futures[s];
      std::copy_n(seq.pose(k), J, local_.begin());
      // Models without a root-rotation node forecast joint 0 as the identity: keep it observed.
      if (skel_.is_static[0]) local_[0] = obs.local[0];
      forward_kinematics<double>(skel_, local_.data(), seq.root_translation[size_t(k)], true,
                                 pos_.data(), rot_.data());
      hits_here += any_within(scratch_, pos_, nullptr, limit);
    }
    risk = std::max(risk, double(hits_here) / count);
  }
  return finish(t, risk, true);
}

SafetyDecision SafetyLayer::iso_rule(double t, const Observation& obs,
                                     const std::vector<Vec3d>& observed_world, const mjData* now,
                                     double robot_speed) {
  const double d = clearance(now, observed_world, &obs.visible);
  const double Tr = spec_.reaction_s, Ts = spec_.stopping_s;
  // S_p(v) = v_h (Tr + Ts) + v (Tr + Ts / 2) + C + separation <= d
  const double margin = d - spec_.human_speed * (Tr + Ts) - spec_.intrusion_m - spec_.separation_m;
  const double denom = Tr + 0.5 * Ts;
  const double allowed = margin <= 0 ? 0.0 : (denom > 0 ? margin / denom : 1e9);
  // A violated separation stops the robot even when it is not moving.
  SafetyDecision out = finish(t,
                              margin <= 0       ? 0.0
                              : robot_speed > 0 ? allowed / robot_speed
                                                : 1.0,
                              false);
  out.allowed_speed = allowed;
  return out;
}

}  // namespace motron::scenarios
