// Headless closed-loop scenario runs (motron-sim run without rendering): the committed handover
// and crossing scenarios with the shipped simulator model queried every 40 ms control step and
// the forecast-aware safety layer at S = 32 samples. Counters: "rtf" = simulated seconds per
// wall second; "<stage>_ms" = wall milliseconds per control step in each stage (replay,
// occlusion, forecast, metrics, safety = belief update + sampling + FK + candidate rollouts and
// distance checks, physics); "rss_mb" = the process's peak resident memory after the runs.
//
// BM_HandoverSafetySamples/S and BM_HandoverSafetyCandidates/I (issue 15): the handover
// scenario with Motron every step against the sample count S (safety.samples) and against the
// candidate list I (safety.candidates, kCandidateLists below). These runs also write their
// outputs to a temporary folder (after the timed part: timings.total_s stops before the files
// are written) so that trace.csv tells which trajectory the forecast rule took at every step;
// from that, "traj_per_step" counts the trajectories the rule rolled out and checked per step
// (replaying the order of SafetyLayer::forecast_rule: fail-safe scales fastest first, go-on,
// standstill, evasion, follow), and "sampled_frac" the fraction of steps that drew forecast
// samples (basis forecast). The safety stage cannot be split by a timer without editing
// safety.cc; docs/PERFORMANCE.md estimates the per-trajectory cost from the candidate lists and
// BM_SafetySamplingFk/S times the rule's "sampling + FK" part on its own: one Motron forecast of
// the handover clip, then per iteration what SafetyLayer::forecast_rule does once per step
// before any candidate (sample_into S futures up to the last checked step, forward kinematics
// of every sample at every checked instant), same calls, outside the control loop. Figures go
// to docs/PERFORMANCE.md.
#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <time.h>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "motron/kinematics.h"
#include "motron/scenarios/runner/forecaster_setup.h"
#include "motron/scenarios/runner/runner.h"
#include "motron/sim/mocap_import.h"
#include "motron/scenarios/scenario/scenario_yaml.h"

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

// Trajectories the forecast rule rolled out and checked at each step, replayed from trace.csv
// (the rule's order in SafetyLayer::forecast_rule; a protective stop's resume_s is tracked from
// the trace's own stops). Returns {trajectories, steps, steps with forecast samples}.
struct TraceCounts {
  double trajectories = 0;
  long steps = 0, sampled = 0;
};

TraceCounts count_trajectories(const std::string& trace_csv, const SafetySpec& spec) {
  TraceCounts c;
  std::ifstream in(trace_csv);
  std::string line;
  std::getline(in, line);  // header
  std::vector<std::string> head;
  {
    std::stringstream hs(line);
    for (std::string f; std::getline(hs, f, ',');) head.push_back(f);
  }
  auto col = [&](const char* name) {
    return int(std::find(head.begin(), head.end(), name) - head.begin());
  };
  const int i_time = col("time_ms"), i_scale = col("speed_scale"), i_stop = col("stop"),
            i_risk = col("risk"), i_basis = col("basis"), i_cand = col("candidate"),
            i_cap = col("speed_cap");
  double stop_until = -1;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ls(line);
    for (std::string x; std::getline(ls, x, ',');) f.push_back(x);
    if (int(f.size()) <= std::max({i_time, i_scale, i_stop, i_risk, i_basis, i_cand, i_cap}))
      continue;
    ++c.steps;
    const double t = std::atof(f[size_t(i_time)].c_str()) / 1000;
    const double scale = std::atof(f[size_t(i_scale)].c_str());
    const double risk = std::atof(f[size_t(i_risk)].c_str());
    const double cap = std::atof(f[size_t(i_cap)].c_str());
    const bool stop = f[size_t(i_stop)] == "1";
    const std::string& basis = f[size_t(i_basis)];
    const std::string& cand = f[size_t(i_cand)];
    if (basis == "forecast") ++c.sampled;
    if (basis != "forecast" && basis != "reachable-set") {
      if (basis == "present" && stop) stop_until = std::max(stop_until, t + spec.resume_s);
      continue;  // no futures drawn, no trajectory checked
    }
    int n = 0;
    const bool in_stop = t < stop_until - 1e-9;
    if (in_stop) {
      ++n;  // standstill first
      if (stop && cand == "brake" && risk <= spec.stop_risk) {
        c.trajectories += n;  // stayed stopped (stop_until unchanged)
        continue;
      }
    }
    // Fail-safe scales fastest first, up to the one taken (all of them otherwise).
    double last = -1;
    int all = 0, upto = -1;
    for (double v : spec.candidates) {
      const double sc = std::min(v, cap);
      if (sc <= 0 || sc == last) continue;
      last = sc;
      ++all;
      if (upto < 0 && cand == "fail-safe" && std::abs(sc - scale) < 1e-6) upto = all;
    }
    const bool top = std::min(spec.candidates.front(), cap) > 0;
    if (cand == "fail-safe") {
      n += upto > 0 ? upto : all;
    } else {
      n += all;
      if (cand == "go-on") {
        n += 1;
      } else {
        n += top ? 1 : 0;  // go-on
        n += 1;            // standstill
        if (cand == "brake" && stop && risk <= spec.stop_risk) {
          // verified standstill: a protective stop
        } else {
          n += top ? 1 : 0;             // evasion
          if (cand == "follow") n += 1;  // the followed trajectory's risk
        }
      }
    }
    if (stop) stop_until = std::max(stop_until, t + spec.resume_s);
    else stop_until = -1;
    c.trajectories += n;
  }
  return c;
}

// The committed handover scenario with Motron every step, one override set; the stage counters
// of run_example plus traj_per_step, sampled_frac, safety_ms_per_traj and steps.
void run_handover_sweep(benchmark::State& state, const std::vector<std::string>& overrides) {
  const Scenario s = load_scenario(
      std::string(MOTRON_SOURCE_DIR) + "/scenarios/examples/handover_walk.yaml", overrides);
  char tmpl[] = "/tmp/bench_scenario_XXXXXX";
  const char* dir = mkdtemp(tmpl);
  if (!dir) {
    state.SkipWithError("mkdtemp failed");
    return;
  }
  double simulated = 0, wall = 0;
  RunTimings total;
  TraceCounts traced;
  double cpu = 0;
  for (auto _ : state) {
    RunOptions opt;
    opt.out_dir = dir;
    timespec c0{}, c1{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c0);
    const RunSummary r = run_scenario(s, opt);
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c1);
    cpu += double(c1.tv_sec - c0.tv_sec) + 1e-9 * double(c1.tv_nsec - c0.tv_nsec);
    simulated += r.simulated_s;
    wall += r.timings.total_s;
    for (const auto& [k, v] : r.timings.seconds) total.seconds[k] += v;
    total.steps += r.steps;
    state.PauseTiming();
    const TraceCounts c = count_trajectories(std::string(dir) + "/trace.csv", s.safety);
    traced.trajectories += c.trajectories;
    traced.steps += c.steps;
    traced.sampled += c.sampled;
    state.ResumeTiming();
  }
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
  state.counters["rtf"] = wall > 0 ? simulated / wall : 0;
  for (const auto& [k, v] : total.seconds)
    state.counters[k + "_ms"] = total.steps > 0 ? 1000 * v / double(total.steps) : 0;
  // Simulated seconds per CPU second of the run (setup and output files included): what the
  // real-time factor would be without being descheduled by other processes.
  state.counters["rtf_cpu"] = cpu > 0 ? simulated / cpu : 0;
  state.counters["steps"] = state.iterations() > 0 ? double(total.steps) / state.iterations() : 0;
  state.counters["traj_per_step"] =
      traced.steps > 0 ? traced.trajectories / double(traced.steps) : 0;
  state.counters["sampled_frac"] = traced.steps > 0 ? double(traced.sampled) / traced.steps : 0;
  const double safety = total.seconds.count("safety") ? total.seconds.at("safety") : 0;
  state.counters["safety_ms_per_traj"] =
      traced.trajectories > 0 ? 1000 * safety / traced.trajectories : 0;
}

// Against S (safety.samples), the default candidates.
void BM_HandoverSafetySamples(benchmark::State& st) {
  run_handover_sweep(st, {"safety.samples=" + std::to_string(st.range(0))});
}

// Against the candidate list, S = 32.
const char* const kCandidateLists[] = {
    "[1]",
    "[1, 0.5]",
    "[1, 0.75, 0.5, 0.25]",
    "[1, 0.9, 0.8, 0.7, 0.6, 0.5, 0.4, 0.3, 0.2, 0.1]",
};
void BM_HandoverSafetyCandidates(benchmark::State& st) {
  const char* list = kCandidateLists[st.range(0)];
  st.SetLabel(std::string("candidates=") + list);
  run_handover_sweep(st, {std::string("safety.candidates=") + list});
}

// The forecast rule's once-per-step part, outside the loop (see the header comment): counters
// "sample_ms" (sample_into) and "fk_ms" (forward kinematics of S x instants poses) per step.
void BM_SafetySamplingFk(benchmark::State& state) {
  const int S = int(state.range(0));
  const Scenario s = load_scenario(
      std::string(MOTRON_SOURCE_DIR) + "/scenarios/examples/handover_walk.yaml",
      {"safety.samples=" + std::to_string(S)});
  const Clip clip = sim::import_clip(s.human.clip);
  const ScenarioForecaster fc = make_scenario_forecaster(s, clip, nullptr);
  const Skeleton& skel = clip.skeleton;
  const int J = skel.num_joints();
  // The checked steps of a fresh observation: T_r old, forecast steps k0 .. last within the
  // horizon of now (SafetyLayer::check_instants).
  const double step = 1.0 / fc.fps, age = std::ceil(s.safety.reaction_s / step - 1e-9) * step;
  const int k0 = int(std::floor(age / step + 1e-9)) + 1;
  int last = k0;
  while (last + 1 <= fc.steps && (last + 1) * step - age <= s.safety.horizon_s + 1e-9) ++last;
  const int instants = last - k0 + 1;
  const PoseSequence history = slice_clip(clip, clip.num_frames() / 2, fc.history);
  Forecast f;
  fc.forecaster->predict_into(history, fc.steps, &f);
  if (!f.distribution) {
    state.SkipWithError("the forecaster has no distribution");
    return;
  }
  std::vector<PoseSequence> samples;
  std::vector<int> modes;
  const size_t nj = static_cast<size_t>(J);
  std::vector<Quatd> local(nj), rot(nj);
  std::vector<Vec3d> pos(nj), futures(static_cast<size_t>(S) * size_t(instants) * nj);
  double sample_s = 0, fk_s = 0;
  uint64_t seed = 1;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    f.distribution->sample_into(S, seed++, &samples, &modes, last);
    const auto t1 = std::chrono::steady_clock::now();
    for (int i = 0; i < S; ++i)
      for (int k = 0; k < instants; ++k) {
        const int idx = k0 + k - 1;
        std::copy_n(samples[size_t(i)].pose(idx), J, local.begin());
        forward_kinematics<double>(skel, local.data(), samples[size_t(i)].root_translation[size_t(idx)],
                                   true, pos.data(), rot.data());
        std::copy(pos.begin(), pos.end(),
                  futures.begin() + (size_t(i) * size_t(instants) + size_t(k)) * size_t(J));
      }
    const auto t2 = std::chrono::steady_clock::now();
    sample_s += std::chrono::duration<double>(t1 - t0).count();
    fk_s += std::chrono::duration<double>(t2 - t1).count();
    benchmark::DoNotOptimize(futures.data());
  }
  const double n = double(state.iterations());
  state.counters["sample_ms"] = 1000 * sample_s / n;
  state.counters["fk_ms"] = 1000 * fk_s / n;
  state.counters["instants"] = instants;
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
BENCHMARK(BM_HandoverSafetySamples)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2)
    ->ArgName("S")
    ->Arg(8)
    ->Arg(32)
    ->Arg(128)
    ->Arg(512);
BENCHMARK(BM_SafetySamplingFk)
    ->Unit(benchmark::kMicrosecond)
    ->ArgName("S")
    ->Arg(8)
    ->Arg(32)
    ->Arg(128)
    ->Arg(512);
BENCHMARK(BM_HandoverSafetyCandidates)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2)
    ->ArgName("list")
    ->DenseRange(0, 3);

}  // namespace
}  // namespace motron::scenarios

BENCHMARK_MAIN();
