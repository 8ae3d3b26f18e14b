// Windows, horizon schedule, augmentations and the resumable data order of the trainer.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <vector>

#include "motron/error.h"
#include "motron/model/train_rng.h"
#include "motron/model/training_batch.h"
#include "motron/quat.h"

namespace motron {
namespace {

// Two sequences of N = 2 nodes; node 0 rotates about z, positions march along x.
SequenceSet synthetic(int frames0, int frames1) {
  SequenceSet set;
  set.nodes = 2;
  set.root_is_node = true;
  for (int frames : {frames0, frames1}) {
    TrainingSequence s;
    s.frames = frames;
    for (int f = 0; f < frames; ++f) {
      const Quatd a = quat_exp<double>(Vec3d(0, 0, 0.05 * f));
      const Quatd b = quat_exp<double>(Vec3d(0.02 * f, 0, 0));
      for (const Quatd& q : {a, b})
        for (int i = 0; i < 4; ++i) s.q.push_back(float(q[i]));
      s.p.insert(s.p.end(), {0.1f * f, 1.0f, 0.9f});
    }
    set.sequences.push_back(s);
  }
  return set;
}

ModelConfig small_model() {
  ModelConfig m;
  m.history = 4;
  m.horizon = 3;
  m.position = true;
  return m;
}

TEST(TrainRng, DeterministicUniformAndSerialisable) {
  TrainRng a(42), b(42);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(a.next_u64(), b.next_u64());
  std::set<uint64_t> seen;
  double sum = 0;
  for (int i = 0; i < 20000; ++i) {
    const uint64_t k = a.uniform_int(7);
    ASSERT_LT(k, 7u);
    seen.insert(k);
    const double u = a.uniform01();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
  }
  EXPECT_EQ(seen.size(), 7u);
  EXPECT_NEAR(sum / 20000, 0.5, 0.01);
  TrainRng c;
  c.from_text(a.to_text());
  EXPECT_TRUE(c == a);
  EXPECT_EQ(c.next_u64(), a.next_u64());
  EXPECT_THROW(c.from_text("1 2 x"), Error);
}

TEST(TrainingBatch, WindowsLeaveOutTheLastStart) {
  const SequenceSet set = synthetic(10, 7);
  // Length 7: sequence 0 has starts 0..2 (3 = 10 - 7 is left out), sequence 1 none (7 - 7 - 1 < 0).
  const std::vector<WindowRef> w = make_windows(set, 7);
  ASSERT_EQ(w.size(), 3u);
  EXPECT_EQ(w[0].sequence, 0);
  EXPECT_EQ(w[2].start, 2);
  EXPECT_EQ(make_windows(set, 5).size(), 5u + 2u);
}

TEST(TrainingBatch, CurriculumAndHorizonBound) {
  EXPECT_DOUBLE_EQ(curriculum_factor(0, 10000), 1.0);
  EXPECT_NEAR(curriculum_factor(5000, 10000), 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(curriculum_factor(10000, 10000), 0.0);
  EXPECT_DOUBLE_EQ(curriculum_factor(3, 0), 0.0);
  EXPECT_EQ(horizon_bound(0, 10000, 100), 1);  // p = max(round(0), 1)
  EXPECT_EQ(horizon_bound(5000, 10000, 100), 50);
  EXPECT_EQ(horizon_bound(20000, 10000, 100), 100);
  EXPECT_EQ(horizon_bound(7, 0, 25), 25);
}

TEST(TrainingBatch, RandomHorizonCoversOneToTmaxInclusive) {
  const SequenceSet set = synthetic(40, 30);
  TrainConfig cfg;
  cfg.batch_size = 2;
  cfg.yaw_augment = false;
  BatchSampler s(&set, small_model(), cfg);
  std::set<int> seen;
  TrainingBatch b;
  for (int i = 0; i < 200; ++i) {
    s.next_batch(i, &b);
    seen.insert(b.T);
    ASSERT_EQ(b.q_target.size(), size_t(2) * b.T * 2 * 4);
  }
  EXPECT_EQ(seen, (std::set<int>{1, 2, 3}));  // T_max = 3 is trained (spec 12.3)
}

// The horizon tests' data and model: T_max = 10, one window per batch, no rotation.
struct HorizonCase {
  SequenceSet set = synthetic(60, 50);
  ModelConfig m = small_model();
  TrainConfig cfg;
  HorizonCase() {
    m.horizon = 10;
    cfg.batch_size = 1;
    cfg.yaw_augment = false;
  }
};

TEST(TrainingBatch, ShortHorizonShareCapsThatShareOfBatches) {
  HorizonCase c;
  const SequenceSet& set = c.set;
  const ModelConfig& m = c.m;
  TrainConfig& cfg = c.cfg;
  cfg.short_horizon_share = 0.5;
  cfg.short_horizon_max = 2;
  BatchSampler s(&set, m, cfg);
  TrainingBatch b;
  int counts[11] = {0};
  const int n = 4000;
  for (int i = 0; i < n; ++i) {
    s.next_batch(i, &b);
    ASSERT_GE(b.T, 1);
    ASSERT_LE(b.T, 10);
    ++counts[b.T];
  }
  // Half the batches draw from U{1..2}, half from U{1..10}: P(T' = 1) = 0.5/2 + 0.5/10 = 0.3,
  // P(T' = 5) = 0.05 (binomial std about 0.007 and 0.003 at n = 4000).
  EXPECT_NEAR(counts[1] / double(n), 0.30, 0.03);
  EXPECT_NEAR(counts[2] / double(n), 0.30, 0.03);
  EXPECT_NEAR(counts[5] / double(n), 0.05, 0.015);
  EXPECT_GT(counts[10], 0);  // the full horizon is still trained

  cfg.short_horizon_share = 1.0;  // every batch capped
  BatchSampler all(&set, m, cfg);
  for (int i = 0; i < 200; ++i) {
    all.next_batch(i, &b);
    ASSERT_LE(b.T, 2);
  }
}

TEST(TrainingBatch, ShortHorizonShareOffKeepsTheReferenceSchedule) {
  // Share 0 must leave the RNG stream as it was before the option existed, so that runs resumed
  // from older checkpoints go on bit-identically. The horizons below were printed by the sampler
  // of commit 558ee51 (before the option) for this set, model and seed.
  HorizonCase hc;
  const SequenceSet& set = hc.set;
  const ModelConfig& m = hc.m;
  TrainConfig& cfg = hc.cfg;
  const std::vector<int> before = {5, 5, 4, 4, 9, 5, 10, 8, 1, 6, 3, 9,
                                   1, 2, 3, 9, 3, 10, 10, 4, 3, 4, 10, 1};
  BatchSampler off(&set, m, cfg);
  cfg.short_horizon_share = 1e-300;  // never caps, but spends a draw per batch
  BatchSampler drawing(&set, m, cfg);
  TrainingBatch a, c;
  std::vector<int> got, drawn;
  for (int i = 0; i < int(before.size()); ++i) {
    off.next_batch(i, &a);
    drawing.next_batch(i, &c);
    got.push_back(a.T);
    drawn.push_back(c.T);
  }
  EXPECT_EQ(got, before);
  EXPECT_NE(drawn, before);
}

TEST(TrainingBatch, CopiesWindowFramesWithoutAugmentation) {
  const SequenceSet set = synthetic(12, 12);
  TrainConfig cfg;
  cfg.batch_size = 1;
  cfg.yaw_augment = false;
  BatchSampler s(&set, small_model(), cfg);
  TrainingBatch b;
  s.next_batch_with_horizon(3, &b);
  // Recover the window from the position x = 0.1 f of the first history frame.
  const int start = static_cast<int>(std::lround(b.p_hist[0] / 0.1f));
  for (int f = 0; f < 4; ++f) EXPECT_NEAR(b.p_hist[f * 3], 0.1f * (start + f), 1e-6);
  for (int t = 0; t < 3; ++t) EXPECT_NEAR(b.p_target[t * 3], 0.1f * (start + 4 + t), 1e-6);
  const Quatd a = quat_exp<double>(Vec3d(0, 0, 0.05 * (start + 4)));
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(b.q_target[i], a[i], 1e-6);  // node 0, target frame 0
}

TEST(TrainingBatch, YawRotatesRootNodeAndPositionsOnly) {
  const SequenceSet set = synthetic(12, 12);
  TrainConfig cfg;
  cfg.batch_size = 1;
  cfg.yaw_augment = true;
  BatchSampler s(&set, small_model(), cfg);
  TrainingBatch b;
  s.next_batch_with_horizon(3, &b);
  // Height unchanged, horizontal distance from the axis preserved.
  for (int f = 0; f < 4; ++f) {
    EXPECT_NEAR(b.p_hist[f * 3 + 2], 0.9f, 1e-6);
  }
  // Node 0 stays a rotation about z (yaw composes with yaw), node 1 is untouched (about x).
  for (int f = 0; f < 4; ++f) {
    const float* q0 = &b.q_hist[(f * 2 + 0) * 4];
    const float* q1 = &b.q_hist[(f * 2 + 1) * 4];
    EXPECT_NEAR(q0[1], 0, 1e-6);
    EXPECT_NEAR(q0[2], 0, 1e-6);
    EXPECT_NEAR(q0[0] * q0[0] + q0[3] * q0[3], 1, 1e-5);
    EXPECT_NEAR(q1[2], 0, 1e-6);
    EXPECT_NEAR(q1[3], 0, 1e-6);
    EXPECT_GE(q1[0], 0.99f);
  }
  // Original frame-0 position (0.1 s, 1, 0.9): its distance from the axis gives the start s.
  const double h = std::hypot(b.p_hist[0], b.p_hist[1]);
  const double start = std::sqrt(h * h - 1) / 0.1;
  EXPECT_NEAR(start, std::round(start), 1e-3);
  // Steps keep their length (0.1 per frame); the original step is along +x, so its heading is
  // the yaw angle a. Node 0 was Exp(0.05 s e_z) and is now Exp((a + 0.05 s) e_z).
  const float dx = b.p_hist[3] - b.p_hist[0], dy = b.p_hist[4] - b.p_hist[1];
  EXPECT_NEAR(std::hypot(dx, dy), 0.1f, 1e-5);
  const double a = std::atan2(dy, dx);
  const double node_yaw = 2 * std::atan2(b.q_hist[3], b.q_hist[0]);
  EXPECT_NEAR(wrap_angle(node_yaw - 0.05 * std::round(start) - a), 0.0, 1e-4);
}

TEST(TrainingBatch, NodeDropoutOccludesATrailingStretchWithIdentity) {
  const SequenceSet set = synthetic(40, 40);
  TrainConfig cfg;
  cfg.batch_size = 16;
  cfg.yaw_augment = false;
  cfg.node_dropout = 1.0;  // every node occluded: the stretch is visible on all of them
  BatchSampler s(&set, small_model(), cfg);
  TrainingBatch b;
  s.next_batch_with_horizon(2, &b);
  std::set<int> lengths;
  for (int e = 0; e < 16; ++e) {
    int k = 0;
    for (int f = 3; f >= 0; --f) {
      const float* q = &b.q_hist[((e * 4 + f) * 2 + 1) * 4];
      if (q[0] == 1.f && q[1] == 0.f && q[2] == 0.f && q[3] == 0.f)
        ++k;
      else
        break;
    }
    // k >= 1 (spec 12.4), and the frames before the stretch are untouched: node 1 still holds
    // the sequence's rotation Exp(0.02 f e_x), f recovered from the position x = 0.1 f.
    lengths.insert(k);
    EXPECT_GE(k, 1);
    const int start = static_cast<int>(std::lround(b.p_hist[e * 4 * 3] / 0.1f));
    for (int f = 0; f < 4 - k; ++f) {
      const Quatd want = quat_exp<double>(Vec3d(0.02 * (start + f), 0, 0));
      const float* q = &b.q_hist[((e * 4 + f) * 2 + 1) * 4];
      for (int c = 0; c < 4; ++c) EXPECT_NEAR(q[c], want[c], 1e-6) << "element " << e << " f " << f;
    }
  }
  EXPECT_GE(lengths.size(), 2u);  // k drawn per batch element
  // Targets are never occluded.
  for (int e = 0; e < 16; ++e) EXPECT_LT(b.q_target[((e * 2 + 0) * 2 + 1) * 4], 1.f);
}

// model.occluded_start = last-visible: node dropout gives the encoder the identity exactly as in
// the paper's mode (same data, same random numbers), and the decoder start of an occluded node
// is its last visible value (the frame before the stretch), or the mean rotation when the whole
// history is occluded; visible nodes start at q_{H-1}.
TEST(TrainingBatch, LastVisibleStartUnderNodeDropout) {
  const SequenceSet set = synthetic(40, 40);
  TrainConfig cfg;
  cfg.batch_size = 32;
  cfg.yaw_augment = false;
  cfg.node_dropout = 0.5;
  ModelConfig paper = small_model();
  ModelConfig lv = small_model();
  lv.occluded_start = "last-visible";
  lv.occluded_start_mean = mean_node_rotations(set);
  ASSERT_EQ(lv.occluded_start_mean.size(), 8u);
  BatchSampler a(&set, paper, cfg), b(&set, lv, cfg);
  TrainingBatch ba, bb;
  a.next_batch(0, &ba);
  b.next_batch(0, &bb);
  EXPECT_FALSE(ba.has_start());
  ASSERT_TRUE(bb.has_start());
  EXPECT_EQ(ba.T, bb.T);
  EXPECT_EQ(ba.q_hist, bb.q_hist);  // the encoder input is the paper's
  EXPECT_EQ(ba.q_target, bb.q_target);
  const int H = 4, N = 2;
  int held = 0, whole = 0;
  for (int e = 0; e < 32; ++e)
    for (int n = 0; n < N; ++n) {
      auto q = [&](int f) { return &bb.q_hist[((size_t(e) * H + f) * N + n) * 4]; };
      auto is_id = [](const float* x) { return x[0] == 1.f && x[1] == 0.f && x[2] == 0.f && x[3] == 0.f; };
      const float* st = &bb.q_start[(size_t(e) * N + n) * 4];
      // The synthetic rotations are the identity only at frame 0 of a sequence, so an identity
      // input after it is an occluded one (window start from the position x = 0.1 f).
      const int start = static_cast<int>(std::lround(bb.p_hist[size_t(e) * H * 3] / 0.1f));
      const bool occluded_now = is_id(q(H - 1));
      EXPECT_EQ(bb.start_held[size_t(e) * N + n], occluded_now ? 1 : 0);
      if (!occluded_now) {
        for (int c = 0; c < 4; ++c) EXPECT_EQ(st[c], q(H - 1)[c]);
        continue;
      }
      ++held;
      int f = H - 1;
      while (f >= 0 && is_id(q(f))) --f;
      if (f < 0 && start == 0) continue;  // frame 0 may be seen (the identity) or occluded
      if (f >= 0) {
        for (int c = 0; c < 4; ++c) EXPECT_EQ(st[c], q(f)[c]) << e << " " << n;
      } else {
        ++whole;
        for (int c = 0; c < 4; ++c)
          EXPECT_NEAR(st[c], lv.occluded_start_mean[size_t(n) * 4 + c], 1e-6);
      }
    }
  EXPECT_GT(held, 0);
  EXPECT_GT(whole, 0);
  // Validation batches are never occluded: no start.
  EXPECT_FALSE(make_validation_batches(set, lv, 4, 1)[0].has_start());
}

TEST(TrainingBatch, MeanNodeRotationsIsTheQuaternionMean) {
  SequenceSet set;
  set.nodes = 1;
  TrainingSequence s;
  s.frames = 3;
  // Rotations about x by 0.1, 0.2, 0.3 rad, one stored as -q: the mean is about x by 0.2.
  for (double a : {0.1, 0.2, 0.3}) {
    Quatd q = quat_exp<double>(Vec3d(a, 0, 0));
    if (a == 0.2) q = -q;
    for (int c = 0; c < 4; ++c) s.q.push_back(float(q[c]));
    s.p.insert(s.p.end(), {0.f, 0.f, 0.f});
  }
  set.sequences.push_back(s);
  const std::vector<double> m = mean_node_rotations(set);
  const Quatd want = quat_exp<double>(Vec3d(0.2, 0, 0));
  for (int c = 0; c < 4; ++c) EXPECT_NEAR(m[c], want[c], 1e-3);
  EXPECT_GE(m[0], 0);
}

TEST(TrainingBatch, EpochsVisitEveryWindowOnceAndStateResumes) {
  const SequenceSet set = synthetic(20, 15);
  TrainConfig cfg;
  cfg.batch_size = 3;
  cfg.yaw_augment = true;
  BatchSampler a(&set, small_model(), cfg);
  const int64_t W = a.num_windows();
  EXPECT_EQ(W, (20 - 7) + (15 - 7));
  // One epoch's worth of position-x fingerprints covers each window once (sequence 1 differs
  // from sequence 0 only by index, so count starts via p.x = 0.1 * start, per sequence twice).
  TrainingBatch b;
  for (int i = 0; i < 4; ++i) a.next_batch(i, &b);
  const SamplerState st = a.state();
  std::vector<float> expect;
  for (int i = 4; i < 30; ++i) {  // crosses epoch boundaries
    a.next_batch(i, &b);
    expect.insert(expect.end(), b.q_hist.begin(), b.q_hist.end());
    expect.push_back(float(b.T));
  }
  BatchSampler c(&set, small_model(), cfg);
  c.set_state(st);
  std::vector<float> got;
  for (int i = 4; i < 30; ++i) {
    c.next_batch(i, &b);
    got.insert(got.end(), b.q_hist.begin(), b.q_hist.end());
    got.push_back(float(b.T));
  }
  EXPECT_EQ(got, expect);  // bit-identical continuation
}

TEST(TrainingBatch, EpochIsAPermutation) {
  const SequenceSet set = synthetic(30, 7);  // sequence 1 is too short for a window
  TrainConfig cfg;
  cfg.batch_size = 1;
  cfg.yaw_augment = false;
  ModelConfig m = small_model();
  BatchSampler s(&set, m, cfg);
  ASSERT_EQ(s.num_windows(), 30 - 7);
  std::multiset<int> starts;
  TrainingBatch b;
  for (int i = 0; i < s.num_windows(); ++i) {
    s.next_batch_with_horizon(1, &b);
    starts.insert(static_cast<int>(std::lround(b.p_hist[0] / 0.1f)));
  }
  for (int st = 0; st < 23; ++st) EXPECT_EQ(starts.count(st), 1u) << st;
}

TEST(TrainingBatch, ValidationBatchesAreFixedAndFullHorizon) {
  const SequenceSet set = synthetic(30, 30);
  const std::vector<TrainingBatch> v = make_validation_batches(set, small_model(), 4, 3);
  ASSERT_EQ(v.size(), 3u);
  EXPECT_EQ(v[0].T, 3);
  EXPECT_EQ(v[0].B, 4);
  EXPECT_EQ(v[0].p_hist[0], 0.0f);                       // first window
  EXPECT_NEAR(v[2].p_hist[3 * 4 * 3], 0.1f * 22, 1e-5);  // last window: sequence 1, start 22
  EXPECT_TRUE(make_validation_batches(synthetic(5, 5), small_model(), 4, 3).empty());
}

TEST(TrainingBatch, NoWindowIsAnError) {
  const SequenceSet set = synthetic(7, 5);
  EXPECT_THROW(BatchSampler(&set, small_model(), TrainConfig{}), Error);
}

}  // namespace
}  // namespace motron
