// Headless closed-loop scenario runs (motron-sim run without rendering): the committed handover
// and crossing scenarios with the shipped simulator model queried every 40 ms control step and
// the forecast-aware safety layer at S = 32 samples. Counters: "rtf" = simulated seconds per
// wall second; "<stage>_ms" = wall milliseconds per control step in each stage (replay,
// occlusion, forecast, metrics, safety = sampling + FK + distances, physics); "rss_mb" = the
// process's peak resident memory after the runs. Figures go to docs/PERFORMANCE.md.
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <string>

#include "motron/scenarios/runner.h"
#include "motron/scenarios/scenario_yaml.h"

namespace motron::scenarios {
namespace {

void run_example(benchmark::State& state, const std::string& file,
                 const std::vector<std::string>& overrides) {
  const Scenario s =
      load_scenario(std::string(MOTRON_SOURCE_DIR) + "/scenarios/examples/" + file, overrides);
  double simulated = 0, wall = 0;
  RunTimings total;
  for (auto _ : state) {
    const RunSummary r = run_scenario(s, RunOptions{});
    simulated += r.simulated_s;
    wall += r.timings.total_s;
    for (const auto& [k, v] : r.timings.seconds) total.seconds[k] += v;
    total.steps += r.steps;
  }
  state.counters["rtf"] = wall > 0 ? simulated / wall : 0;
  for (const auto& [k, v] : total.seconds)
    state.counters[k + "_ms"] = total.steps > 0 ? 1000 * v / double(total.steps) : 0;
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  state.counters["rss_mb"] = double(u.ru_maxrss) / 1024.0;
}

void BM_HandoverMotronForecastSafety(benchmark::State& st) {
  run_example(st, "handover_walk.yaml", {});
}
void BM_HandoverMotronIso(benchmark::State& st) {
  run_example(st, "handover_walk.yaml", {"safety.rule=iso"});
}
void BM_HandoverZeroVelocityForecastSafety(benchmark::State& st) {
  run_example(st, "handover_walk.yaml", {"forecaster.type=zero-velocity"});
}
void BM_CrossingMotronForecastSafety(benchmark::State& st) {
  run_example(st, "crossing_walk.yaml", {});
}

BENCHMARK(BM_HandoverMotronForecastSafety)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_HandoverMotronIso)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_HandoverZeroVelocityForecastSafety)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_CrossingMotronForecastSafety)->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace
}  // namespace motron::scenarios

BENCHMARK_MAIN();
