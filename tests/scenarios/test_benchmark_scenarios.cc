// The benchmark's scenario pieces (issue 16): crossing by design (human.cross_point /
// cross_time_ms), the held-out check of a scenario's clip against the checkpoint's training
// lists, and every committed example and study run passing the scenario check.
#include <gtest/gtest.h>

#include <filesystem>
#include <set>
#include <sstream>

#include "motron/error.h"
#include "motron/scenarios/runner/held_out.h"
#include "motron/scenarios/report/report.h"
#include "motron/scenarios/runner/runner.h"
#include "motron/scenarios/scenario/scenario_yaml.h"
#include "motron/scenarios/study/study.h"
#include "runner/runner_internal.h"
#include "scenario_test_util.h"

namespace motron::scenarios {
namespace {

namespace fs = std::filesystem;

TEST(CrossingByDesign, TheRootPassesTheCrossingPointAtTheCrossingTime) {
  const std::string base = test::source_path("scenarios/examples/crossing_family.yaml");
  for (const char* t : {"2200", "3400"}) {
    const Scenario s = load_scenario(
        base, {std::string("human.cross_time_ms=") + t, "forecaster.type=zero-velocity"});
    runner::Setup st(s);
    std::vector<Quatd> local(size_t(st.clip.num_joints()));
    Vec3d root;
    st.truth->pose(s.human.cross_time_s, local.data(), &root);
    EXPECT_NEAR(root.x(), 1.5, 1e-9) << t;
    EXPECT_NEAR(root.y(), 0.0, 1e-9) << t;
    // The walker is elsewhere before and after: really walking through the point.
    st.truth->pose(s.human.cross_time_s - 1.0, local.data(), &root);
    EXPECT_GT(std::hypot(root.x() - 1.5, root.y()), 0.8) << t;
  }
}

TEST(CrossingByDesign, ACrossingAfterTheClipEndsIsRefused) {
  const std::string base = test::source_path("scenarios/examples/crossing_family.yaml");
  try {
    runner::Setup st(load_scenario(base, {"human.cross_time_ms=20000"}));
    ADD_FAILURE() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("human.cross_time_ms"), std::string::npos) << e.what();
  }
  // Before a clip that starts late (a negative offset) is refused the same way.
  try {
    runner::Setup st(
        load_scenario(base, {"human.cross_time_ms=500", "human.time_offset_ms=-1000"}));
    ADD_FAILURE() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("the crossing must fall inside"), std::string::npos)
        << e.what();
  }
  // cross_point without cross_time_ms names the missing partner.
  const std::string dir = test::scratch_dir("cross_partner");
  const std::string text = test::crossing_yaml(test::walk_clip(), "");
  std::string bad = text;
  bad.replace(bad.find("  yaw_deg: 90\n"), 13, "  yaw_deg: 90\n  cross_point: [1, 0]\n");
  try {
    load_scenario(test::write_text(dir + "/s.yaml", bad));
    ADD_FAILURE() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("cross_point and cross_time_ms go together"),
              std::string::npos)
        << e.what();
  }
}

// A negative offset: the person stands in the clip's first pose until the clip starts.
TEST(CrossingByDesign, ANegativeOffsetHoldsTheFirstFrameUntilTheClipStarts) {
  const std::string base = test::source_path("scenarios/examples/crossing_family.yaml");
  const Scenario s = load_scenario(base, {"human.time_offset_ms=-1500", "human.cross_time_ms=3500",
                                          "forecaster.type=zero-velocity"});
  runner::Setup st(s);
  std::vector<Quatd> local(size_t(st.clip.num_joints()));
  Vec3d a, b, c;
  st.truth->pose(0.0, local.data(), &a);
  st.truth->pose(1.4, local.data(), &b);
  st.truth->pose(2.5, local.data(), &c);
  EXPECT_LT((a - b).norm(), 1e-12);  // still waiting at 1.4 s
  EXPECT_GT((c - b).norm(), 0.3);    // walking one second after the start
  st.truth->pose(3.5, local.data(), &c);
  EXPECT_NEAR(c.x(), 1.5, 1e-9);
}

TEST(HeldOut, ClipsAreMatchedByNameAgainstTheTrainingLists) {
  const std::string dir = test::scratch_dir("held_out");
  fs::create_directories(dir + "/train");
  test::write_text(dir + "/train/a.bvh.gz", "x");
  test::write_text(dir + "/train/b.bvh.gz", "x");
  TrainConfig t;
  t.train_data = {dir + "/train", "/elsewhere/single.bvh"};
  t.val_data = {"/some/other/machine/train/b.bvh.gz"};
  EXPECT_EQ(clip_split(t, "/anywhere/b.bvh.gz"), ClipSplit::kValidation);
  EXPECT_EQ(clip_split(t, "/anywhere/a.bvh.gz"), ClipSplit::kTraining);
  EXPECT_EQ(clip_split(t, "/x/single.bvh"), ClipSplit::kTraining);
  EXPECT_EQ(clip_split(t, "/x/c.bvh.gz"), ClipSplit::kUnknown);
  EXPECT_STREQ(clip_split_name(ClipSplit::kValidation), "validation");
}

TEST(HeldOut, TheCommittedClipsAreValidationClipsOfTheShippedModel) {
  // Every clip (every segment of a sequence) that the benchmark's studies and the demo replay:
  // held out of the shipped simulator model.
  std::set<std::string> clips, stories;
  for (const char* file :
       {"study_crossing.yaml", "study_handover.yaml", "study_workcell.yaml", "study_demo.yaml"}) {
    const Study study = load_study(test::source_path(std::string("scenarios/examples/") + file));
    for (const StudyRun& r : study.runs) {
      const Scenario s = load_scenario(study.base_path, r.overrides);
      std::string story = s.human.clip;
      for (const ClipSegmentSpec& g : s.human.sequence) story += "|" + g.clip;
      if (!stories.insert(story).second) continue;
      clips.insert(s.human.clip);
      for (const ClipSegmentSpec& g : s.human.sequence) clips.insert(g.clip);
      runner::Setup st(s);
      EXPECT_EQ(st.clip_split, "validation") << file << " " << story;
    }
  }
  // 8 walks of the crossing, 3 guide clips of the handover and workcell.
  EXPECT_EQ(clips.size(), 11u);
}

// scenario-check on every committed example and on one run of every distinct placement of every
// committed study (the other swept fields only pick forecasters and rules, checked once each).
TEST(CommittedExamples, EveryScenarioAndStudyRunPassesTheCheck) {
  const std::string dir = test::source_path("scenarios/examples");
  int scenarios = 0, studies = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string p = e.path().string();
    if (e.path().extension() != ".yaml") continue;
    if (e.path().filename().string().rfind("study_", 0) == 0) {
      const Study study = load_study(p);
      std::set<std::string> placements, configs;
      for (const StudyRun& r : study.runs) {
        const Scenario s = load_scenario(study.base_path, r.overrides);
        std::string placement =
            std::string(task_name(s.robot.task)) + "|" + s.human.clip + "|" +
            std::to_string(s.human.yaw) + "|" + std::to_string(s.human.cross_time_s) + "|" +
            std::to_string(s.human.position.x()) + "|" + std::to_string(s.human.cross_point.x()) +
            "|" + std::to_string(s.human.cross_point.y());
        for (const ClipSegmentSpec& g : s.human.sequence) placement += "|" + g.clip;
        const std::string config = std::string(forecaster_name(s.forecaster.kind)) + "|" +
                                   safety_rule_name(s.safety.rule) + "|" +
                                   std::to_string(s.occlusion.size());
        const bool new_placement = placements.insert(placement).second;
        const bool new_config = configs.insert(config).second;
        if (new_placement || new_config) {
          EXPECT_NO_THROW(check_scenario(s)) << p << " " << r.id;
        }
      }
      EXPECT_FALSE(study.runs.empty()) << p;
      ++studies;
    } else {
      EXPECT_NO_THROW(check_scenario(load_scenario(p))) << p;
      ++scenarios;
    }
  }
  EXPECT_GE(scenarios, 5);
  EXPECT_GE(studies, 8);
}

// The headline table on hand-made results: 2 rules x 2 seeds, values chosen so that every
// column is known.
TEST(Headline, SummarisesSuccessTimeAndContactsPerCell) {
  const std::string dir = test::scratch_dir("headline");
  const std::string study_file = test::write_text(
      dir + "/study.yaml",
      "name: h\nbase: " + test::source_path("scenarios/examples/crossing_family.yaml") +
          "\ngrid:\n  safety.rule: [forecast, none]\nseeds: [1, 2]\n");
  const Study st = load_study(study_file);
  ASSERT_EQ(st.runs.size(), 4u);
  fs::create_directories(dir + "/out");
  test::write_text(dir + "/out/plan.yaml", study_plan_text(st));
  std::string csv = "run,safety.rule,seed,metric,horizon_ms,joint_group,value\n";
  // forecast: both succeed (8 and 10 s), no contacts, 0.2 s below separation each;
  // none: one success (6 s), both with a robot-caused contact, one human-caused.
  const double success[4] = {1, 1, 1, 0}, time[4] = {8, 10, 6, NAN}, robot[4] = {0, 0, 1, 2},
               human[4] = {0, 0, 0, 3}, below[4] = {0.2, 0.2, 1.0, 2.0};
  for (int i = 0; i < 4; ++i) {
    const StudyRun& r = st.runs[size_t(i)];
    const std::string pre = r.id + "," + r.values[0] + "," + std::to_string(r.seed) + ",";
    auto row = [&](const char* m, const char* g, double v) {
      csv += pre + m + ",," + g + "," + (std::isnan(v) ? std::string("nan") : std::to_string(v)) +
             "\n";
    };
    row("task_success", "task", success[i]);
    row("task_time_s", "task", time[i]);
    row("robot_caused_contacts", "body", robot[i]);
    row("human_caused_contacts", "body", human[i]);
    row("time_below_separation_s", "body", below[i]);
  }
  // The study's run order: grid first, then seeds.
  ASSERT_EQ(st.runs[0].values[0], "forecast");
  ASSERT_EQ(st.runs[2].values[0], "none");
  test::write_text(dir + "/out/results.csv", csv);
  const std::string t = headline_table_text(dir + "/out");
  // The cells of a row in order, split where two or more spaces separate them.
  auto cells_of = [&](const std::string& cell) {
    std::istringstream in(t);
    std::string line;
    while (std::getline(in, line)) {
      if (line.find(cell) == std::string::npos) continue;
      std::vector<std::string> out;
      size_t i = 0;
      while (i < line.size()) {
        while (i < line.size() && line[i] == ' ') ++i;
        size_t j = line.find("  ", i);
        if (j == std::string::npos) j = line.size();
        if (j > i) out.push_back(line.substr(i, j - i));
        i = j;
      }
      return out;
    }
    return std::vector<std::string>{};
  };
  // Columns: level, cell, runs, success, task time, robot-caused, human-caused, below separation,
  // false stops, missed stops. Shares of 2 runs with 95 % Wilson intervals (z = 1.96): 2 of 2 is
  // [0.34, 1], 1 of 2 [0.09, 0.91], 0 of 2 [0, 0.66]; means with t-intervals (t = 12.706).
  const std::vector<std::string> fc = cells_of("Motron");
  ASSERT_GE(fc.size(), 8u) << t;
  EXPECT_EQ(fc[2], "2");
  EXPECT_EQ(fc[3], "1.00 [0.34, 1.00]");
  EXPECT_EQ(fc[4], "9.00 [-3.71, 21.71]");  // s = 1.414
  EXPECT_EQ(fc[5], "0.00 [0.00, 0.66]");
  EXPECT_EQ(fc[6], "0.00 [0.00, 0.66]");
  EXPECT_EQ(fc[7], "0.20 [0.20, 0.20]");
  const std::vector<std::string> none = cells_of("no safety layer");
  ASSERT_GE(none.size(), 8u) << t;
  EXPECT_EQ(none[3], "0.50 [0.09, 0.91]");
  EXPECT_EQ(none[4], "6.00 [6.00, 6.00]");  // the one successful run
  EXPECT_EQ(none[5], "1.00 [0.34, 1.00]");
  EXPECT_EQ(none[6], "0.50 [0.09, 0.91]");
  EXPECT_EQ(none[7], "1.50 [-4.85, 7.85]");
}

// The Pareto figure and table on hand-made results: separation 0.1 m is fast but has a
// robot-caused contact, 0.3 m is slower without one, so 0.3 is the best setting.
TEST(Pareto, TheBestSettingHasNoRobotCausedContact) {
  const std::string dir = test::scratch_dir("pareto");
  const std::string study_file = test::write_text(
      dir + "/study.yaml",
      "name: p\nbase: " + test::source_path("scenarios/examples/crossing_family.yaml") +
          "\ngrid:\n  safety.separation_m: [0.1, 0.3]\nseeds: [1, 2]\n"
          "report:\n  pareto: safety.separation_m\n  video: false\n");
  const Study st = load_study(study_file);
  ASSERT_EQ(st.report.pareto, "safety.separation_m");
  ASSERT_EQ(st.runs.size(), 4u);
  fs::create_directories(dir + "/out");
  test::write_text(dir + "/out/plan.yaml", study_plan_text(st));
  // The plan keeps the field.
  EXPECT_EQ(load_study_plan(dir + "/out").report.pareto, "safety.separation_m");
  std::string csv = "run,safety.separation_m,seed,metric,horizon_ms,joint_group,value\n";
  const double time[4] = {6, 6.5, 9, 9.5}, robot[4] = {1, 0, 0, 0};
  for (int i = 0; i < 4; ++i) {
    const StudyRun& r = st.runs[size_t(i)];
    const std::string pre = r.id + "," + r.values[0] + "," + std::to_string(r.seed) + ",";
    csv += pre + "task_success,,task,1\n";
    csv += pre + "task_time_s,,task," + std::to_string(time[i]) + "\n";
    csv += pre + "robot_caused_contacts,,body," + std::to_string(robot[i]) + "\n";
    csv += pre + "human_caused_contacts,,body,0\n";
  }
  test::write_text(dir + "/out/results.csv", csv);
  test::write_text(dir + "/out/runs.csv", "run,status\n");
  ReportOptions o;
  o.dir = dir + "/out";
  o.video = false;
  const std::string page = test::read_file(write_report(o));
  const size_t table = page.find("Best productivity with no robot-caused contact");
  ASSERT_NE(table, std::string::npos);
  // The best row: 0.3 m, 2 runs, success 1, task time 9.25, no contact.
  EXPECT_NE(page.find("<td>0.3</td><td>2</td><td>1</td><td>9.25", table), std::string::npos)
      << page.substr(table, 900);
  EXPECT_TRUE(fs::exists(dir + "/out/report/pareto.svg"));
  const std::string pareto_csv = test::read_file(dir + "/out/report/pareto.csv");
  // x = share of runs with a contact: 0.5 at 0.1 m, 0 at 0.3 m.
  EXPECT_NE(pareto_csv.find(",0.5,"), std::string::npos) << pareto_csv;
}

}  // namespace
}  // namespace motron::scenarios

namespace motron::scenarios {
namespace {

// Corridor blocking: the base without a safety layer drives through the walker's path (1 s in
// the walker's corridor at a crossing at 4.4 s); the oracle waits outside it; a person who
// stands has no corridor.
TEST(Corridor, TheBaseWithoutSafetyBlocksTheWalkerAndTheOracleDoesNot) {
  const std::string base = test::source_path("scenarios/examples/crossing_family.yaml");
  auto corridor = [&](const std::vector<std::string>& sets) {
    const RunSummary r = run_scenario(load_scenario(base, sets), RunOptions{});
    return r.metrics.value("corridor_blocking_s", -1, "robot");
  };
  const double free =
      corridor({"safety.rule=none", "forecaster.type=zero-velocity", "human.cross_time_ms=4400"});
  EXPECT_GT(free, 0.5);
  EXPECT_LT(free, 2.0);
  EXPECT_EQ(corridor({"forecaster.type=oracle", "human.cross_time_ms=4400"}), 0.0);
  const std::string clip = test::standing_clip(test::scratch_dir("corridor_standing"), 16);
  EXPECT_EQ(corridor({"safety.rule=none", "forecaster.type=zero-velocity", "human.clip=" + clip,
                      "human.cross_time_ms=4400", "human.yaw_deg=0", "duration_ms=8000"}),
            0.0);
}

}  // namespace
}  // namespace motron::scenarios
