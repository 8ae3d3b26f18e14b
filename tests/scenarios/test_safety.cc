// The safety layer (docs/scenarios.md, "Safety rules"): the forecast rule's risk as a union over
// time per sample, its check instants, slowing down lowering the risk, the controller's rollout
// against the trajectory it flies, the occlusion bounds of both rules, the observation latency,
// the reachable-set fallback on padded histories, and the committed crossing with the oracle.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <memory>
#include <sstream>

#include "motron/kinematics.h"
#include "motron/scenarios/runner/runner.h"
#include "motron/scenarios/safety/safety.h"
#include "motron/scenarios/scenario/scenario_yaml.h"
#include "runner/runner_internal.h"
#include "scenario_test_util.h"

namespace motron::scenarios {
namespace {

// A forecast distribution whose samples are given: sample i is futures[i % size].
class FixedDistribution : public ForecastDistribution {
 public:
  explicit FixedDistribution(std::vector<PoseSequence> futures) : futures_(std::move(futures)) {}
  std::vector<double> log_likelihood_per_step(const PoseSequence& truth) const override {
    return std::vector<double>(size_t(truth.frames()), 0.0);
  }
  std::vector<PoseSequence> sample(int count, uint64_t) const override {
    std::vector<PoseSequence> out;
    for (int i = 0; i < count; ++i) out.push_back(futures_[size_t(i) % futures_.size()]);
    return out;
  }

 private:
  std::vector<PoseSequence> futures_;
};

Scenario load(const std::string& name, const std::string& text,
              const std::vector<std::string>& overrides = {}) {
  const std::string dir = test::scratch_dir("safety_" + name);
  return load_scenario(test::write_text(dir + "/s.yaml", text), overrides);
}

// A crossing whose person stands far away (the futures under test are given by hand).
Scenario far_crossing(const std::string& name, const std::string& safety) {
  const std::string dir = test::scratch_dir("safety_clip_" + name);
  return load(
      name,
      test::crossing_yaml(test::standing_clip(dir, 4), "safety:\n" + safety, "zero-velocity", 3000),
      {"human.position=[12, 12, 0]"});
}

// The walk clip's first pose, as 25 forecast steps with the root at `root(k)`.
template <class RootAt>
PoseSequence standing_future(const Clip& clip, RootAt root) {
  PoseSequence seq;
  seq.resize(25, clip.num_joints());
  for (int k = 0; k < 25; ++k) {
    for (int j = 0; j < clip.num_joints(); ++j) seq.pose(k)[j] = clip.rotation(0, j);
    seq.root_translation[size_t(k)] = root(k);
  }
  return seq;
}

// Every joint seen at capture time `seen` in the pose of `future` step 0.
HumanBelief belief_from(const Skeleton& skel, const PoseSequence& future, double seen) {
  const int J = skel.num_joints();
  HumanBelief b;
  b.position.resize(size_t(J));
  std::vector<Quatd> rot(static_cast<size_t>(J));
  forward_kinematics<double>(skel, future.pose(0), future.root_translation[0], true,
                             b.position.data(), rot.data());
  b.seen_s.assign(size_t(J), seen);
  b.extra_m.assign(size_t(J), 0.0);
  b.visible.assign(size_t(J), 1);
  b.root_rotation = future.pose(0)[0];
  return b;
}

struct Bench {
  explicit Bench(const Scenario& s) : st(s), data(mj_makeData(st.scene->model())) {
    st.task->reset(data.get());
    mj_forward(st.scene->model(), data.get());
  }
  runner::Setup st;
  sim::DataPtr data;
};

Vec3d base_position(const Bench& b) {
  const RobotBinding& r = b.st.scene->robot();
  const mjModel* m = b.st.scene->model();
  return Vec3d(m->body_pos[3 * r.root_body] + b.st.task->state().q[0],
               m->body_pos[3 * r.root_body + 1] + b.st.task->state().q[1], 0);
}

TEST(ForecastRule, RiskIsTheFractionOfSamplesViolatingAtAnyStep) {
  Bench b(far_crossing("union", "  stop_risk: 0.6\n  samples: 4\n"));
  b.st.task->plan(TaskTarget{});
  const Clip& clip = b.st.clip;
  const double z = clip.root_translation[0].z();
  const Vec3d far(20, 20, z), at_robot = base_position(b) + Vec3d(0, 0, z);
  auto near_at = [&](std::vector<int> steps) {
    return standing_future(clip, [=](int k) {
      for (int s : steps)
        if (k == s) return at_robot;
      return far;
    });
  };
  const PoseSequence far_future = standing_future(clip, [&](int) { return far; });
  const HumanBelief belief = belief_from(clip.skeleton, far_future, 0.92);
  SafetyQuery q;
  q.t = 1.0;
  q.present_s = 0.92;  // the forecast's present is T_r = 80 ms old
  q.step_s = 0.04;
  q.belief = &belief;
  Forecast f;
  f.point = far_future;
  // Two samples violating at different steps (pose indices 4 and 14, both inside the checked
  // 900 ms): 2 of 4, where the largest per-step fraction would say 1 of 4.
  f.distribution = std::make_shared<FixedDistribution>(
      std::vector<PoseSequence>{near_at({4}), near_at({14}), far_future, far_future});
  q.forecast = &f;
  SafetyDecision d = b.st.safety->forecast_rule(q, *b.st.task);
  EXPECT_DOUBLE_EQ(d.risk, 0.5);
  EXPECT_EQ(d.candidate, Candidate::kFailSafe);
  EXPECT_DOUBLE_EQ(d.scale, 1.0);
  // One sample violating at two steps counts once.
  f.distribution = std::make_shared<FixedDistribution>(
      std::vector<PoseSequence>{near_at({4, 14}), far_future, far_future, far_future});
  d = b.st.safety->forecast_rule(q, *b.st.task);
  EXPECT_DOUBLE_EQ(d.risk, 0.25);
  // A violation after the horizon (pose index 24 lies 1.0 s after the present, 0.92 s from now)
  // does not count; the last checked step (index 22, 0.84 s) does.
  f.distribution = std::make_shared<FixedDistribution>(
      std::vector<PoseSequence>{near_at({24}), near_at({22}), far_future, far_future});
  d = b.st.safety->forecast_rule(q, *b.st.task);
  EXPECT_DOUBLE_EQ(d.risk, 0.25);
  // Above stop_risk nothing is verified: the robot brakes and reports the standstill's risk.
  f.distribution = std::make_shared<FixedDistribution>(
      std::vector<PoseSequence>{near_at({4}), near_at({5}), near_at({6}), far_future});
  d = b.st.safety->forecast_rule(q, *b.st.task);
  EXPECT_TRUE(d.stop);
  EXPECT_EQ(d.candidate, Candidate::kBrake);
  EXPECT_DOUBLE_EQ(d.risk, 0.75);
}

TEST(ForecastRule, ChecksEveryForecastStepWithinTheHorizonEndsIncluded) {
  Bench b(far_crossing("instants", "  horizon_ms: 600\n"));
  SafetyQuery q;
  q.t = 2.0;
  q.present_s = 2.0;
  q.step_s = 0.04;
  Forecast f;
  f.point.resize(25, b.st.clip.num_joints());
  q.forecast = &f;
  int first = 0;
  std::vector<double> taus = b.st.safety->check_instants(q, &first);
  // 600 ms at 25 Hz: steps 1 .. 15.
  ASSERT_EQ(taus.size(), 15u);
  EXPECT_EQ(first, 1);
  EXPECT_NEAR(taus.front(), 0.04, 1e-12);
  EXPECT_NEAR(taus.back(), 0.6, 1e-12);
  // A present 80 ms old: steps 3 .. 17, the first 40 ms from now.
  q.present_s = 1.92;
  taus = b.st.safety->check_instants(q, &first);
  ASSERT_EQ(taus.size(), 15u);
  EXPECT_EQ(first, 3);
  EXPECT_NEAR(taus.front(), 0.04, 1e-9);
  // A padded history: the reachable set on the same grid.
  q.padded = true;
  taus = b.st.safety->check_instants(q, &first);
  EXPECT_EQ(taus.size(), 15u);
}

TEST(ForecastRule, SlowingDownLowersTheRisk) {
  Bench b(far_crossing("slowing", "  samples: 40\n"));
  // Up to cruise speed: 1 m/s after 0.4 s at 2.5 m/s^2.
  for (int i = 0; i < 12; ++i) {
    b.st.task->plan(TaskTarget{});
    b.st.task->apply(1.0, b.data.get());
  }
  b.st.task->plan(TaskTarget{});
  ASSERT_NEAR(b.st.task->state().qdot[1], 1.0, 1e-9);
  const Clip& clip = b.st.clip;
  const double z = clip.root_translation[0].z();
  const Vec3d robot = base_position(b);
  // 40 people standing still ahead of the base, 0.5 .. 1.5 m on, in 2.5 cm steps.
  std::vector<PoseSequence> futures;
  for (int i = 0; i < 40; ++i)
    futures.push_back(
        standing_future(clip, [&](int) -> Vec3d { return robot + Vec3d(0, 0.5 + 0.025 * i, z); }));
  const PoseSequence far_future = standing_future(clip, [&](int) { return Vec3d(20, 20, z); });
  const HumanBelief belief = belief_from(clip.skeleton, far_future, 0.92);
  Forecast f;
  f.point = far_future;
  f.distribution = std::make_shared<FixedDistribution>(futures);
  SafetyQuery q;
  q.t = 1.0;
  q.present_s = 0.92;
  q.forecast = &f;
  q.belief = &belief;
  const double dt = b.st.task->control_period();
  std::vector<double> risk;
  for (double s : {1.0, 0.75, 0.5, 0.25, 0.0})
    risk.push_back(b.st.safety->trajectory_risk(q, *b.st.task, s, s > 0 ? dt : 0.0));
  for (size_t i = 1; i < risk.size(); ++i) EXPECT_LE(risk[i], risk[i - 1]) << i;
  EXPECT_GT(risk.front(), risk.back());
  EXPECT_GT(risk.front(), 0.0);
  EXPECT_LT(risk.front(), 1.0);
  // Going on at full speed over the whole horizon reaches everyone within about 0.9 m more.
  EXPECT_GT(b.st.safety->trajectory_risk(q, *b.st.task, 1.0, 1.0), risk.front());
}

// The rollout is the controller's own law: the commanded joint positions of 13 real control
// periods (plan + apply) equal the rollout to rounding, and so does the tool, far inside 1 mm;
// the physical arm behind its position servos follows within 1.5 cm.
TEST(TaskRollout, EqualsTheControllersTrajectory) {
  const Scenario s = load_scenario(test::source_path("scenarios/examples/handover_walk.yaml"),
                                   {"forecaster.type=oracle"});
  Bench b(s);
  TaskController& task = *b.st.task;
  Vec3d tool;
  ASSERT_TRUE(task.tool_position(&tool));
  TaskTarget target;
  target.valid = true;
  target.point = tool + Vec3d(0.3, 0.25, 0.15);
  task.plan(target);
  const double dt = task.control_period();
  std::vector<double> taus;
  for (int i = 1; i <= 13; ++i) taus.push_back(i * dt);
  for (double hold : {0.52, 0.2}) {  // going on for the whole 0.5 s, and braking after 0.2 s
    Bench run(s);
    TaskController& real = *run.st.task;
    real.plan(target);
    std::vector<double> rollout;
    real.rollout(1.0, hold, taus, &rollout);
    const int n = real.joints();
    sim::DataPtr scratch(mj_makeData(run.st.scene->model()));
    double worst_q = 0, worst_tool = 0, moved = 0, worst_flown = 0;
    const mjModel* m = run.st.scene->model();
    const int substeps = int(std::lround(dt / m->opt.timestep));
    for (int i = 0; i < 13; ++i) {
      real.plan(target);
      real.apply((i + 1) * dt <= hold + 1e-9 ? 1.0 : 0.0, run.data.get());
      for (int k = 0; k < substeps; ++k) mj_step(m, run.data.get());
      for (int j = 0; j < n; ++j)
        worst_q =
            std::max(worst_q, std::fabs(real.state().q[size_t(j)] - rollout[size_t(i * n + j)]));
      Vec3d p;
      real.tool_position(&p);
      real.place(&rollout[size_t(i * n)], scratch.get());
      const int site = run.st.scene->robot().tool_site;
      const Vec3d r(scratch->site_xpos[3 * site], scratch->site_xpos[3 * site + 1],
                    scratch->site_xpos[3 * site + 2]);
      worst_tool = std::max(worst_tool, (p - r).norm());
      // The physical arm behind its position servos.
      const Vec3d flown(run.data->site_xpos[3 * site], run.data->site_xpos[3 * site + 1],
                        run.data->site_xpos[3 * site + 2]);
      worst_flown = std::max(worst_flown, (flown - r).norm());
      moved = std::max(moved, (p - tool).norm());
    }
    EXPECT_LT(worst_q, 1e-9) << hold;
    EXPECT_LT(worst_tool, 1e-6) << hold;
    EXPECT_GT(moved, 0.05) << hold;  // the arm really moved
    // The servos trail the command by a few milliseconds: measured 8.4 and 8.9 mm at these
    // speeds (docs/scenarios.md); the path is the same, reached a little later.
    EXPECT_LT(worst_flown, 0.015) << hold;
  }
  // After braking the commanded velocity is zero and stays there.
  std::vector<double> late;
  task.rollout(1.0, 0.04, {2.0, 3.0}, &late);
  for (int j = 0; j < task.joints(); ++j)
    EXPECT_EQ(late[size_t(j)], late[size_t(task.joints() + j)]);
}

TEST(IsoRule, OccludingTheWholeBodyNeverRaisesTheMargin) {
  const std::string dir = test::scratch_dir("safety_iso_clip");
  const Scenario s = load("iso",
                          test::crossing_yaml(test::standing_clip(dir, 4), "safety:\n  rule: iso\n",
                                              "zero-velocity", 3000),
                          {"human.position=[1.5, 0, 0]"});
  Bench b(s);
  b.st.task->plan(TaskTarget{});
  const Clip& clip = b.st.clip;
  const PoseSequence here = standing_future(clip, [&](int) { return clip.root_translation[0]; });
  auto margin = [&](double age, bool visible) {
    HumanBelief belief = belief_from(clip.skeleton, here, 1.0 - age);
    if (!visible) std::fill(belief.visible.begin(), belief.visible.end(), 0);
    bound_occluded_joints(clip.skeleton, 1.0, s.safety.human_speed, &belief);
    SafetyQuery q;
    q.t = 1.0;
    q.belief = &belief;
    SafetyLayer layer(s.safety, b.st.scene->model(), clip.skeleton, b.st.scene->robot().geoms, {},
                      b.st.intrusion_m);
    return layer.iso_rule(q, *b.st.task, b.data.get()).margin;
  };
  const double seen = margin(0.08, true);
  EXPECT_GT(seen, 0);  // 3 m away: the ISO rule lets the base start
  double last = seen;
  for (double age : {0.08, 0.2, 0.5, 1.0}) {
    const double hidden = margin(age, false);
    EXPECT_LE(hidden, seen + 1e-12) << age;
    EXPECT_LE(hidden, last + 1e-12) << age;  // the longer unseen, the smaller
    last = hidden;
  }
  // One second unseen: 1.6 m of reach used up.
  EXPECT_NEAR(seen - margin(1.0, false), 1.6 * (1.0 - 0.08), 1e-9);
}

TEST(HumanBelief, AnOccludedJointIsBoundedByAVisibleRelative) {
  const Clip clip = sim::import_clip(test::walk_clip());
  const Skeleton& skel = clip.skeleton;
  const PoseSequence pose = standing_future(clip, [&](int) { return clip.root_translation[0]; });
  HumanBelief b = belief_from(skel, pose, 1.0);
  const int hand = skel.index_of("Hand_R"), elbow = skel.index_of("LowerArm_R");
  ASSERT_GE(hand, 0);
  ASSERT_EQ(skel.parents[size_t(hand)], elbow);
  const Vec3d elbow_at = b.position[size_t(elbow)];
  // Last seen 2 s ago: 3.2 m of reach, far more than the forearm.
  b.visible[size_t(hand)] = 0;
  b.seen_s[size_t(hand)] = -1.0;
  bound_occluded_joints(skel, 1.0, 1.6, &b);
  EXPECT_EQ(b.position[size_t(hand)], elbow_at);
  EXPECT_NEAR(b.extra_m[size_t(hand)], skel.offsets[size_t(hand)].norm(), 1e-12);
  EXPECT_DOUBLE_EQ(b.seen_s[size_t(hand)], 1.0);
  // Seen 40 ms ago: its own sighting (6.4 cm) is the tighter bound and stays.
  HumanBelief c = belief_from(skel, pose, 1.0);
  c.visible[size_t(hand)] = 0;
  c.seen_s[size_t(hand)] = 0.96;
  const Vec3d own = c.position[size_t(hand)];
  bound_occluded_joints(skel, 1.0, 1.6, &c);
  EXPECT_EQ(c.position[size_t(hand)], own);
  EXPECT_EQ(c.extra_m[size_t(hand)], 0.0);
}

// trace.csv column `name` of every row.
std::vector<std::string> trace_column(const std::string& path, const std::string& name) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> head;
  std::stringstream hs(line);
  for (std::string h; std::getline(hs, h, ',');) head.push_back(h);
  const size_t col = size_t(std::find(head.begin(), head.end(), name) - head.begin());
  std::vector<std::string> out;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ls(line);
    for (std::string v; std::getline(ls, v, ',');) f.push_back(v);
    out.push_back(col < f.size() ? f[col] : std::string());
  }
  return out;
}

TEST(ScenarioLatency, TheObservationAgeIsTheReactionTime) {
  for (int reaction_ms : {0, 80, 120}) {
    const std::string name = "latency_" + std::to_string(reaction_ms);
    const Scenario s =
        load(name, test::crossing_yaml(test::walk_clip(),
                                       "safety:\n  horizon_ms: 800\n  reaction_ms: " +
                                           std::to_string(reaction_ms) + "\n",
                                       "zero-velocity", 1000));
    RunOptions o;
    o.out_dir = test::scratch_dir(name) + "/run";
    run_scenario(s, o);
    const std::vector<std::string> age =
        trace_column(o.out_dir + "/trace.csv", "observation_age_ms");
    const size_t late = size_t(reaction_ms / 40);
    ASSERT_EQ(age.size(), 25u);
    for (size_t k = 0; k < age.size(); ++k)
      EXPECT_EQ(age[k], k < late ? "" : std::to_string(reaction_ms)) << reaction_ms << " " << k;
  }
  // A dropped frame holds an older observation: its age grows by the control period.
  const Scenario d =
      load("latency_dropped",
           test::crossing_yaml(test::walk_clip(),
                               "occlusion:\n  - type: dropped_frames\n    rate: 0.5\n",
                               "zero-velocity", 2000));
  RunOptions o;
  o.out_dir = test::scratch_dir("latency_dropped") + "/run";
  run_scenario(d, o);
  int older = 0;
  for (const std::string& a : trace_column(o.out_dir + "/trace.csv", "observation_age_ms"))
    if (!a.empty()) {
      EXPECT_GE(std::stod(a), 80 - 1e-9);
      older += std::stod(a) > 80 + 1e-9;
    }
  EXPECT_GT(older, 5);
}

TEST(ScenarioLatency, PaddedHistoriesFallBackToTheReachableSet) {
  const Scenario s =
      load("padded", test::crossing_yaml(test::walk_clip(), "", "zero-velocity", 3000));
  RunOptions o;
  o.out_dir = test::scratch_dir("padded") + "/run";
  run_scenario(s, o);
  const std::vector<std::string> basis = trace_column(o.out_dir + "/trace.csv", "basis");
  ASSERT_EQ(basis.size(), 75u);
  // Nothing delivered for T_r = 2 steps; the history is padded until 50 frames have arrived
  // (steps 2 .. 50); then the forecast.
  for (size_t k = 0; k < basis.size(); ++k)
    EXPECT_EQ(basis[k], k < 2 ? "nothing-seen" : k < 51 ? "reachable-set" : "forecast") << k;
}

// The committed crossing (docs/scenarios.md, "Figures of the committed examples") with the true
// future in the loop: where going on is safe the oracle goes on, and where the walker would
// reach the base's stopping point it waits or backs out instead of stopping in the corridor;
// the ISO rule, blind to where the walker goes, stops in it.
TEST(CommittedCrossing, TheOracleNeverStopsInTheWalkersPath) {
  auto run = [](const std::string& rule, const std::string& start) {
    const Scenario s =
        load_scenario(test::source_path("scenarios/examples/crossing_walk.yaml"),
                      {"forecaster.type=oracle", "safety.rule=" + rule, "robot.start=" + start});
    return run_scenario(s, RunOptions{});
  };
  auto m = [](const RunSummary& r, const char* name) { return r.metrics.value(name, -1, "body"); };
  // As committed: going on is safe.
  const RunSummary free = run("none", "[1.5, -2.6]");
  const RunSummary oracle = run("forecast", "[1.5, -2.6]");
  ASSERT_TRUE(free.success);
  ASSERT_TRUE(oracle.success);
  EXPECT_EQ(m(free, "time_below_separation_s"), 0);
  EXPECT_EQ(m(oracle, "robot_caused_contacts") + m(oracle, "human_caused_contacts"), 0);
  EXPECT_EQ(m(oracle, "time_below_separation_s"), 0);
  EXPECT_LE(oracle.task_time_s, free.task_time_s + 0.5);
  const RunSummary iso = run("iso", "[1.5, -2.6]");
  EXPECT_EQ(m(iso, "robot_caused_contacts"), 0);
  // 0.4 m further back the base without a safety layer passes within the separation distance
  // of the walker: the oracle keeps clear at the price of time, the ISO rule stops in the path
  // and the walker walks into the standing base.
  const RunSummary near_free = run("none", "[1.5, -3.0]");
  const RunSummary wait = run("forecast", "[1.5, -3.0]");
  const RunSummary iso_wait = run("iso", "[1.5, -3.0]");
  EXPECT_GT(m(near_free, "time_below_separation_s"), 0);
  EXPECT_EQ(m(wait, "robot_caused_contacts") + m(wait, "human_caused_contacts"), 0);
  EXPECT_EQ(m(wait, "time_below_separation_s"), 0);
  EXPECT_GT(wait.task_time_s, near_free.task_time_s + 1.0);
  EXPECT_EQ(m(iso_wait, "robot_caused_contacts"), 0);
  EXPECT_GT(m(iso_wait, "human_caused_contacts"), 0);
}

// Seeing less never lets either rule bring the base closer to a person standing in its path:
// random joint dropout and a sensor that never sees the person, against full visibility. The
// forecast rule leaves occluded joints to its forecaster's samples (docs/scenarios.md, "Safety
// rules"); zero velocity holds them where they were last seen, which for a person standing still
// is exact, so only the timing of decisions may differ: 1 mm of slack there, none for ISO.
TEST(ScenarioOcclusion, NeitherRuleGetsLessConservative) {
  const std::string dir = test::scratch_dir("safety_occ_clip");
  const std::string clip = test::standing_clip(dir, 8);
  for (const char* rule : {"forecast", "iso"}) {
    auto closest = [&](const std::string& occlusion, const std::string& name) {
      const Scenario s =
          load(std::string("occ_") + rule + "_" + name,
               test::crossing_yaml(clip, std::string("safety:\n  rule: ") + rule + "\n" + occlusion,
                                   "zero-velocity", 7000),
               {"human.position=[1.5, 0, 0]"});
      const RunSummary r = run_scenario(s, RunOptions{});
      EXPECT_FALSE(r.success) << rule << " " << name;
      EXPECT_EQ(r.metrics.value("contact_steps", -1, "body"), 0) << rule << " " << name;
      return r.metrics.value("min_distance_m", -1, "body");
    };
    const double seen = closest("", "clear");
    EXPECT_LT(seen, 1.5) << rule;  // the base did come near
    for (double rate : {0.25, 0.5, 0.76}) {
      const std::string occ =
          "occlusion:\n  - type: random_dropout\n    rate: " + std::to_string(rate) + "\n";
      const double slack = std::string(rule) == "iso" ? 1e-9 : 1e-3;
      EXPECT_GE(closest(occ, "dropout" + std::to_string(int(rate * 100))), seen - slack)
          << rule << " " << rate;
    }
    // A wall between the sensor and the person: nothing is ever seen, the base never moves.
    const std::string blind =
        "occlusion:\n  - type: line_of_sight\n    position: [6, 0, 1.2]\n"
        "    look_at: [1.5, 0, 1]\nobstacles:\n  - name: wall\n    position: [4, 0, 1]\n"
        "    size: [0.05, 1.5, 1]\n";
    EXPECT_GE(closest(blind, "blind"), seen) << rule;
  }
}

// Against the oracle's decision at the same step: the oracle in the forecast rule agrees with
// itself (no false or missed stop, every predicted risk 0 and never violated), no safety layer
// misses stops on a crossing by design, the ISO rule stops where the oracle would go on, and a
// forecaster that assumes the walker stands still is surprised by violations it gave no risk.
TEST(OracleShadow, FalseAndMissedStopsAndRiskCalibration) {
  auto run = [](const std::string& rule, const std::string& fc) {
    const Scenario s =
        load_scenario(test::source_path("scenarios/examples/crossing_family.yaml"),
                      {"safety.rule=" + rule, "forecaster.type=" + fc, "human.cross_time_ms=4400"});
    return run_scenario(s, RunOptions{});
  };
  auto m = [](const RunSummary& r, const char* name, const char* group = "robot") {
    return r.metrics.value(name, -1, group);
  };
  const RunSummary oracle = run("forecast", "oracle");
  EXPECT_EQ(m(oracle, "false_stop_s"), 0);
  EXPECT_EQ(m(oracle, "missed_stop_s"), 0);
  EXPECT_EQ(m(oracle, "risk_brier"), 0);
  EXPECT_GT(m(oracle, "risk_bin_decisions", "risk<0.01"), 100);
  EXPECT_EQ(m(oracle, "risk_bin_violations", "risk<0.01"), 0);
  EXPECT_GT(m(run("none", "zero-velocity"), "missed_stop_s"), 0.5);
  EXPECT_GT(m(run("iso", "zero-velocity"), "false_stop_s"), 0.5);
  const RunSummary zero = run("forecast", "zero-velocity");
  EXPECT_GT(m(zero, "risk_bin_violations", "risk<0.01"), 0);
  EXPECT_GT(m(zero, "risk_brier"), 0.01);
}

}  // namespace
}  // namespace motron::scenarios
