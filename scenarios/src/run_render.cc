#include "motron/scenarios/run_render.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "motron/render/humanoid_binding.h"
#include "motron/render/renderer.h"
#include "motron/render/video_writer.h"

namespace motron::scenarios {

namespace fs = std::filesystem;

struct RunRenderer::Impl {
  Scenario s;
  Skeleton skel;
  std::string out_dir, label;
  double fps = 25;
  std::unique_ptr<render::HumanoidBinding> binding;
  std::unique_ptr<render::ForecastRenderer> renderer;
  std::unique_ptr<render::VideoWriter> video;
  render::Image img;
  std::vector<render::Image> sheet;
  std::vector<PoseSequence> samples;
  std::vector<int> modes;
  int frames = 0;
};

RunRenderer::RunRenderer(const Scenario& s, const Scene& scene, const Skeleton& skeleton,
                         const std::string& out_dir, double model_fps, const std::string& label)
    : impl_(new Impl) {
  Impl& r = *impl_;
  r.s = s;
  r.skel = skeleton;
  r.out_dir = out_dir;
  r.label = label;
  r.fps = model_fps;
  r.binding =
      std::make_unique<render::HumanoidBinding>(scene.model(), skeleton, scene.human_prefix());
  render::RenderOptions o;
  o.width = s.render.width - s.render.width % 2;
  o.height = s.render.height - s.render.height % 2;
  o.preset = render::parse_preset(s.render.preset);
  o.opacity_mapping = render::OpacityMapping::kSqrtRelativeToMax;
  if (s.render.camera == "fixed") {
    o.camera.kind = render::CameraSpec::Kind::kFixed;
    o.camera.lookat = s.render.look_at;
  } else {
    o.camera.kind = render::CameraSpec::Kind::kTracking;
  }
  o.camera.distance = s.render.distance;
  o.camera.azimuth = s.render.azimuth;
  o.camera.elevation = s.render.elevation;
  r.renderer = std::make_unique<render::ForecastRenderer>(scene.model(), *r.binding, o);
  fs::create_directories(out_dir);
  r.video = std::make_unique<render::VideoWriter>((fs::path(out_dir) / "video.mp4").string(),
                                                  o.width, o.height, s.control_rate);
}

RunRenderer::~RunRenderer() = default;

void RunRenderer::frame(double t, int step, mjData* d, const Forecast* f, double present,
                        const Observation& obs, const std::string& status) {
  Impl& r = *impl_;
  const int J = r.skel.num_joints();
  render::ForecastFrame ff;
  ff.time_s = t;
  ff.frame = step;
  ff.label = r.label + (status.empty() ? "" : "\n" + status);
  for (int j = 0; j < J; ++j)
    if (!obs.visible[size_t(j)]) ff.occluded_joints.push_back(j);
  auto to_pose = [&](const PoseSequence& seq, int k) {
    render::Pose p;
    p.root_translation = seq.root_translation[size_t(k)];
    p.local.assign(seq.pose(k), seq.pose(k) + J);
    if (r.skel.is_static[0]) p.local[0] = obs.local[0];  // no root-rotation node
    return p;
  };
  if (f && f->point.frames() > 0) {
    if (f->distribution && r.s.render.samples > 0)
      f->distribution->sample_into(r.s.render.samples, uint64_t(step) + 1, &r.samples, &r.modes);
    for (double h : r.s.render.horizons_s) {
      const int k = std::clamp(int(std::lround((t + h - present) * r.fps)), 1, f->point.frames());
      render::HorizonGhosts g;
      g.horizon_s = h;
      if (!f->modes.empty()) {
        for (size_t m = 0; m < f->modes.size(); ++m)
          g.modes.push_back({to_pose(f->modes[m], k - 1), f->mode_weights[m]});
      } else {
        g.modes.push_back({to_pose(f->point, k - 1), 1.0});
      }
      if (f->distribution)
        for (size_t i = 0; i < r.samples.size(); ++i)
          g.samples.push_back({to_pose(r.samples[i], k - 1), r.modes[i]});
      ff.horizons.push_back(std::move(g));
    }
  }
  r.renderer->render(d, &ff, &r.img);
  r.video->write(r.img);
  // A contact sheet of 12 frames spread evenly over the scenario's duration.
  const int total = std::max(1, int(std::lround(r.s.duration_s * r.s.control_rate)));
  if (step % std::max(1, total / 12) == 0 && r.sheet.size() < 12) r.sheet.push_back(r.img);
  ++r.frames;
}

void RunRenderer::close() {
  Impl& r = *impl_;
  r.video->close();
  if (!r.sheet.empty())
    render::write_png((fs::path(r.out_dir) / "contact_sheet.png").string(),
                      render::contact_sheet(r.sheet, 4, 2));
}

}  // namespace motron::scenarios
