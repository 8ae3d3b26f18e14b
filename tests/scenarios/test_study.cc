// Study files: expansion (grid x zip x seeds: counts, order, ids), refusals naming the field and
// the line, plan round trip, shards.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "../test_util.h"
#include "motron/error.h"
#include "motron/io/binary_io.h"
#include "motron/scenarios/study/study.h"
#include "motron/scenarios/study/study_driver.h"

namespace motron::scenarios {
namespace {

namespace fs = std::filesystem;

// A study file next to a copy of the example scenario (so relative paths resolve).
std::string write_study(const std::string& name, const std::string& body) {
  const std::string dir = test::scratch_dir("study_" + name);
  const std::string base = test::source_path("scenarios/examples/handover_walk.yaml");
  std::string text = test::read_file(base);
  // The copy lives elsewhere: make its relative paths absolute.
  const std::string ex = test::source_path("scenarios/examples/");
  for (const std::string rel : {"../../assets/", "../../models/"}) {
    for (size_t p = text.find(rel); p != std::string::npos;
         p = text.find(rel, p + ex.size() + rel.size()))
      text.replace(p, rel.size(), ex + rel);
  }
  std::ofstream(dir + "/base.yaml") << text;
  const std::string path = dir + "/study.yaml";
  std::ofstream(path) << body;
  return path;
}

std::string error_of(const std::string& path) {
  try {
    load_study(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(Study, GridZipSeedsExpandInOrder) {
  const std::string p = write_study("expand",
                                    "name: expand\n"
                                    "base: base.yaml\n"
                                    "overrides:\n"
                                    "  duration_ms: 2200\n"
                                    "grid:\n"
                                    "  occlusion.0.rate: [0.0, 0.3, 0.6]\n"
                                    "  forecaster.type: [zero-velocity, oracle]\n"
                                    "zip:\n"
                                    "  - human.yaw_deg: [90, 60]\n"
                                    "    human.time_offset_ms: [0, 1000]\n"
                                    "seeds: [1, 2]\n");
  const Study st = load_study(p);
  ASSERT_EQ(st.runs.size(), 3u * 2u * 2u * 2u);
  EXPECT_EQ(st.fields, (std::vector<std::string>{"occlusion.0.rate", "forecaster.type",
                                                 "human.yaw_deg", "human.time_offset_ms", "seed"}));
  EXPECT_EQ(st.fixed, std::vector<std::string>{"duration_ms=2200"});
  // Last dimension fastest.
  EXPECT_EQ(st.runs[0].values, (std::vector<std::string>{"0.0", "zero-velocity", "90", "0", "1"}));
  EXPECT_EQ(st.runs[1].values, (std::vector<std::string>{"0.0", "zero-velocity", "90", "0", "2"}));
  EXPECT_EQ(st.runs[2].values,
            (std::vector<std::string>{"0.0", "zero-velocity", "60", "1000", "1"}));
  EXPECT_EQ(st.runs[4].values, (std::vector<std::string>{"0.0", "oracle", "90", "0", "1"}));
  EXPECT_EQ(st.runs[23].values, (std::vector<std::string>{"0.6", "oracle", "60", "1000", "2"}));
  EXPECT_EQ(st.runs[0].id, "r0000-0.0_zero-velocity_90_0_1");
  EXPECT_EQ(st.runs[23].id, "r0023-0.6_oracle_60_1000_2");
  EXPECT_EQ(st.runs[4].forecaster, "oracle");
  EXPECT_EQ(st.runs[1].seed, 2u);
  EXPECT_EQ(st.runs[0].overrides.front(), "duration_ms=2200");
  EXPECT_EQ(st.report.occlusion, "occlusion.0.rate");
  EXPECT_EQ(st.report.clip, "human.yaw_deg");
  // The plan round-trips and is the same study.
  const Study back = parse_study_plan(study_plan_text(st), "plan.yaml");
  EXPECT_TRUE(same_plan(st, back));
  EXPECT_EQ(back.runs[23].id, st.runs[23].id);
  EXPECT_EQ(study_plan_text(back), study_plan_text(st));
}

// Recorded inputs against a new plan's: a changed file, a file only one side reads, and a plan
// with a malformed crc32, each refused with a message naming it.
TEST(Study, InputDifferenceNamesChangedMissingAndExtraFiles) {
  Study rec, now;
  rec.inputs = {{"/d/a.ckpt", 10, "t", 0x1234abcdu}, {"/d/b.bvh", 20, "t", 0x5u}};
  now.inputs = rec.inputs;
  EXPECT_EQ(input_difference(rec, now), "");
  now.inputs[1].crc32 = 0x6u;
  EXPECT_NE(input_difference(rec, now).find("/d/b.bvh has changed since"), std::string::npos);
  now.inputs = {rec.inputs[0]};
  EXPECT_NE(input_difference(rec, now).find(
                "/d/b.bvh is an input of the recorded study plan but not of this one"),
            std::string::npos)
      << input_difference(rec, now);
  now.inputs = rec.inputs;
  now.inputs.push_back({"/d/c.bvh", 30, "t", 0x7u});
  EXPECT_NE(input_difference(rec, now).find(
                "/d/c.bvh is an input of this study but not of the recorded study plan"),
            std::string::npos)
      << input_difference(rec, now);
  // A plan from before inputs were recorded has nothing to compare.
  EXPECT_EQ(input_difference(Study(), now), "");

  rec.base_path = "/d/base.yaml";
  rec.path = "/d/study.yaml";
  const std::string text = study_plan_text(rec);
  EXPECT_EQ(parse_study_plan(text, "plan.yaml").inputs[0].crc32, 0x1234abcdu);
  for (const std::string bad : {"1234abcd zz", "", "123456789", "-1"}) {
    std::string t = text;
    const size_t at = t.find("1234abcd");
    ASSERT_NE(at, std::string::npos) << t;
    t.replace(at, 8, bad.empty() ? "\"\"" : bad);
    try {
      parse_study_plan(t, "plan.yaml");
      ADD_FAILURE() << "accepted crc32 '" << bad << "'";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("plan.yaml: not a study plan"), std::string::npos)
          << e.what();
    }
  }
}

// Motron with occluded_input last-seen is its own forecaster in the plan (and so in the
// report); the baselines ignore the field.
TEST(Study, LastSeenMotronIsLabelledApart) {
  const std::string p = write_study("last_seen",
                                    "name: last_seen\n"
                                    "base: base.yaml\n"
                                    "zip:\n"
                                    "  - forecaster.type: [motron, motron, zero-velocity]\n"
                                    "    forecaster.occluded_input: [identity, last-seen, "
                                    "last-seen]\n");
  const Study st = load_study(p);
  ASSERT_EQ(st.runs.size(), 3u);
  EXPECT_EQ(st.runs[0].forecaster, "motron");
  EXPECT_EQ(st.runs[1].forecaster, "motron (last seen)");
  EXPECT_EQ(st.runs[2].forecaster, "zero-velocity");
  const Study back = parse_study_plan(study_plan_text(st), "plan.yaml");
  EXPECT_EQ(back.runs[1].forecaster, "motron (last seen)");
}

// The demo's folder: a previous version of the same study goes when its plan or an input
// differs, and only its files; a matching folder is left alone (so an interrupted demo
// continues); a folder of another study, or with a plan that does not parse, is refused with
// nothing removed.
TEST(Study, RemoveStaleStudyTakesOnlyTheStudysFiles) {
  const Study a = load_study(write_study("stale_a",
                                         "name: demo\nbase: base.yaml\n"
                                         "grid:\n  seed: [1, 2]\n"));
  const Study b = load_study(write_study("stale_b",
                                         "name: demo\nbase: base.yaml\n"
                                         "grid:\n  seed: [1, 2, 3]\n"));
  const Study other = load_study(write_study("stale_other",
                                             "name: mine\nbase: base.yaml\n"
                                             "grid:\n  seed: [1, 2]\n"));
  const std::string dir = test::scratch_dir("study_stale_folder");
  auto populate = [&](const Study& st) {
    fs::create_directories(dir + "/runs/r0000-1");
    std::ofstream(dir + "/runs/r0000-1/log.txt") << "x";
    std::ofstream(dir + "/plan.yaml") << study_plan_text(st);
    for (const char* f : {"/runs.csv", "/results.csv", "/report.html"})
      std::ofstream(dir + f) << "x";
    fs::create_directories(dir + "/report");
    std::ofstream(dir + "/keep.mp4") << "not the study's";
  };
  const std::vector<std::string> study_files = {"/plan.yaml",   "/runs",        "/runs.csv",
                                                "/results.csv", "/report.html", "/report"};
  populate(a);
  EXPECT_EQ(remove_stale_study(a, dir), "");
  for (const std::string& f : study_files) EXPECT_TRUE(fs::exists(dir + f)) << f;
  // Another study's folder (or a user's own study given as the demo's --out) is refused.
  populate(other);
  try {
    remove_stale_study(a, dir);
    ADD_FAILURE() << "another study's folder was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("holds another study (mine, 2 runs"), std::string::npos)
        << e.what();
  }
  for (const std::string& f : study_files) EXPECT_TRUE(fs::exists(dir + f)) << f;
  std::ofstream(dir + "/plan.yaml") << "not: [a plan";
  EXPECT_THROW(remove_stale_study(a, dir), Error);
  EXPECT_TRUE(fs::exists(dir + "/runs/r0000-1/log.txt"));
  // Another version of the same study is replaced.
  populate(a);
  const std::string why = remove_stale_study(b, dir);
  EXPECT_NE(why.find("its plan (2 runs) is from another version of the study file"),
            std::string::npos)
      << why;
  for (const std::string& f : study_files) EXPECT_FALSE(fs::exists(dir + f)) << f;
  EXPECT_TRUE(fs::exists(dir + "/keep.mp4"));
  // The same study with a changed input (the shipped model re-exported): also replaced.
  populate(a);
  Study a2 = a;
  ASSERT_FALSE(a2.inputs.empty());
  a2.inputs[0].digest ^= 1;
  EXPECT_NE(remove_stale_study(a2, dir).find("has changed since"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir + "/plan.yaml"));
  // Nothing there: nothing to do.
  EXPECT_EQ(remove_stale_study(a, dir), "");
}

// Two different files of the same size that each end with the CRC-32 of what precedes it, as
// our checkpoints and .mclip files do: their CRC-32 is the same constant (the residue), so only
// the FNV-1a digest tells a re-exported model from the recorded one.
TEST(Study, DigestTellsApartFilesThatCarryTheirOwnCrc) {
  const std::string dir = test::scratch_dir("study_digest");
  auto write_with_trailer = [&](const std::string& name, const std::string& body) {
    const uint32_t c = crc32(body.data(), body.size());
    std::string bytes = body;
    for (int i = 0; i < 4; ++i) bytes.push_back(char((c >> (8 * i)) & 0xff));
    std::ofstream(dir + "/" + name, std::ios::binary) << bytes;
    return dir + "/" + name;
  };
  const InputFile a = fingerprint_file(write_with_trailer("a.ckpt", "model weights, version A"));
  const InputFile b = fingerprint_file(write_with_trailer("b.ckpt", "model weights, version B"));
  EXPECT_EQ(a.size, b.size);
  EXPECT_EQ(a.crc32, 0x2144df1cu);  // the residue: the plain CRC cannot tell them apart
  EXPECT_EQ(b.crc32, 0x2144df1cu);
  EXPECT_NE(a.digest, b.digest);
  Study rec, now;
  rec.inputs = {a};
  InputFile b_as_a = b;
  b_as_a.path = a.path;
  now.inputs = {b_as_a};
  EXPECT_NE(input_difference(rec, now).find("has changed since"), std::string::npos);
  // The digest round-trips through plan.yaml; a plan without it falls back to the plain CRC-32.
  rec.base_path = dir + "/base.yaml";
  const Study back = parse_study_plan(study_plan_text(rec), "plan.yaml");
  ASSERT_EQ(back.inputs.size(), 1u);
  EXPECT_TRUE(back.inputs[0].has_digest);
  EXPECT_EQ(back.inputs[0].digest, a.digest);
  std::string bad = study_plan_text(rec);
  const size_t at = bad.find("fnv1a64: ");
  ASSERT_NE(at, std::string::npos) << bad;
  bad.erase(at + 9, 1);  // 15 digits
  EXPECT_THROW(parse_study_plan(bad, "plan.yaml"), Error);
  Study old = back;
  old.base_path.clear();
  old.inputs[0].has_digest = false;
  EXPECT_EQ(input_difference(old, now), "");  // what older plans could not see
}

TEST(Study, NoSweepIsOneRun) {
  const Study st = load_study(write_study("single", "base: base.yaml\n"));
  ASSERT_EQ(st.runs.size(), 1u);
  EXPECT_EQ(st.runs[0].id, "r0000");
  EXPECT_EQ(st.name, "study");
}

TEST(Study, RefusesUnknownFieldNamingLine) {
  const std::string e = error_of(write_study("unknown",
                                             "base: base.yaml\n"
                                             "grid:\n"
                                             "  forecaster.type: [oracle]\n"
                                             "  forecaster.typo: [1, 2]\n"));
  EXPECT_NE(e.find("study.yaml:4: grid.forecaster.typo"), std::string::npos) << e;
  EXPECT_NE(e.find("not a known field"), std::string::npos) << e;
}

TEST(Study, RefusesEmptyList) {
  const std::string e = error_of(write_study("empty",
                                             "base: base.yaml\n"
                                             "grid:\n"
                                             "  forecaster.type: []\n"));
  EXPECT_NE(e.find("study.yaml:3: grid.forecaster.type must not be an empty list"),
            std::string::npos)
      << e;
}

TEST(Study, RefusesMismatchedZip) {
  const std::string e = error_of(write_study("zip",
                                             "base: base.yaml\n"
                                             "zip:\n"
                                             "  - human.yaw_deg: [0, 90, 180]\n"
                                             "    human.time_offset_ms: [0, 500]\n"));
  EXPECT_NE(e.find("study.yaml:4: zip.0.human.time_offset_ms has 2 values but "
                   "zip.0.human.yaw_deg has 3"),
            std::string::npos)
      << e;
}

TEST(Study, RefusesBadValueNamingFieldAndLine) {
  const std::string e = error_of(write_study("range",
                                             "base: base.yaml\n"
                                             "seeds: [1]\n"
                                             "grid:\n"
                                             "  occlusion.0.rate: [0.1, 5]\n"));
  EXPECT_NE(e.find("study.yaml:4: grid.occlusion.0.rate = 5"), std::string::npos) << e;
  EXPECT_NE(e.find("must be in"), std::string::npos) << e;
}

TEST(Study, RefusesUnknownStudyKeyAndDoubleSweep) {
  std::string e = error_of(write_study("key", "base: base.yaml\nsweep: {}\n"));
  EXPECT_NE(e.find("study.yaml:2: sweep is not a known field"), std::string::npos) << e;
  e = error_of(write_study("twice",
                           "base: base.yaml\n"
                           "overrides: {seed: 3}\n"
                           "seeds: [1, 2]\n"));
  EXPECT_NE(e.find("study.yaml:3: seeds: seed is already set by overrides.seed"), std::string::npos)
      << e;
  e = error_of(write_study("notlist", "base: base.yaml\ngrid:\n  seed: 3\n"));
  EXPECT_NE(e.find("study.yaml:3: grid.seed must be a list"), std::string::npos) << e;
  e = error_of(write_study("nobase", "base: nothere.yaml\n"));
  EXPECT_NE(e.find("study.yaml:1: base names a file that does not exist"), std::string::npos) << e;
  // ENAMETOOLONG threw std::filesystem_error (found writing fuzz/, docs/FUZZING.md).
  e = error_of(write_study("longbase", "base: " + std::string(300, 'b') + ".yaml\n"));
  EXPECT_NE(e.find("study.yaml:1: base names a file that cannot be looked up"), std::string::npos)
      << e;
}

TEST(Study, ShardsPartitionRuns) {
  EXPECT_EQ(parse_shard("").count, 1);
  const Shard s = parse_shard("2/3");
  EXPECT_EQ(s.index, 2);
  EXPECT_EQ(s.count, 3);
  EXPECT_TRUE(s.contains(1));
  EXPECT_TRUE(s.contains(4));
  EXPECT_FALSE(s.contains(0));
  EXPECT_THROW(parse_shard("0/3"), Error);
  EXPECT_THROW(parse_shard("4/3"), Error);
  EXPECT_THROW(parse_shard("a/3"), Error);
  setenv("SLURM_ARRAY_TASK_ID", "3", 1);
  setenv("SLURM_ARRAY_TASK_COUNT", "4", 1);
  setenv("SLURM_ARRAY_TASK_MIN", "0", 1);
  const Shard sl = parse_shard("slurm");
  EXPECT_EQ(sl.index, 4);
  EXPECT_EQ(sl.count, 4);
  unsetenv("SLURM_ARRAY_TASK_ID");
  EXPECT_THROW(parse_shard("slurm"), Error);
}

TEST(Study, CsvCells) {
  EXPECT_EQ(csv_cell("abc"), "abc");
  EXPECT_EQ(csv_cell("[-3, 0]"), "\"[-3, 0]\"");
  EXPECT_EQ(csv_cell("a\"b"), "\"a\"\"b\"");
}

}  // namespace
}  // namespace motron::scenarios

// The report's statistics: 95% Student-t intervals.
#include "report/report_internal.h"

namespace motron::scenarios::report {
namespace {

TEST(StudyReport, StudentTInterval) {
  const Cell c = summarize({1.0, 2.0, 3.0, NAN});
  EXPECT_EQ(c.n, 3);
  EXPECT_DOUBLE_EQ(c.mean, 2.0);
  EXPECT_NEAR(c.hi - c.mean, 4.303 / std::sqrt(3.0), 1e-9);  // s = 1, t(0.975, 2) = 4.303
  EXPECT_NEAR(c.mean - c.lo, c.hi - c.mean, 1e-12);
  const Cell one = summarize({5.0});
  EXPECT_EQ(one.n, 1);
  EXPECT_EQ(one.lo, 5.0);
  EXPECT_EQ(one.hi, 5.0);
  EXPECT_EQ(summarize({}).n, 0);
  EXPECT_NEAR(t_quantile_975(30), 2.042, 1e-9);
  EXPECT_NEAR(t_quantile_975(60), 2.000, 0.002);
  EXPECT_NEAR(t_quantile_975(1000), 1.962, 0.002);
}

TEST(StudyReport, Base64) {
  EXPECT_EQ(base64(""), "");
  EXPECT_EQ(base64("f"), "Zg==");
  EXPECT_EQ(base64("fo"), "Zm8=");
  EXPECT_EQ(base64("foo"), "Zm9v");
  EXPECT_EQ(base64("foobar"), "Zm9vYmFy");
}

// A share of runs (task success) gets the 95 % Wilson score interval, hand-computed with
// z = 1.959964: it stays inside [0, 1] where the t-interval does not.
TEST(StudyReport, WilsonIntervalOfASuccessRate) {
  const Cell none = wilson_interval(0, 10);
  EXPECT_EQ(none.n, 10);
  EXPECT_EQ(none.mean, 0.0);
  EXPECT_EQ(none.lo, 0.0);
  EXPECT_NEAR(none.hi, 0.2775, 5e-5);
  const Cell half = wilson_interval(5, 10);
  EXPECT_EQ(half.mean, 0.5);
  EXPECT_NEAR(half.lo, 0.2366, 5e-5);
  EXPECT_NEAR(half.hi, 0.7634, 5e-5);
  const Cell all = wilson_interval(10, 10);
  EXPECT_NEAR(all.lo, 0.7225, 5e-5);
  EXPECT_EQ(all.hi, 1.0);
  EXPECT_NEAR(wilson_interval(1, 3).lo, 0.0615, 5e-5);  // 1 of 3: [0.0615, 0.7923]
  EXPECT_NEAR(wilson_interval(1, 3).hi, 0.7923, 5e-5);
  EXPECT_TRUE(std::isnan(wilson_interval(0, 0).mean));

  // From the runs' 0/1 values (non-finite ones left out, as in summarize); the t-interval of the
  // same values reaches above 1.
  const Cell s = summarize_proportion({1, 1, 1, 1, 0, NAN});
  EXPECT_EQ(s.n, 5);
  EXPECT_DOUBLE_EQ(s.mean, 0.8);
  EXPECT_NEAR(s.lo, 0.3755, 5e-5);
  EXPECT_NEAR(s.hi, 0.9638, 5e-5);
  EXPECT_GT(summarize({1, 1, 1, 1, 0}).hi, 1.0);
  const Cell ones = summarize_proportion({1, 1, 1});
  EXPECT_EQ(ones.hi, 1.0);
  EXPECT_NEAR(ones.lo, 0.4385, 5e-5);
}

// The plot table names the interval it shows.
TEST(StudyReport, ShareTablesNameTheWilsonInterval) {
  PlotSpec p;
  p.bars = true;
  Series s;
  s.label = "all runs";
  s.points.push_back({0, "Motron", summarize_proportion({1, 0, 1})});
  p.series.push_back(s);
  EXPECT_EQ(plot_table_html(p).find("Wilson"), std::string::npos);
  p.proportion = true;
  EXPECT_NE(plot_table_html(p).find("95 % Wilson interval"), std::string::npos);
}

}  // namespace
}  // namespace motron::scenarios::report
