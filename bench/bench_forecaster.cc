// Motron network benchmarks (figures in docs/PERFORMANCE.md, "Forecaster: network"):
//   BM_Forecast        one inference forecast at batch 1, H3.6M config (N=20, K=12,
//                      E=Bt=Hd=96, O=128, Z=5, H=50, T=25), random weights, 1 thread.
//   BM_TrainStep/B     forward + mixture loss + backward at batch B, T'=25, 1 thread.
//   *Position          the same for the simulator's model (dynamic root + position node).
//   BM_Sample1000      drawing 1000 sampled trajectories (spec 5.2) for one input, after the
//                      forecast (Arg 0) or including it (Arg 1).
//   BM_FmaPeak         the core's FP32 multiply-add peak, measured (the reference of peak_frac).
// Counters: GFLOP per query (forward GEMM/mixing flops, counted analytically), achieved
// GFLOP/s and its fraction (peak_frac) of the single-core FMA peak measured by
// measured_peak_gflops(); samples/s for training.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <random>
#include <vector>

#include "motron/model/distribution.h"
#include "motron/model/mixture_loss.h"
#include "motron/model/network.h"
#include "motron/quat.h"

namespace motron {
namespace {

constexpr int kH = 50, kT = 25;

// Independent multiply-add chains over one SIMD register width each: enough chains to cover the
// FMA latency on every pipe (4 cycles x 2 pipes on Zen 4 and most x86 cores), few enough to stay
// in registers (12 vectors + 2 constants of the 16 AVX2 or 32 AVX-512 registers). The compiler
// turns acc * a + b into vector FMAs (-O3, -march=native, GCC's default -ffp-contract=fast).
#if defined(__AVX512F__)
constexpr int kFmaWidth = 16;
#else
constexpr int kFmaWidth = 8;
#endif
constexpr int kFmaChains = 12;

// Runs `iterations` rounds of every chain; returns the flops done (2 per multiply-add).
double fma_kernel(long iterations, float* out) {
  alignas(64) float acc[kFmaChains][kFmaWidth];
  for (int c = 0; c < kFmaChains; ++c)
    for (int w = 0; w < kFmaWidth; ++w) acc[c][w] = 1e-3f * float(c * kFmaWidth + w);
  const float a = 0.9999999f, b = 1e-7f;
  for (long i = 0; i < iterations; ++i)
    for (int c = 0; c < kFmaChains; ++c)
      for (int w = 0; w < kFmaWidth; ++w) acc[c][w] = acc[c][w] * a + b;
  float sum = 0;
  for (int c = 0; c < kFmaChains; ++c)
    for (int w = 0; w < kFmaWidth; ++w) sum += acc[c][w];
  *out = sum;
  return 2.0 * kFmaChains * kFmaWidth * double(iterations);
}

// The single-core FP32 FMA peak in GFLOP/s, measured once per process: the best of five
// 50 ms runs of fma_kernel (the best, because interference only ever slows a run down).
double measured_peak_gflops() {
  static const double peak = [] {
    float sink = 0;
    fma_kernel(1000000, &sink);  // warm-up: clocks up, pages in
    double best = 0;
    for (int r = 0; r < 5; ++r) {
      long n = 1000000;
      double flops = 0, seconds = 0;
      const auto t0 = std::chrono::steady_clock::now();
      while (seconds < 0.05) {
        flops += fma_kernel(n, &sink);
        seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      }
      best = std::max(best, flops / seconds * 1e-9);
    }
    benchmark::DoNotOptimize(sink);
    return best;
  }();
  return peak;
}

void BM_FmaPeak(benchmark::State& state) {
  float sink = 0;
  double flops = 0;
  for (auto _ : state) {
    flops += fma_kernel(100000, &sink);
    benchmark::DoNotOptimize(sink);
  }
  state.counters["GFLOP/s"] = benchmark::Counter(flops * 1e-9, benchmark::Counter::kIsRate);
  state.counters["simd_width"] = kFmaWidth;
  state.counters["peak_gflops_used"] = measured_peak_gflops();  // the peak_frac reference
}
BENCHMARK(BM_FmaPeak);

// Multiply-add flops (2 per MAC) of one forward pass per batch element.
double forward_flops(const NetShape& s, int H, int T) {
  const double n = s.nodes(), n2 = n * n, D = NetShape::kState, E = s.E, Bt = s.Bt, Hd = s.Hd,
               O = s.O, Z = s.Z;
  double f = 0;
  f += 2 * E * D * n + 2 * E * n2;                                           // enc0
  f += H * (2 * 3 * E * D * n + 2 * 3 * E * n2);                             // GRU input path
  f += H * (2 * 3 * E * E * n + 2 * 3 * E * n2);                             // GRU hidden path
  f += 2 * Bt * E * n + 2 * Bt * n2 + 2 * Z * Bt * n;                        // bottleneck, latent
  f += 2 * 3 * Hd * Bt * n + 2 * Hd * (D + Bt) * n + 2 * Hd * n2 * (1 + Z);  // context, dec0
  const double step = 2 * 3 * Hd * D * n + 2 * 3 * Hd * Hd * n + 2 * 2 * 3 * Hd * n2 +
                      2 * 2 * O * Hd * n + 2 * 2 * O * n2 + 2 * 9 * O * n;
  f += T * Z * step;
  return f;
}

NetShape bench_shape(bool position) {
  return position ? h36m_shape(true, true, 25) : h36m_shape(false, false, 25);
}

std::vector<float> inputs_q(int B, int H, int N, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> nd;
  std::vector<float> q(size_t(B) * H * N * 4);
  for (int b = 0; b < B; ++b)
    for (int j = 0; j < N; ++j) {
      Quatd cur(1, 0.1 * nd(rng), 0.1 * nd(rng), 0.1 * nd(rng));
      cur.normalize();
      for (int s = 0; s < H; ++s) {
        cur = quat_mul(quat_exp(Vec3d(Vec3d(nd(rng), nd(rng), nd(rng)) * 0.02)), cur);
        for (int c = 0; c < 4; ++c) q[((size_t(b) * H + s) * N + j) * 4 + c] = float(cur[c]);
      }
    }
  return q;
}

std::vector<float> inputs_p(int B, int H) {
  std::vector<float> p(size_t(B) * H * 3);
  for (int b = 0; b < B; ++b)
    for (int s = 0; s < H; ++s) p[(size_t(b) * H + s) * 3] = 0.03f * s;
  return p;
}

void set_flop_counters(benchmark::State& state, double flops_per_query, double queries) {
  state.counters["GFLOP/query"] = flops_per_query * 1e-9;
  state.counters["GFLOP/s"] =
      benchmark::Counter(flops_per_query * queries * 1e-9, benchmark::Counter::kIsRate);
  state.counters["peak_frac"] = benchmark::Counter(
      flops_per_query * queries * 1e-9 / measured_peak_gflops(), benchmark::Counter::kIsRate);
}

void forecast_bench(benchmark::State& state, bool position) {
  const NetShape s = bench_shape(position);
  Model<float> model(s);
  init_model(model, 1);
  const NetworkInference<float> fc(model, kH, kT);
  Workspace<float> ws = fc.make_workspace();
  const auto q = inputs_q(1, kH, s.joints, 2);
  const auto p = inputs_p(1, kH);
  float sink = 0;
  for (auto _ : state) {
    const ForecastResult<float> r = fc.forecast(q.data(), position ? p.data() : nullptr, ws);
    sink += r.mu[0];
    benchmark::DoNotOptimize(sink);
  }
  set_flop_counters(state, forward_flops(s, kH, kT), double(state.iterations()));
}

void BM_Forecast(benchmark::State& state) {
  forecast_bench(state, false);
}
void BM_ForecastPosition(benchmark::State& state) {
  forecast_bench(state, true);
}

void train_bench(benchmark::State& state, bool position) {
  const int B = static_cast<int>(state.range(0));
  const NetShape s = bench_shape(position);
  Model<float> model(s);
  init_model(model, 1);
  Workspace<float> ws(s, B, kH, kT, true);
  GraphCache<float> gc;
  const auto q = inputs_q(B, kH, s.joints, 3);
  const auto p = inputs_p(B, kH);
  const auto yq = inputs_q(B, kT, s.joints, 4);
  const auto yp = inputs_p(B, kT);
  const size_t nq = size_t(B) * kT * s.joints * s.Z;
  std::vector<float> g_log(size_t(B) * s.Z), g_dq(4 * nq), g_mu(4 * nq), g_w(6 * nq),
      g_m(size_t(B) * kT * s.Z * 3), g_wp(size_t(B) * kT * s.Z * 6), grad(model.layout.total);
  MixtureLossWorkspace<float> lws;
  for (auto _ : state) {
    prepare_graphs(model, kT, gc);
    forward(model, gc, NetInput<float>{B, kH, kT, q.data(), position ? p.data() : nullptr}, ws);
    MixtureGradients<float> mg{g_log.data(),
                               g_dq.data(),
                               g_mu.data(),
                               g_w.data(),
                               position ? g_m.data() : nullptr,
                               position ? g_wp.data() : nullptr};
    const float L =
        mixture_loss(mixture_view(model, ws),
                     MixtureTargets<float>{yq.data(), position ? yp.data() : nullptr}, lws, &mg);
    benchmark::DoNotOptimize(L);
    std::fill(grad.begin(), grad.end(), 0.f);
    backward(model, gc, ws,
             OutputGrads<float>{g_log.data(), g_dq.data(), g_mu.data(), g_w.data(),
                                position ? g_m.data() : nullptr, position ? g_wp.data() : nullptr},
             grad.data());
    benchmark::DoNotOptimize(grad.data());
  }
  state.SetItemsProcessed(state.iterations() * B);
  // Backward costs about twice the forward (dW and dX GEMMs).
  set_flop_counters(state, 3 * forward_flops(s, kH, kT), double(state.iterations()) * B);
}

void BM_TrainStep(benchmark::State& state) {
  train_bench(state, false);
}
void BM_TrainStepPosition(benchmark::State& state) {
  train_bench(state, true);
}

// 1000 sampled trajectories [1000][T][N][4] for one input window (H3.6M config).
void BM_Sample1000(benchmark::State& state) {
  const bool include_forecast = state.range(0) != 0;
  const NetShape s = bench_shape(false);
  Model<float> model(s);
  init_model(model, 1);
  const NetworkInference<float> fc(model, kH, kT);
  Workspace<float> ws = fc.make_workspace();
  const auto q = inputs_q(1, kH, s.joints, 2);
  fc.forecast(q.data(), nullptr, ws);
  const int S = 1000;
  std::vector<float> samples(size_t(S) * kT * s.joints * 4);
  uint64_t seed = 1;
  for (auto _ : state) {
    if (include_forecast) fc.forecast(q.data(), nullptr, ws);
    sample_mixture<float>(mixture_view(model, ws), S, seed++, samples.data(), nullptr, nullptr);
    benchmark::DoNotOptimize(samples.data());
  }
  state.counters["trajectories/s"] =
      benchmark::Counter(double(S) * state.iterations(), benchmark::Counter::kIsRate);
}

BENCHMARK(BM_Forecast)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ForecastPosition)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TrainStep)->Arg(16)->Arg(32)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_Sample1000)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TrainStepPosition)->Arg(32)->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace
}  // namespace motron

BENCHMARK_MAIN();
