#include "motron/render/render_run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "motron/error.h"
#include "motron/eval/history_occlusion.h"
#include "motron/eval/motron_forecaster.h"
#include "motron/model/checkpoint.h"
#include "motron/render/forecast_adapter.h"
#include "motron/render/humanoid_lookup.h"
#include "motron/render/renderer.h"
#include "motron/render/video_writer.h"
#include "motron/sim/mocap_import.h"

namespace motron::render {

namespace {

namespace fs = std::filesystem;

OpacityMapping parse_opacity(const std::string& s) {
  if (s == "relative") return OpacityMapping::kRelativeToMax;
  if (s == "absolute") return OpacityMapping::kAbsolute;
  if (s == "sqrt") return OpacityMapping::kSqrtRelativeToMax;
  if (s == "spec") return OpacityMapping::kSpecFigure;
  throw Error("--opacity: unknown mapping '" + s + "' (expected relative, sqrt, absolute or spec)");
}

// The forecaster (Motron from a checkpoint, the test baseline, or none: replay only) and what
// is asked of it at every frame.
struct ForecastSetup {
  std::unique_ptr<PoseForecaster> forecaster;
  ForecastRequest request;
  std::string occlusion_note;  // for the label and the summary; empty without occlusion
};

ForecastRequest base_request(const RenderArgs& a) {
  ForecastRequest request;
  request.horizons_s.clear();
  for (double h : a.horizons_ms) {
    if (!(h > 0)) throw Error("--horizons-ms: horizons must be positive");
    request.horizons_s.push_back(h / 1000.0);
  }
  request.samples = a.samples;
  request.seed = a.seed;
  return request;
}

// Motron from `a.checkpoint`, checked against the clip's skeleton and the horizons asked for.
std::unique_ptr<MotronPoseForecaster> load_motron(const RenderArgs& a, const Clip& clip,
                                                  ForecastRequest* request) {
  const Checkpoint ckpt = load_checkpoint(a.checkpoint);
  require_skeleton(ckpt, clip.skeleton, a.clip);
  request->model_fps = ckpt.model.fps;
  char fps_buf[32];
  std::snprintf(fps_buf, sizeof(fps_buf), "%g", ckpt.model.fps);
  const std::string fps_text = fps_buf;
  for (double h : request->horizons_s) {
    if (std::lround(h * ckpt.model.fps) > ckpt.model.horizon) {
      throw Error("--horizons-ms: " + std::to_string(int(h * 1000)) + " ms is beyond the model's " +
                  std::to_string(ckpt.model.horizon) + " steps at " + fps_text + " Hz");
    }
  }
  auto motron =
      std::make_unique<MotronPoseForecaster>(model_from_checkpoint(ckpt, a.checkpoint),
                                             ckpt.skeleton, ckpt.model.history, ckpt.model.horizon);
  if (a.occluded_input == "last-seen") motron->set_occluded_input(OccludedInput::kHoldLastVisible);
  return motron;
}

// --occlude-joints: the named joints hidden over the forecaster's whole history, resolved by
// the same code as evaluate's (history_occlusion.h).
void set_occlusion(const RenderArgs& a, const Clip& clip, bool motron, ForecastSetup* s) {
  if (a.occluded_input != "identity" && a.occluded_input != "last-seen")
    throw Error("--occluded-input: expected identity or last-seen, not '" + a.occluded_input + "'");
  if (a.occluded_input != "identity" && (a.occlude_joints.empty() || !motron))
    std::fprintf(stderr,
                 "render: --occluded-input has no effect without --occlude-joints and a Motron "
                 "checkpoint\n");
  if (a.occlude_joints.empty()) return;
  if (!s->forecaster) throw Error("render: --occlude-joints needs --checkpoint or --baseline");
  s->request.occlusion = named_history_occlusion(clip.skeleton, s->forecaster->history_frames(),
                                                 a.occlude_joints, "render: --occlude-joints");
  std::string names;
  for (int j : s->request.occlusion.joints)
    names += (names.empty() ? "" : "+") + clip.skeleton.joints[size_t(j)];
  s->occlusion_note = names + " occluded";
  if (motron) s->occlusion_note += " (" + a.occluded_input + " input)";
}

ForecastSetup load_forecaster(const RenderArgs& a, const Clip& clip) {
  ForecastSetup s;
  s.request = base_request(a);
  if (!a.checkpoint.empty() && a.baseline)
    throw Error("--checkpoint and --baseline exclude each other");
  if (!a.checkpoint.empty()) {
    s.forecaster = load_motron(a, clip, &s.request);
  } else if (a.baseline) {
    s.forecaster = std::make_unique<StandInMixtureForecaster>();
    s.request.model_fps = 25;
  }
  set_occlusion(a, clip, !a.checkpoint.empty(), &s);
  return s;
}

// The instants rendered, and which of them go on the contact sheet.
struct FrameSchedule {
  double t0 = 0, t1 = 0;
  int frames = 0;
  std::vector<int> sheet_index;
};

FrameSchedule frame_schedule(const RenderArgs& a, const Clip& clip) {
  FrameSchedule s;
  s.t0 = std::max(0.0, a.from_ms / 1000.0);
  s.t1 = a.to_ms < 0 ? (clip.num_frames() - 1) / clip.fps
                     : std::min(a.to_ms / 1000.0, (clip.num_frames() - 1) / clip.fps);
  if (s.t1 < s.t0) throw Error("--from-ms is after --to-ms (or after the clip's end)");
  s.frames = int(std::floor((s.t1 - s.t0) * a.fps + 1e-9)) + 1;
  // Frames for the contact sheet: evenly spaced over the range, first and last included.
  const int sheet_n = std::max(1, std::min(a.sheet_frames, s.frames));
  for (int i = 0; i < sheet_n; ++i) {
    s.sheet_index.push_back(
        sheet_n == 1 ? 0 : int(std::lround(double(i) * (s.frames - 1) / (sheet_n - 1))));
  }
  return s;
}

ForecastFrame frame_forecast(const ForecastSetup& s, const Clip& clip, double t) {
  ForecastFrame f;
  if (s.forecaster) {
    f = forecast_frame(*s.forecaster, clip, t, s.request);
    if (!s.occlusion_note.empty()) f.label += ", " + s.occlusion_note;
  } else {
    f.time_s = t;
    f.frame = int(std::lround(t * clip.fps));
    f.label = "replay only (no --checkpoint)";
  }
  return f;
}

// Renders every scheduled frame into the PNG files, the video and the sheet's list.
std::vector<Image> draw_frames(const RenderArgs& a, const Clip& clip, const ForecastSetup& forecast,
                               const FrameSchedule& sched, const HumanoidBinding& binding,
                               ForecastRenderer* renderer, mjData* data, VideoWriter* video) {
  std::vector<Image> sheet;
  Image img;
  for (int i = 0; i < sched.frames; ++i) {
    const double t = sched.t0 + i / a.fps;
    binding.apply(clip_pose_at(clip, t), data);
    const ForecastFrame f = frame_forecast(forecast, clip, t);
    renderer->render(data, &f, &img);
    if (!a.no_png) {
      char name[32];
      std::snprintf(name, sizeof(name), "frame_%05d.png", i);
      write_png((fs::path(a.out) / name).string(), img);
    }
    if (video) video->write(img);
    if (std::find(sched.sheet_index.begin(), sched.sheet_index.end(), i) !=
        sched.sheet_index.end()) {
      sheet.push_back(img);
    }
  }
  return sheet;
}

void print_summary(const RenderArgs& a, const Humanoid& humanoid, const ForecastSetup& s,
                   const FrameSchedule& sched, Preset preset, double secs,
                   const std::string& sheet_path, size_t sheet_frames) {
  std::printf("render: %s on %s\n", a.clip.c_str(), humanoid.label.c_str());
  std::printf("  forecast:  %s\n", s.forecaster ? s.forecaster->name().c_str()
                                                : "none (replay only; pass --checkpoint)");
  if (!s.occlusion_note.empty())
    std::printf("  history:   %s over all %d frames\n", s.occlusion_note.c_str(),
                s.request.occlusion.frames);
  std::printf("  frames:    %d (%.3f s .. %.3f s at %g fps), %dx%d, preset %s\n", sched.frames,
              sched.t0, sched.t1, a.fps, a.width, a.height, preset_name(preset));
  std::printf("  wall time: %.2f s (%.1f frames/s)\n", secs, sched.frames / secs);
  if (!a.no_png) std::printf("  PNG:       %s/frame_%%05d.png\n", a.out.c_str());
  if (!a.video.empty()) std::printf("  video:     %s\n", a.video.c_str());
  std::printf("  sheet:     %s (%zu frames)\n", sheet_path.c_str(), sheet_frames);
}

}  // namespace

void run_render(const RenderArgs& a) {
  if (!(a.fps > 0)) throw Error("--fps must be positive");
  const Clip clip = sim::import_clip(a.clip);
  if (clip.num_frames() == 0) throw Error(a.clip + ": clip has no frames");
  const ForecastSetup forecast = load_forecaster(a, clip);

  const Humanoid humanoid = resolve_humanoid(clip.skeleton, a.humanoid);
  const HumanoidBinding binding(humanoid.model.get(), clip.skeleton);
  RenderOptions opts;
  opts.width = a.width;
  opts.height = a.height;
  opts.preset = parse_preset(a.preset);
  opts.camera = parse_camera(a.camera);
  opts.opacity_mapping = parse_opacity(a.opacity);
  ForecastRenderer renderer(humanoid.model.get(), binding, opts);
  sim::DataPtr data(mj_makeData(humanoid.model.get()));
  const FrameSchedule sched = frame_schedule(a, clip);

  fs::create_directories(a.out);
  std::unique_ptr<VideoWriter> video;
  if (!a.video.empty()) video = std::make_unique<VideoWriter>(a.video, a.width, a.height, a.fps);
  const auto start = std::chrono::steady_clock::now();
  const std::vector<Image> sheet =
      draw_frames(a, clip, forecast, sched, binding, &renderer, data.get(), video.get());
  if (video) video->close();
  const std::string sheet_path = (fs::path(a.out) / "contact_sheet.png").string();
  write_png(sheet_path, contact_sheet(sheet, 4, a.width >= 1280 ? 4 : 2));
  const double secs =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  print_summary(a, humanoid, forecast, sched, opts.preset, secs, sheet_path, sheet.size());
}

}  // namespace motron::render
