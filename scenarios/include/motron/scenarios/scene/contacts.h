// Human–robot contacts of a run, with who caused them (docs/scenarios.md, "Contacts and
// separation").
//
// The human geoms list every human–robot pair within kProximityMargin in mjData.contact, never
// active (scene.cc), so the list holds the true signed distance of each pair and nothing in it
// pushes the robot. At each control step ContactLog reads that list and
//   * for every penetrating pair (dist < 0) takes the robot's velocity at the contact point and
//     its component towards the human: the approach speed. The robot caused the contact when
//     that speed exceeds SafetySpec::robot_caused_speed; otherwise the person walked into a
//     robot that stood or moved away (the human is kinematic, so its own speed cannot push);
//   * groups consecutive steps of contact of one human body into an event (its class, peak
//     approach speed, duration, body, collaborative zone or not);
//   * sums the time the distance outside the zone is below SafetySpec::separation_m.
// The grouping and the classification are pure code (ContactEvents, classify_contact) so that
// they can be tested on hand-made contact data.
#pragma once

#include <mujoco/mujoco.h>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "motron/scenarios/scenario/scenario.h"
#include "motron/scenarios/scene/scene.h"

namespace motron::scenarios {

enum class ContactClass { kHumanCaused, kRobotCaused };
const char* contact_class_name(ContactClass c);  // "human-caused", "robot-caused"

// Robot-caused when the robot approaches faster than `robot_caused_speed` (m/s) at the contact
// point; a robot standing (0) or moving away (< 0) never is.
ContactClass classify_contact(double approach_speed, double robot_caused_speed);

// One penetrating human–robot pair at one control step.
struct ContactSample {
  std::string region;         // the human body (its name without the humanoid's prefix)
  bool zone = false;          // the body belongs to the collaborative (handover) zone
  double approach_speed = 0;  // m/s, robot velocity at the contact point towards the human
  double dist = 0;            // m, signed distance (< 0)
};

// One stretch of consecutive control steps in which one human body touches the robot.
struct ContactEvent {
  std::string region;
  bool zone = false;
  ContactClass cls = ContactClass::kHumanCaused;  // robot-caused if any of its steps was
  double start_s = 0;                             // time of the first step in contact
  double duration_s = 0;                          // steps in contact x control period
  double speed_mps = 0;                           // peak approach speed over the event (signed)
  double depth_m = 0;                             // deepest penetration (>= 0)
};

// Groups per-step contact samples into events; no MuJoCo.
class ContactEvents {
 public:
  explicit ContactEvents(double robot_caused_speed) : threshold_(robot_caused_speed) {}
  // The penetrating pairs of the control step at time t lasting dt. Several pairs of one body
  // (one per robot geom) merge into that body's event; a body absent from `samples` ends its
  // event.
  void step(double t, double dt, const std::vector<ContactSample>& samples);
  // Every event so far, in order of onset (those still open included).
  const std::vector<ContactEvent>& events() const { return events_; }

 private:
  double threshold_;
  std::vector<ContactEvent> events_;
  std::map<std::string, size_t> open_;  // body -> index of its open event
};

// What one control step's contact list says (the runner's body distance metrics).
struct StepContacts {
  double dist_body = kProximityMargin;  // min human–robot distance outside the zone (capped)
  double dist_any = kProximityMargin;   // the same, zone included
  bool contact_body = false;            // a penetrating pair outside the zone
};

class ContactLog {
 public:
  // `zone_joints`: skeleton joints of the collaborative zone (Setup::exempt); their bodies'
  // contacts are recorded as zone contacts and left out of the separation time.
  ContactLog(const Scene& scene, const std::vector<int>& zone_joints, const SafetySpec& safety);

  // Reads d->contact (after mj_forward, so that cvel holds the robot's velocity) for the
  // control step at time t lasting dt.
  StepContacts observe(const mjData* d, double t, double dt);

  const std::vector<ContactEvent>& events() const { return events_.events(); }
  double time_below_separation_s() const { return below_s_; }
  // The approach speed (m/s) of the robot geom `robot_geom` at contact `c`: the velocity of the
  // point c.pos moving with that geom's body, along the direction from the robot towards the
  // human (MuJoCo's normal c.frame[0..2] points from geom1 to geom2).
  static double approach_speed(const mjModel* m, const mjData* d, const mjContact& c,
                               int robot_geom);

 private:
  const mjModel* m_;
  double separation_m_;
  // Per body: 1 human, 2 robot, 0 neither; and for human bodies the region name and zone flag.
  std::vector<int> kind_;
  std::vector<uint8_t> zone_;
  std::vector<std::string> region_;
  ContactEvents events_;
  double below_s_ = 0;
  std::vector<ContactSample> samples_;  // scratch of one step
};

}  // namespace motron::scenarios
