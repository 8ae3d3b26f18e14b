// motron-sim render --clip FILE [--checkpoint FILE | --baseline] --out DIR [options]
//
// Off-screen rendering (OSMesa) of a clip replayed on its humanoid, with the forecast's modes
// as probability-weighted ghosts for each chosen horizon: PNG frames, an optional H.264 MP4
// (raw frames piped into ffmpeg, no PNG on that path) and a contact sheet for reports.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "motron/error.h"
#include "motron/eval/motron_forecaster.h"
#include "motron/model/checkpoint.h"
#include "motron/render/forecast_adapter.h"
#include "motron/render/renderer.h"
#include "motron/render/video_writer.h"
#include "motron/sim/mocap_import.h"
#include "render_run.h"
#include "replay_common.h"
#include "verbs.h"

namespace motron::cli {

namespace {

render::OpacityMapping parse_opacity(const std::string& s) {
  if (s == "relative") return render::OpacityMapping::kRelativeToMax;
  if (s == "absolute") return render::OpacityMapping::kAbsolute;
  if (s == "sqrt") return render::OpacityMapping::kSqrtRelativeToMax;
  if (s == "spec") return render::OpacityMapping::kSpecFigure;
  throw Error("--opacity: unknown mapping '" + s + "' (expected relative, sqrt, absolute or spec)");
}

}  // namespace

void run_render(const RenderArgs& a) {
  namespace fs = std::filesystem;
  if (!(a.fps > 0)) throw Error("--fps must be positive");
  const Clip clip = sim::import_clip(a.clip);
  if (clip.num_frames() == 0) throw Error(a.clip + ": clip has no frames");

  // The forecaster: Motron from a checkpoint, the test baseline, or none (replay only).
  std::unique_ptr<PoseForecaster> forecaster;
  render::ForecastRequest request;
  request.horizons_s.clear();
  for (double h : a.horizons_ms) {
    if (!(h > 0)) throw Error("--horizons-ms: horizons must be positive");
    request.horizons_s.push_back(h / 1000.0);
  }
  request.samples = a.samples;
  request.seed = a.seed;
  if (!a.checkpoint.empty() && a.baseline)
    throw Error("--checkpoint and --baseline exclude each other");
  if (!a.checkpoint.empty()) {
    const Checkpoint ckpt = load_checkpoint(a.checkpoint);
    require_skeleton(ckpt, clip.skeleton, a.clip);
    request.model_fps = ckpt.model.fps;
    char fps_buf[32];
    std::snprintf(fps_buf, sizeof(fps_buf), "%g", ckpt.model.fps);
    const std::string fps_text = fps_buf;
    for (double h : request.horizons_s) {
      if (std::lround(h * ckpt.model.fps) > ckpt.model.horizon) {
        throw Error("--horizons-ms: " + std::to_string(int(h * 1000)) +
                    " ms is beyond the model's " + std::to_string(ckpt.model.horizon) +
                    " steps at " + fps_text + " Hz");
      }
    }
    forecaster = std::make_unique<MotronPoseForecaster>(model_from_checkpoint(ckpt, a.checkpoint),
                                                        ckpt.skeleton, ckpt.model.history,
                                                        ckpt.model.horizon);
  } else if (a.baseline) {
    forecaster = std::make_unique<render::StandInMixtureForecaster>();
    request.model_fps = 25;
  }

  const Humanoid humanoid = resolve_humanoid(clip.skeleton, a.humanoid);
  const render::HumanoidBinding binding(humanoid.model.get(), clip.skeleton);
  render::RenderOptions opts;
  opts.width = a.width;
  opts.height = a.height;
  opts.preset = render::parse_preset(a.preset);
  opts.camera = render::parse_camera(a.camera);
  opts.opacity_mapping = parse_opacity(a.opacity);
  render::ForecastRenderer renderer(humanoid.model.get(), binding, opts);
  sim::DataPtr data(mj_makeData(humanoid.model.get()));

  const double t0 = std::max(0.0, a.from_ms / 1000.0);
  const double t1 = a.to_ms < 0 ? (clip.num_frames() - 1) / clip.fps
                                : std::min(a.to_ms / 1000.0, (clip.num_frames() - 1) / clip.fps);
  if (t1 < t0) throw Error("--from-ms is after --to-ms (or after the clip's end)");
  const int frames = int(std::floor((t1 - t0) * a.fps + 1e-9)) + 1;

  fs::create_directories(a.out);
  std::unique_ptr<render::VideoWriter> video;
  if (!a.video.empty()) {
    video = std::make_unique<render::VideoWriter>(a.video, a.width, a.height, a.fps);
  }
  // Frames for the contact sheet: evenly spaced over the range, first and last included.
  const int sheet_n = std::max(1, std::min(a.sheet_frames, frames));
  std::vector<int> sheet_index;
  for (int i = 0; i < sheet_n; ++i) {
    sheet_index.push_back(
        sheet_n == 1 ? 0 : int(std::lround(double(i) * (frames - 1) / (sheet_n - 1))));
  }
  std::vector<render::Image> sheet;

  const auto start = std::chrono::steady_clock::now();
  render::Image img;
  for (int i = 0; i < frames; ++i) {
    const double t = t0 + i / a.fps;
    binding.apply(render::clip_pose_at(clip, t), data.get());
    render::ForecastFrame f;
    if (forecaster) {
      f = render::forecast_frame(*forecaster, clip, t, request);
    } else {
      f.time_s = t;
      f.frame = int(std::lround(t * clip.fps));
      f.label = "replay only (no --checkpoint)";
    }
    renderer.render(data.get(), &f, &img);
    if (!a.no_png) {
      char name[32];
      std::snprintf(name, sizeof(name), "frame_%05d.png", i);
      render::write_png((fs::path(a.out) / name).string(), img);
    }
    if (video) video->write(img);
    if (std::find(sheet_index.begin(), sheet_index.end(), i) != sheet_index.end()) {
      sheet.push_back(img);
    }
  }
  if (video) video->close();
  const std::string sheet_path = (fs::path(a.out) / "contact_sheet.png").string();
  render::write_png(sheet_path, render::contact_sheet(sheet, 4, a.width >= 1280 ? 4 : 2));
  const double secs =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  std::printf("render: %s on %s\n", a.clip.c_str(), humanoid.label.c_str());
  std::printf("  forecast:  %s\n",
              forecaster ? forecaster->name().c_str() : "none (replay only; pass --checkpoint)");
  std::printf("  frames:    %d (%.3f s .. %.3f s at %g fps), %dx%d, preset %s\n", frames, t0, t1,
              a.fps, a.width, a.height, render::preset_name(opts.preset));
  std::printf("  wall time: %.2f s (%.1f frames/s)\n", secs, frames / secs);
  if (!a.no_png) std::printf("  PNG:       %s/frame_%%05d.png\n", a.out.c_str());
  if (video) std::printf("  video:     %s\n", a.video.c_str());
  std::printf("  sheet:     %s (%zu frames)\n", sheet_path.c_str(), sheet.size());
}

void add_render_verb(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "render",
      "Render a clip off-screen with the forecast modes as probability-weighted ghosts "
      "(PNG frames, MP4 video, contact sheet). Without --checkpoint or --baseline only the "
      "replayed human is drawn.");
  auto a = std::make_shared<RenderArgs>();
  cmd->add_option("--clip", a->clip, "Mocap clip (.bvh[.gz], .txt[.gz], .mclip)")->required();
  cmd->add_option("--checkpoint", a->checkpoint,
                  "Motron checkpoint: draws its mixture modes (opacity from pi). Optional: "
                  "without it only the replay is rendered");
  cmd->add_flag("--baseline", a->baseline,
                "Instead of a model, draw two test ghosts: constant velocity (weight 0.6) and "
                "half velocity (0.4). Not a probabilistic forecast; for checking the renderer");
  cmd->add_option("--out", a->out, "Folder for frame_NNNNN.png and contact_sheet.png")->required();
  cmd->add_option("--horizons-ms", a->horizons_ms, "Forecast horizons to draw, e.g. 500,1000")
      ->delimiter(',');
  cmd->add_option("--video", a->video, "Also write an H.264 MP4 (needs ffmpeg)");
  cmd->add_option("--preset", a->preset,
                  "fast (no multisampling or shadows) or quality (4x MSAA, shadows)")
      ->check(CLI::IsMember({"fast", "quality"}));
  cmd->add_option("--width", a->width, "Image width in pixels (even for video)");
  cmd->add_option("--height", a->height, "Image height in pixels (even for video)");
  cmd->add_option("--from-ms", a->from_ms, "Start time in the clip");
  cmd->add_option("--to-ms", a->to_ms, "End time in the clip (default: its end)");
  cmd->add_option("--fps", a->fps, "Output frames per second (default 25)");
  cmd->add_option("--camera", a->camera,
                  "tracking (follows the human), fixed, or the name of a camera of the model");
  cmd->add_option("--humanoid", a->humanoid,
                  "MJCF humanoid (default: humanoid_models/ if one matches the clip's skeleton, "
                  "else generated from it)");
  cmd->add_option("--opacity", a->opacity,
                  "Mode opacity: relative (pi / max pi), sqrt (sqrt(pi / max pi)), absolute (pi) "
                  "or spec (paper figures: "
                  "min-max rescaled, floor 0.15); always capped below opaque");
  cmd->add_option("--samples", a->samples, "Sampled poses per horizon, drawn as dots");
  cmd->add_option("--seed", a->seed, "Seed for the sampled poses");
  cmd->add_option("--sheet-frames", a->sheet_frames, "Frames in the contact sheet (default 12)");
  cmd->add_flag("--no-png", a->no_png, "Do not write the PNG frames (video and sheet only)");
  cmd->callback([a] { run_render(*a); });
}

}  // namespace motron::cli
