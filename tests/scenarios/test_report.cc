// The study report's words and plot splitting (report_internal.h), and the scenario video's
// drawing (run_render.h): contact markers where MuJoCo puts the contact, by class, and the
// interaction camera on a run's scene.
#include <gtest/gtest.h>

#include <cmath>

#include "motron/scenarios/runner/run_render.h"
#include "motron/scenarios/scenario/scenario_yaml.h"
#include "report/report_internal.h"
#include "runner/runner_internal.h"
#include "scenario_test_util.h"

namespace motron::scenarios {
namespace {

using report::PlotSpec;
using report::Series;

// One series per forecaster and level, with a point so that it counts.
PlotSpec plot_of(const std::vector<std::string>& forecasters,
                 const std::vector<std::string>& levels) {
  PlotSpec p;
  p.name = "mae";
  p.title = "Forecast error";
  for (const std::string& l : levels)
    for (const std::string& f : forecasters) {
      Series s;
      s.label = f;
      s.facet = l;
      s.points.push_back({80, "80", {1, 1.0, 1.0, 1.0}});
      p.series.push_back(s);
    }
  return p;
}

TEST(ReportWords, IdsBecomeWordsWithUnits) {
  using namespace report;
  EXPECT_EQ(forecaster_words("none"), "worst-case reachable set");
  EXPECT_EQ(forecaster_words("zero-velocity"), "zero velocity");
  EXPECT_EQ(forecaster_words("motron (last seen)"), "Motron (occluded joints: last seen)");
  EXPECT_EQ(rule_words("iso"), "ISO 13855 rule");
  EXPECT_EQ(rule_words("none"), "no safety layer");
  EXPECT_EQ(cell_words("zero-velocity", "forecast"), "zero velocity");
  EXPECT_EQ(cell_words("zero-velocity", "iso"), "ISO 13855 rule");
  EXPECT_EQ(field_words("occlusion.0.rate", "random_dropout"), "joint dropout rate (%)");
  EXPECT_EQ(field_words("safety.separation_m"), "separation distance (m)");
  EXPECT_EQ(field_words("robot.unknown_field"), "robot.unknown_field");
  EXPECT_EQ(level_words("occlusion.0.rate", "random_dropout", "0.3"), "30 % joint dropout");
  EXPECT_EQ(level_words("occlusion.0.rate", "random_dropout", "0.0"), "no occlusion");
  EXPECT_EQ(level_words("safety.separation_m", "", "0.3"), "separation distance 0.3");
  EXPECT_EQ(level_words("", "", "-"), "");
  EXPECT_EQ(percent_text("0.125"), "12.5");
  EXPECT_EQ(metric_words("min_distance_m"), "minimum human-robot distance (m)");
  EXPECT_EQ(metric_words("mae_l2"), "Euler-angle error, mean L2 over joints (rad)");
  EXPECT_EQ(report::slug("30 % joint dropout"), "30_joint_dropout");
}

// Six forecasters at two levels: one plot per level, six series each, titled by the level, the
// legend the forecaster alone, each forecaster in the same colour in both.
TEST(ReportSplit, TwelveSeriesBecomeOnePlotPerLevel) {
  const PlotSpec p = plot_of({"Motron", "Motron (last seen)", "zero velocity", "constant velocity",
                              "worst-case reachable set", "oracle"},
                             {"no occlusion", "30 % joint dropout"});
  const std::vector<PlotSpec> out = report::split_plot(p);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].title, "Forecast error, no occlusion");
  EXPECT_EQ(out[1].title, "Forecast error, 30 % joint dropout");
  EXPECT_EQ(out[0].name, "mae_no_occlusion");
  EXPECT_EQ(out[1].name, "mae_30_joint_dropout");
  for (const PlotSpec& q : out) {
    ASSERT_EQ(q.series.size(), 6u);
    EXPECT_EQ(q.series[2].label, "zero velocity");
    EXPECT_EQ(q.series[2].colour, 2);
  }
}

// Few series: one plot, the legend naming the level.
TEST(ReportSplit, FewSeriesStayInOnePlotWithTheLevelInTheLegend) {
  const std::vector<PlotSpec> out =
      report::split_plot(plot_of({"Motron", "oracle"}, {"no occlusion", "30 % joint dropout"}));
  ASSERT_EQ(out.size(), 1u);
  ASSERT_EQ(out[0].series.size(), 4u);
  EXPECT_EQ(out[0].series[3].label, "oracle, 30 % joint dropout");
  EXPECT_EQ(out[0].title, "Forecast error");
}

// Eight cells at two levels: per level two parts of four, the same cells in the same part at
// both levels.
TEST(ReportSplit, MoreThanSixPerLevelAreCutConsistently) {
  const std::vector<std::string> cells = {"a", "b", "c", "d", "e", "f", "g", "h"};
  const std::vector<PlotSpec> out = report::split_plot(plot_of(cells, {"L0", "L1"}));
  ASSERT_EQ(out.size(), 4u);
  for (const PlotSpec& q : out) EXPECT_LE(q.series.size(), report::kMaxSeries);
  EXPECT_EQ(out[0].title, "Forecast error, L0 (part 1 of 2)");
  EXPECT_EQ(out[3].name, "mae_l1_part2");
  for (size_t k : {0u, 2u}) {
    ASSERT_EQ(out[k].series.size(), 4u);
    EXPECT_EQ(out[k].series[0].label, "a");
    EXPECT_EQ(out[k + 1].series[0].label, "e");
    EXPECT_EQ(out[k + 1].series[0].colour, 4);
  }
  // No facet at all: just the parts.
  const std::vector<PlotSpec> flat = report::split_plot(plot_of(cells, {""}));
  ASSERT_EQ(flat.size(), 2u);
  EXPECT_EQ(flat[1].series.size(), 4u);
}

// ---------------------------------------------------------------- the run's video

struct Pushed {
  Scenario s;
  std::unique_ptr<runner::Setup> st;
  sim::DataPtr d;
};

// A person standing at (1.5, 0) and the crossing base placed into the shins, moving towards
// them at `speed` (m/s, along +y) or standing.
Pushed base_in_the_shins(double speed) {
  const std::string dir = test::scratch_dir("report_render");
  const std::string clip = test::standing_clip(dir, 3);
  Pushed p;
  p.s = load_scenario(test::write_text(dir + "/s.yaml", test::crossing_yaml(clip, "")),
                      {"human.position=[1.5, 0, 0]", "safety.rule=none"});
  p.st = std::make_unique<runner::Setup>(p.s);
  const mjModel* m = p.st->scene->model();
  p.d.reset(mj_makeData(m));
  mjData* d = p.d.get();
  p.st->task->reset(d);
  std::vector<Quatd> local(size_t(p.st->clip.num_joints()));
  Vec3d root;
  runner::place_human(*p.st, 0, d, &local, &root);
  const RobotBinding& rb = p.st->scene->robot();
  // The base's slides are world x and y: its centre 0.25 m short of the person's root, so its
  // front half is in the legs.
  d->qpos[rb.qpos[0]] = root.x();
  d->qpos[rb.qpos[1]] = root.y() - 0.25;
  d->qvel[rb.dof[1]] = speed;
  mj_forward(m, d);
  return p;
}

TEST(RunVideo, ContactsAreFoundAndClassedAsTheContactLogDoes) {
  Pushed moving = base_in_the_shins(0.8);
  const std::vector<ActiveContact> a =
      active_contacts(*moving.st->scene, moving.d.get(), moving.s.safety.robot_caused_speed);
  // The front face meets the legs head on: robot-caused there (a foot under the chassis has a
  // vertical normal, along which the base does not move: human-caused, as in the contact log).
  int robot_caused = 0;
  for (const ActiveContact& c : a) {
    EXPECT_NEAR(c.position.x(), 1.5, 0.4);
    if (c.cls != ContactClass::kRobotCaused) continue;
    ++robot_caused;
    EXPECT_EQ(contact_marker(c).rgba[0], 0.95f);
    EXPECT_EQ(contact_marker(c).rgba[1], 0.0f);
  }
  EXPECT_GT(robot_caused, 0);
  Pushed standing = base_in_the_shins(0.0);
  const std::vector<ActiveContact> b =
      active_contacts(*standing.st->scene, standing.d.get(), standing.s.safety.robot_caused_speed);
  ASSERT_FALSE(b.empty());
  for (const ActiveContact& c : b) EXPECT_EQ(c.cls, ContactClass::kHumanCaused);
  EXPECT_GT(contact_marker(b[0]).rgba[1], 0.5f);  // amber, not red
}

// The whole path: a RunRenderer frame with the interaction camera shows the robot-caused
// contact as red pixels at the contact point's projection, and frames the person and the base.
TEST(RunVideo, RobotCausedContactIsRedInTheFrameAndBothAreInView) {
  MOTRON_REQUIRE(std::system("ffmpeg -version > /dev/null 2>&1") == 0, "ffmpeg");
  Pushed p = base_in_the_shins(0.8);
  p.s.render.camera = "interaction";
  const Scene& scene = *p.st->scene;
  const render::CameraSpec cam = run_camera(p.s.render, scene);
  ASSERT_EQ(cam.kind, render::CameraSpec::Kind::kInteraction);
  ASSERT_EQ(cam.frame_bodies, std::vector<int>{scene.robot().root_body});
  const std::string dir = test::scratch_dir("report_render_video");
  RunRenderer r(p.s, scene, p.st->clip.skeleton, dir, 25, "test");
  Observation obs;
  obs.visible.assign(size_t(p.st->clip.num_joints()), 1);
  r.frame(0, 0, p.d.get(), nullptr, 0, obs, "");
  const render::Image& img = r.last_image();
  render::write_png(dir + "/frame.png", img);
  const std::vector<ActiveContact> a =
      active_contacts(scene, p.d.get(), p.s.safety.robot_caused_speed);
  ASSERT_FALSE(a.empty());
  // Some robot-caused contact's marker shows red at its centre (others may be behind the base).
  int red = 0;
  for (const ActiveContact& c : a) {
    if (c.cls != ContactClass::kRobotCaused) continue;
    double x = 0, y = 0;
    ASSERT_TRUE(r.renderer().project(c.position, &x, &y));
    ASSERT_GE(x, 0);
    ASSERT_LT(x, img.width);
    ASSERT_GE(y, 0);
    ASSERT_LT(y, img.height);
    const uint8_t* px = img.pixel(int(x), int(y));
    red += px[0] > 170 && px[1] < 70 && px[2] < 70;
  }
  EXPECT_GT(red, 0) << dir << "/frame.png";
  const render::InteractionView& v = r.renderer().last_interaction_view();
  EXPECT_NEAR(v.lookat.x(), 1.5, 0.3);
  EXPECT_GE(v.distance, 2.5);
  EXPECT_LT(v.distance, p.s.render.distance);  // closer than the fixed default
  r.close();
}

}  // namespace
}  // namespace motron::scenarios
