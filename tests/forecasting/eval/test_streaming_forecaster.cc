// The streaming forecaster of a control loop: the ring buffer at the model rate, resampling,
// occlusion inputs, dropped frames, padding, and no allocation after warm-up. This binary
// counts heap allocations through a replaced global operator new.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>

#include "motron/error.h"
#include "motron/eval/baselines.h"
#include "motron/eval/motron_forecaster.h"
#include "motron/eval/streaming_forecaster.h"
#include "motron/model/model_setup.h"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  return operator new(n);
}
void* operator new(std::size_t n, std::align_val_t a) {
  ++g_allocations;
  const std::size_t al = static_cast<std::size_t>(a);
  if (void* p = std::aligned_alloc(al, (n + al - 1) / al * al)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n, std::align_val_t a) {
  return operator new(n, a);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}

namespace motron {
namespace {

// A moving H3.6M clip at `fps`: every dynamic joint turns smoothly, the root walks along x.
Clip moving_clip(int frames, double fps) {
  Clip c;
  c.skeleton = h36m_skeleton();
  c.fps = fps;
  c.source = "moving";
  c.resize(frames);
  for (int f = 0; f < frames; ++f) {
    const double t = f / fps;
    for (int j = 0; j < c.num_joints(); ++j)
      c.rotation(f, j) = quat_exp<double>(
          Vec3d(0.4 * std::sin(2.5 * t + j), 0.3 * std::cos(1.75 * t + 2 * j), 0.05 * j));
    c.root_translation[f] = Vec3d(1.2 * t, 0.1, 0.9);
  }
  return c;
}

std::vector<uint8_t> all_visible(int J) {
  return std::vector<uint8_t>(size_t(J), 1);
}

double quat_distance(const Quatd& a, const Quatd& b) {
  return std::min((a - b).norm(), (a + b).norm());
}

TEST(StreamingForecaster, HistoryEqualsTheClipFramesWhenNothingIsOccluded) {
  const Clip clip = moving_clip(80, 25);
  const ZeroVelocityForecaster zv;
  const int J = clip.num_joints(), H = 10;
  StreamingForecaster s(&zv, J, 25, H, 5, OccludedInput::kHoldLastVisible);
  const std::vector<uint8_t> vis = all_visible(J);
  for (int f = 0; f < 40; ++f) {
    s.observe(f / 25.0, &clip.rotations[size_t(f) * J], clip.root_translation[f], vis.data());
    const StreamingForecast& r = s.query(3);
    EXPECT_EQ(r.padded, f + 1 < H);
    EXPECT_NEAR(r.present_time_s, f / 25.0, 1e-12);
    // The history's last H frames are the clip's frames f-H+1 .. f, the first repeated before.
    for (int k = 0; k < H; ++k) {
      const int src = std::max(0, f - H + 1 + k);
      for (int j = 0; j < J; ++j)
        ASSERT_EQ(s.history().pose(k)[j], clip.rotation(src, j)) << "f " << f << " k " << k;
      ASSERT_EQ(s.history().root_translation[k], clip.root_translation[src]);
    }
    // Zero velocity repeats the present.
    for (int j = 0; j < J; ++j) EXPECT_EQ(r.forecast.point.pose(2)[j], clip.rotation(f, j));
  }
}

TEST(StreamingForecaster, ResamplesAFasterControlRateOntoTheModelGrid) {
  // Control at 50 Hz, model at 25 Hz: model frames are every second observation exactly; at
  // 40 Hz they are slerps between observations.
  const Clip clip = moving_clip(200, 50);
  const ZeroVelocityForecaster zv;
  const int J = clip.num_joints(), H = 8;
  StreamingForecaster s(&zv, J, 25, H, 2, OccludedInput::kHoldLastVisible);
  const std::vector<uint8_t> vis = all_visible(J);
  for (int f = 0; f <= 60; ++f)
    s.observe(f / 50.0, &clip.rotations[size_t(f) * J], clip.root_translation[f], vis.data());
  s.query(1);
  for (int k = 0; k < H; ++k) {
    const int src = 60 - 2 * (H - 1 - k);
    for (int j = 0; j < J; ++j) ASSERT_EQ(s.history().pose(k)[j], clip.rotation(src, j));
  }
  // 40 Hz control of a clip sampled exactly at 40 Hz and 25 Hz model frames in between.
  const Clip c40 = moving_clip(200, 40), c25 = moving_clip(200, 25);
  StreamingForecaster s40(&zv, J, 25, H, 2, OccludedInput::kHoldLastVisible);
  for (int f = 0; f <= 80; ++f)
    s40.observe(f / 40.0, &c40.rotations[size_t(f) * J], c40.root_translation[f], vis.data());
  s40.query(1);
  // The last model frame is at 2.0 s = clip frame 50 at 25 Hz; slerp between 40 Hz samples of
  // a smooth motion is within a few milliradians of the true pose there.
  for (int k = 0; k < H; ++k) {
    const int src = 50 - (H - 1 - k);
    for (int j = 0; j < J; ++j)
      ASSERT_LT(quat_distance(s40.history().pose(k)[j], c25.rotation(src, j)), 5e-3);
    ASSERT_NEAR((s40.history().root_translation[k] - c25.root_translation[src]).norm(), 0, 1e-9);
  }
}

TEST(StreamingForecaster, OccludedJointsAreIdentityForMotronAndHeldForBaselines) {
  const Clip clip = moving_clip(40, 25);
  const ZeroVelocityForecaster zv;
  const int J = clip.num_joints(), H = 6, hidden = 7;
  StreamingForecaster id(&zv, J, 25, H, 2, OccludedInput::kIdentity);
  StreamingForecaster hold(&zv, J, 25, H, 2, OccludedInput::kHoldLastVisible);
  std::vector<uint8_t> vis = all_visible(J);
  for (int f = 0; f < 20; ++f) {
    vis[hidden] = f < 15;  // hidden from frame 15 on
    vis[0] = f < 17;       // the root too, from 17 on: its translation is held
    for (StreamingForecaster* s : {&id, &hold})
      s->observe(f / 25.0, &clip.rotations[size_t(f) * J], clip.root_translation[f], vis.data());
  }
  id.query(1);
  hold.query(1);
  for (int k = 0; k < H; ++k) {
    const int src = 19 - (H - 1 - k);
    const bool seen = src < 15;
    EXPECT_EQ(id.history().pose(k)[hidden],
              seen ? clip.rotation(src, hidden) : quat_identity<double>());
    EXPECT_EQ(hold.history().pose(k)[hidden], clip.rotation(seen ? src : 14, hidden));
    EXPECT_EQ(id.history_visibility()[size_t(k) * J + hidden], seen ? 1 : 0);
    EXPECT_EQ(hold.history().root_translation[k], clip.root_translation[std::min(src, 16)]);
    EXPECT_EQ(hold.history().pose(k)[3], clip.rotation(src, 3));  // others untouched
  }
}

TEST(StreamingForecaster, DroppedFramesHoldTheLastObservation) {
  const Clip clip = moving_clip(40, 25);
  const ZeroVelocityForecaster zv;
  const int J = clip.num_joints(), H = 5;
  StreamingForecaster s(&zv, J, 25, H, 2, OccludedInput::kHoldLastVisible);
  const std::vector<uint8_t> vis = all_visible(J);
  for (int f = 0; f < 10; ++f) {
    if (f >= 7)
      s.observe_dropped(f / 25.0);
    else
      s.observe(f / 25.0, &clip.rotations[size_t(f) * J], clip.root_translation[f], vis.data());
  }
  s.query(1);
  for (int k = 0; k < H; ++k) {
    const int src = std::min(5 + k, 6);  // frames 5, 6, then 6 held three times
    for (int j = 0; j < J; ++j) ASSERT_EQ(s.history().pose(k)[j], clip.rotation(src, j));
  }
  EXPECT_THROW(StreamingForecaster(&zv, J, 25, H, 2, OccludedInput::kIdentity).observe_dropped(0),
               Error);
}

TEST(StreamingForecaster, DroppedFrameLeavesTheLastQuerysVisibilityAlone) {
  // history_visibility() is the mask of the last query's history until the next query, even when
  // a frame is dropped in between; the next query repeats the held frame's mask.
  const Clip clip = moving_clip(20, 25);
  const ZeroVelocityForecaster zv;
  const int J = clip.num_joints(), H = 5, blink = 5;
  StreamingForecaster s(&zv, J, 25, H, 2, OccludedInput::kIdentity);
  std::vector<uint8_t> vis = all_visible(J);
  for (int f = 0; f <= 5; ++f) {
    vis[blink] = f >= 3;  // hidden in frames 0..2: the oldest of the history (frame 1) too
    vis[0] = f != 5;      // the root hidden in the newest frame only
    s.observe(f / 25.0, &clip.rotations[size_t(f) * J], clip.root_translation[f], vis.data());
  }
  s.query(1);
  const std::vector<uint8_t> before = s.history_visibility();
  ASSERT_EQ(before[size_t(blink)], 0);          // frame 1, oldest
  ASSERT_EQ(before[size_t(4) * J + blink], 1);  // frame 5, newest
  ASSERT_EQ(before[0], 1);
  ASSERT_EQ(before[size_t(4) * J], 0);
  s.observe_dropped(6 / 25.0);
  EXPECT_EQ(s.history_visibility(), before);
  s.query(1);
  // Frames 2..5 and frame 5 held: the oldest is frame 2 (joint hidden), the newest two frame 5.
  const std::vector<uint8_t>& after = s.history_visibility();
  EXPECT_EQ(after[size_t(blink)], 0);
  for (int k : {3, 4}) {
    EXPECT_EQ(after[size_t(k) * J + blink], 1) << k;
    EXPECT_EQ(after[size_t(k) * J], 0) << k;
    for (int j = 0; j < J; ++j) EXPECT_EQ(s.history().pose(k)[j], s.history().pose(3)[j]);
  }
}

TEST(StreamingForecaster, RefusesBadUse) {
  const ConstantVelocityForecaster cv;
  const int J = 32;
  EXPECT_THROW(StreamingForecaster(&cv, J, 25, 1, 5, OccludedInput::kIdentity), Error);
  StreamingForecaster s(&cv, J, 25, 4, 5, OccludedInput::kIdentity);
  EXPECT_THROW(s.query(1), Error);  // nothing observed yet
  const Clip clip = moving_clip(5, 25);
  const std::vector<uint8_t> vis = all_visible(J);
  s.observe(0.0, &clip.rotations[0], clip.root_translation[0], vis.data());
  EXPECT_THROW(s.query(6), Error);
  EXPECT_THROW(s.observe(0.0, &clip.rotations[0], clip.root_translation[0], vis.data()), Error);
}

TEST(StreamingForecaster, MotronQueriesAllocateNothingAfterWarmUp) {
  ModelConfig c;
  c.skeleton = "h36m";
  c.fps = 25;
  c.history = 8;
  c.horizon = 6;
  c.latent = 3;
  c.encoder_hidden = c.bottleneck = c.decoder_hidden = c.output_size = 8;
  const Skeleton skel = h36m_skeleton();
  Model<float> model(net_shape(c, skel));
  init_model(model, 3);
  const MotronPoseForecaster motron(model, skel, c.history, c.horizon);
  const ConstantVelocityForecaster cv;
  const Clip clip = moving_clip(120, 25);
  const int J = clip.num_joints();
  for (const PoseForecaster* fc :
       {static_cast<const PoseForecaster*>(&motron), static_cast<const PoseForecaster*>(&cv)}) {
    StreamingForecaster s(fc, J, 25, c.history, c.horizon, OccludedInput::kIdentity);
    std::vector<uint8_t> vis = all_visible(J);
    std::vector<PoseSequence> samples;
    std::vector<int> modes;
    long during = 0;
    for (int f = 0; f < 100; ++f) {
      vis[5] = (f / 7) % 2;  // a joint blinking in and out
      const long before = g_allocations.load();
      if (f % 11 == 3)
        s.observe_dropped(f / 25.0);
      else
        s.observe(f / 25.0, &clip.rotations[size_t(f) * J], clip.root_translation[f], vis.data());
      const StreamingForecast& r = s.query(c.horizon);
      if (r.forecast.distribution) r.forecast.distribution->sample_into(16, f, &samples, &modes);
      if (f >= 20) during += g_allocations.load() - before;
    }
    EXPECT_EQ(during, 0) << fc->name() << " allocated after warm-up";
    // The query's result is a real forecast of the right shape.
    const StreamingForecast& r = s.query(c.horizon);
    EXPECT_EQ(r.forecast.point.frames(), c.horizon);
    if (fc == &motron) {
      EXPECT_EQ(r.forecast.modes.size(), 3u);
      EXPECT_EQ(samples.size(), 16u);
      for (int k : modes) EXPECT_TRUE(k >= 0 && k < 3);
    }
  }
}

TEST(StreamingForecaster, MotronThroughTheStreamEqualsADirectPrediction) {
  ModelConfig c;
  c.skeleton = "h36m";
  c.history = 8;
  c.horizon = 4;
  c.latent = 2;
  c.encoder_hidden = c.bottleneck = c.decoder_hidden = c.output_size = 8;
  const Skeleton skel = h36m_skeleton();
  Model<float> model(net_shape(c, skel));
  init_model(model, 9);
  const MotronPoseForecaster motron(model, skel, c.history, c.horizon);
  const Clip clip = moving_clip(40, 25);
  const int J = clip.num_joints();
  StreamingForecaster s(&motron, J, 25, c.history, c.horizon, OccludedInput::kIdentity);
  const std::vector<uint8_t> vis = all_visible(J);
  for (int f = 0; f < 30; ++f)
    s.observe(f / 25.0, &clip.rotations[size_t(f) * J], clip.root_translation[f], vis.data());
  const Forecast direct = motron.predict(slice_clip(clip, 30 - c.history, c.history), c.horizon);
  const Forecast& streamed = s.query(c.horizon).forecast;
  for (int t = 0; t < c.horizon; ++t)
    for (int j = 0; j < J; ++j) ASSERT_EQ(streamed.point.pose(t)[j], direct.point.pose(t)[j]);
  EXPECT_EQ(streamed.mode_weights, direct.mode_weights);
}

}  // namespace
}  // namespace motron
