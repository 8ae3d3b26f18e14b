#include "motron/scenarios/safety/safety.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "motron/kinematics.h"
#include "motron/scenarios/scene/geometry.h"

namespace motron::scenarios {

namespace {
// A retreat may let the person's clearance shrink by this much over its horizon (the robot's
// and the samples' discretisation), never more.
constexpr double kRetreatSlack = 0.01;  // metres
}  // namespace

const char* safety_basis_name(SafetyBasis b) {
  switch (b) {
    case SafetyBasis::kForecast:
      return "forecast";
    case SafetyBasis::kReachableSet:
      return "reachable-set";
    case SafetyBasis::kPresent:
      return "present";
    case SafetyBasis::kNothingSeen:
      return "nothing-seen";
    case SafetyBasis::kIso:
      return "iso";
    case SafetyBasis::kNone:
      return "none";
  }
  return "?";
}

const char* candidate_name(Candidate c) {
  switch (c) {
    case Candidate::kFailSafe:
      return "fail-safe";
    case Candidate::kGoOn:
      return "go-on";
    case Candidate::kEvade:
      return "evade";
    case Candidate::kFollow:
      return "follow";
    case Candidate::kRetreat:
      return "retreat";
    case Candidate::kBrake:
      return "brake";
  }
  return "?";
}

bool HumanBelief::any() const {
  for (double s : seen_s)
    if (std::isfinite(s)) return true;
  return false;
}

void bound_occluded_joints(const Skeleton& skel, double t, double human_speed, HumanBelief* b) {
  const int J = skel.num_joints();
  // Shortest bone paths from the joints seen in the latest observation (a plain relaxation
  // until nothing changes: the tree is small).
  std::vector<double> dist(size_t(J), std::numeric_limits<double>::infinity());
  std::vector<int> from(size_t(J), -1);
  for (int j = 0; j < J; ++j)
    if (b->visible[size_t(j)]) {
      dist[size_t(j)] = 0;
      from[size_t(j)] = j;
    }
  for (bool changed = true; changed;) {
    changed = false;
    for (int j = 1; j < J; ++j) {
      const int p = skel.parents[size_t(j)];
      if (p < 0) continue;
      const double len = skel.offsets[size_t(j)].norm();
      for (auto [a, c] : {std::pair{p, j}, std::pair{j, p}})
        if (dist[size_t(a)] + len < dist[size_t(c)] - 1e-12) {
          dist[size_t(c)] = dist[size_t(a)] + len;
          from[size_t(c)] = from[size_t(a)];
          changed = true;
        }
    }
  }
  // An occluded joint is where it was last seen, grown by v_h times its age, or within the
  // bone lengths of a joint seen now: whichever bound is tighter (both grow alike from here).
  for (int j = 0; j < J; ++j) {
    const int f = from[size_t(j)];
    if (b->visible[size_t(j)] || f < 0) continue;
    const double own =
        std::isfinite(b->seen_s[size_t(j)])
            ? b->extra_m[size_t(j)] + human_speed * std::max(0.0, t - b->seen_s[size_t(j)])
            : std::numeric_limits<double>::infinity();
    const double rel = dist[size_t(j)] + b->extra_m[size_t(f)] +
                       human_speed * std::max(0.0, t - b->seen_s[size_t(f)]);
    if (rel < own) {
      b->position[size_t(j)] = b->position[size_t(f)];
      b->seen_s[size_t(j)] = b->seen_s[size_t(f)];
      b->extra_m[size_t(j)] = b->extra_m[size_t(f)] + dist[size_t(j)];
    }
  }
}

SafetyLayer::SafetyLayer(const SafetySpec& spec, const mjModel* model, const Skeleton& skeleton,
                         std::vector<int> robot_geoms, std::vector<int> exempt_joints,
                         double intrusion_m)
    : spec_(spec),
      m_(model),
      skel_(skeleton),
      geoms_(std::move(robot_geoms)),
      intrusion_m_(intrusion_m) {
  check_separation_ = spec_.separation_m;
  exempt_.assign(size_t(skel_.num_joints()), 0);
  for (int j : exempt_joints)
    if (j >= 0 && j < skel_.num_joints()) exempt_[size_t(j)] = 1;
  scratch_ = mj_makeData(m_);
  fk_pos_.resize(size_t(skel_.num_joints()));
  fk_rot_.resize(size_t(skel_.num_joints()));
  local_.resize(size_t(skel_.num_joints()));
}

SafetyLayer::~SafetyLayer() {
  mj_deleteData(scratch_);
}

double SafetyLayer::clearance(const mjData* d, const std::vector<Vec3d>& points,
                              const std::vector<double>* radius,
                              const std::vector<uint8_t>* mask) const {
  double best = std::numeric_limits<double>::infinity();
  for (size_t j = 0; j < points.size(); ++j) {
    if (exempt_[j] || (mask && !(*mask)[j])) continue;
    const double r = spec_.body_radius_m + (radius ? (*radius)[j] : 0.0);
    for (int g : geoms_) best = std::min(best, point_geom_distance(m_, d, g, points[j]) - r);
  }
  return best;
}

bool SafetyLayer::any_within(const mjData* d, const Vec3d* points, const double* radius,
                             double limit) const {
  const size_t J = exempt_.size();
  for (size_t j = 0; j < J; ++j) {
    if (exempt_[j]) continue;
    const double reach = limit + spec_.body_radius_m + (radius ? radius[j] : 0.0);
    for (int g : geoms_) {
      const Vec3d c(d->geom_xpos[3 * g], d->geom_xpos[3 * g + 1], d->geom_xpos[3 * g + 2]);
      const double r = m_->geom_rbound[g];
      if (r > 0 && (points[j] - c).squaredNorm() >= (reach + r) * (reach + r)) continue;
      if (point_geom_distance(m_, d, g, points[j]) < reach) return true;
    }
  }
  return false;
}

std::vector<double> SafetyLayer::check_instants(const SafetyQuery& q, int* first_step) const {
  std::vector<double> taus;
  const double h = spec_.horizon_s;
  const Forecast* f = q.forecast;
  const bool reachable = !f || f->point.frames() == 0 || q.padded;
  if (reachable) {
    const int n = std::max(1, int(std::ceil(h / q.step_s - 1e-9)));
    for (int i = 1; i <= n; ++i) taus.push_back(std::min(h, i * q.step_s));
    *first_step = 0;
    return taus;
  }
  // Forecast step k (1-based) lies at present + k step: every one after now and within the
  // horizon of now, ends included.
  const int k0 = std::max(1, int(std::floor((q.t - q.present_s) / q.step_s + 1e-9)) + 1);
  *first_step = k0;
  for (int k = k0; k <= f->point.frames(); ++k) {
    const double tau = q.present_s + k * q.step_s - q.t;
    if (tau > h + 1e-9) break;
    taus.push_back(tau);
  }
  return taus;
}

double SafetyLayer::candidate_risk(const TaskController& task, const std::vector<double>& qs,
                                   int futures, bool reachable, int give_up) {
  const int J = skel_.num_joints(), n = task.joints();
  std::fill(violated_.begin(), violated_.begin() + futures, 0);
  int count = 0;
  for (int k = 0; k < instants_; ++k) {
    task.place(&qs[size_t(k) * size_t(n)], scratch_);
    for (int s = 0; s < futures; ++s) {
      if (violated_[size_t(s)]) continue;
      const Vec3d* pts = &futures_[(size_t(s) * size_t(instants_) + size_t(k)) * size_t(J)];
      const double* rad = reachable ? &radius_[size_t(k) * size_t(J)] : nullptr;
      if (any_within(scratch_, pts, rad, check_separation_)) {
        violated_[size_t(s)] = 1;
        if (++count > give_up) return double(count) / futures;
      }
    }
  }
  return double(count) / futures;
}

double SafetyLayer::trajectory_risk(const TaskController& task, double scale, double hold_s,
                                    Motion motion, int futures, bool reachable, int give_up) {
  task.rollout(scale, hold_s, taus_, &rollout_, motion);
  return candidate_risk(task, rollout_, futures, reachable, give_up);
}

SafetyDecision SafetyLayer::hold_stop(double t, SafetyDecision d) {
  d.stop = true;
  d.scale = 0;
  d.candidate = Candidate::kBrake;
  d.motion = Motion::kTask;
  follow_ = Candidate::kBrake;
  stop_until_ = std::max(stop_until_, t + spec_.resume_s);
  return d;
}

int SafetyLayer::prepare_futures(const SafetyQuery& q, bool* reachable) {
  const HumanBelief& b = *q.belief;
  const int J = skel_.num_joints();
  const double vh = spec_.human_speed;
  int first = 0;
  taus_ = check_instants(q, &first);
  instants_ = int(taus_.size());
  const Forecast* f = q.forecast;
  *reachable = !f || f->point.frames() == 0 || q.padded;
  int futures = 1;
  if (*reachable) {
    futures_.resize(size_t(instants_) * size_t(J));
    radius_.resize(size_t(instants_) * size_t(J));
    for (int k = 0; k < instants_; ++k)
      for (int j = 0; j < J; ++j) {
        futures_[size_t(k) * J + j] = b.position[size_t(j)];
        radius_[size_t(k) * J + j] =
            b.extra_m[size_t(j)] + vh * std::max(0.0, q.t + taus_[size_t(k)] - b.seen_s[size_t(j)]);
      }
  } else {
    const PoseSequence* seqs = &f->point;
    const int last = instants_ > 0 ? first + instants_ - 1 : first;
    if (f->distribution) {
      f->distribution->sample_into(spec_.samples, q.seed, &samples_, &modes_, last);
      seqs = samples_.data();
      futures = spec_.samples;
    }
    futures_.resize(size_t(futures) * size_t(instants_) * size_t(J));
    for (int s = 0; s < futures; ++s)
      for (int k = 0; k < instants_; ++k) {
        const int idx = first + k - 1;  // pose index of forecast step first + k
        const PoseSequence& seq = seqs[s];
        std::copy_n(seq.pose(idx), J, local_.begin());
        // Models without a root-rotation node forecast joint 0 as the identity: keep it observed.
        if (skel_.is_static[0]) local_[0] = b.root_rotation;
        forward_kinematics<double>(skel_, local_.data(), seq.root_translation[size_t(idx)], true,
                                   fk_pos_.data(), fk_rot_.data());
        std::copy(fk_pos_.begin(), fk_pos_.end(),
                  futures_.begin() + (size_t(s) * size_t(instants_) + size_t(k)) * size_t(J));
      }
  }
  violated_.resize(size_t(futures));
  prepared_ = {true, q.t, q.present_s, q.forecast, q.belief, q.padded, q.seed, *reachable, futures};
  return futures;
}

double SafetyLayer::trajectory_risk(const SafetyQuery& q, const TaskController& task, double scale,
                                    double hold_s, Motion motion) {
  // The futures forecast_rule just drew and placed for this very query are reused (the oracle
  // beside a run scores the trajectory taken right after deciding).
  const bool same = prepared_.valid && prepared_.t == q.t && prepared_.present_s == q.present_s &&
                    prepared_.forecast == q.forecast && prepared_.belief == q.belief &&
                    prepared_.padded == q.padded && prepared_.seed == q.seed;
  bool reachable = prepared_.reachable;
  const int futures = same ? prepared_.futures : prepare_futures(q, &reachable);
  return trajectory_risk(task, scale, hold_s, motion, futures, reachable, futures);
}

SafetyDecision SafetyLayer::forecast_rule(const SafetyQuery& q, const TaskController& task) {
  prepared_.valid = false;
  SafetyDecision out;
  if (!q.belief->any()) {
    // Not a protective stop to hold: the robot simply has nothing to judge yet.
    out.basis = SafetyBasis::kNothingSeen;
    out.risk = 1;
    out.scale = 0;
    out.candidate = Candidate::kBrake;
    return out;
  }
  // The futures: forecast samples (a deterministic forecast is one), or the reachable set.
  Judging j;
  j.q = &q;
  j.task = &task;
  j.futures = prepare_futures(q, &j.reachable);
  out.basis = j.reachable ? SafetyBasis::kReachableSet : SafetyBasis::kForecast;
  double clear_now = 0;
  const bool inside = present_inside(q, task, j.reachable, &clear_now);
  violated_.resize(size_t(j.futures));
  j.give_up = int(std::floor(spec_.stop_risk * j.futures + 1e-9));
  j.dt = task.control_period();
  j.top = std::min(spec_.candidates.front(), q.max_scale);
  check_separation_ = spec_.separation_m;
  return inside ? judge_inside(j, clear_now, out) : judge_candidates(j, out);
}

bool SafetyLayer::present_inside(const SafetyQuery& q, const TaskController& task, bool reachable,
                                 double* clear_now) {
  const HumanBelief& b = *q.belief;
  const int J = skel_.num_joints();
  const double vh = spec_.human_speed;
  // Every joint at its last sighting. Without a forecast an occluded joint may be anywhere it
  // could have reached since (or within the bone lengths of a joint seen now,
  // HumanBelief::extra_m). With one, where it went is the forecaster's to say: its samples hold
  // the occluded joints from the observed present on (a model that knows what it did not see
  // widens them), so the present check takes each joint where it was itself last seen, adding no
  // bound of its own, which would judge every forecaster by the same worst case.
  present_pos_ = b.position;
  present_radius_.assign(size_t(J), 0.0);
  const bool own_sightings = !reachable && b.sighting.size() == size_t(J);
  for (int j = 0; j < J; ++j) {
    const size_t u = size_t(j);
    if (own_sightings && b.sighted[u]) {
      present_pos_[u] = b.sighting[u];
      continue;
    }
    present_radius_[u] =
        b.extra_m[u] + (b.visible[u] || !reachable ? 0.0 : vh * std::max(0.0, q.t - b.seen_s[u]));
  }
  task.place(task.state().q.data(), scratch_);
  const bool inside =
      any_within(scratch_, present_pos_.data(), present_radius_.data(), spec_.separation_m);
  // The person's clearance now, for a retreat (judge_inside).
  *clear_now =
      std::min(spec_.separation_m, clearance(scratch_, present_pos_, &present_radius_, nullptr));
  return inside;
}

// Retreat: the task's evasive motion (retract, back out) when it keeps every future at least as
// far as the person is now, although closer than the separation (someone walked into the
// robot's separation, or nothing else is verified). Braking there would hold the robot in place
// while the person comes on; moving away never closes the gap. Project decision
// (docs/scenarios.md, "Safety rules"): ISO/TS 15066 speed and separation monitoring asks for a
// protective stop, and says nothing of motion away from the person.
SafetyDecision SafetyLayer::judge_inside(const Judging& j, double clear_now, SafetyDecision out) {
  out.basis = SafetyBasis::kPresent;
  double r = 2.0;  // no retreat without motion
  if (j.top > 0) {
    check_separation_ = std::max(0.0, clear_now - kRetreatSlack);
    r = trajectory_risk(*j.task, j.top, spec_.horizon_s + j.dt, Motion::kEvade, j.futures,
                        j.reachable, j.give_up);
    check_separation_ = spec_.separation_m;
  }
  if (r <= spec_.stop_risk) {
    out.candidate = Candidate::kRetreat;
    out.scale = j.top;
    out.motion = Motion::kEvade;
    out.risk = r;
    stop_until_ = -1;
    follow_ = Candidate::kBrake;
    return out;
  }
  out.risk = 1;
  return hold_stop(j.q->t, out);
}

SafetyDecision SafetyLayer::take(const Judging& j, Candidate c, double scale, Motion motion,
                                 double risk, SafetyDecision out) {
  out.candidate = c;
  out.scale = scale;
  out.motion = motion;
  out.risk = risk;
  stop_until_ = -1;
  follow_ = c == Candidate::kFailSafe ? Candidate::kBrake : c;
  follow_scale_ = scale;
  follow_until_ = j.q->t + spec_.horizon_s;
  return out;
}

// Outside the separation now: the first verified candidate, in order.
SafetyDecision SafetyLayer::judge_candidates(const Judging& j, SafetyDecision out) {
  const TaskController& task = *j.task;
  const double hold = spec_.horizon_s + j.dt;
  // Inside a protective stop: stay stopped while standing is verified.
  if (j.q->t < stop_until_) {
    const double r = trajectory_risk(task, 0, 0, Motion::kTask, j.futures, j.reachable, j.futures);
    if (r <= spec_.stop_risk) {
      out.risk = r;
      out.stop = true;
      out.scale = 0;
      out.candidate = Candidate::kBrake;
      return out;
    }
  }
  double last_scale = -1;
  for (size_t c = 0; c < spec_.candidates.size(); ++c) {
    const double scale = std::min(spec_.candidates[c], j.q->max_scale);
    if (scale <= 0 || scale == last_scale) continue;
    last_scale = scale;
    const double r =
        trajectory_risk(task, scale, j.dt, Motion::kTask, j.futures, j.reachable, j.give_up);
    if (r <= spec_.stop_risk) return take(j, Candidate::kFailSafe, scale, Motion::kTask, r, out);
  }
  // Then, in order: going on (the task clears the conflict without stopping), braking to a
  // verified standstill (a protective stop), backing out or retracting.
  if (j.top > 0) {
    const double r =
        trajectory_risk(task, j.top, hold, Motion::kTask, j.futures, j.reachable, j.give_up);
    if (r <= spec_.stop_risk) return take(j, Candidate::kGoOn, j.top, Motion::kTask, r, out);
  }
  const double standing =
      trajectory_risk(task, 0, 0, Motion::kTask, j.futures, j.reachable, j.futures);
  if (standing <= spec_.stop_risk) {
    out.risk = standing;
    return hold_stop(j.q->t, out);
  }
  if (j.top > 0) {
    const double r =
        trajectory_risk(task, j.top, hold, Motion::kEvade, j.futures, j.reachable, j.give_up);
    if (r <= spec_.stop_risk) return take(j, Candidate::kEvade, j.top, Motion::kEvade, r, out);
  }
  return judge_unverified(j, standing, out);
}

// Nothing verified now: a verified go-on or evasion is followed while its horizon lasts;
// otherwise brake, which is where the last verified fail-safe brakes.
SafetyDecision SafetyLayer::judge_unverified(const Judging& j, double standing,
                                             SafetyDecision out) {
  const double t = j.q->t;
  if (follow_ != Candidate::kBrake && t <= follow_until_ + 1e-9) {
    out.candidate = Candidate::kFollow;
    out.scale = follow_scale_;
    out.motion = follow_ == Candidate::kEvade ? Motion::kEvade : Motion::kTask;
    out.risk = trajectory_risk(*j.task, follow_scale_, follow_until_ - t + j.dt, out.motion,
                               j.futures, j.reachable, j.futures);
    return out;
  }
  // Still nothing: the lesser risk of standing and of moving away (a person who walks at an
  // arm stretched out is better met by its retraction than by a stop).
  if (j.top > 0) {
    const double r = trajectory_risk(*j.task, j.top, spec_.horizon_s + j.dt, Motion::kEvade,
                                     j.futures, j.reachable, j.futures);
    if (r < standing) {
      out.candidate = Candidate::kRetreat;
      out.scale = j.top;
      out.motion = Motion::kEvade;
      out.risk = r;
      out.stop = false;
      stop_until_ = -1;
      follow_ = Candidate::kBrake;
      return out;
    }
  }
  out.risk = standing;
  return hold_stop(t, out);
}

SafetyDecision SafetyLayer::iso_rule(const SafetyQuery& q, const TaskController& task,
                                     const mjData* now) {
  prepared_.valid = false;
  const HumanBelief& b = *q.belief;
  const int J = skel_.num_joints();
  const double vh = spec_.human_speed, dt = task.control_period();
  SafetyDecision out;
  out.basis = SafetyBasis::kIso;
  if (!b.any()) {
    out.basis = SafetyBasis::kNothingSeen;
    out.scale = 0;
    return out;
  }
  // Every joint where it was last seen, reduced by how far it may have moved since (T_r for
  // a joint in the latest observation, more for an occluded one).
  radius_.assign(size_t(J), 0.0);
  for (int j = 0; j < J; ++j)
    radius_[size_t(j)] = b.extra_m[size_t(j)] + vh * std::max(0.0, q.t - b.seen_s[size_t(j)]);
  const double d = clearance(now, b.position, &radius_, nullptr);
  const double fixed = intrusion_m_ + spec_.separation_m;
  auto margin = [&](double s) {
    const TaskController::AfterPeriod a = task.after_period(s);
    return d - vh * (dt + a.stopping_time) - a.speed * (dt + 0.5 * a.stopping_time) - fixed;
  };
  const double m0 = margin(0);
  out.margin = m0;
  if (m0 < 0) return hold_stop(q.t, out);  // violated even when braking now
  if (q.t < stop_until_) {                 // inside a protective stop's minimum duration
    out.stop = true;
    out.scale = 0;
    return out;
  }
  const double top = std::min(1.0, q.max_scale);
  double s = top;
  if (margin(top) < 0) {
    double lo = 0, hi = top;
    for (int i = 0; i < 20; ++i) {
      const double mid = 0.5 * (lo + hi);
      (margin(mid) >= 0 ? lo : hi) = mid;
    }
    s = lo;
  }
  out.scale = s;
  out.margin = margin(s);
  out.allowed_speed = task.after_period(s).speed;
  return out;
}

}  // namespace motron::scenarios
