// Human–robot contacts of a run: classification, grouping into events, time below the
// separation distance (see contacts.h).
#include "motron/scenarios/scene/contacts.h"

#include <algorithm>
#include <set>

namespace motron::scenarios {

const char* contact_class_name(ContactClass c) {
  return c == ContactClass::kRobotCaused ? "robot-caused" : "human-caused";
}

ContactClass classify_contact(double approach_speed, double robot_caused_speed) {
  return approach_speed > robot_caused_speed ? ContactClass::kRobotCaused
                                             : ContactClass::kHumanCaused;
}

void ContactEvents::step(double t, double dt, const std::vector<ContactSample>& samples) {
  // This step's bodies in contact, each once, in the order the contact list first names them
  // (deterministic, so that events of one step keep a reproducible order).
  std::vector<ContactSample> bodies;
  for (const ContactSample& s : samples) {
    auto it = std::find_if(bodies.begin(), bodies.end(),
                           [&](const ContactSample& b) { return b.region == s.region; });
    if (it == bodies.end()) {
      bodies.push_back(s);
    } else {
      it->approach_speed = std::max(it->approach_speed, s.approach_speed);
      it->dist = std::min(it->dist, s.dist);
    }
  }
  std::set<std::string> now;
  for (const ContactSample& b : bodies) {
    now.insert(b.region);
    auto open = open_.find(b.region);
    if (open == open_.end()) {
      ContactEvent e;
      e.region = b.region;
      e.zone = b.zone;
      e.start_s = t;
      e.speed_mps = b.approach_speed;
      open = open_.emplace(b.region, events_.size()).first;
      events_.push_back(e);
    }
    ContactEvent& e = events_[open->second];
    e.duration_s += dt;
    e.speed_mps = std::max(e.speed_mps, b.approach_speed);
    e.depth_m = std::max(e.depth_m, -b.dist);
    // Robot-caused if any step was: the peak speed decides.
    e.cls = classify_contact(e.speed_mps, threshold_);
  }
  for (auto it = open_.begin(); it != open_.end();)
    it = now.count(it->first) ? std::next(it) : open_.erase(it);
}

ContactLog::ContactLog(const Scene& scene, const std::vector<int>& zone_joints,
                       const SafetySpec& safety)
    : m_(scene.model()),
      separation_m_(safety.separation_m),
      kind_(size_t(scene.model()->nbody), 0),
      zone_(size_t(scene.model()->nbody), 0),
      region_(size_t(scene.model()->nbody)),
      events_(safety.robot_caused_speed) {
  // Resolved once per body: the contact list is read every control step.
  const std::string& prefix = scene.human_prefix();
  for (int b = 1; b < m_->nbody; ++b) {
    if (scene.is_human_body(b)) {
      kind_[size_t(b)] = 1;
      const char* n = mj_id2name(m_, mjOBJ_BODY, b);
      std::string name = n ? n : "body" + std::to_string(b);
      if (!prefix.empty() && name.rfind(prefix, 0) == 0) name = name.substr(prefix.size());
      region_[size_t(b)] = name;
    } else if (scene.is_robot_body(b)) {
      kind_[size_t(b)] = 2;
    }
  }
  for (int j : zone_joints) {
    const int b = scene.joint_body()[size_t(j)];
    if (b > 0) zone_[size_t(b)] = 1;
  }
}

double ContactLog::approach_speed(const mjModel* m, const mjData* d, const mjContact& c,
                                  int robot_geom) {
  // mj_objectVelocity (2.2.2): [angular; linear] of the geom's frame, the linear part at
  // geom_xpos, both in world axes with flg_local = 0. The point c.pos moving with the body:
  // v + omega x (p - geom_xpos).
  mjtNum vel[6];
  mj_objectVelocity(m, d, mjOBJ_GEOM, robot_geom, vel, 0);
  mjtNum r[3], wxr[3];
  mju_sub3(r, c.pos, d->geom_xpos + 3 * robot_geom);
  mju_cross(wxr, vel, r);
  const double v[3] = {vel[3] + wxr[0], vel[4] + wxr[1], vel[5] + wxr[2]};
  // The normal points from geom1 to geom2: towards the human when the robot is geom1.
  const double sign = c.geom1 == robot_geom ? 1.0 : -1.0;
  return sign * (v[0] * c.frame[0] + v[1] * c.frame[1] + v[2] * c.frame[2]);
}

StepContacts ContactLog::observe(const mjData* d, double t, double dt) {
  StepContacts out;
  samples_.clear();
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    const int b1 = m_->geom_bodyid[c.geom1], b2 = m_->geom_bodyid[c.geom2];
    const int k1 = kind_[size_t(b1)], k2 = kind_[size_t(b2)];
    if (!((k1 == 1 && k2 == 2) || (k1 == 2 && k2 == 1))) continue;
    const int human = k1 == 1 ? b1 : b2;
    const int robot_geom = k1 == 2 ? c.geom1 : c.geom2;
    const bool zone = zone_[size_t(human)] != 0;
    out.dist_any = std::min(out.dist_any, c.dist);
    if (!zone) {
      out.dist_body = std::min(out.dist_body, c.dist);
      out.contact_body = out.contact_body || c.dist < 0;
    }
    if (c.dist < 0) {
      ContactSample s;
      s.region = region_[size_t(human)];
      s.zone = zone;
      s.approach_speed = approach_speed(m_, d, c, robot_geom);
      s.dist = c.dist;
      samples_.push_back(std::move(s));
    }
  }
  events_.step(t, dt, samples_);
  if (out.dist_body < separation_m_) below_s_ += dt;
  return out;
}

}  // namespace motron::scenarios
