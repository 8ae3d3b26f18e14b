// Speed and separation monitoring in the spirit of ISO/TS 15066, in two flavours that charge the
// same physics: observations T_r old (the loop delivers them that late), a command held for one
// control period, and the robot's own braking model (task_control.h). docs/scenarios.md,
// "Safety rules", gives the formulas and the figures of the committed examples.
//
// Forecast-aware (rule "forecast"), a verified fail-safe: for each candidate speed scale
// (fastest first) the trajectory "the controller's own rollout at that scale for one control
// period, then braking to a stop under the braking model, then standing" is checked against S
// futures drawn from the forecast, placed in the world by forward kinematics, at every forecast
// step whose instant lies within `horizon_s` of now. A sample violates a candidate when any of
// its joint points (inflated by body_radius) comes within the separation distance of the robot
// at any of those instants; the candidate's risk is the fraction of samples that violate it
// (the union over time per sample). The fastest candidate whose risk is at most stop_risk is
// taken. After them come two trajectories that do not brake: going on with the task at the
// highest allowed scale over the whole horizon (a base that can no longer stop outside a
// walker's corridor clears it), and the task's evasive motion (the base backs out, the arm
// retracts). If none is verified, the robot follows the last verified trajectory: braking (one
// control period after a fail-safe candidate was verified, that is braking now), or the
// verified go-on or evasion until its horizon runs out. So stopping in a predicted path is
// risky and slowing down lowers the risk. Before the forecaster has a full history, or without one,
// the futures are replaced by the reachable set of the present: every joint anywhere within v_h
// (age + tau) of where it was last seen.
//
// Worst case (rule "iso"): the classical rule with no forecast, in the same terms.
//   S_p(s) = v_h (dt + T_s(s)) + v(s) (dt + T_s(s) / 2) + C + separation
// against the clearance of the last-seen joint points reduced by v_h times their age (T_r for a
// joint seen in the latest observation, more for an occluded one), with v(s) and T_s(s) the
// watched point's speed and the braking time after one control period at scale s, and C the
// ISO 13855 intrusion distance for the sensor's detection capability. The largest s in [0, 1]
// with S_p(s) <= clearance is taken; none is a protective stop.
//
// Both rules: joints of the collaborative zone (a handover's hand) take no part; near the zone
// the scale is capped so that the tool moves no faster than the power-and-force-limiting speed;
// a protective stop lasts at least resume_s unless standing is itself unverified and a moving
// candidate is (forecast rule).
#pragma once

#include <mujoco/mujoco.h>

#include <vector>

#include "motron/eval/forecaster.h"
#include "motron/scenarios/scenario/scenario.h"
#include "motron/scenarios/scene/task_control.h"
#include "motron/skeleton.h"

namespace motron::scenarios {

// Which trajectory the forecast rule took (trace.csv `candidate`): a speed scale then braking
// (the fail-safe candidates), going on with the task over the whole horizon, the task's evasive
// motion, following the last verified go-on or evasion when nothing is verified now, or
// braking.
enum class Candidate { kFailSafe, kGoOn, kEvade, kFollow, kRetreat, kBrake };
const char* candidate_name(Candidate c);

// What the decision rested on (trace.csv `basis`).
enum class SafetyBasis { kForecast, kReachableSet, kPresent, kNothingSeen, kIso, kNone };
const char* safety_basis_name(SafetyBasis b);

struct SafetyDecision {
  double scale = 1;          // speed scale in [0, 1]
  bool stop = false;         // protective stop: braking, nothing else was verified
  double risk = 0;           // forecast rule: the risk of the trajectory taken
  double allowed_speed = 0;  // iso rule: the watched point's speed at the scale taken (m/s)
  double margin = 0;         // iso rule: clearance minus S_p at the scale taken (m)
  Candidate candidate = Candidate::kFailSafe;
  Motion motion = Motion::kTask;  // what the command pursues
  SafetyBasis basis = SafetyBasis::kNone;
};

// What the rules know about the human at decision time: every joint where it was last seen,
// when (capture time), and how much farther it may be for reasons other than time (an occluded
// joint may be bounded by a visible relative and the bone lengths between them).
struct HumanBelief {
  std::vector<Vec3d> position;   // world (m)
  std::vector<double> seen_s;    // capture time of that sighting; -inf = nothing known
  std::vector<double> extra_m;   // added radius (m)
  std::vector<uint8_t> visible;  // seen in the latest delivered observation
  // Where each joint was itself last seen (finite seen time), before bound_occluded_joints may
  // re-anchor `position` at a joint seen now; empty = not known (position is used).
  std::vector<Vec3d> sighting;
  std::vector<uint8_t> sighted;
  Quatd root_rotation = Quatd::Identity();  // observed root orientation (models without it)
  bool any() const;
};

// Tightens the bound of every joint not seen in the latest observation: where it was last seen
// grown by human_speed times its age at t, or the nearest joint seen now (along the skeleton
// tree) with the bone lengths between them as extra radius, whichever is smaller. A joint
// never seen takes the second. Joints with no bound at all keep seen_s = -inf.
void bound_occluded_joints(const Skeleton& skeleton, double t, double human_speed,
                           HumanBelief* belief);

struct SafetyQuery {
  double t = 0;  // now (s)
  // The forecast (null: none), the time of its last history frame, its step, and whether its
  // history was padded (fewer than H frames observed).
  const Forecast* forecast = nullptr;
  double present_s = 0, step_s = 0.04;
  bool padded = false;
  const HumanBelief* belief = nullptr;
  double max_scale = 1;  // the power-and-force-limiting cap near the zone
  uint64_t seed = 0;     // sample seed of this step
};

class SafetyLayer {
 public:
  SafetyLayer(const SafetySpec& spec, const mjModel* model, const Skeleton& skeleton,
              std::vector<int> robot_geoms, std::vector<int> exempt_joints, double intrusion_m);

  SafetyDecision forecast_rule(const SafetyQuery& q, const TaskController& task);
  // `now` holds the robot's current geometry (after mj_forward).
  SafetyDecision iso_rule(const SafetyQuery& q, const TaskController& task, const mjData* now);

  // Minimum over the non-exempt points of (distance to the robot geoms in d) - body radius -
  // radius[j] (null: 0); points with mask[j] == 0 are skipped (null: none).
  double clearance(const mjData* d, const std::vector<Vec3d>& points,
                   const std::vector<double>* radius, const std::vector<uint8_t>* mask) const;
  // True when some non-exempt point comes closer than `limit` (+ body radius + radius[j]) to a
  // robot geom in d: bounding spheres first, exact distances only near them.
  bool any_within(const mjData* d, const Vec3d* points, const double* radius, double limit) const;

  // The risk of one trajectory for this query: `scale` of the task's command (or its evasion)
  // for hold_s, then braking, against the same futures the forecast rule would use. Exposed
  // for tests and benchmarks; forecast_rule calls the same code.
  double trajectory_risk(const SafetyQuery& q, const TaskController& task, double scale,
                         double hold_s, Motion motion = Motion::kTask);

  const SafetySpec& spec() const { return spec_; }
  double intrusion_m() const { return intrusion_m_; }
  // The instants (seconds from now) the forecast rule checks for this query.
  std::vector<double> check_instants(const SafetyQuery& q, int* first_step) const;

  ~SafetyLayer();
  SafetyLayer(const SafetyLayer&) = delete;
  SafetyLayer& operator=(const SafetyLayer&) = delete;

 private:
  SafetyDecision hold_stop(double t, SafetyDecision d);
  // Draws and places the futures of q (or the reachable set) into futures_ / radius_; returns
  // their count.
  int prepare_futures(const SafetyQuery& q, bool* reachable);
  // Fraction of the futures (pos_[s][k]: k over instants) that violate the rollout `qs`;
  // stops counting above `give_up` violations.
  double candidate_risk(const TaskController& task, const std::vector<double>& qs, int futures,
                        bool reachable, int give_up);
  double trajectory_risk(const TaskController& task, double scale, double hold_s, Motion motion,
                         int futures, bool reachable, int give_up);

  // The stages of forecast_rule (safety.cc), and what they share for one query.
  struct Judging {
    const SafetyQuery* q = nullptr;
    const TaskController* task = nullptr;
    int futures = 0;         // how many futures prepare_futures placed
    bool reachable = false;  // ... of the reachable set, not of a forecast
    int give_up = 0;         // violations beyond which a candidate cannot pass
    double dt = 0;           // the task's control period
    double top = 0;          // the highest speed scale the query allows
  };
  // The present check: true when the robot, where it is commanded now, is within the
  // separation of the person; *clear_now is the person's clearance now (at most the separation).
  bool present_inside(const SafetyQuery& q, const TaskController& task, bool reachable,
                      double* clear_now);
  SafetyDecision judge_inside(const Judging& j, double clear_now, SafetyDecision out);
  SafetyDecision judge_candidates(const Judging& j, SafetyDecision out);
  SafetyDecision take(const Judging& j, Candidate c, double scale, Motion motion, double risk,
                      SafetyDecision out);
  SafetyDecision judge_unverified(const Judging& j, double standing, SafetyDecision out);

  SafetySpec spec_;
  const mjModel* m_;
  Skeleton skel_;
  std::vector<int> geoms_;
  std::vector<uint8_t> exempt_;
  double intrusion_m_ = 0;
  mjData* scratch_ = nullptr;
  double stop_until_ = -1;
  // The last verified trajectory that does not end in braking, and until when it was verified.
  Candidate follow_ = Candidate::kBrake;
  double follow_scale_ = 0, follow_until_ = -1;
  // Reused buffers (the control loop does not allocate after warm-up).
  std::vector<PoseSequence> samples_;
  std::vector<int> modes_;
  std::vector<Vec3d> fk_pos_;
  std::vector<Quatd> fk_rot_, local_;
  std::vector<Vec3d> futures_;  // [future][instant][joint]
  // The separation the futures are checked against: spec_.separation_m, or for a retreat the
  // clearance the person has now (forecast_rule).
  double check_separation_ = 0;
  std::vector<Vec3d> present_pos_;  // forecast_rule's present check: [joint]
  std::vector<double> present_radius_;
  std::vector<double> radius_;     // reachable set: [instant][joint]
  std::vector<uint8_t> violated_;  // per future
  std::vector<double> taus_, rollout_;
  int instants_ = 0;
  // Which query futures_ / radius_ were last prepared for.
  struct Prepared {
    bool valid = false;
    double t = 0, present_s = 0;
    const Forecast* forecast = nullptr;
    const HumanBelief* belief = nullptr;
    bool padded = false;
    uint64_t seed = 0;
    bool reachable = false;
    int futures = 0;
  } prepared_;
};

}  // namespace motron::scenarios
