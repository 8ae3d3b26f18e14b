// Off-screen rendering speed (OSMesa/llvmpipe, one rendering thread: LP_NUM_THREADS=1 is set
// before the first GL context unless the environment already sets it).
//
//   BM_RenderFrame/<preset>/<ghosts>: one 640x480 frame of the H3.6M humanoid with 0, 5 or 10
//     ghost humanoids, including pixel readback (no PNG encoding).
//   BM_RenderToMp4/<ghosts>: the whole video path, render + pipe raw RGB into ffmpeg (H.264,
//     yuv420p), fast preset; items_per_second is the frame rate including ffmpeg's flush.
// Figures: docs/PERFORMANCE.md, section "Rendering".
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <memory>

#include "motron/render/renderer.h"
#include "motron/render/video_writer.h"
#include "motron/sim/mujoco_util.h"

namespace {

using namespace motron;
using namespace motron::render;

struct BenchScene {
  sim::ModelPtr model;
  sim::DataPtr data;
  std::unique_ptr<HumanoidBinding> binding;
  Pose pose;

  BenchScene() {
    model = sim::load_model_file(std::string(MOTRON_SOURCE_DIR) + "/humanoid_models/h36m.xml");
    data.reset(mj_makeData(model.get()));
    const Skeleton skel = h36m_skeleton();
    binding = std::make_unique<HumanoidBinding>(model.get(), skel);
    pose.root_translation = Vec3d(0, 0, 0.9);
    pose.local.assign(skel.num_joints(), quat_identity<double>());
    pose.local[0] = quat_from_matrix<double>(y_up_to_z_up());
    binding->apply(pose, data.get());
  }

  // `n` ghosts in a fan in front of the human, probabilities decreasing.
  ForecastFrame ghosts(int n) const {
    ForecastFrame f;
    f.label = "bench";
    f.horizons.resize(1);
    f.horizons[0].horizon_s = 1.0;
    const Skeleton& skel = binding->skeleton();
    const int knee = skel.index_of("RightLeg"), hip = skel.index_of("LeftUpLeg");
    for (int k = 0; k < n; ++k) {
      ModeGhost g;
      g.pose = pose;
      g.pose.root_translation = Vec3d(0.8, -1.0 + 0.5 * k, 0.9);
      if (knee >= 0) g.pose.local[knee] = quat_axis_angle<double>(Vec3d(1, 0, 0), 0.1 * k);
      if (hip >= 0) g.pose.local[hip] = quat_axis_angle<double>(Vec3d(1, 0, 0), -0.08 * k);
      g.probability = 1.0 / (k + 1);
      f.horizons[0].modes.push_back(g);
    }
    return f;
  }
};

RenderOptions bench_options(Preset preset) {
  RenderOptions o;
  o.width = 640;
  o.height = 480;
  o.preset = preset;
  o.camera.kind = CameraSpec::Kind::kFixed;
  o.camera.lookat = Vec3d(0.5, 0.5, 0.9);
  o.camera.distance = 6;
  return o;
}

void BM_RenderFrame(benchmark::State& state) {
  const Preset preset = state.range(0) == 0 ? Preset::kFast : Preset::kQuality;
  const int n = int(state.range(1));
  BenchScene s;
  ForecastRenderer r(s.model.get(), *s.binding, bench_options(preset));
  const ForecastFrame f = s.ghosts(n);
  Image img;
  for (auto _ : state) {
    r.render(s.data.get(), &f, &img);
    benchmark::DoNotOptimize(img.rgb.data());
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(std::string(preset_name(preset)) + ", " + std::to_string(n) + " ghosts");
}
BENCHMARK(BM_RenderFrame)
    ->ArgsProduct({{0, 1}, {0, 5, 10}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_RenderToMp4(benchmark::State& state) {
  if (find_ffmpeg().empty()) {
    state.SkipWithError("ffmpeg not installed");
    return;
  }
  const int n = int(state.range(0));
  BenchScene s;
  ForecastRenderer r(s.model.get(), *s.binding, bench_options(Preset::kFast));
  ForecastFrame f = s.ghosts(n);
  const std::string dir = std::filesystem::temp_directory_path().string();
  const std::string path = dir + "/motron_bench_render.mp4";
  const int frames = 100;
  Image img;
  for (auto _ : state) {
    VideoWriter v(path, 640, 480, 25);
    for (int i = 0; i < frames; ++i) {
      s.pose.root_translation.x() = 0.01 * i;  // a moving scene, as in a real video
      s.binding->apply(s.pose, s.data.get());
      f.time_s = i / 25.0;
      f.frame = i;
      r.render(s.data.get(), &f, &img);
      v.write(img);
    }
    v.close();
  }
  std::filesystem::remove(path);
  state.SetItemsProcessed(state.iterations() * frames);
  state.SetLabel("fast, " + std::to_string(n) + " ghosts, 100 frames to mp4");
}
BENCHMARK(BM_RenderToMp4)->Arg(5)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

}  // namespace

int main(int argc, char** argv) {
  setenv("LP_NUM_THREADS", "1", 0);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
