// Training throughput (samples/s) of the H3.6M deterministic Motron (spec 3.4: 20 nodes,
// 12 types, 96/96/96/128, Z = 5, H = 50) at batch 32 with the horizon fixed at T' = 25, on 1 and
// 2 threads: one full iteration = forward, mixture loss, backward, fixed-order gradient sum,
// clipping and the AdamW step. Random weights (seed 52345), synthetic smooth motion.
// Run under the build lock:  flock /tmp/motron-build.lock build-<you>/bench/bench_train
// Figures go to docs/PERFORMANCE.md, section "Training".
#include <benchmark/benchmark.h>

#include <cmath>

#include "motron/model/model_setup.h"
#include "motron/model/trainer.h"
#include "motron/model/training_batch.h"
#include "motron/quat.h"

namespace motron {
namespace {

// Smooth synthetic motion: each node rotates about its own slowly drifting axis.
SequenceSet synthetic_set(int nodes, int sequences, int frames) {
  SequenceSet set;
  set.nodes = nodes;
  set.root_is_node = false;
  for (int s = 0; s < sequences; ++s) {
    TrainingSequence seq;
    seq.frames = frames;
    for (int f = 0; f < frames; ++f) {
      for (int n = 0; n < nodes; ++n) {
        const double t = 0.04 * f + 0.3 * n + s;
        const Vec3d v(0.4 * std::sin(t), 0.3 * std::cos(1.3 * t), 0.2 * std::sin(0.7 * t + n));
        const Quatd q = quat_exp<double>(v);
        for (int i = 0; i < 4; ++i) seq.q.push_back(static_cast<float>(q[i]));
      }
      seq.p.insert(seq.p.end(), {0.01f * f, 0.f, 0.9f});
    }
    set.sequences.push_back(std::move(seq));
  }
  return set;
}

void BM_TrainIterationH36m(benchmark::State& state) {
  ModelConfig m;  // defaults: the deterministic H3.6M model
  TrainConfig t;
  t.batch_size = 32;
  t.threads = static_cast<int>(state.range(0));
  t.mirror = false;
  const Skeleton skel = h36m_skeleton(false);
  const SequenceSet data = synthetic_set(20, 4, 400);
  Trainer trainer(m, t, skel, &data, nullptr);
  BatchSampler sampler(&data, m, t);
  TrainingBatch batch;
  sampler.next_batch_with_horizon(25, &batch);
  trainer.step_on(batch);  // warm-up: first touch of the workspaces
  for (auto _ : state) {
    const StepResult r = trainer.step_on(batch);
    benchmark::DoNotOptimize(r.loss);
  }
  state.SetItemsProcessed(state.iterations() * t.batch_size);
  state.counters["samples/s"] =
      benchmark::Counter(double(state.iterations()) * t.batch_size, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_TrainIterationH36m)
    ->Arg(1)
    ->Arg(2)
    ->ArgName("threads")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(5.0);

}  // namespace
}  // namespace motron

BENCHMARK_MAIN();
