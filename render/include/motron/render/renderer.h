// Off-screen rendering of a MuJoCo scene with the probability-weighted forecast modes.
//
// The replayed human and every other body of the scene (robots, obstacles) are drawn as they
// are. For each horizon of a ForecastFrame, each mode becomes a ghost humanoid in the mode's
// colour whose visible opacity follows its probability (forecast_frame.h documents the
// mapping); probability 0 adds no geom at all. Ghosts are placed with a scratch mjData and
// mj_kinematics, their geoms appended to the same mjvScene with mjv_addGeoms and recoloured.
// Ghosts cast no shadow: with shadows on, the GL alpha test keeps transparent geoms out of the
// shadow map (renderer.cc explains; only the first shadow-casting light keeps its shadows), and
// for the same reason the floor does not reflect ghosts in the quality preset.
//
// One renderer owns one OSMesa context, a private copy of the model (its <visual> settings are
// changed for the off-screen size and preset) and the MuJoCo render context. Use it from one
// thread at a time; it makes its context current on every call.
#pragma once

#include <mujoco/mujoco.h>

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "motron/render/forecast_frame.h"
#include "motron/render/gl_context.h"
#include "motron/render/humanoid_binding.h"
#include "motron/render/image.h"
#include "motron/render/interaction_camera.h"

namespace motron::render {

// fast: no multisampling, no shadows or reflections, coarse tessellation (for video and tests).
// quality: 4x multisampling, shadows, reflections, MuJoCo's default tessellation.
enum class Preset { kFast, kQuality };
Preset parse_preset(const std::string& name);  // "fast" | "quality"; throws motron::Error
const char* preset_name(Preset p);

struct CameraSpec {
  enum class Kind {
    kFixed,     // a free camera at lookat/distance/azimuth/elevation
    kTracking,  // follows the human's root subtree centre of mass at distance/azimuth/elevation
    kNamed,     // a <camera> of the model, by name
    // keeps the human's root, `frame_bodies` / `frame_sites` and the likeliest ghost of each
    // horizon in view together at azimuth/elevation, distance from their spread
    // (interaction_camera.h)
    kInteraction,
  };
  Kind kind = Kind::kTracking;
  std::string name;                 // kNamed
  Vec3d lookat = Vec3d(0, 0, 0.9);  // kFixed
  double distance = 4.5;            // metres
  double azimuth = 120;             // degrees (MuJoCo's convention)
  double elevation = -15;           // degrees
  // kInteraction: what to keep in view besides the human (e.g. the robot's base body and tool
  // site), and how; lookat.z() is the view's height. fovy and aspect are taken from the model
  // and the image size.
  std::vector<int> frame_bodies, frame_sites;
  InteractionFraming framing;
};
// "fixed", "track" or "tracking", "interaction", or "camera:NAME" / any other string naming a
// model camera.
CameraSpec parse_camera(const std::string& text);

struct RenderOptions {
  int width = 640;
  int height = 480;
  Preset preset = Preset::kFast;
  CameraSpec camera;
  OpacityMapping opacity_mapping = OpacityMapping::kRelativeToMax;
  double max_opacity = 0.8;  // opacity of the likeliest mode; kept <= 0.95 (never opaque)
  // Ghost limbs are drawn this much thinner than the real human's, so that where a ghost
  // overlaps the human (short horizons, models without root motion) the human's own surface
  // still shows around it.
  double ghost_radius_scale = 0.7;
  bool overlay = true;               // time, frame and mode probabilities as text
  bool add_floor_if_missing = true;  // a grey plane at z = 0 when the model has no plane
  bool add_light_if_missing = true;  // a shadow-casting light above when the model has none
  double sample_radius = 0.015;      // sampled-pose dots, metres
  double occluded_radius = 0.085;    // occlusion markers, metres (wider than the limbs)
  std::array<float, 4> occluded_rgba = {0.95f, 0.05f, 0.05f, 1.0f};
  // Draw the replayed human in `human_rgba` (opaque), so that its colour never resembles a
  // mode's; false keeps the model's own colours.
  bool recolour_human = true;
  std::array<float, 4> human_rgba = {0.85f, 0.80f, 0.75f, 1.0f};
};

class ForecastRenderer {
 public:
  // Throws motron::Error if OSMesa or MuJoCo's render context cannot be made at this size.
  ForecastRenderer(const mjModel* model, const HumanoidBinding& binding,
                   const RenderOptions& options);
  ~ForecastRenderer();
  ForecastRenderer(const ForecastRenderer&) = delete;
  ForecastRenderer& operator=(const ForecastRenderer&) = delete;

  // Renders the scene in `state` (qpos and mocap set by the caller; positions, lights and
  // cameras are recomputed here with mj_kinematics, mj_comPos and mj_camlight) with the ghosts
  // of `forecast` (may be null). `state` must belong to the model given to the constructor.
  void render(mjData* state, const ForecastFrame* forecast, Image* out);
  Image render(mjData* state, const ForecastFrame* forecast = nullptr);

  const RenderOptions& options() const { return opts_; }
  const mjModel* model() const { return model_; }
  const HumanoidBinding& binding() const { return binding_; }
  mjvCamera& camera() { return cam_; }
  // Number of ghost geoms (modes and sample dots) added in the last render.
  int last_ghost_geoms() const { return last_ghost_geoms_; }
  // The interaction camera's view in the last render (smoothed; kInteraction only).
  const InteractionView& last_interaction_view() const { return interaction_view_; }
  // Where a world point appears in the last rendered image: pixel (x, y), y downwards, from the
  // top-left corner; false when the point is behind the camera.
  bool project(const Vec3d& world, double* x, double* y) const;

 private:
  void setup_camera(const mjData* state, const ForecastFrame* forecast);
  void ensure_capacity(int extra_geoms);
  mjData* scratch(size_t index, const mjData* state);
  void add_ghost(const Pose& pose, const std::array<float, 3>& rgb, double opacity, size_t slot,
                 const mjData* state);
  void add_samples(const HorizonGhosts& h, size_t* slot, const mjData* state);
  void add_occlusion_markers(const ForecastFrame& f, const mjData* state);
  void add_decorations(const ForecastFrame& f);
  void place_interaction_camera(const mjData* state, const ForecastFrame* forecast);
  void add_floor_and_light();
  void recolour_human();
  void add_forecast(const ForecastFrame* forecast, const mjData* state);
  void draw_overlay(const ForecastFrame* f, const mjData* state);
  mjvGeom* new_geom();

  RenderOptions opts_;
  HumanoidBinding binding_;
  mjModel* model_ = nullptr;  // private copy
  std::unique_ptr<OsMesaContext> gl_;
  mjvScene scn_;
  mjrContext con_;
  mjvOption opt_;
  mjvPerturb pert_;
  mjvCamera cam_;
  bool model_has_floor_ = false;
  int human_geoms_ = 0;
  std::vector<mjData*> scratch_;
  std::vector<uint8_t> readback_;
  int last_ghost_geoms_ = 0;
  InteractionSmoother smoother_{0};
  InteractionView interaction_view_;
};

}  // namespace motron::render
