// Human–robot contacts (contacts.h, docs/scenarios.md "Contacts and separation"): the
// classification and the event grouping on hand-made data, MuJoCo's velocity and normal
// conventions on two-body models, a walker that does not push a free-standing base, and the
// classes, speeds, zone contacts and separation time of closed-loop runs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <regex>
#include <sstream>

#include "motron/scenarios/scene/contacts.h"
#include "motron/scenarios/runner/runner.h"
#include "motron/scenarios/scenario/scenario_yaml.h"
#include "runner/runner_internal.h"
#include "scenario_test_util.h"

namespace motron::scenarios {
namespace {

Scenario scenario(const std::string& name, const std::string& text,
                  const std::vector<std::string>& overrides = {}) {
  const std::string dir = test::scratch_dir("contacts_" + name);
  return load_scenario(test::write_text(dir + "/s.yaml", text), overrides);
}

double metric(const RunSummary& r, const std::string& m, const std::string& g) {
  return r.metrics.value(m, -1, g);
}

// The "contacts" list of summary.json, read back field by field.
struct JsonEvent {
  double start_ms, duration_ms, speed_mps;
  std::string cls, region;
  bool zone;
};
std::vector<JsonEvent> summary_events(const std::string& dir) {
  const std::string js = test::read_file(dir + "/summary.json");
  const size_t at = js.find("\"contacts\": [");
  EXPECT_NE(at, std::string::npos) << js;
  std::vector<JsonEvent> out;
  if (at == std::string::npos) return out;
  const std::regex ev(
      "\\{\"start_ms\": ([-0-9.e+]+), \"duration_ms\": ([-0-9.e+]+), \"class\": \"([a-z-]+)\", "
      "\"region\": \"([^\"]*)\", \"zone\": (true|false), \"speed_mps\": ([-0-9.e+]+)");
  const std::string tail = js.substr(at);
  for (std::sregex_iterator it(tail.begin(), tail.end(), ev), end; it != end; ++it) {
    const std::smatch& mt = *it;
    out.push_back(
        {std::stod(mt[1]), std::stod(mt[2]), std::stod(mt[6]), mt[3], mt[4], mt[5] == "true"});
  }
  return out;
}

// ---------------------------------------------------------------- pure classification, grouping

TEST(ContactClass, RobotCausedOnlyAboveTheThreshold) {
  EXPECT_EQ(classify_contact(0.5, 0.1), ContactClass::kRobotCaused);
  EXPECT_EQ(classify_contact(0.1001, 0.1), ContactClass::kRobotCaused);
  EXPECT_EQ(classify_contact(0.1, 0.1), ContactClass::kHumanCaused);   // strict
  EXPECT_EQ(classify_contact(0.0, 0.1), ContactClass::kHumanCaused);   // standing robot
  EXPECT_EQ(classify_contact(-1.0, 0.1), ContactClass::kHumanCaused);  // moving away
  EXPECT_EQ(classify_contact(0.01, 0.0), ContactClass::kRobotCaused);
  EXPECT_STREQ(contact_class_name(ContactClass::kRobotCaused), "robot-caused");
  EXPECT_STREQ(contact_class_name(ContactClass::kHumanCaused), "human-caused");
}

TEST(ContactEvents, ConsecutiveStepsOfOneBodyAreOneEvent) {
  ContactEvents ev(0.1);
  const double dt = 0.04;
  auto s = [](const char* region, double speed, double dist, bool zone = false) {
    ContactSample c;
    c.region = region;
    c.approach_speed = speed;
    c.dist = dist;
    c.zone = zone;
    return c;
  };
  ev.step(0.00, dt, {});
  // Steps 1..3: the shin, touched by two robot geoms at step 2; the robot speeds up to 0.3 m/s
  // at step 2 only, so the event is robot-caused with that peak.
  ev.step(0.04, dt, {s("RightLeg", 0.0, -0.01)});
  ev.step(
      0.08, dt,
      {s("RightLeg", 0.05, -0.02), s("RightHand", 0.02, -0.005, true), s("RightLeg", 0.3, -0.04)});
  ev.step(0.12, dt, {s("RightLeg", -0.2, -0.03)});
  ev.step(0.16, dt, {s("RightHand", 0.02, -0.001, true)});  // the hand again: a second event
  ev.step(0.20, dt, {});
  const std::vector<ContactEvent>& e = ev.events();
  ASSERT_EQ(e.size(), 3u);
  EXPECT_EQ(e[0].region, "RightLeg");
  EXPECT_NEAR(e[0].start_s, 0.04, 1e-12);
  EXPECT_NEAR(e[0].duration_s, 0.12, 1e-12);
  EXPECT_DOUBLE_EQ(e[0].speed_mps, 0.3);
  EXPECT_DOUBLE_EQ(e[0].depth_m, 0.04);
  EXPECT_EQ(e[0].cls, ContactClass::kRobotCaused);
  EXPECT_FALSE(e[0].zone);
  EXPECT_EQ(e[1].region, "RightHand");
  EXPECT_TRUE(e[1].zone);
  EXPECT_NEAR(e[1].start_s, 0.08, 1e-12);
  EXPECT_NEAR(e[1].duration_s, 0.04, 1e-12);
  EXPECT_EQ(e[1].cls, ContactClass::kHumanCaused);
  EXPECT_EQ(e[2].region, "RightHand");
  EXPECT_NEAR(e[2].start_s, 0.16, 1e-12);
}

TEST(ContactEvents, AnEventStillOpenAtTheEndIsListed) {
  ContactEvents ev(0.1);
  ContactSample c;
  c.region = "Hips";
  c.approach_speed = -0.4;  // the robot backs away while the person walks into it
  c.dist = -0.02;
  for (int k = 0; k < 5; ++k) ev.step(k * 0.04, 0.04, {c});
  ASSERT_EQ(ev.events().size(), 1u);
  EXPECT_NEAR(ev.events()[0].duration_s, 0.2, 1e-12);
  EXPECT_DOUBLE_EQ(ev.events()[0].speed_mps, -0.4);
  EXPECT_EQ(ev.events()[0].cls, ContactClass::kHumanCaused);
}

// ---------------------------------------------------------------- MuJoCo's conventions

// The first penetrating contact between the two named geoms after mj_forward.
const mjContact* find_contact(const mjModel* m, const mjData* d, const char* a, const char* b) {
  const int ga = mj_name2id(m, mjOBJ_GEOM, a), gb = mj_name2id(m, mjOBJ_GEOM, b);
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    if ((c.geom1 == ga && c.geom2 == gb) || (c.geom1 == gb && c.geom2 == ga)) return &c;
  }
  return nullptr;
}

TEST(ContactApproachSpeed, TranslationTowardsTheHumanIsPositiveWhicheverGeomComesFirst) {
  // The robot is once a sphere against a box (MuJoCo orders the pair sphere first) and once a
  // box against a sphere, so both signs of the geom1 -> geom2 normal are exercised.
  for (const bool robot_sphere : {true, false}) {
    const std::string robot_geom =
        robot_sphere ? "type=\"sphere\" size=\"0.1\"" : "type=\"box\" size=\"0.1 0.1 0.1\"";
    const std::string human_geom =
        robot_sphere ? "type=\"box\" size=\"0.1 0.1 0.1\"" : "type=\"sphere\" size=\"0.1\"";
    const std::string xml =
        "<mujoco><worldbody>"
        "<body name=\"robot\"><joint name=\"x\" type=\"slide\" axis=\"1 0 0\"/>"
        "<geom name=\"r\" " +
        robot_geom +
        "/></body>"
        "<body name=\"human\" pos=\"0.18 0 0\"><geom name=\"h\" " +
        human_geom +
        "/></body>"
        "</worldbody></mujoco>";
    sim::ModelPtr m = sim::load_model_string(xml);
    sim::DataPtr d(mj_makeData(m.get()));
    d->qvel[0] = 0.7;  // towards the human (+x)
    mj_forward(m.get(), d.get());
    const mjContact* c = find_contact(m.get(), d.get(), "r", "h");
    ASSERT_NE(c, nullptr);
    ASSERT_LT(c->dist, 0);
    const int rg = mj_name2id(m.get(), mjOBJ_GEOM, "r");
    EXPECT_EQ(c->geom1 == rg, robot_sphere) << "the pair order this test relies on changed";
    EXPECT_NEAR(ContactLog::approach_speed(m.get(), d.get(), *c, rg), 0.7, 1e-9) << robot_sphere;
    d->qvel[0] = -0.25;  // away from the human
    mj_forward(m.get(), d.get());
    c = find_contact(m.get(), d.get(), "r", "h");
    ASSERT_NE(c, nullptr);
    EXPECT_NEAR(ContactLog::approach_speed(m.get(), d.get(), *c, rg), -0.25, 1e-9);
  }
}

TEST(ContactApproachSpeed, RotationCountsAtTheContactPointNotAtTheGeomCentre) {
  // A bar 1 m long turning about its centre (on the z axis): its centre does not move, but
  // where the person stands, 0.4 m out along the bar, the surface sweeps towards them at
  // |omega| x 0.4 m.
  const std::string xml =
      "<mujoco><worldbody>"
      "<body name=\"robot\"><joint name=\"yaw\" type=\"hinge\" axis=\"0 0 1\"/>"
      "<geom name=\"r\" type=\"box\" size=\"0.05 0.5 0.05\"/></body>"
      "<body name=\"human\" pos=\"0.13 0.4 0\"><geom name=\"h\" type=\"sphere\" size=\"0.1\"/>"
      "</body></worldbody></mujoco>";
  sim::ModelPtr m = sim::load_model_string(xml);
  sim::DataPtr d(mj_makeData(m.get()));
  d->qvel[0] = -1.5;  // clockwise seen from above: the +y end of the bar moves towards +x
  mj_forward(m.get(), d.get());
  const mjContact* c = find_contact(m.get(), d.get(), "r", "h");
  ASSERT_NE(c, nullptr);
  const int rg = mj_name2id(m.get(), mjOBJ_GEOM, "r");
  EXPECT_NEAR(c->pos[1], 0.4, 1e-9);
  EXPECT_NEAR(ContactLog::approach_speed(m.get(), d.get(), *c, rg), 1.5 * 0.4, 1e-9);
}

// ---------------------------------------------------------------- in the scene

// The walk clip's person walks along +x through (1.5, 0) at about 4 s, where the base stands
// with actuation off (nothing holds it: any contact force would move it). Returns the largest
// planar displacement of the base, and fills the log.
struct WalkThrough {
  double max_shift_m = 0;
  double max_speed = 0;  // m/s, planar
  long contact_steps = 0;
  std::vector<ContactEvent> events;
};
WalkThrough walk_into_free_base(bool contacts_active) {
  const Scenario s =
      scenario("walk_through", test::crossing_yaml(test::walk_clip(), "", "none", 7000),
               {"robot.start=[1.5, 0]", "robot.goal=[1.5, 3]", "safety.rule=none"});
  runner::Setup st(s);
  const mjModel* m0 = st.scene->model();
  sim::ModelPtr mcopy(mj_copyModel(nullptr, m0));
  mjModel* m = mcopy.get();
  m->opt.disableflags |= mjDSBL_ACTUATION;
  // The control experiment: the human geoms' former contact attributes (priority 1, the
  // softest impedance, gap = margin), under which a penetration is an active, soft contact.
  if (contacts_active)
    for (int g = 0; g < m->ngeom; ++g)
      if (st.scene->is_human_body(m->geom_bodyid[g])) {
        m->geom_gap[g] = m->geom_margin[g];
        m->geom_priority[g] = 1;
        const double soft[mjNIMP] = {0.0001, 0.0001, 0.001, 0.5, 2};
        std::copy(soft, soft + mjNIMP, m->geom_solimp + mjNIMP * g);
      }
  sim::DataPtr data(mj_makeData(m));
  mjData* d = data.get();
  st.task->reset(d);
  std::vector<Quatd> local(size_t(st.clip.num_joints()));
  Vec3d root;
  const RobotBinding& rb = st.scene->robot();
  const double x0 = d->qpos[rb.qpos[0]], y0 = d->qpos[rb.qpos[1]];
  EXPECT_NEAR(x0, 1.5, 1e-9);
  EXPECT_NEAR(y0, 0.0, 1e-9);
  ContactLog log(*st.scene, st.exempt, s.safety);
  WalkThrough out;
  const double dt = 1.0 / s.control_rate;
  const int substeps = int(std::lround(dt / s.timestep));
  for (int k = 0; k < int(std::lround(s.duration_s * s.control_rate)); ++k) {
    const double t = k * dt;
    runner::place_human(st, t, d, &local, &root);
    mj_forward(m, d);
    out.contact_steps += log.observe(d, t, dt).contact_body;
    out.max_shift_m =
        std::max(out.max_shift_m, std::hypot(d->qpos[rb.qpos[0]] - x0, d->qpos[rb.qpos[1]] - y0));
    out.max_speed = std::max(out.max_speed, std::hypot(d->qvel[rb.dof[0]], d->qvel[rb.dof[1]]));
    for (int sub = 0; sub < substeps; ++sub) {
      runner::place_human(st, t + sub * s.timestep, d, &local, &root);
      mj_step(m, d);
    }
  }
  out.events = log.events();
  return out;
}

TEST(ContactsInScene, AWalkerPassesThroughAFreeStandingBaseWithoutPushingIt) {
  const WalkThrough w = walk_into_free_base(false);
  std::printf(
      "walk through a free-standing base: %ld contact steps, %zu events, base moved %.3g m\n",
      w.contact_steps, w.events.size(), w.max_shift_m);
  EXPECT_GE(w.contact_steps, 10);  // the walk really goes through the base (0.5 m at ~1.2 m/s)
  EXPECT_LT(w.max_shift_m, 1e-6);
  EXPECT_LT(w.max_speed, 1e-6);
  ASSERT_FALSE(w.events.empty());
  for (const ContactEvent& e : w.events) {
    EXPECT_EQ(e.cls, ContactClass::kHumanCaused) << e.region;
    EXPECT_NEAR(e.speed_mps, 0.0, 1e-9) << e.region;  // a base at rest
    EXPECT_FALSE(e.zone);
    EXPECT_GT(e.start_s, 3.0);
    EXPECT_LT(e.start_s, 5.5);
  }
  // The measurement can tell: under the former attributes the walk shoves the base.
  const WalkThrough active = walk_into_free_base(true);
  std::printf("the same under the former attributes: base shoved to %.3g m/s, moved %.3g m\n",
              active.max_speed, active.max_shift_m);
  EXPECT_GT(active.max_shift_m, 0.01);
  EXPECT_GT(active.max_speed, 0.05);
}

TEST(ContactsInScene, AWalkerIntoACreepingBaseIsHumanCaused) {
  // The base creeps at the slowest cruise speed (0.01 m/s, along +y) while the person walks
  // through it along +x.
  const std::string dir = test::scratch_dir("contacts_creep_out");
  const Scenario s =
      scenario("creep", test::crossing_yaml(test::walk_clip(), "", "zero-velocity", 6000),
               {"robot.start=[1.5, 0]", "robot.goal=[1.5, 3]", "robot.cruise_speed=0.01",
                "safety.rule=none"});
  RunOptions o;
  o.out_dir = dir;
  const RunSummary r = run_scenario(s, o);
  EXPECT_EQ(metric(r, "robot_caused_contacts", "body"), 0);
  EXPECT_GE(metric(r, "human_caused_contacts", "body"), 1);
  EXPECT_EQ(metric(r, "robot_caused_contact_speed_max", "body"), 0);
  EXPECT_EQ(metric(r, "zone_contacts", "zone"), 0);  // a crossing has no zone
  EXPECT_GE(metric(r, "contact_events", "body"), 1);
  const std::vector<JsonEvent> ev = summary_events(dir);
  ASSERT_EQ(double(ev.size()), metric(r, "human_caused_contacts", "body") +
                                   metric(r, "robot_caused_contacts", "body"));
  for (const JsonEvent& e : ev) {
    EXPECT_EQ(e.cls, "human-caused") << e.region;
    EXPECT_LE(e.speed_mps, 0.0101) << e.region;  // at most the creep
    EXPECT_GT(e.duration_ms, 0);
    EXPECT_FALSE(e.zone);
  }
}

TEST(ContactsInScene, ABaseDrivenIntoAStandingPersonIsRobotCausedAtItsSpeed) {
  const std::string dir = test::scratch_dir("contacts_drive_out");
  const std::string clip = test::standing_clip(dir, 8);
  for (const double speed : {0.5, 1.2}) {
    // Without a safety layer the base drives from (1.5, -3) through the person at (1.5, 0).
    const Scenario s =
        scenario("drive", test::crossing_yaml(clip, "", "zero-velocity", 6500),
                 {"human.position=[1.5, 0, 0]", "robot.cruise_speed=" + std::to_string(speed),
                  "safety.rule=none"});
    RunOptions o;
    o.out_dir = dir + "/run";
    const RunSummary r = run_scenario(s, o);
    // Its front face meets both shins head on: there the approach speed is the base's speed.
    EXPECT_GE(metric(r, "robot_caused_contacts", "body"), 2) << speed;
    EXPECT_NEAR(metric(r, "robot_caused_contact_speed_max", "body"), speed, 0.02 * speed);
    const std::vector<JsonEvent> ev = summary_events(dir + "/run");
    int shins = 0;
    for (const JsonEvent& e : ev) {
      // The first contact comes about (3 m - half the base - the shins' reach) / speed in.
      EXPECT_GT(e.start_ms, 1000 * 2.2 / speed) << e.region;
      EXPECT_LT(e.start_ms, 1000 * 3.0 / speed + 500) << e.region;
      if (e.region.rfind("LowerLeg", 0) == 0) {
        ++shins;
        EXPECT_EQ(e.cls, "robot-caused") << e.region;
        EXPECT_NEAR(e.speed_mps, speed, 0.02 * speed) << e.region;
      } else if (e.cls == "human-caused") {
        // The known blind spot (docs/scenarios.md): a foot first seen already under the
        // chassis's bottom plate (3 cm above the floor) has a vertical normal, along which the
        // base does not move.
        EXPECT_TRUE(e.region.rfind("Foot", 0) == 0 || e.region.rfind("Toes", 0) == 0) << e.region;
        EXPECT_NEAR(e.speed_mps, 0, 1e-6) << e.region;
      }
    }
    EXPECT_EQ(shins, 2) << speed;
    // The separation time is the trace's steps closer than separation_m, control period each.
    std::istringstream trace(test::read_file(dir + "/run/trace.csv"));
    auto fields = [](const std::string& line) {
      std::vector<std::string> f;
      std::stringstream ls(line);
      for (std::string x; std::getline(ls, x, ',');) f.push_back(x);
      return f;
    };
    std::string line;
    std::getline(trace, line);
    const std::vector<std::string> header = fields(line);
    const size_t col =
        size_t(std::find(header.begin(), header.end(), "distance_m") - header.begin());
    ASSERT_LT(col, header.size()) << line;
    double below = 0;
    while (std::getline(trace, line)) {
      const std::vector<std::string> f = fields(line);
      ASSERT_LT(col, f.size()) << line;
      if (std::stod(f[col]) < s.safety.separation_m) below += 1.0 / s.control_rate;
    }
    EXPECT_GT(below, 0.3 / speed);  // at least the 0.6 m of base plus the legs pass by
    EXPECT_NEAR(metric(r, "time_below_separation_s", "body"), below, 1e-9) << speed;
  }
}

TEST(ContactsInScene, HandoverZoneContactsAreRecordedWithTheirSpeed) {
  // A person standing with their left side to the arm, no safety layer and a hold the tool
  // cannot complete: the tool drives into the left hand, which is the collaborative zone.
  const std::string dir = test::scratch_dir("contacts_zone_out");
  const std::string text =
      "name: zone\nseed: 1\nduration_ms: 4000\nhuman:\n  clip: " + test::standing_clip(dir, 6) +
      "\n  position: [0, 0, 0]\n  yaw_deg: 90\nrobot:\n  task: handover\n"
      "  base_position: [0.0, 0.75, 0.0]\n  base_yaw_deg: -90\n  hand: left_hand\n"
      "  tolerance_m: 0.001\n  hold_ms: 1000000\n  gain: 20\nforecaster:\n  type: oracle\n"
      "safety:\n  rule: none\n";
  const Scenario s = scenario("zone", text);
  RunOptions o;
  o.out_dir = dir + "/run";
  const RunSummary r = run_scenario(s, o);
  std::printf(
      "handover without safety: %g zone contacts (max %.3g m/s), %g robot-caused, %g "
      "human-caused body contacts\n",
      metric(r, "zone_contacts", "zone"), metric(r, "zone_contact_speed_max", "zone"),
      metric(r, "robot_caused_contacts", "body"), metric(r, "human_caused_contacts", "body"));
  EXPECT_GE(metric(r, "zone_contacts", "zone"), 1);
  const std::vector<JsonEvent> ev = summary_events(dir + "/run");
  double zone_peak = 0;
  int zone_events = 0;
  for (const JsonEvent& e : ev) {
    if (!e.zone) continue;
    ++zone_events;
    zone_peak = std::max(zone_peak, e.speed_mps);
    EXPECT_GT(e.duration_ms, 0);
    EXPECT_EQ(e.cls, e.speed_mps > s.safety.robot_caused_speed ? "robot-caused" : "human-caused");
    EXPECT_NE(e.region.find("_L"), std::string::npos) << e.region;  // the left hand's side
    // The resolved-rate tool, clipped to max_tool_speed, slowing as it closes in.
    EXPECT_LE(e.speed_mps, s.robot.max_tool_speed + 0.05) << e.region;
  }
  EXPECT_EQ(zone_events, metric(r, "zone_contacts", "zone"));
  EXPECT_NEAR(metric(r, "zone_contact_speed_max", "zone"), zone_peak, 1e-6);
  EXPECT_GT(zone_peak, 0.1);  // the tool drives into the hand: robot-caused
  // Zone contacts stay out of the body figures.
  EXPECT_EQ(metric(r, "robot_caused_contacts", "body") + metric(r, "human_caused_contacts", "body"),
            double(ev.size() - size_t(zone_events)));
}

}  // namespace
}  // namespace motron::scenarios
