// Stored visibility masks in the BatchSampler (docs/augmentation.md): sequences without masks
// give exactly the batches they gave before masks existed; a stored mask puts the identity at
// its occluded history frames; replace / add / ignore.
#include <gtest/gtest.h>

#include <cstring>

#include <filesystem>
#include <fstream>

#include "../test_util.h"
#include "motron/clip_io.h"
#include "motron/clip_ops.h"
#include "motron/error.h"
#include "motron/model/training_batch.h"
#include "motron/quat.h"
#include "motron/sim/mocap_import.h"
#include "motron/sim/training_data.h"
#include "motron/visibility_mask.h"

namespace motron {
namespace {

// Three sequences of N = 3 nodes with distinct rotations per frame and node.
SequenceSet synthetic_set() {
  SequenceSet set;
  set.nodes = 3;
  set.root_is_node = true;
  for (int frames : {40, 31, 25}) {
    TrainingSequence s;
    s.frames = frames;
    s.name = "seq" + std::to_string(frames);
    for (int f = 0; f < frames; ++f) {
      for (int n = 0; n < 3; ++n) {
        const Quatd q = quat_exp<double>(Vec3d(0.03 * f, 0.02 * n * f, 0.1 * n + 0.01 * f));
        for (int i = 0; i < 4; ++i) s.q.push_back(float(q[i]));
      }
      s.p.insert(s.p.end(), {0.05f * f, 0.3f, 0.9f + 0.001f * f});
    }
    set.sequences.push_back(s);
  }
  return set;
}

ModelConfig mask_model() {
  ModelConfig m;
  m.history = 6;
  m.horizon = 4;
  m.position = true;
  return m;
}

TrainConfig mask_train(double dropout) {
  TrainConfig t;
  t.batch_size = 5;
  t.seed = 777;
  t.yaw_augment = true;
  t.node_dropout = dropout;
  t.curriculum_iterations = 10;
  return t;
}

// FNV-1a over the bytes of 12 batches (all four arrays and the horizon).
uint64_t batches_hash(const SequenceSet& set, const TrainConfig& cfg) {
  BatchSampler s(&set, mask_model(), cfg);
  std::string bytes;
  TrainingBatch b;
  for (int it = 0; it < 12; ++it) {
    s.next_batch(it, &b);
    bytes.append(reinterpret_cast<const char*>(&b.T), sizeof b.T);
    for (const std::vector<float>* v : {&b.q_hist, &b.p_hist, &b.q_target, &b.p_target})
      bytes.append(reinterpret_cast<const char*>(v->data()), v->size() * sizeof(float));
  }
  return fnv1a64(bytes.data(), bytes.size());
}

// A mask per sequence that hides node `hidden` at every frame in [from, to).
void add_masks(SequenceSet* set, int hidden, int from, int to) {
  for (TrainingSequence& s : set->sequences) {
    s.visible.assign(size_t(s.frames) * set->nodes, 1);
    for (int f = from; f < std::min(to, s.frames); ++f)
      s.visible[size_t(f) * set->nodes + hidden] = 0;
  }
}

bool is_identity(const float* q) {
  return q[0] == 1.f && q[1] == 0.f && q[2] == 0.f && q[3] == 0.f;
}

// Sets without masks must keep producing the batches they produced before stored masks existed
// (long runs resume bit-identically across versions). The random draws do not depend on masks,
// so that is tested here as: masks that hide nothing, or masks that are ignored, give exactly the
// batches of the same set without masks, with and without random dropout. (Hashes pinned from
// the pre-mask code were tried and differ between builds: -O2 and -O3 contract the float maths
// differently, so they could not be kept across compilers and CPUs.)
TEST(TrainingMasks, MasksThatHideNothingOrAreIgnoredChangeNoBatch) {
  const SequenceSet plain = synthetic_set();
  for (double dropout : {0.0, 0.3}) {
    const uint64_t want = batches_hash(plain, mask_train(dropout));
    SequenceSet all_visible = synthetic_set();
    add_masks(&all_visible, 1, 0, 0);  // masks present, nothing hidden
    TrainConfig add = mask_train(dropout);
    add.stored_masks = "add";
    EXPECT_EQ(batches_hash(all_visible, add), want) << "add, dropout " << dropout;
    SequenceSet hidden = synthetic_set();
    add_masks(&hidden, 1, 0, 1000);
    TrainConfig ignore = mask_train(dropout);
    ignore.stored_masks = "ignore";
    EXPECT_EQ(batches_hash(hidden, ignore), want) << "ignore, dropout " << dropout;
  }
  // Replace without random dropout: an all-visible mask is no mask.
  SequenceSet all_visible = synthetic_set();
  add_masks(&all_visible, 1, 0, 0);
  TrainConfig replace = mask_train(0.0);
  replace.stored_masks = "replace";
  EXPECT_EQ(batches_hash(all_visible, replace), batches_hash(plain, mask_train(0.0)));
  // And the hash sees a change: hiding a node does change the batches.
  SequenceSet hidden = synthetic_set();
  add_masks(&hidden, 1, 0, 1000);
  EXPECT_NE(batches_hash(hidden, replace), batches_hash(plain, mask_train(0.0)));
}

TEST(TrainingMasks, ReplaceOccludesExactlyTheMaskedHistoryFrames) {
  SequenceSet set = synthetic_set();
  add_masks(&set, 2, 0, 1000);  // node 2 hidden everywhere
  TrainConfig t = mask_train(0.0);
  t.yaw_augment = false;
  BatchSampler s(&set, mask_model(), t);
  TrainingBatch b;
  s.next_batch(3, &b);
  const int H = b.H, N = b.N;
  for (int e = 0; e < b.B; ++e)
    for (int f = 0; f < H; ++f) {
      EXPECT_TRUE(is_identity(&b.q_hist[((size_t(e) * H + f) * N + 2) * 4]));
      EXPECT_FALSE(is_identity(&b.q_hist[((size_t(e) * H + f) * N + 1) * 4]));
    }
  // Targets are never masked: the loss sees the true future.
  for (int e = 0; e < b.B; ++e)
    for (int f = 0; f < b.T; ++f)
      EXPECT_FALSE(is_identity(&b.q_target[((size_t(e) * b.T + f) * N + 2) * 4]));
}

TEST(TrainingMasks, MaskFollowsTheWindowStart) {
  // One sequence, node 1 hidden at frames 10..12 only: the window starting at s hides history
  // frames 10 - s .. 12 - s.
  SequenceSet set = synthetic_set();
  set.sequences.resize(1);
  add_masks(&set, 1, 10, 13);
  TrainConfig t = mask_train(0.0);
  t.yaw_augment = false;
  t.batch_size = 1;
  BatchSampler s(&set, mask_model(), t);
  const int H = mask_model().history, N = 3;
  for (int it = 0; it < 29; ++it) {  // one epoch: every window once
    TrainingBatch b;
    s.next_batch_with_horizon(4, &b);
    // Identify the window by its root position (p.x = 0.05 f).
    const int start = int(std::lround(b.p_hist[0] / 0.05f));
    for (int f = 0; f < H; ++f) {
      const bool hidden = start + f >= 10 && start + f < 13;
      EXPECT_EQ(is_identity(&b.q_hist[(size_t(f) * N + 1) * 4]), hidden)
          << "window " << start << " frame " << f;
    }
  }
}

TEST(TrainingMasks, AddCombinesMaskAndRandomDropout) {
  SequenceSet with = synthetic_set(), without = synthetic_set();
  add_masks(&with, 0, 0, 1000);  // the root node hidden everywhere
  TrainConfig t = mask_train(0.5);
  t.yaw_augment = false;
  t.stored_masks = "add";
  BatchSampler a(&with, mask_model(), t), r(&without, mask_model(), t);
  TrainingBatch ba, br;
  int random_hidden = 0;
  for (int it = 0; it < 5; ++it) {
    a.next_batch(20, &ba);
    r.next_batch(20, &br);
    ASSERT_EQ(ba.q_hist.size(), br.q_hist.size());
    for (size_t i = 0; i < ba.q_hist.size(); i += 4) {
      const int node = int((i / 4) % 3);
      if (node == 0) {
        EXPECT_TRUE(is_identity(&ba.q_hist[i]));
      } else {  // the same random dropout as without a mask
        EXPECT_EQ(is_identity(&ba.q_hist[i]), is_identity(&br.q_hist[i]));
        random_hidden += is_identity(&br.q_hist[i]);
      }
    }
  }
  EXPECT_GT(random_hidden, 0);
}

TEST(TrainingMasks, WrongMaskSizeIsRefused) {
  SequenceSet set = synthetic_set();
  set.sequences[1].visible.assign(5, 1);
  EXPECT_THROW(BatchSampler(&set, mask_model(), mask_train(0)), Error);
}

TEST(VisibilityMaskFile, RoundTripAndMalformedRows) {
  VisibilityMask m;
  m.reset(3, 4);
  m.at(1, 2) = 0;
  m.at(2, 0) = 0;
  const std::string text = format_mask_csv(m, 30);
  EXPECT_EQ(text,
            "step,time_ms,dropped,mask\n0,0,0,1111\n1,33.3333333,0,1101\n2,66.6666667,0,0111\n");
  const VisibilityMask back = parse_mask_csv(text, "m.csv", 4, 3);
  EXPECT_EQ(back.visible, m.visible);
  EXPECT_DOUBLE_EQ(m.occluded_fraction(), 2.0 / 12);
  auto error_of = [](const std::string& t, int joints, int frames) {
    try {
      parse_mask_csv(t, "m.csv", joints, frames);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error_of("step,mask\n", 4, -1).find("m.csv:1: expected the header"), std::string::npos);
  EXPECT_NE(error_of("step,time_ms,dropped,mask\n0,0,0,111\n", 4, -1).find("m.csv:2: mask has 3"),
            std::string::npos);
  EXPECT_NE(error_of("step,time_ms,dropped,mask\n0,0,0,1111\n2,0,0,1111\n", 4, -1)
                .find("m.csv:3: step must be 1"),
            std::string::npos);
  EXPECT_NE(error_of("step,time_ms,dropped,mask\n0,0,0,11x1\n", 4, -1).find("m.csv:2:"),
            std::string::npos);
  EXPECT_NE(error_of("step,time_ms,dropped,mask\n0,0,0\n", 4, -1).find("4 columns"),
            std::string::npos);
  EXPECT_NE(error_of("step,time_ms,dropped,mask\n0,0,0,1111\n", 4, 2).find("1 frames, the clip 2"),
            std::string::npos);
  // A dropped frame (scenario masks.csv) hides every joint.
  const VisibilityMask d = parse_mask_csv("step,time_ms,dropped,mask\n0,0,1,1111\n", "m", 4);
  EXPECT_EQ(d.occluded_fraction(), 1.0);
}

TEST(VisibilityMaskFile, MirrorSwapsColumnsAndResampleTakesTheNearestFrame) {
  Skeleton sk;
  sk.mirror = {0, 2, 1};
  VisibilityMask m;
  m.reset(4, 3);
  m.at(0, 1) = 0;  // left hidden at frame 0
  m.at(3, 2) = 0;
  const VisibilityMask mm = mirror_mask(m, sk);
  EXPECT_EQ(mm.at(0, 2), 0);
  EXPECT_EQ(mm.at(0, 1), 1);
  EXPECT_EQ(mm.at(3, 1), 0);
  // 30 -> 25 Hz: output frame i reads source 1.2 i: 0, 1.2 -> 1, 2.4 -> 2, 3.6 -> 3 (nearest).
  const VisibilityMask r = resample_mask(m, 0, 1.2, 4);
  EXPECT_EQ(r.at(0, 1), 0);
  EXPECT_EQ(r.at(3, 2), 0);
  EXPECT_EQ(r.at(2, 2), 1);
  const VisibilityMask r2 = resample_mask(m, 1, 2, 2);  // phase 1 of a decimation by 2: 1, 3
  EXPECT_EQ(r2.at(0, 1), 1);
  EXPECT_EQ(r2.at(1, 2), 0);
}

// An augmented folder made by hand: clips/00000.mclip (the 30 Hz demo walk) and a mask that
// hides the left arm's first dynamic joint at frames 30..59.
TEST(TrainingMasks, LoaderReadsStoredMasksThroughMirrorAndResampling) {
  const std::string dir = test::scratch_dir("aug_loader");
  namespace fs = std::filesystem;
  fs::create_directories(dir + "/clips");
  fs::create_directories(dir + "/masks");
  const Clip clip =
      sim::import_clip(test::source_path("assets/mocap/dataset-2_walk_normal_001.bvh.gz"));
  save_clip(clip, dir + "/clips/00000.mclip");
  const Skeleton& sk = clip.skeleton;
  int left = -1;
  for (int j = 1; j < sk.num_joints(); ++j)
    if (sk.joints[j] == "UpperArm_L") left = j;
  ASSERT_GT(left, 0);
  ASSERT_NE(sk.mirror[left], left);
  ASSERT_FALSE(sk.is_static[left]);
  ASSERT_GT(left, 0);
  VisibilityMask m;
  m.reset(clip.num_frames(), clip.num_joints());
  for (int f = 30; f < 60; ++f) m.at(f, left) = 0;
  write_file_atomically(dir + "/masks/00000.mask.csv", format_mask_csv(m, clip.fps));
  // Without the manifest the folder is plain clips: no mask.
  SequenceSet plain = sim::load_training_sequences({dir}, sk, 25, true, 1);
  ASSERT_EQ(plain.sequences.size(), 2u);
  EXPECT_FALSE(plain.sequences[0].has_mask());
  std::ofstream(dir + "/augment.yaml") << "format: motron-augment\nversion: 1\n";
  SequenceSet set = sim::load_training_sequences({dir}, sk, 25, true, 1);
  ASSERT_EQ(set.sequences.size(), 2u);
  const std::vector<int> dyn = sk.dynamic_joints();
  auto node_of = [&](int joint) {
    return int(std::find(dyn.begin(), dyn.end(), joint) - dyn.begin());
  };
  const int N = set.nodes;
  for (int mirrored = 0; mirrored < 2; ++mirrored) {
    const TrainingSequence& s = set.sequences[mirrored];
    ASSERT_TRUE(s.has_mask());
    const int node = node_of(mirrored ? sk.mirror[left] : left);
    int hidden = 0;
    for (int f = 0; f < s.frames; ++f) {
      // 25 Hz frame f reads 30 Hz frame 1.2 f: hidden for 30 <= round(1.2 f) < 60.
      const long src = std::lround(1.2 * f);
      EXPECT_EQ(s.visible[size_t(f) * N + node], (src >= 30 && src < 60) ? 0 : 1) << f;
      for (int n = 0; n < N; ++n) hidden += n != node && !s.visible[size_t(f) * N + n];
    }
    EXPECT_EQ(hidden, 0);
  }
  // Another format version is refused, naming the file.
  std::ofstream(dir + "/augment.yaml") << "format: motron-augment\nversion: 2\n";
  try {
    sim::load_training_sequences({dir}, sk, 25, false, 1);
    ADD_FAILURE() << "version 2 accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("augment.yaml:2"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace motron
