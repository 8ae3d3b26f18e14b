// Forward (+ backward) of Motron's mixture loss at the training shape B=32, T=25, N=20, Z=5 in
// float, with and without the root-position branch. Figures go to docs/PERFORMANCE.md.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "motron/model/mixture_loss.h"
#include "motron/quat.h"

namespace motron {
namespace {

struct Batch {
  int B = 32, T = 25, N = 20, Z = 5;
  std::vector<float> logits, q0, dq, mu, w, y, p0, m, wp, yp;
  std::vector<float> g_logits, g_dq, g_mu, g_w, g_m, g_wp;

  Batch() {
    std::mt19937_64 rng(7);
    std::normal_distribution<float> n;
    const size_t cells = size_t(B) * T * N * Z;
    auto rv = [&](float s) { return Vec3<float>(n(rng) * s, n(rng) * s, n(rng) * s); };
    logits.resize(B * Z);
    for (float& x : logits) x = n(rng);
    q0.resize(B * N * 4, 0.f);
    dq.resize(4 * cells);
    mu.resize(4 * cells);
    w.resize(6 * cells);
    y.resize(size_t(B) * T * N * 4);
    for (size_t i = 0; i < cells; ++i) {
      Eigen::Map<Quatf>{&dq[4 * i]} = quat_exp(rv(0.05f));
      Eigen::Map<Quatf>{&mu[4 * i]} = quat_exp(rv(0.5f));
      for (int c = 0; c < 6; ++c) w[6 * i + c] = 0.3f * n(rng) + (c < 3 ? -2.f : 0.f);
    }
    for (size_t i = 0; i < y.size() / 4; ++i) Eigen::Map<Quatf>{&y[4 * i]} = quat_exp(rv(0.5f));
    p0.resize(3 * B, 0.f);
    m.resize(size_t(B) * T * Z * 3);
    wp.resize(size_t(B) * T * Z * 6);
    yp.resize(size_t(B) * T * 3);
    for (float& x : m) x = 0.02f * n(rng);
    for (float& x : wp) x = 0.3f * n(rng);
    for (float& x : yp) x = 0.1f * n(rng);
    g_logits.resize(logits.size());
    g_dq.resize(dq.size());
    g_mu.resize(mu.size());
    g_w.resize(w.size());
    g_m.resize(m.size());
    g_wp.resize(wp.size());
  }

  MixtureView<float> view(bool position) const {
    MixtureView<float> v;
    v.B = B, v.T = T, v.N = N, v.Z = Z;
    v.logits = logits.data(), v.q0 = q0.data(), v.dq = dq.data(), v.mu = mu.data(), v.w = w.data();
    if (position) v.p0 = p0.data(), v.m = m.data(), v.wp = wp.data(), v.velocity_factor = 25.f;
    return v;
  }
};

void run(benchmark::State& state, bool backward, bool position) {
  Batch b;
  const MixtureView<float> v = b.view(position);
  const MixtureTargets<float> tg{b.y.data(), position ? b.yp.data() : nullptr};
  MixtureGradients<float> g{b.g_logits.data(), b.g_dq.data(), b.g_mu.data(),
                            b.g_w.data(),      b.g_m.data(),  b.g_wp.data()};
  MixtureLossWorkspace<float> ws;
  for (auto _ : state) {
    const float L = mixture_loss(v, tg, ws, backward ? &g : nullptr);
    benchmark::DoNotOptimize(L);
    benchmark::ClobberMemory();
  }
  state.counters["cells/s"] = benchmark::Counter(double(b.B) * b.T * b.N * b.Z,
                                                 benchmark::Counter::kIsIterationInvariantRate);
}

void BM_LossForward(benchmark::State& s) {
  run(s, false, false);
}
void BM_LossForwardBackward(benchmark::State& s) {
  run(s, true, false);
}
void BM_LossForwardBackwardPosition(benchmark::State& s) {
  run(s, true, true);
}
BENCHMARK(BM_LossForward)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LossForwardBackward)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LossForwardBackwardPosition)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace motron

BENCHMARK_MAIN();
