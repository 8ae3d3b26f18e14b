#include "motron/scenarios/scene/task_control.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "motron/error.h"

namespace motron::scenarios {

TaskController::TaskController(const Scene& scene, double control_period)
    : m_(scene.model()), r_(scene.robot()), dt_(control_period) {
  const size_t n = r_.joints.size();
  state_.q.assign(n, 0.0);
  state_.qdot.assign(n, 0.0);
  nominal_.assign(n, 0.0);
  scratch_ = mj_makeData(m_);
}

TaskController::~TaskController() {
  mj_deleteData(scratch_);
}

void TaskController::plan(const TaskTarget& target) {
  target_ = aim(target);
  law(state_.q, &nominal_);
  nominal_speed_ = point_speed(nominal_);
}

void TaskController::step(std::vector<double>* q, std::vector<double>* qdot,
                          const std::vector<double>& desired) const {
  const size_t n = q->size();
  // The largest change any joint may make this period sets one ratio for all of them, so a
  // brake keeps the direction of motion (the path does not bend while stopping).
  double over = 1;
  for (size_t i = 0; i < n; ++i)
    over = std::max(over, std::fabs(desired[i] - (*qdot)[i]) / (r_.deceleration_limit[i] * dt_));
  for (size_t i = 0; i < n; ++i) {
    (*qdot)[i] += (desired[i] - (*qdot)[i]) / over;
    // A change smaller than rounding is a finished stop, not a residual creep.
    if (desired[i] == 0 && std::fabs((*qdot)[i]) < 1e-12) (*qdot)[i] = 0;
    const double next = (*q)[i] + (*qdot)[i] * dt_;
    (*q)[i] = std::clamp(next, r_.range_lo[i], r_.range_hi[i]);
  }
}

void TaskController::apply(double scale, mjData* d, Motion motion) {
  std::vector<double> desired(nominal_.size());
  if (motion == Motion::kEvade) evade_law(state_.q, &desired);
  for (size_t i = 0; i < desired.size(); ++i)
    desired[i] = scale * (motion == Motion::kEvade ? desired[i] : nominal_[i]);
  step(&state_.q, &state_.qdot, desired);
  write_ctrl(d);
}

void TaskController::rollout(double scale, double hold_s, const std::vector<double>& taus,
                             std::vector<double>* out, Motion motion) const {
  const size_t n = state_.q.size();
  out->resize(taus.size() * n);
  std::vector<double> q = state_.q, qdot = state_.qdot, desired(n, 0.0), prev(n);
  // Period p covers [p dt, (p + 1) dt]; within it the positions move linearly from the state at
  // its start with the velocity commanded for it, exactly as apply() integrates them.
  const int hold_periods = int(std::ceil(hold_s / dt_ - 1e-9));
  int period = -1;  // the period whose end state (q) has been computed
  for (size_t i = 0; i < taus.size(); ++i) {
    const int p = std::max(0, int(std::floor(taus[i] / dt_ - 1e-12)));
    while (period < p) {
      ++period;
      prev = q;
      if (period < hold_periods) {
        if (motion == Motion::kEvade)
          evade_law(q, &desired);
        else if (period == 0)
          desired = nominal_;
        else
          law(q, &desired);
        for (double& v : desired) v *= scale;
      } else {
        std::fill(desired.begin(), desired.end(), 0.0);
      }
      step(&q, &qdot, desired);
    }
    const double f = std::clamp((taus[i] - p * dt_) / dt_, 0.0, 1.0);
    for (size_t j = 0; j < n; ++j) (*out)[i * n + j] = prev[j] + f * (q[j] - prev[j]);
  }
}

void TaskController::place(const double* q, mjData* scratch) const {
  for (size_t i = 0; i < r_.joints.size(); ++i) scratch->qpos[r_.qpos[i]] = q[i];
  mj_kinematics(m_, scratch);
}

TaskController::AfterPeriod TaskController::after_period(double scale) const {
  std::vector<double> q = state_.q, qdot = state_.qdot, desired(nominal_.size());
  for (size_t i = 0; i < desired.size(); ++i) desired[i] = scale * nominal_[i];
  step(&q, &qdot, desired);
  AfterPeriod out;
  out.speed = point_speed(qdot);
  for (size_t i = 0; i < qdot.size(); ++i)
    out.stopping_time = std::max(out.stopping_time, std::fabs(qdot[i]) / r_.deceleration_limit[i]);
  return out;
}

namespace {

// The UR5e's shared machinery: home pose, resolved-rate law towards target_.point, retraction.
class ArmController : public TaskController {
 public:
  ArmController(const Scenario& s, const Scene& scene)
      : TaskController(scene, 1.0 / s.control_rate), spec_(s.robot) {
    const size_t n = r_.joints.size();
    home_ = spec_.home_qpos;
    if (home_.empty()) {
      // A common UR home pose: upper arm up, forearm forward, tool pointing down.
      const double h[6] = {0, -M_PI / 2, M_PI / 2, -M_PI / 2, -M_PI / 2, 0};
      home_.assign(h, h + std::min<size_t>(6, n));
      home_.resize(n, 0.0);
    }
    if (home_.size() != n)
      throw file_error(s.path, 0,
                       "robot.home_qpos_deg has " + std::to_string(home_.size()) +
                           " entries, the robot has " + std::to_string(n) + " joints");
    state_.q = home_;
    jac_.resize(3 * size_t(m_->nv));
  }

  void reset(mjData* d) override {
    for (size_t i = 0; i < r_.joints.size(); ++i) {
      d->qpos[r_.qpos[i]] = home_[i];
      d->qvel[r_.dof[i]] = 0;
      d->ctrl[r_.actuators[i]] = home_[i];
    }
    state_.q = home_;
    std::fill(state_.qdot.begin(), state_.qdot.end(), 0.0);
    std::fill(nominal_.begin(), nominal_.end(), 0.0);
  }

  bool tool_position(Vec3d* p) const override {
    kinematics(state_.q);
    const int site = r_.tool_site;
    *p = Vec3d(scratch_->site_xpos[3 * site], scratch_->site_xpos[3 * site + 1],
               scratch_->site_xpos[3 * site + 2]);
    return true;
  }

 protected:
  // The tool site and its Jacobian at the commanded joint positions q (into scratch_).
  void kinematics(const std::vector<double>& q) const {
    for (size_t i = 0; i < r_.joints.size(); ++i) scratch_->qpos[r_.qpos[i]] = q[i];
    mj_kinematics(m_, scratch_);
    mj_comPos(m_, scratch_);
  }

  Eigen::MatrixXd jacobian() const {
    const size_t n = r_.joints.size();
    mj_jacSite(m_, scratch_, jac_.data(), nullptr, r_.tool_site);
    Eigen::MatrixXd J(3, n);
    for (size_t i = 0; i < n; ++i)
      for (int r = 0; r < 3; ++r) J(r, Eigen::Index(i)) = jac_[size_t(r) * m_->nv + r_.dof[i]];
    return J;
  }

  void law(const std::vector<double>& q, std::vector<double>* qdot) const override {
    const size_t n = r_.joints.size();
    qdot->assign(n, 0.0);
    if (!target_.valid) return;
    kinematics(q);
    const int site = r_.tool_site;
    const Vec3d tool(scratch_->site_xpos[3 * site], scratch_->site_xpos[3 * site + 1],
                     scratch_->site_xpos[3 * site + 2]);
    Vec3d v = spec_.gain * (target_.point - tool);
    if (v.norm() > spec_.max_tool_speed) v *= spec_.max_tool_speed / v.norm();
    const Eigen::MatrixXd J = jacobian();
    const double lambda = 0.05;
    const Eigen::Matrix3d A = J * J.transpose() + lambda * lambda * Eigen::Matrix3d::Identity();
    Eigen::VectorXd qd = J.transpose() * A.ldlt().solve(v);
    double over = 1;
    for (size_t i = 0; i < n; ++i)
      if (std::isfinite(r_.velocity_limit[i]))
        over = std::max(over, std::fabs(qd[Eigen::Index(i)]) / r_.velocity_limit[i]);
    qd /= over;
    for (size_t i = 0; i < n; ++i) (*qdot)[i] = qd[Eigen::Index(i)];
  }

  // Retract: every joint towards the home pose at the task gain, within its velocity limit.
  void evade_law(const std::vector<double>& q, std::vector<double>* qdot) const override {
    qdot->resize(q.size());
    for (size_t i = 0; i < q.size(); ++i) {
      const double lim = std::isfinite(r_.velocity_limit[i]) ? r_.velocity_limit[i] : 1.0;
      (*qdot)[i] = std::clamp(spec_.gain * (home_[i] - q[i]), -lim, lim);
    }
  }

  double point_speed(const std::vector<double>& qdot) const override {
    kinematics(state_.q);
    const Eigen::Map<const Eigen::VectorXd> qd(qdot.data(), Eigen::Index(qdot.size()));
    return (jacobian() * qd).norm();
  }

  void write_ctrl(mjData* d) const override {
    for (size_t i = 0; i < r_.joints.size(); ++i) d->ctrl[r_.actuators[i]] = state_.q[i];
  }

  Vec3d tool_now(const mjData* d) const {
    const int site = r_.tool_site;
    return Vec3d(d->site_xpos[3 * site], d->site_xpos[3 * site + 1], d->site_xpos[3 * site + 2]);
  }

  RobotSpec spec_;
  std::vector<double> home_;
  mutable std::vector<double> jac_;
};

// handover: the target is the forecast hand (the runner's aim); success is the tool held within
// tolerance_m of the true hand for hold_s.
class HandoverController : public ArmController {
 public:
  using ArmController::ArmController;

  double task_error(const Vec3d& truth, const mjData* d) const override {
    return (tool_now(d) - truth).norm();
  }

  bool update_success(double, double dt, const Vec3d& truth, const mjData* d) override {
    if (task_error(truth, d) <= spec_.tolerance_m)
      held_ += dt;
    else
      held_ = 0;
    return held_ + 1e-9 >= spec_.hold_s && held_ > 0;
  }

 private:
  double held_ = 0;
};

// workcell: pick and place between the stations in turn, whatever the forecast says; each stay of
// hold_s within tolerance_m of the station being served moves on to the next, and every visit
// to the last station completes a cycle. Success: robot.cycles cycles.
class WorkcellController : public ArmController {
 public:
  WorkcellController(const Scenario& s, const Scene& scene) : ArmController(s, scene) {
    if (spec_.stations.size() < 2)
      throw file_error(s.path, 0, "robot.stations: a workcell needs at least two stations");
  }

  void reset(mjData* d) override {
    ArmController::reset(d);
    station_ = 0;
    visits_ = 0;
    held_ = 0;
  }

  TaskTarget aim(const TaskTarget&) const override {
    TaskTarget t;
    t.valid = true;
    t.point = spec_.stations[station_];
    return t;
  }

  double task_error(const Vec3d&, const mjData* d) const override {
    return (tool_now(d) - spec_.stations[station_]).norm();
  }

  bool update_success(double, double dt, const Vec3d& truth, const mjData* d) override {
    if (task_error(truth, d) > spec_.tolerance_m) {
      held_ = 0;
      return false;
    }
    held_ += dt;
    if (held_ + 1e-9 < spec_.hold_s) return false;
    held_ = 0;
    ++visits_;
    station_ = (station_ + 1) % spec_.stations.size();
    return cycles_done() >= spec_.cycles;
  }

  int cycles_done() const override { return int(visits_ / spec_.stations.size()); }

 private:
  size_t station_ = 0;  // the station being served
  int visits_ = 0;      // stays completed, over all stations
  double held_ = 0;
};

class CrossingController : public TaskController {
 public:
  CrossingController(const Scenario& s, const Scene& scene)
      : TaskController(scene, 1.0 / s.control_rate), spec_(s.robot) {
    const int b = r_.root_body;
    body_origin_ = Vec3d(m_->body_pos[3 * b], m_->body_pos[3 * b + 1], 0);
  }

  void reset(mjData* d) override {
    const Vec3d dir = (spec_.goal - spec_.start);
    state_.q = {spec_.start.x() - body_origin_.x(), spec_.start.y() - body_origin_.y(),
                std::atan2(dir.y(), dir.x())};
    std::fill(state_.qdot.begin(), state_.qdot.end(), 0.0);
    std::fill(nominal_.begin(), nominal_.end(), 0.0);
    for (int i = 0; i < 3; ++i) {
      d->qpos[r_.qpos[size_t(i)]] = state_.q[size_t(i)];
      d->qvel[r_.dof[size_t(i)]] = 0;
      d->ctrl[r_.actuators[size_t(i)]] = 0;
    }
  }

  double task_error(const Vec3d&, const mjData* d) const override {
    const Vec3d p = body_origin_ + Vec3d(d->qpos[r_.qpos[0]], d->qpos[r_.qpos[1]], 0);
    return Vec3d(spec_.goal.x() - p.x(), spec_.goal.y() - p.y(), 0).norm();
  }

  bool update_success(double, double, const Vec3d& truth, const mjData* d) override {
    return task_error(truth, d) <= spec_.goal_tolerance_m;
  }

 protected:
  void law(const std::vector<double>& q, std::vector<double>* qdot) const override {
    drive_to(spec_.goal, q, qdot);
  }

  // Back out: the same drive towards the start.
  void evade_law(const std::vector<double>& q, std::vector<double>* qdot) const override {
    drive_to(spec_.start, q, qdot);
  }

  void drive_to(const Vec3d& goal, const std::vector<double>& q, std::vector<double>* qdot) const {
    const Vec3d pos = body_origin_ + Vec3d(q[0], q[1], 0);
    Vec3d to_goal = goal - pos;
    to_goal.z() = 0;
    const double dist = to_goal.norm();
    const double speed = std::min(spec_.cruise_speed, 2.0 * std::max(0.0, dist - 0.02));
    const Vec3d v = dist > 1e-9 ? Vec3d(to_goal / dist * speed) : Vec3d::Zero();
    *qdot = {v.x(), v.y(), 0.0};
  }

  double point_speed(const std::vector<double>& qdot) const override {
    return std::hypot(qdot[0], qdot[1]);
  }

  // Velocity servos follow the commanded velocity; the commanded positions are what the
  // rollout predicts (the base reaches them about one servo time constant, 20 ms, later).
  void write_ctrl(mjData* d) const override {
    for (size_t i = 0; i < 3; ++i) d->ctrl[r_.actuators[i]] = state_.qdot[i];
  }

 private:
  RobotSpec spec_;
  Vec3d body_origin_;
};

}  // namespace

std::unique_ptr<TaskController> make_task_controller(const Scenario& s, const Scene& scene) {
  if (s.robot.task == Task::kHandover) return std::make_unique<HandoverController>(s, scene);
  if (s.robot.task == Task::kWorkcell) return std::make_unique<WorkcellController>(s, scene);
  return std::make_unique<CrossingController>(s, scene);
}

}  // namespace motron::scenarios
