// motron-sim render --clip FILE [--checkpoint FILE | --baseline] --out DIR [options]
//
// Off-screen rendering (OSMesa) of a clip replayed on its humanoid, with the forecast's modes
// as probability-weighted ghosts for each chosen horizon: PNG frames, an optional H.264 MP4
// (raw frames piped into ffmpeg, no PNG on that path) and a contact sheet for reports. With
// --occlude-joints the forecast is made from a history with those joints hidden. The work is
// render::run_render (render/src/render_run.cc).
#include <memory>

#include "motron/render/render_run.h"
#include "verbs.h"

namespace motron::cli {

void add_render_verb(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "render",
      "Render a clip off-screen with the forecast modes as probability-weighted ghosts "
      "(PNG frames, MP4 video, contact sheet). Without --checkpoint or --baseline only the "
      "replayed human is drawn.");
  auto a = std::make_shared<render::RenderArgs>();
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
  cmd->add_option("--occlude-joints", a->occlude_joints,
                  "Occlude these joints (skeleton names, comma-separated) over the whole history "
                  "of every forecast, as evaluate --occlude-joints does; the modes and --samples "
                  "drawn are the occluded forecast's, the joints marked in red on the human")
      ->delimiter(',');
  cmd->add_option("--occluded-input", a->occluded_input,
                  "How Motron takes the occluded joints: identity (as node dropout trains it; "
                  "the decoder starts where the checkpoint's model.occluded_start says) or "
                  "last-seen (the value before the history), as evaluate --occluded-input")
      ->check(CLI::IsMember({"identity", "last-seen"}))
      ->capture_default_str();
  cmd->callback([a] { render::run_render(*a); });
}

}  // namespace motron::cli
