// Every committed configuration loads: configs/*.yaml with the training config reader or the
// augment spec reader (told apart by their top-level keys), every scenario file of
// scenarios/examples/ passes the scenario check, and every study file there expands, with a run
// for each value of each swept field passing the check too. The folders are iterated, so a newly
// committed file is covered without touching this test.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "../test_util.h"
#include "motron/config/config_yaml.h"
#include "motron/error.h"
#include "motron/scenarios/augment/augment.h"
#include "motron/scenarios/runner/runner.h"
#include "motron/scenarios/scenario/scenario_yaml.h"
#include "motron/scenarios/study/study.h"

namespace motron::scenarios {
namespace {

namespace fs = std::filesystem;

// The YAML files of a source folder, sorted.
std::vector<std::string> yaml_files(const std::string& rel) {
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(test::source_path(rel)))
    if (e.is_regular_file() && e.path().extension() == ".yaml") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

// The top-level keys of a YAML file (lines that start with a name and a colon).
std::set<std::string> top_level_keys(const std::string& path) {
  std::set<std::string> keys;
  std::istringstream in(test::read_file(path));
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == ' ' || line[0] == '#' || line[0] == '-') continue;
    const size_t colon = line.find(':');
    if (colon != std::string::npos) keys.insert(line.substr(0, colon));
  }
  return keys;
}

std::string name_of(const std::string& path) {
  return fs::path(path).filename().string();
}

TEST(CommittedFiles, EveryTrainingAndAugmentConfigLoads) {
  int training = 0, augment = 0;
  std::set<std::string> seen;
  for (const std::string& path : yaml_files("configs")) {
    const std::set<std::string> keys = top_level_keys(path);
    seen.insert(name_of(path));
    if (keys.count("model") || keys.count("train")) {
      ++training;
      try {
        const ConfigFile c = load_config_yaml(path);
        EXPECT_FALSE(c.model.skeleton.empty()) << path;
        EXPECT_GT(c.model.fps, 0) << path;
        EXPECT_GT(c.model.history, 0) << path;
        EXPECT_GT(c.model.horizon, 0) << path;
        EXPECT_GT(c.train.batch_size, 0) << path;  // (train_data may be empty: amass.yaml)
        EXPECT_GT(c.train.iterations, 0) << path;
      } catch (const Error& e) {
        ADD_FAILURE() << path << ": " << e.what();
      }
    } else if (keys.count("sources")) {
      ++augment;
      try {
        const AugmentSpec s = load_augment_spec(path);
        EXPECT_FALSE(s.sources.empty()) << path;
        EXPECT_GE(s.copies, 1) << path;
      } catch (const Error& e) {
        ADD_FAILURE() << path << ": " << e.what();
      }
    } else {
      ADD_FAILURE() << path << " is neither a training config (model:, train:) nor an augment "
                    << "spec (sources:)";
    }
  }
  // The shipped model's config and the augment specs are among them.
  EXPECT_TRUE(seen.count("sim_bandai.yaml"));
  EXPECT_TRUE(seen.count("augment_bandai.yaml"));
  EXPECT_GE(training, 15);
  EXPECT_GE(augment, 3);
}

// Loads and checks one scenario; returns "" or what failed.
std::string check(const std::string& path, const std::vector<std::string>& overrides = {}) {
  try {
    check_scenario(load_scenario(path, overrides));
    return "";
  } catch (const Error& e) {
    return e.what();
  }
}

TEST(CommittedFiles, EveryScenarioFilePassesTheScenarioCheck) {
  int scenarios = 0;
  for (const std::string& path : yaml_files("scenarios/examples")) {
    if (top_level_keys(path).count("base")) continue;  // a study file
    ++scenarios;
    const std::string err = check(path);
    EXPECT_TRUE(err.empty()) << path << ": " << err;
  }
  EXPECT_GE(scenarios, 5);
}

// A study's runs are thousands (study_benchmark_full: 4,480) and load_study already applies the
// loader's rules to each; the check (files, checkpoint, scene, sensors) runs on the first run
// that has each value of each swept field, so every value is set up at least once.
TEST(CommittedFiles, EveryStudyFileExpandsAndItsSweptValuesPassTheScenarioCheck) {
  int studies = 0;
  std::map<std::string, size_t> runs;
  for (const std::string& path : yaml_files("scenarios/examples")) {
    if (!top_level_keys(path).count("base")) continue;
    ++studies;
    Study st;
    try {
      st = load_study(path);
    } catch (const Error& e) {
      ADD_FAILURE() << path << ": " << e.what();
      continue;
    }
    runs[name_of(path)] = st.runs.size();
    ASSERT_FALSE(st.runs.empty()) << path;
    std::set<std::pair<size_t, std::string>> covered;
    int checked = 0;
    for (const StudyRun& r : st.runs) {
      bool news = false;
      for (size_t f = 0; f < r.values.size(); ++f) news |= covered.insert({f, r.values[f]}).second;
      if (!news && checked > 0) continue;
      ++checked;
      const std::string err = check(st.base_path, r.overrides);
      EXPECT_TRUE(err.empty()) << path << " run " << r.id << ": " << err;
    }
    std::printf("%s: %zu runs, %d checked\n", name_of(path).c_str(), st.runs.size(), checked);
  }
  EXPECT_GE(studies, 9);
  // The main job's study, the demo's default (cli/verb_demo.cc).
  EXPECT_EQ(runs["study_demo.yaml"], 192u);
}

}  // namespace
}  // namespace motron::scenarios
