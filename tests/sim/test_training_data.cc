// Mocap folders -> training sequences: file selection, phases, mirrored copies, skeleton checks.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "../test_util.h"
#include "motron/error.h"
#include "motron/model/config.h"
#include "motron/sim/mocap_import.h"
#include "motron/sim/training_data.h"

namespace motron::sim {
namespace {

const std::string kBow = test::source_path("assets/mocap/dataset-1_bow_normal_001.bvh.gz");
const std::string kBye = test::source_path("assets/mocap/dataset-1_bye_normal_001.bvh.gz");

TEST(TrainingData, FolderScanTakesClipFilesOnly) {
  const std::string dir = test::scratch_dir("training_data_scan");
  std::filesystem::create_directories(dir + "/cfg");
  for (const char* f : {"walking_1.txt.gz", "eating_2.txt", "b/x.bvh", "a.mclip", "cfg/labels.txt",
                        "x.json", "LICENSE", "README.md"}) {
    std::filesystem::create_directories(std::filesystem::path(dir + "/" + f).parent_path());
    std::ofstream(dir + "/" + f) << "x";
  }
  const std::vector<std::string> files = list_clip_files({dir});
  std::vector<std::string> names;
  for (const std::string& f : files) names.push_back(std::filesystem::path(f).filename().string());
  EXPECT_EQ(names,
            (std::vector<std::string>{"a.mclip", "x.bvh", "eating_2.txt", "walking_1.txt.gz"}));
  EXPECT_THROW(list_clip_files({dir + "/missing"}), Error);
}

TEST(TrainingData, ExcludedFilesAndFoldersAreLeftOut) {
  const std::string dir = test::scratch_dir("training_data_exclude");
  for (const char* f : {"a.bvh", "b.bvh", "sub/c.bvh", "sub/d.bvh"}) {
    std::filesystem::create_directories(std::filesystem::path(dir + "/" + f).parent_path());
    std::ofstream(dir + "/" + f) << "x";
  }
  int excluded = -1;
  // A file named through another spelling of its path, and a whole folder.
  const std::vector<std::string> files =
      list_clip_files({dir}, {dir + "/sub/../b.bvh", dir + "/sub"}, &excluded);
  ASSERT_EQ(files.size(), 1u);
  EXPECT_EQ(std::filesystem::path(files[0]).filename(), "a.bvh");
  EXPECT_EQ(excluded, 3);
  // A folder name that is only a prefix of another ("su" of "sub") excludes nothing.
  EXPECT_EQ(list_clip_files({dir}, {dir + "/su"}).size(), 4u);
}

TEST(TrainingData, OtherSkeletonsAreSkippedOnRequest) {
  // The shipped set-2 walk clip has the 21-joint rig, the set-1 bow clip a 26-joint one.
  const std::string walk = test::source_path("assets/mocap/dataset-2_walk_normal_001.bvh.gz");
  const Skeleton skel = import_clip(walk).skeleton;
  DataReport r;
  const SequenceSet s = load_training_sequences({walk, kBow}, skel, 25.0, false, 1, &r, {}, true);
  EXPECT_EQ(r.files, 2);
  EXPECT_EQ(r.skipped, 1);
  ASSERT_EQ(s.sequences.size(), 1u);
  EXPECT_NE(s.sequences[0].name.find("dataset-2_walk"), std::string::npos);
  EXPECT_THROW(load_training_sequences({walk, kBow}, skel, 25.0, false, 1), Error);
}

TEST(TrainingData, BandaiIsResampledToOneSequencePlusMirror) {
  const Clip bow = import_clip(kBow);
  ModelConfig m;
  m.skeleton = "from-data";
  TrainConfig t;
  t.train_data = {kBow, kBye};
  const Skeleton skel = resolve_model_skeleton(m, t);
  EXPECT_EQ(skel.num_joints(), bow.num_joints());
  DataReport r;
  const SequenceSet plain = load_training_sequences({kBow}, skel, 25.0, false, 1, &r);
  ASSERT_EQ(plain.sequences.size(), 1u);  // 30 -> 25 Hz is not an integer ratio: one phase
  EXPECT_EQ(r.files, 1);
  const int expect = static_cast<int>(std::floor((bow.num_frames() - 1) / 30.0 * 25.0)) + 1;
  EXPECT_NEAR(plain.sequences[0].frames, expect, 1);
  EXPECT_EQ(plain.nodes, static_cast<int>(skel.dynamic_joints().size()));
  EXPECT_TRUE(plain.root_is_node);
  const SequenceSet both = load_training_sequences({kBow}, skel, 25.0, true, 2);
  ASSERT_EQ(both.sequences.size(), 2u);
  EXPECT_EQ(both.sequences[1].frames, both.sequences[0].frames);
  // The mirrored copy is a different motion with the same frame count; its sign continuity holds.
  const TrainingSequence& s = both.sequences[1];
  EXPECT_NE(s.q, both.sequences[0].q);
  const size_t N = both.nodes;
  for (int f = 1; f < s.frames; ++f)
    for (size_t n = 0; n < N; ++n) {
      const float* a = &s.q[((f - 1) * N + n) * 4];
      const float* b = &s.q[(f * N + n) * 4];
      ASSERT_GE(a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3], 0.f);
    }
}

TEST(TrainingData, WrongSkeletonNamesTheFile) {
  try {
    load_training_sequences({kBow}, h36m_skeleton(), 25.0, false, 1);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("dataset-1_bow_normal_001"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("not the model's"), std::string::npos);
  }
}

TEST(TrainingData, H36mKeepsBothPhases) {
  MOTRON_REQUIRE_SHARED(f, "h36m/S1/walking_1.txt.gz");
  const Clip c = import_clip(f);
  const SequenceSet set = load_training_sequences({f}, h36m_skeleton(true), 25.0, true, 2);
  ASSERT_EQ(set.sequences.size(), 4u);  // phases 0 and 1, original and mirrored
  EXPECT_EQ(set.nodes, 21);
  EXPECT_EQ(set.sequences[0].frames, (c.num_frames() + 1) / 2);
  EXPECT_EQ(set.sequences[1].frames, c.num_frames() / 2);
  // Phase 1 frame 0 is 50 Hz frame 1; root positions in metres.
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(set.sequences[1].p[a], c.root_translation[1][a], 1e-6);
    EXPECT_NEAR(set.sequences[0].p[3 + a], c.root_translation[2][a], 1e-6);
  }
}

}  // namespace
}  // namespace motron::sim
