// Decision 12.2 (revised 2026-12-16): per window and joint, w >= 0 at the present frame and
// sign continuity outwards, in training batches, validation batches and every forecast query.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "../../test_util.h"
#include "motron/model/training_batch.h"
#include "motron/model/window_signs.h"
#include "motron/quat.h"
#include "motron/sim/training_data.h"

namespace motron {
namespace {

float dot4(const float* a, const float* b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
}

// Checks the rule on one window ([H][N][4] and [T][N][4]); returns the number of violations.
int violations(const float* h, int H, const float* y, int T, int N) {
  int bad = 0;
  for (int n = 0; n < N; ++n) {
    const float* present = h + (size_t(H - 1) * N + n) * 4;
    bad += present[0] < 0;
    for (int s = 0; s + 1 < H; ++s)
      bad += dot4(h + (size_t(s) * N + n) * 4, h + (size_t(s + 1) * N + n) * 4) < 0;
    const float* prev = present;
    for (int t = 0; t < T; ++t) {
      const float* q = y + (size_t(t) * N + n) * 4;
      bad += dot4(q, prev) < 0;
      prev = q;
    }
  }
  return bad;
}

TEST(WindowSigns, AnchorsAtThePresentAndKeepsContinuityBothWays) {
  // One joint turning through 180 degrees about x: continuous from the first frame, w goes
  // negative at the end; the rule flips the whole window so that the present has w >= 0.
  const int H = 6, T = 3;
  std::vector<float> h(H * 4), y(T * 4);
  for (int s = 0; s < H + T; ++s) {
    const Quatd q = quat_exp<double>(Vec3d(0.7 * s, 0, 0));  // angle 0.7 s, w = cos(0.35 s)
    float* dst = s < H ? &h[s * 4] : &y[(s - H) * 4];
    for (int c = 0; c < 4; ++c) dst[c] = float(q[c]);
  }
  ASSERT_LT(h[(H - 1) * 4], 0.f);  // cos(1.75) < 0: the present frame starts in the -w half
  const std::vector<float> h0 = h, y0 = y;
  anchor_window_signs(h.data(), H, y.data(), T, 1);
  EXPECT_EQ(violations(h.data(), H, y.data(), T, 1), 0);
  for (int i = 0; i < H * 4; ++i) EXPECT_FLOAT_EQ(h[i], -h0[i]);  // one global flip here
  for (int i = 0; i < T * 4; ++i) EXPECT_FLOAT_EQ(y[i], -y0[i]);
}

TEST(WindowSigns, ZeroWUsesTheFirstNonZeroComponent) {
  float q[4] = {0.f, 0.f, -1.f, 0.f};
  anchor_hemisphere(q);
  EXPECT_EQ(q[2], 1.f);
  float r[4] = {0.f, 0.6f, -0.8f, 0.f};
  anchor_hemisphere(r);
  EXPECT_EQ(r[1], 0.6f);
  EXPECT_EQ(r[2], -0.8f);
}

TEST(WindowSigns, IdentityFromDropoutIsAnchoredToo) {
  // An occluded joint (identity, w = 1) in the last frames keeps w = 1 at the present, and the
  // earlier real rotations are made continuous with it.
  const int H = 4;
  std::vector<float> h = {
      -0.9f, 0.435889894f, 0, 0, -0.95f, 0.312249899f, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};
  anchor_window_signs(h.data(), H, static_cast<float*>(nullptr), 0, 1);
  EXPECT_EQ(h[12], 1.f);
  EXPECT_GT(h[0], 0.f);
  EXPECT_GT(h[4], 0.f);
  EXPECT_EQ(violations(h.data(), H, nullptr, 0, 1), 0);
}

// A real clip where the first rule (the clip's stored signs, continuous from its first frame)
// puts some joint at w < 0 at the present frame of many windows: every training and
// validation window follows the new rule and holds the same rotations up to sign.
void check_real_data(const std::string& path, const Skeleton& skel, int* old_rule_negative) {
  ModelConfig model;
  model.history = 50;
  model.horizon = 25;
  model.position = false;
  TrainConfig cfg;
  cfg.batch_size = 64;
  cfg.seed = 7;
  cfg.node_dropout = 0.3;  // identities go in before the anchor
  const SequenceSet set = sim::load_training_sequences({path}, skel, 25.0, false, 1);
  ASSERT_GT(set.sequences.size(), 0u);
  const int N = set.nodes, H = model.history;
  // The first rule, measured on the stored sequence: present frames with some w < 0.
  int negative = 0;
  const std::vector<WindowRef> windows = make_windows(set, H + model.horizon);
  for (const WindowRef& w : windows) {
    const TrainingSequence& s = set.sequences[size_t(w.sequence)];
    for (int n = 0; n < N; ++n)
      if (s.q[(size_t(w.start + H - 1) * N + n) * 4] < 0) {
        ++negative;
        break;
      }
  }
  *old_rule_negative = negative;
  BatchSampler sampler(&set, model, cfg);
  TrainingBatch b;
  for (int it = 0; it < 20; ++it) {
    sampler.next_batch(it, &b);
    const size_t fh = size_t(b.H) * N * 4, ft = size_t(b.T) * N * 4;
    for (int e = 0; e < b.B; ++e)
      ASSERT_EQ(violations(b.q_hist.data() + e * fh, b.H, b.q_target.data() + e * ft, b.T, N), 0)
          << "batch " << it << " element " << e;
  }
  for (const TrainingBatch& v : make_validation_batches(set, model, 16, 4)) {
    const size_t fh = size_t(v.H) * N * 4, ft = size_t(v.T) * N * 4;
    for (int e = 0; e < v.B; ++e)
      ASSERT_EQ(violations(v.q_hist.data() + e * fh, v.H, v.q_target.data() + e * ft, v.T, N), 0);
  }
}

TEST(WindowSigns, H36mS1WindowsHaveNonNegativeWAtThePresent) {
  MOTRON_REQUIRE_SHARED(path, "h36m/S1");
  int negative = 0;
  check_real_data(path, h36m_skeleton(), &negative);
  // The case the revision is about: the first rule gave w < 0 at the present in many windows.
  EXPECT_GT(negative, 1000);
  std::printf("S1 windows with some joint at w < 0 at the present under the first rule: %d\n",
              negative);
}

}  // namespace
}  // namespace motron
