// The evaluator's history occlusion (node dropout on held-out windows): the draw follows the
// training process's law, occluded entries are what each forecaster's convention says, and
// evaluate_windows hands every forecaster the same occlusion.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "motron/error.h"
#include "motron/eval/baselines.h"
#include "motron/eval/evaluator.h"
#include "motron/eval/history_occlusion.h"
#include "motron/metrics/metric_table.h"

namespace motron {
namespace {

// A root (static) with a chain of `dynamic` joints, every joint turning at its own rate.
Clip turning_clip(int dynamic, int frames) {
  Clip c;
  Skeleton& s = c.skeleton;
  s.name = "turning";
  for (int j = 0; j <= dynamic; ++j) {
    s.joints.push_back("J" + std::to_string(j));
    s.parents.push_back(j - 1);
    s.offsets.push_back(j == 0 ? Vec3d::Zero() : Vec3d(0.1, 0, 0));
    s.is_static.push_back(j == 0);
    s.mirror.push_back(j);
  }
  c.fps = 25;
  c.source = "turning";
  c.resize(frames);
  for (int f = 0; f < frames; ++f)
    for (int j = 1; j <= dynamic; ++j)
      c.rotation(f, j) = quat_axis_angle<double>(Vec3d::UnitZ(), 0.01 * j * (f + 1));
  return c;
}

bool is_identity(const Quatd& q) {
  return q == quat_identity<double>();
}

TEST(HistoryOcclusion, DrawFollowsTheNodeDropoutLaw) {
  const Skeleton s = turning_clip(10, 1).skeleton;
  const int H = 50, draws = 4000;
  double occluded = 0, k_sum = 0;
  int k_min = H, k_max = 0;
  for (int i = 0; i < draws; ++i) {
    const HistoryOcclusion o = draw_history_occlusion(s, H, 0.3, window_seed(7, i));
    for (int j : o.joints) ASSERT_FALSE(s.is_static[j]) << "a static joint was occluded";
    occluded += o.joints.size();
    k_sum += o.frames;
    k_min = std::min(k_min, o.frames);
    k_max = std::max(k_max, o.frames);
  }
  // 40,000 Bernoulli(0.3) draws: sd 0.0023, so 0.01 is four sigma.
  EXPECT_NEAR(occluded / (10.0 * draws), 0.3, 0.01);
  // k ~ U{1..50}: mean 25.5, sd of the mean 0.23.
  EXPECT_NEAR(k_sum / draws, 25.5, 1.0);
  EXPECT_EQ(k_min, 1);
  EXPECT_EQ(k_max, H);
}

TEST(HistoryOcclusion, DrawIsReproducibleAndHonoursTheExtremes) {
  const Skeleton s = turning_clip(6, 1).skeleton;
  const HistoryOcclusion a = draw_history_occlusion(s, 20, 0.5, 123);
  const HistoryOcclusion b = draw_history_occlusion(s, 20, 0.5, 123);
  EXPECT_EQ(a.frames, b.frames);
  EXPECT_EQ(a.joints, b.joints);
  EXPECT_TRUE(draw_history_occlusion(s, 20, 0.0, 123).empty());
  EXPECT_EQ(draw_history_occlusion(s, 20, 1.0, 123).joints, s.dynamic_joints());
  EXPECT_THROW(draw_history_occlusion(s, 20, 1.5, 1), Error);
  EXPECT_THROW(draw_history_occlusion(s, 20, -0.1, 1), Error);
  EXPECT_THROW(draw_history_occlusion(s, 0, 0.5, 1), Error);
}

TEST(HistoryOcclusion, ApplyReplacesExactlyTheStretch) {
  const Clip c = turning_clip(3, 30);
  HistoryOcclusion occ;
  occ.frames = 4;
  occ.joints = {1, 3};
  const PoseSequence raw = slice_clip(c, 10, 8);  // frames 10..17, present 17
  const Quatd* seen = &c.rotation(17 - 4, 0);

  PoseSequence id = raw, held = raw, never = raw;
  apply_history_occlusion(occ, OccludedInput::kIdentity, seen, &id);
  apply_history_occlusion(occ, OccludedInput::kHoldLastVisible, seen, &held);
  apply_history_occlusion(occ, OccludedInput::kHoldLastVisible, nullptr, &never);
  for (int f = 0; f < 8; ++f)
    for (int j = 0; j < 4; ++j) {
      const bool hit = f >= 4 && (j == 1 || j == 3);
      if (!hit) {
        EXPECT_EQ(id.pose(f)[j], raw.pose(f)[j]) << f << " " << j;
        EXPECT_EQ(held.pose(f)[j], raw.pose(f)[j]) << f << " " << j;
        continue;
      }
      EXPECT_TRUE(is_identity(id.pose(f)[j]));
      EXPECT_EQ(held.pose(f)[j], c.rotation(13, j));
      EXPECT_TRUE(is_identity(never.pose(f)[j]));
    }
  // The mask records the stretch in every mode (a last-visible Motron reads it).
  EXPECT_TRUE(raw.visible.empty());
  for (const PoseSequence* s : {&id, &held, &never}) {
    ASSERT_EQ(s->visible.size(), size_t(8 * 4));
    for (int f = 0; f < 8; ++f)
      for (int j = 0; j < 4; ++j)
        EXPECT_EQ(s->visible[size_t(f) * 4 + j], (f >= 4 && (j == 1 || j == 3)) ? 0 : 1) << f << j;
  }
  // A stretch longer than the history covers all of it.
  occ.frames = 50;
  PoseSequence all = raw;
  apply_history_occlusion(occ, OccludedInput::kIdentity, nullptr, &all);
  for (int f = 0; f < 8; ++f) EXPECT_TRUE(is_identity(all.pose(f)[3]));
  occ.joints = {4};
  EXPECT_THROW(apply_history_occlusion(occ, OccludedInput::kIdentity, nullptr, &all), Error);
}

// Records the history of every query; predicts zero velocity.
class RecordingForecaster : public PoseForecaster {
 public:
  RecordingForecaster(int history, OccludedInput input) : H_(history), input_(input) {}
  std::string name() const override { return "recording"; }
  int history_frames() const override { return H_; }
  OccludedInput occluded_input() const override { return input_; }
  Forecast predict(const PoseSequence& history, int steps) const override {
    seen.push_back(history);
    return ZeroVelocityForecaster().predict(history, steps);
  }
  mutable std::vector<PoseSequence> seen;

 private:
  int H_;
  OccludedInput input_;
};

TEST(HistoryOcclusion, EvaluatorGivesEveryForecasterTheSameDraw) {
  const Clip c = turning_clip(5, 60);
  std::vector<EvalWindow> windows;
  for (int p = 20; p < 50; p += 3) windows.push_back({0, p, "turning"});
  RecordingForecaster motron_like(20, OccludedInput::kIdentity);
  RecordingForecaster baseline_like(1, OccludedInput::kHoldLastVisible);
  EvalOptions opt;
  opt.steps = 5;
  opt.occlusion_rate = 0.5;
  opt.occlusion_seed = 99;
  MetricTable table;
  evaluate_windows({&c}, windows, {&motron_like, &baseline_like}, opt, &table);
  ASSERT_EQ(motron_like.seen.size(), windows.size());
  int identity_entries = 0, held_entries = 0;
  for (size_t w = 0; w < windows.size(); ++w) {
    // The stretch is drawn against the longest history (20), for both forecasters.
    const HistoryOcclusion occ =
        draw_history_occlusion(c.skeleton, 20, 0.5, window_seed(opt.occlusion_seed, w));
    const int present = windows[w].present;
    const PoseSequence& a = motron_like.seen[w];
    const PoseSequence& b = baseline_like.seen[w];
    for (int f = 0; f < 20; ++f)
      for (int j = 0; j < 6; ++j) {
        const bool hit = f >= 20 - occ.frames &&
                         std::find(occ.joints.begin(), occ.joints.end(), j) != occ.joints.end();
        const Quatd truth = c.rotation(present - 19 + f, j);
        if (hit) ++identity_entries;
        EXPECT_EQ(a.pose(f)[j], hit ? quat_identity<double>() : truth) << w << " " << f;
      }
    for (int j = 0; j < 6; ++j) {
      const bool hit = std::find(occ.joints.begin(), occ.joints.end(), j) != occ.joints.end();
      if (hit) ++held_entries;
      EXPECT_EQ(b.pose(0)[j], c.rotation(hit ? present - occ.frames : present, j)) << w;
    }
  }
  EXPECT_GT(identity_entries, 0);
  EXPECT_GT(held_entries, 0);

  // Without occlusion, the raw slices.
  motron_like.seen.clear();
  baseline_like.seen.clear();
  opt.occlusion_rate = 0;
  evaluate_windows({&c}, windows, {&motron_like, &baseline_like}, opt, &table);
  for (size_t w = 0; w < windows.size(); ++w)
    EXPECT_EQ(motron_like.seen[w].rotations, slice_clip(c, windows[w].present - 19, 20).rotations);
  opt.occlusion_rate = 2;
  EXPECT_THROW(evaluate_windows({&c}, windows, {&motron_like}, opt, &table), Error);
}

// The group metrics in closed form: every joint occluded, zero velocity holding frame present-k,
// so joint j (turning 0.01 j rad per frame) is off by 0.01 j (k + t) at step t; the mean over
// joints 1..5 is 0.03 (k + t).
TEST(HistoryOcclusion, GroupErrorsInClosedForm) {
  const Clip c = turning_clip(5, 80);
  std::vector<EvalWindow> windows;
  for (int p = 30; p < 55; p += 5) windows.push_back({0, p, "turning"});
  ZeroVelocityForecaster zv;
  EvalOptions opt;
  opt.steps = 4;
  opt.occlusion_rate = 1;
  opt.occlusion_history = 25;
  opt.occlusion_seed = 5;
  MetricTable table;
  evaluate_windows({&c}, windows, {&zv}, opt, &table);
  const auto avg = MetricTable::Average::kOverWindows;
  for (int t = 1; t <= 4; ++t) {
    double expected = 0;
    for (size_t w = 0; w < windows.size(); ++w)
      expected += 0.03 * (draw_history_occlusion(c.skeleton, 25, 1, window_seed(5, w)).frames + t);
    expected /= windows.size();
    EXPECT_NEAR(table.value("zero_velocity", "average", "angle_error_rad_occluded", t, avg),
                expected, 1e-9)
        << t;
  }
  // Nothing visible, and no distribution: those cells stay empty.
  EXPECT_TRUE(
      std::isnan(table.value("zero_velocity", "average", "angle_error_rad_visible", 1, avg)));
  EXPECT_TRUE(
      std::isnan(table.value("zero_velocity", "average", "rotation_std_rad_occluded", 1, avg)));
  // Without occlusion there are no group metrics at all.
  MetricTable clean;
  opt.occlusion_rate = 0;
  evaluate_windows({&c}, windows, {&zv}, opt, &clean);
  for (const std::string& m : clean.metrics()) EXPECT_EQ(m.find("_occluded"), std::string::npos);
}

// A fixed joint set (EvalOptions::occluded_joints, `evaluate --occlude-joints`): J2 and J4
// occluded over the whole 25-frame history of every window, so zero velocity holds frame
// present - 25 for them (error 0.01 j (25 + t), mean 0.03 (25 + t)) and the present for the
// visible J1, J3, J5 (mean 0.03 t); with occluded_frames = 0 they are only scored as the group.
TEST(HistoryOcclusion, AFixedJointSetOverTheWholeHistory) {
  const Clip c = turning_clip(5, 80);
  std::vector<EvalWindow> windows;
  for (int p = 30; p < 55; p += 5) windows.push_back({0, p, "turning"});
  ZeroVelocityForecaster zv;
  EvalOptions opt;
  opt.steps = 4;
  opt.occlusion_history = 25;
  opt.occluded_joints = {"J4", "J2", "J2"};
  const auto avg = MetricTable::Average::kOverWindows;
  MetricTable table;
  evaluate_windows({&c}, windows, {&zv}, opt, &table);
  for (int t = 1; t <= 4; ++t) {
    EXPECT_NEAR(table.value("zero_velocity", "average", "angle_error_rad_occluded", t, avg),
                0.03 * (25 + t), 1e-9)
        << t;
    EXPECT_NEAR(table.value("zero_velocity", "average", "angle_error_rad_visible", t, avg),
                0.03 * t, 1e-9)
        << t;
  }
  MetricTable marked;
  opt.occluded_frames = 0;
  evaluate_windows({&c}, windows, {&zv}, opt, &marked);
  for (int t = 1; t <= 4; ++t)
    EXPECT_NEAR(marked.value("zero_velocity", "average", "angle_error_rad_occluded", t, avg),
                0.03 * t, 1e-9)
        << t;
  opt.occluded_joints = {"J2", "nope"};
  try {
    evaluate_windows({&c}, windows, {&zv}, opt, &marked);
    FAIL() << "an unknown joint must be refused";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'nope'"), std::string::npos) << e.what();
  }
  opt.occluded_joints = {"J0"};  // static: not a node
  EXPECT_THROW(evaluate_windows({&c}, windows, {&zv}, opt, &marked), Error);
}

// evaluate --stored-masks: a window takes its part of the clip's stored mask (dynamic joints
// only; the *_occluded group is what is hidden at the present frame), and the held value of a
// baseline is each joint's own last sighting, which may lie inside the history.
TEST(HistoryOcclusion, AStoredMaskGivesTheWindowItsOwnPattern) {
  const Clip c = turning_clip(3, 30);
  VisibilityMask m;
  m.reset(30, 4);
  for (int f = 12; f <= 14; ++f) m.at(f, 1) = 0;
  for (int f = 15; f <= 17; ++f) m.at(f, 3) = 0;
  m.at(16, 0) = 0;  // a static joint is not a node: ignored
  const HistoryOcclusion occ = mask_history_occlusion(m, c.skeleton, 17, 8);  // frames 10..17
  ASSERT_FALSE(occ.empty());
  EXPECT_EQ(occ.frames, 8);
  EXPECT_EQ(occ.joints, std::vector<int>({3}));  // hidden at the present frame
  const PoseSequence raw = slice_clip(c, 10, 8);
  PoseSequence id = raw, held = raw;
  apply_history_occlusion(occ, OccludedInput::kIdentity, &c.rotation(9, 0), &id);
  apply_history_occlusion(occ, OccludedInput::kHoldLastVisible, &c.rotation(9, 0), &held);
  for (int f = 0; f < 8; ++f)
    for (int j = 0; j < 4; ++j) {
      const int frame = 10 + f;
      const bool hidden1 = j == 1 && frame >= 12 && frame <= 14;
      const bool hidden3 = j == 3 && frame >= 15;
      EXPECT_EQ(id.visible[size_t(f) * 4 + j], hidden1 || hidden3 ? 0 : 1) << frame << " " << j;
      if (!hidden1 && !hidden3) {
        EXPECT_EQ(id.pose(f)[j], raw.pose(f)[j]);
        EXPECT_EQ(held.pose(f)[j], raw.pose(f)[j]);
        continue;
      }
      EXPECT_TRUE(is_identity(id.pose(f)[j]));
      EXPECT_EQ(held.pose(f)[j], c.rotation(hidden1 ? 11 : 14, j)) << frame << " " << j;
    }
  // Hidden from before the window: the value before it (last_seen), or the identity without.
  VisibilityMask early;
  early.reset(30, 4);
  for (int f = 5; f <= 17; ++f) early.at(f, 2) = 0;
  const HistoryOcclusion e = mask_history_occlusion(early, c.skeleton, 17, 8);
  PoseSequence before = raw, never = raw;
  apply_history_occlusion(e, OccludedInput::kHoldLastVisible, &c.rotation(4, 0), &before);
  apply_history_occlusion(e, OccludedInput::kHoldLastVisible, nullptr, &never);
  for (int f = 0; f < 8; ++f) {
    EXPECT_EQ(before.pose(f)[2], c.rotation(4, 2));
    EXPECT_TRUE(is_identity(never.pose(f)[2]));
  }
  // A window the mask leaves whole, or whose only hidden joint is static, is not occluded.
  EXPECT_TRUE(mask_history_occlusion(m, c.skeleton, 11, 8).empty());
  EXPECT_TRUE(mask_history_occlusion(m, c.skeleton, 27, 8).empty());
  // The window starts at the clip's first frame when the history is longer than the clip so far.
  EXPECT_EQ(mask_history_occlusion(m, c.skeleton, 13, 50).frames, 14);
  EXPECT_THROW(mask_history_occlusion(m, c.skeleton, 30, 8), Error);
  VisibilityMask narrow;
  narrow.reset(30, 3);
  EXPECT_THROW(mask_history_occlusion(narrow, c.skeleton, 17, 8), Error);
}

TEST(HistoryOcclusion, StoredMasksScoreTheHiddenJointsInClosedForm) {
  const Clip c = turning_clip(3, 80);
  VisibilityMask m;
  m.reset(80, 4);
  std::vector<EvalWindow> windows;
  for (int p : {30, 40, 50}) {
    windows.push_back({0, p, "turning"});
    for (int f = p - 2; f <= p; ++f) m.at(f, 3) = 0;  // J3 unseen for the last 3 frames
  }
  ZeroVelocityForecaster zv;
  EvalOptions opt;
  opt.steps = 4;
  opt.occlusion_history = 25;
  opt.stored_masks = {&m};
  const auto avg = MetricTable::Average::kOverWindows;
  MetricTable table;
  evaluate_windows({&c}, windows, {&zv}, opt, &table);
  for (int t = 1; t <= 4; ++t) {
    // Zero velocity holds J3 at frame p - 3 (its last sighting); J3 turns 0.03 rad per frame.
    EXPECT_NEAR(table.value("zero_velocity", "average", "angle_error_rad_occluded", t, avg),
                0.03 * (3 + t), 1e-9)
        << t;
    // J1 and J2 are seen: 0.01 t and 0.02 t.
    EXPECT_NEAR(table.value("zero_velocity", "average", "angle_error_rad_visible", t, avg),
                0.015 * t, 1e-9)
        << t;
  }
  // A clip without a mask is scored unoccluded; the list must match the clips.
  MetricTable none;
  opt.stored_masks = {nullptr};
  evaluate_windows({&c}, windows, {&zv}, opt, &none);
  EXPECT_NEAR(none.value("zero_velocity", "average", "angle_error_rad_visible", 1, avg),
              (0.01 + 0.02 + 0.03) / 3, 1e-9);
  opt.stored_masks = {&m, &m};
  EXPECT_THROW(evaluate_windows({&c}, windows, {&zv}, opt, &none), Error);
}

}  // namespace
}  // namespace motron
