#include "motron/scenarios/task_control.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "motron/error.h"

namespace motron::scenarios {

namespace {

class HandoverController : public TaskController {
 public:
  HandoverController(const Scenario& s, const Scene& scene)
      : spec_(s.robot), m_(scene.model()), r_(scene.robot()) {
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
    q_cmd_ = home_;
    qdot_.assign(n, 0.0);
    jac_.resize(3 * size_t(m_->nv));
  }

  void reset(mjData* d) override {
    for (size_t i = 0; i < r_.joints.size(); ++i) {
      d->qpos[r_.qpos[i]] = home_[i];
      d->qvel[r_.dof[i]] = 0;
      d->ctrl[r_.actuators[i]] = home_[i];
    }
    q_cmd_ = home_;
    std::fill(qdot_.begin(), qdot_.end(), 0.0);
  }

  void plan(const TaskTarget& target, const mjData* d) override {
    const size_t n = r_.joints.size();
    std::fill(qdot_.begin(), qdot_.end(), 0.0);
    speed_ = 0;
    if (!target.valid) return;
    const int site = r_.tool_site;
    const Vec3d tool(d->site_xpos[3 * site], d->site_xpos[3 * site + 1],
                     d->site_xpos[3 * site + 2]);
    Vec3d v = spec_.gain * (target.point - tool);
    if (v.norm() > spec_.max_tool_speed) v *= spec_.max_tool_speed / v.norm();
    mj_jacSite(m_, d, jac_.data(), nullptr, site);
    Eigen::MatrixXd J(3, n);
    for (size_t i = 0; i < n; ++i)
      for (int r = 0; r < 3; ++r) J(r, Eigen::Index(i)) = jac_[size_t(r) * m_->nv + r_.dof[i]];
    const double lambda = 0.05;
    const Eigen::Matrix3d A = J * J.transpose() + lambda * lambda * Eigen::Matrix3d::Identity();
    Eigen::VectorXd qd = J.transpose() * A.ldlt().solve(v);
    double over = 1;
    for (size_t i = 0; i < n; ++i)
      if (std::isfinite(r_.velocity_limit[i]))
        over = std::max(over, std::fabs(qd[Eigen::Index(i)]) / r_.velocity_limit[i]);
    qd /= over;
    for (size_t i = 0; i < n; ++i) qdot_[i] = qd[Eigen::Index(i)];
    speed_ = (J * qd).norm();
  }

  void apply(double scale, double dt, mjData* d) override {
    for (size_t i = 0; i < r_.joints.size(); ++i) {
      q_cmd_[i] = std::clamp(q_cmd_[i] + scale * qdot_[i] * dt, r_.range_lo[i], r_.range_hi[i]);
      d->ctrl[r_.actuators[i]] = q_cmd_[i];
    }
  }

  void planned_pose(double tau, mjData* scratch) const override {
    for (size_t i = 0; i < r_.joints.size(); ++i)
      scratch->qpos[r_.qpos[i]] =
          std::clamp(q_cmd_[i] + qdot_[i] * tau, r_.range_lo[i], r_.range_hi[i]);
    mj_kinematics(m_, scratch);
  }

  double nominal_speed() const override { return speed_; }

  double task_error(const Vec3d& truth, const mjData* d) const override {
    const int site = r_.tool_site;
    return (Vec3d(d->site_xpos[3 * site], d->site_xpos[3 * site + 1], d->site_xpos[3 * site + 2]) -
            truth)
        .norm();
  }

  bool update_success(double t, double dt, const Vec3d& truth, const mjData* d) override {
    if (task_error(truth, d) <= spec_.tolerance_m)
      held_ += dt;
    else
      held_ = 0;
    return held_ + 1e-9 >= spec_.hold_s && held_ > 0;
  }

 private:
  RobotSpec spec_;
  const mjModel* m_;
  RobotBinding r_;
  std::vector<double> home_, q_cmd_, qdot_, jac_;
  double speed_ = 0, held_ = 0;
};

class CrossingController : public TaskController {
 public:
  CrossingController(const Scenario& s, const Scene& scene)
      : spec_(s.robot), m_(scene.model()), r_(scene.robot()) {
    const int b = r_.root_body;
    body_origin_ = Vec3d(m_->body_pos[3 * b], m_->body_pos[3 * b + 1], 0);
  }

  Vec3d position(const mjData* d) const {
    return body_origin_ + Vec3d(d->qpos[r_.qpos[0]], d->qpos[r_.qpos[1]], 0);
  }

  void reset(mjData* d) override {
    const Vec3d dir = (spec_.goal - spec_.start);
    d->qpos[r_.qpos[0]] = spec_.start.x() - body_origin_.x();
    d->qpos[r_.qpos[1]] = spec_.start.y() - body_origin_.y();
    d->qpos[r_.qpos[2]] = std::atan2(dir.y(), dir.x());
    for (int i = 0; i < 3; ++i) {
      d->qvel[r_.dof[size_t(i)]] = 0;
      d->ctrl[r_.actuators[size_t(i)]] = 0;
    }
  }

  void plan(const TaskTarget&, const mjData* d) override {
    pos_ = position(d);
    yaw_ = d->qpos[r_.qpos[2]];
    Vec3d to_goal = spec_.goal - pos_;
    to_goal.z() = 0;
    const double dist = to_goal.norm();
    const double speed = std::min(spec_.cruise_speed, 2.0 * std::max(0.0, dist - 0.02));
    v_ = dist > 1e-9 ? Vec3d(to_goal / dist * speed) : Vec3d::Zero();
  }

  void apply(double scale, double, mjData* d) override {
    d->ctrl[r_.actuators[0]] = scale * v_.x();
    d->ctrl[r_.actuators[1]] = scale * v_.y();
    d->ctrl[r_.actuators[2]] = 0;
  }

  void planned_pose(double tau, mjData* scratch) const override {
    Vec3d p = pos_ + v_ * tau;
    const Vec3d to_goal = spec_.goal - pos_;
    if ((v_ * tau).norm() > Vec3d(to_goal.x(), to_goal.y(), 0).norm()) p = spec_.goal;
    scratch->qpos[r_.qpos[0]] = p.x() - body_origin_.x();
    scratch->qpos[r_.qpos[1]] = p.y() - body_origin_.y();
    scratch->qpos[r_.qpos[2]] = yaw_;
    mj_kinematics(m_, scratch);
  }

  double nominal_speed() const override { return v_.norm(); }

  double task_error(const Vec3d&, const mjData* d) const override {
    const Vec3d p = position(d);
    return Vec3d(spec_.goal.x() - p.x(), spec_.goal.y() - p.y(), 0).norm();
  }

  bool update_success(double, double, const Vec3d& truth, const mjData* d) override {
    return task_error(truth, d) <= spec_.goal_tolerance_m;
  }

 private:
  RobotSpec spec_;
  const mjModel* m_;
  RobotBinding r_;
  Vec3d body_origin_, pos_ = Vec3d::Zero(), v_ = Vec3d::Zero();
  double yaw_ = 0;
};

}  // namespace

std::unique_ptr<TaskController> make_task_controller(const Scenario& s, const Scene& scene) {
  if (s.robot.task == Task::kHandover) return std::make_unique<HandoverController>(s, scene);
  return std::make_unique<CrossingController>(s, scene);
}

}  // namespace motron::scenarios
