// AdamW-amsgrad and clipping against values computed by hand (spec 6.3, test list of spec 11).
#include <gtest/gtest.h>

#include <cmath>

#include "motron/error.h"
#include "motron/model/adamw.h"

namespace motron {
namespace {

TEST(AdamW, TwoStepsMatchHandComputedValues) {
  // Step 1 moves every parameter with a non-zero gradient by lr (after the decay):
  //   p1 = p0 (1 - 1e-5) - 1e-3 sign(g) (1 - ~1e-7).
  // Step 2 of element 0 has a smaller gradient, so v shrinks and amsgrad keeps v_max = v_1:
  //   p = 0.99899000002 * 0.99999 = 0.99898001012, m = 0.046, step = 1e-3 / 0.19,
  //   denom = sqrt(2.5e-4) / sqrt(1 - 0.999^2) + 1e-8 = 0.353642, p2 = p - 0.000684605.
  AdamWOptions o;  // lr 1e-3, betas (0.9, 0.999), eps 1e-8, wd 0.01, amsgrad
  AdamW opt(3, o);
  float p[3] = {1.0f, -2.0f, 0.5f};
  const float g1[3] = {0.5f, -0.2f, 0.0f};
  const float g2[3] = {0.01f, 0.3f, -0.4f};
  opt.step(p, g1);
  EXPECT_NEAR(p[0], 0.998990000020, 2e-7);
  EXPECT_NEAR(p[1], -1.998980000050, 2e-7);
  EXPECT_NEAR(p[2], 0.499995000000, 2e-7);  // zero gradient: decay only
  EXPECT_EQ(opt.state().step, 1);
  EXPECT_NEAR(opt.state().m[0], 0.05, 1e-8);
  EXPECT_NEAR(opt.state().v[1], 4e-5, 1e-11);
  opt.step(p, g2);
  EXPECT_NEAR(p[0], 0.998295404262, 2e-7);
  EXPECT_NEAR(p[1], -1.999207712056, 2e-7);
  EXPECT_NEAR(p[2], 0.500734136847, 2e-7);
  EXPECT_EQ(opt.state().step, 2);
  EXPECT_NEAR(opt.state().v[0], 2.4985e-4, 1e-10);
  EXPECT_NEAR(opt.state().v_max[0], 2.5e-4, 1e-10);  // the maximum, not the current v
  EXPECT_NEAR(opt.state().v_max[2], 1.6e-4, 1e-10);
}

TEST(AdamW, WithoutAmsgradUsesCurrentSecondMoment) {
  AdamWOptions o;
  o.amsgrad = false;
  AdamW opt(1, o);
  float p[1] = {1.0f};
  const float g1[1] = {0.5f}, g2[1] = {0.01f};
  opt.step(p, g1);
  opt.step(p, g2);
  // Same as element 0 above but with v = 2.4985e-4 instead of v_max = 2.5e-4.
  const double pd = 0.998990000020 * 0.99999;
  const double denom = std::sqrt(2.4985e-4) / std::sqrt(1 - 0.999 * 0.999) + 1e-8;
  EXPECT_NEAR(p[0], pd - 1e-3 / 0.19 * 0.046 / denom, 2e-7);
  EXPECT_TRUE(opt.state().v_max.empty());
}

TEST(AdamW, SetStateChecksSizes) {
  AdamW opt(4, AdamWOptions{});
  AdamWState s;
  s.m.assign(3, 0.f);
  s.v.assign(3, 0.f);
  s.v_max.assign(3, 0.f);
  EXPECT_THROW(opt.set_state(s), Error);
  s.m.assign(4, 1.f);
  s.v.assign(4, 2.f);
  s.v_max.assign(4, 3.f);
  s.step = 7;
  opt.set_state(s);
  EXPECT_EQ(opt.state().step, 7);
  EXPECT_EQ(opt.state().v_max[3], 3.f);
}

TEST(ClipGlobalNorm, ScalesOnlyAboveTheLimit) {
  float g[2] = {3.0f, 4.0f};
  EXPECT_DOUBLE_EQ(clip_global_norm(g, 2, 1.0), 5.0);
  EXPECT_FLOAT_EQ(g[0], static_cast<float>(3.0 * (1.0 / (5.0 + 1e-6))));
  EXPECT_FLOAT_EQ(g[1], static_cast<float>(4.0 * (1.0 / (5.0 + 1e-6))));
  float h[2] = {0.3f, 0.4f};
  EXPECT_NEAR(clip_global_norm(h, 2, 1.0), 0.5, 1e-7);
  EXPECT_EQ(h[0], 0.3f);  // untouched below the limit
  EXPECT_EQ(h[1], 0.4f);
}

}  // namespace
}  // namespace motron
