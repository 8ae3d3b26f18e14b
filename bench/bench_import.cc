// Import throughput in frames per second. Default (Google Benchmark): each demo clip in
// assets/mocap, split into reading+decompression and the whole import. With --all: imports
// every file of ../shared/data/bandai and ../shared/data/h36m once and prints frames/s per
// dataset (the figure in docs/PERFORMANCE.md, section "Import").
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "motron/sim/file_list.h"
#include "motron/sim/file_reader.h"
#include "motron/sim/mocap_import.h"

namespace motron::sim {
namespace {

const std::string kSource = MOTRON_SOURCE_DIR;
const std::string kShared = MOTRON_SHARED_DATA;

const char* kDemo[] = {"dataset-2_walk_normal_001.bvh.gz", "dataset-1_bow_normal_001.bvh.gz",
                       "dataset-1_bye_normal_001.bvh.gz"};

void BM_Import(benchmark::State& state) {
  const std::string path = kSource + "/assets/mocap/" + kDemo[state.range(0)];
  long frames = 0;
  for (auto _ : state) {
    const Clip c = import_clip(path);
    frames += c.num_frames();
    benchmark::DoNotOptimize(c.rotations.data());
  }
  state.counters["frames/s"] = benchmark::Counter(double(frames), benchmark::Counter::kIsRate);
  state.SetLabel(kDemo[state.range(0)]);
}
BENCHMARK(BM_Import)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

void BM_ReadAndGunzip(benchmark::State& state) {
  const std::string path = kSource + "/assets/mocap/" + kDemo[state.range(0)];
  for (auto _ : state) benchmark::DoNotOptimize(read_file_contents(path).size());
  state.SetLabel(kDemo[state.range(0)]);
}
BENCHMARK(BM_ReadAndGunzip)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

int import_all() {
  struct Set {
    const char* name;
    std::string dir, suffix;
  };
  const Set sets[] = {{"bandai", kShared + "/bandai", ".bvh.gz"},
                      {"h36m", kShared + "/h36m", ".txt.gz"}};
  for (const Set& s : sets) {
    if (!std::filesystem::exists(s.dir)) {
      std::printf("%s: %s not present, skipped\n", s.name, s.dir.c_str());
      continue;
    }
    const std::vector<std::string> files = files_with_suffix(s.dir, {s.suffix});
    long frames = 0;
    double read_s = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (const std::string& f : files) {
      const auto r0 = std::chrono::steady_clock::now();
      benchmark::DoNotOptimize(read_file_contents(f).size());
      read_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - r0).count();
      frames += import_clip(f).num_frames();
    }
    const double total =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() - read_s;
    std::printf(
        "%s: %zu files, %ld frames, import %.2f s -> %.0f frames/s "
        "(of which read+gunzip %.2f s, timed separately)\n",
        s.name, files.size(), frames, total, frames / total, read_s);
  }
  return 0;
}

}  // namespace
}  // namespace motron::sim

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i)
    if (std::strcmp(argv[i], "--all") == 0) return motron::sim::import_all();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
