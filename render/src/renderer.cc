#include "motron/render/renderer.h"

#include <GL/gl.h>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "motron/error.h"
#include "motron/sim/mujoco_util.h"

namespace motron::render {

Preset parse_preset(const std::string& name) {
  if (name == "fast") return Preset::kFast;
  if (name == "quality") return Preset::kQuality;
  throw Error("unknown render preset '" + name + "' (expected fast or quality)");
}

const char* preset_name(Preset p) {
  return p == Preset::kFast ? "fast" : "quality";
}

CameraSpec parse_camera(const std::string& text) {
  CameraSpec c;
  if (text == "fixed") {
    c.kind = CameraSpec::Kind::kFixed;
  } else if (text == "track" || text == "tracking") {
    c.kind = CameraSpec::Kind::kTracking;
  } else if (text == "interaction") {
    c.kind = CameraSpec::Kind::kInteraction;
  } else if (text.empty()) {
    throw Error("empty camera name");
  } else {
    c.kind = CameraSpec::Kind::kNamed;
    c.name = text.rfind("camera:", 0) == 0 ? text.substr(7) : text;
  }
  return c;
}

namespace {
constexpr int kBaseGeoms = 1000;

void make_scene(const mjModel* model, mjvScene* scn, int maxgeom) {
  mjv_makeScene(model, scn, maxgeom);
  // mjv_makeScene mallocs the geoms without clearing them, and neither mjv_updateScene nor
  // mjv_initGeom writes every field (transparent, camdist; objtype, objid and segid of the geoms
  // added here): zeroed, nothing drawn can depend on what the heap held before.
  std::memset(scn->geoms, 0, sizeof(mjvGeom) * size_t(scn->maxgeom));
}
}  // namespace

ForecastRenderer::ForecastRenderer(const mjModel* model, const HumanoidBinding& binding,
                                   const RenderOptions& options)
    : opts_(options), binding_(binding) {
  sim::install_mujoco_error_handler();
  if (opts_.width <= 0 || opts_.height <= 0 || opts_.width > 8192 || opts_.height > 8192) {
    throw Error("render size must be between 1x1 and 8192x8192, got " +
                std::to_string(opts_.width) + "x" + std::to_string(opts_.height));
  }
  opts_.max_opacity = std::clamp(opts_.max_opacity, 0.0, 0.95);
  model_ = mj_copyModel(nullptr, model);
  // The interaction framing needs the view's real angles: the free camera's fovy is the model's.
  opts_.camera.framing.fovy_deg = model_->vis.global.fovy;
  opts_.camera.framing.aspect = double(opts_.width) / opts_.height;
  smoother_ = InteractionSmoother(opts_.camera.framing.smoothing_s);
  // The off-screen buffer's size and the tessellation are read from the model by
  // mjr_makeContext, so the private copy is adjusted before the context is made.
  mjVisual& vis = model_->vis;
  vis.global.offwidth = opts_.width;
  vis.global.offheight = opts_.height;
  if (opts_.preset == Preset::kFast) {
    vis.quality.offsamples = 0;
    vis.quality.numslices = 10;
    vis.quality.numstacks = 4;
    vis.quality.numquads = 2;
  } else {
    vis.quality.offsamples = 4;
    vis.quality.numslices = std::max(vis.quality.numslices, 28);
    vis.quality.numstacks = std::max(vis.quality.numstacks, 16);
    vis.quality.shadowsize = std::max(vis.quality.shadowsize, 4096);
  }
  for (int g = 0; g < model_->ngeom; ++g) {
    if (model_->geom_type[g] == mjGEOM_PLANE) {
      model_has_floor_ = true;
      // A plane's third size is its rendering grid spacing: "20 20 0.1" draws up to 200 x 200
      // quads, the largest single cost of a fast frame on llvmpipe. 16 quads a side keep the
      // lighting smooth enough for previews.
      mjtNum* size = model_->geom_size + 3 * g;
      if (opts_.preset == Preset::kFast && size[2] > 0) {
        size[2] = std::max(size[2], std::max(size[0], size[1]) / 8);
      }
    }
    if (binding_.is_human_body(model_->geom_bodyid[g])) ++human_geoms_;
  }

  gl_ = std::make_unique<OsMesaContext>(opts_.width, opts_.height);
  mjv_defaultOption(&opt_);
  mjv_defaultPerturb(&pert_);
  mjv_defaultCamera(&cam_);
  mjv_defaultScene(&scn_);
  make_scene(model_, &scn_, kBaseGeoms);
  mjr_defaultContext(&con_);
  mjr_makeContext(model_, &con_, mjFONTSCALE_150);
  mjr_setBuffer(mjFB_OFFSCREEN, &con_);
  if (con_.currentBuffer != mjFB_OFFSCREEN || con_.offWidth < opts_.width ||
      con_.offHeight < opts_.height) {
    mjr_freeContext(&con_);
    mjv_freeScene(&scn_);
    mj_deleteModel(model_);
    throw Error("MuJoCo could not create a " + std::to_string(opts_.width) + "x" +
                std::to_string(opts_.height) + " off-screen framebuffer");
  }
  readback_.resize(size_t(opts_.width) * opts_.height * 3);
}

ForecastRenderer::~ForecastRenderer() {
  gl_->make_current();
  mjr_freeContext(&con_);
  mjv_freeScene(&scn_);
  for (mjData* d : scratch_) mj_deleteData(d);
  mj_deleteModel(model_);
}

Image ForecastRenderer::render(mjData* state, const ForecastFrame* forecast) {
  Image img;
  render(state, forecast, &img);
  return img;
}

void ForecastRenderer::setup_camera(const mjData* state, const ForecastFrame* forecast) {
  const CameraSpec& c = opts_.camera;
  switch (c.kind) {
    case CameraSpec::Kind::kFixed:
      cam_.type = mjCAMERA_FREE;
      for (int i = 0; i < 3; ++i) cam_.lookat[i] = c.lookat[i];
      break;
    case CameraSpec::Kind::kTracking: {
      // Follow the human's centre of mass horizontally; keep the height of the view fixed at
      // the lookat height so that crouching does not bob the camera.
      cam_.type = mjCAMERA_FREE;
      const mjtNum* com = state->subtree_com + 3 * binding_.root_body();
      cam_.lookat[0] = com[0];
      cam_.lookat[1] = com[1];
      cam_.lookat[2] = c.lookat[2];
      break;
    }
    case CameraSpec::Kind::kInteraction:
      place_interaction_camera(state, forecast);
      break;
    case CameraSpec::Kind::kNamed: {
      const int id = mj_name2id(model_, mjOBJ_CAMERA, c.name.c_str());
      if (id < 0) {
        std::string names;
        for (int i = 0; i < model_->ncam; ++i) {
          names += std::string(names.empty() ? "" : ", ") + mj_id2name(model_, mjOBJ_CAMERA, i);
        }
        throw Error("the model has no camera named '" + c.name + "' (cameras: " +
                    (names.empty() ? "none" : names) + "; or use fixed, tracking)");
      }
      cam_.type = mjCAMERA_FIXED;
      cam_.fixedcamid = id;
      return;
    }
  }
  if (c.kind != CameraSpec::Kind::kInteraction) cam_.distance = c.distance;
  cam_.azimuth = c.azimuth;
  cam_.elevation = c.elevation;
}

void ForecastRenderer::place_interaction_camera(const mjData* state,
                                                const ForecastFrame* forecast) {
  const CameraSpec& c = opts_.camera;
  auto point = [](const mjtNum* p) { return Vec3d(p[0], p[1], p[2]); };
  std::vector<Vec3d> points = {point(state->xpos + 3 * binding_.root_body())};
  for (int b : c.frame_bodies)
    if (b >= 0 && b < model_->nbody) points.push_back(point(state->xpos + 3 * b));
  for (int s : c.frame_sites)
    if (s >= 0 && s < model_->nsite) points.push_back(point(state->site_xpos + 3 * s));
  // The likeliest ghost of each horizon too: the forecast is what the video is about, and it
  // runs ahead of the walker.
  if (forecast)
    for (const HorizonGhosts& h : forecast->horizons) {
      const ModeGhost* best = nullptr;
      for (const ModeGhost& g : h.modes)
        if (!best || g.probability > best->probability) best = &g;
      if (best && best->probability > 0) points.push_back(best->pose.root_translation);
    }
  interaction_view_ = smoother_.update(
      interaction_view(points, c.lookat.z(), c.azimuth, c.elevation, c.framing), state->time);
  cam_.type = mjCAMERA_FREE;
  for (int i = 0; i < 3; ++i) cam_.lookat[i] = interaction_view_.lookat[i];
  cam_.distance = interaction_view_.distance;
}

bool ForecastRenderer::project(const Vec3d& world, double* px, double* py) const {
  // The view mjr_render draws: the average of the two eyes (no stereo), its frustum widened
  // to the image's aspect about frustum_center.
  mjvGLCamera cam = mjv_averageCamera(scn_.camera, scn_.camera + 1);
  Vec3d fwd(cam.forward[0], cam.forward[1], cam.forward[2]);
  Vec3d up(cam.up[0], cam.up[1], cam.up[2]);
  const Vec3d right = fwd.cross(up);
  const Vec3d rel = world - Vec3d(cam.pos[0], cam.pos[1], cam.pos[2]);
  const double z = rel.dot(fwd);
  if (z <= 1e-9) return false;
  const double half_h = 0.5 * (cam.frustum_top - cam.frustum_bottom);
  const double half_w = half_h * opts_.width / opts_.height;
  const double xn = (rel.dot(right) * cam.frustum_near / z - cam.frustum_center) / half_w;
  const double yn =
      (rel.dot(up) * cam.frustum_near / z - 0.5 * (cam.frustum_top + cam.frustum_bottom)) / half_h;
  *px = 0.5 * (xn + 1) * opts_.width;
  *py = 0.5 * (1 - yn) * opts_.height;
  return true;
}

void ForecastRenderer::ensure_capacity(int extra_geoms) {
  const int need = scn_.ngeom + extra_geoms;
  if (need <= scn_.maxgeom) return;
  // Grow and rebuild: the scene is cheap to refill, and render() calls mjv_updateScene again.
  mjtByte flags[mjNRNDFLAG];
  std::memcpy(flags, scn_.flags, sizeof(flags));
  mjv_freeScene(&scn_);
  make_scene(model_, &scn_, std::max(need * 2, kBaseGeoms));
  std::memcpy(scn_.flags, flags, sizeof(flags));
}

mjData* ForecastRenderer::scratch(size_t index, const mjData* state) {
  while (scratch_.size() <= index) scratch_.push_back(mj_makeData(model_));
  mjData* d = scratch_[index];
  // Joints of other bodies (robots) as in the scene, so that a ghost never moves anything else.
  mju_copy(d->qpos, state->qpos, model_->nq);
  if (model_->nmocap) {
    mju_copy(d->mocap_pos, state->mocap_pos, 3 * model_->nmocap);
    mju_copy(d->mocap_quat, state->mocap_quat, 4 * model_->nmocap);
  }
  return d;
}

mjvGeom* ForecastRenderer::new_geom() {
  if (scn_.ngeom >= scn_.maxgeom) return nullptr;  // capacity was reserved; never expected
  return scn_.geoms + scn_.ngeom++;
}

namespace {

float head_distance(const mjvScene& scn, const float* pos) {
  float d2 = 0;
  for (int i = 0; i < 3; ++i) {
    const float h = 0.5f * (scn.camera[0].pos[i] + scn.camera[1].pos[i]);
    d2 += (pos[i] - h) * (pos[i] - h);
  }
  return std::sqrt(d2);
}

}  // namespace

void ForecastRenderer::add_ghost(const Pose& pose, const std::array<float, 3>& rgb, double opacity,
                                 size_t slot, const mjData* state) {
  mjData* d = scratch(slot, state);
  binding_.apply(pose, d);
  mj_kinematics(model_, d);
  const int start = scn_.ngeom;
  mjv_addGeoms(model_, d, &opt_, &pert_, mjCAT_DYNAMIC, &scn_);
  const float alpha = float(geom_alpha_for_opacity(opacity));
  int keep = start;
  for (int i = start; i < scn_.ngeom; ++i) {
    mjvGeom g = scn_.geoms[i];
    // Only the human's own geoms: sites, joints and other bodies of the model are not ghosted.
    if (g.objtype != mjOBJ_GEOM || !binding_.is_human_body(model_->geom_bodyid[g.objid])) {
      continue;
    }
    g.rgba[0] = rgb[0];
    g.rgba[1] = rgb[1];
    g.rgba[2] = rgb[2];
    g.rgba[3] = alpha;
    // Radii only (size[0] of spheres and capsules; the half-length is kept so joints still meet).
    if (g.type == mjGEOM_SPHERE || g.type == mjGEOM_CAPSULE || g.type == mjGEOM_CYLINDER) {
      g.size[0] *= float(opts_.ghost_radius_scale);
      if (g.type == mjGEOM_SPHERE) g.size[1] = g.size[2] = g.size[0];
    }
    g.texid = -1;
    g.emission = 0.25f;
    g.specular = 0.2f;
    g.reflectance = 0;
    g.transparent = 1;
    g.category = mjCAT_DECOR;
    g.segid = -1;
    g.camdist = head_distance(scn_, g.pos);
    scn_.geoms[keep++] = g;
  }
  last_ghost_geoms_ += keep - start;
  scn_.ngeom = keep;
}

void ForecastRenderer::add_samples(const HorizonGhosts& h, size_t* slot, const mjData* state) {
  const int J = binding_.skeleton().num_joints();
  const float alpha = float(geom_alpha_for_opacity(0.6));
  for (const SampledPose& s : h.samples) {
    mjData* d = scratch((*slot)++, state);
    binding_.apply(s.pose, d);
    mj_kinematics(model_, d);
    const std::array<float, 3> rgb =
        s.mode >= 0 ? mode_colour(s.mode) : std::array<float, 3>{0.6f, 0.6f, 0.6f};
    const float rgba[4] = {rgb[0], rgb[1], rgb[2], alpha};
    const mjtNum size[3] = {opts_.sample_radius, opts_.sample_radius, opts_.sample_radius};
    for (int j = 0; j < J; ++j) {
      const int b = binding_.body_of_joint(j);
      if (b < 0) continue;
      mjvGeom* g = new_geom();
      if (!g) return;
      mjv_initGeom(g, mjGEOM_SPHERE, size, d->xpos + 3 * b, nullptr, rgba);
      g->category = mjCAT_DECOR;
      g->transparent = 1;
      g->emission = 0.3f;
      g->camdist = head_distance(scn_, g->pos);
      ++last_ghost_geoms_;
    }
  }
}

void ForecastRenderer::add_occlusion_markers(const ForecastFrame& f, const mjData* state) {
  const mjtNum size[3] = {opts_.occluded_radius, opts_.occluded_radius, opts_.occluded_radius};
  for (int j : f.occluded_joints) {
    if (j < 0 || j >= binding_.skeleton().num_joints()) {
      throw Error("occluded joint index " + std::to_string(j) + " is outside the skeleton");
    }
    const int b = binding_.body_of_joint(j);
    if (b < 0) continue;
    mjvGeom* g = new_geom();
    if (!g) return;
    mjv_initGeom(g, mjGEOM_SPHERE, size, state->xpos + 3 * b, nullptr, opts_.occluded_rgba.data());
    g->category = mjCAT_DECOR;
    g->emission = 0.4f;
  }
}

void ForecastRenderer::add_decorations(const ForecastFrame& f) {
  auto style = [&](mjvGeom* g, const std::array<float, 4>& rgba) {
    g->category = mjCAT_DECOR;
    g->emission = 0.5f;  // reads as its colour in shadow too
    g->transparent = rgba[3] < 1;
    g->camdist = head_distance(scn_, g->pos);
  };
  for (const Segment& s : f.segments) {
    if ((s.to - s.from).norm() < 1e-9) continue;  // a connector needs a direction
    mjvGeom* g = new_geom();
    if (!g) return;
    mjv_initGeom(g, mjGEOM_CAPSULE, nullptr, nullptr, nullptr, s.rgba.data());
    mjv_makeConnector(g, mjGEOM_CAPSULE, s.radius, s.from.x(), s.from.y(), s.from.z(), s.to.x(),
                      s.to.y(), s.to.z());
    style(g, s.rgba);
  }
  for (const Marker& m : f.markers) {
    mjvGeom* g = new_geom();
    if (!g) return;
    const mjtNum size[3] = {m.radius, m.radius, m.radius};
    const mjtNum pos[3] = {m.position.x(), m.position.y(), m.position.z()};
    mjv_initGeom(g, mjGEOM_SPHERE, size, pos, nullptr, m.rgba.data());
    style(g, m.rgba);
  }
}

void ForecastRenderer::add_floor_and_light() {
  if (opts_.add_floor_if_missing && !model_has_floor_) {
    mjvGeom* g = new_geom();
    if (g) {
      const mjtNum size[3] = {20, 20, 0.1};
      const mjtNum pos[3] = {0, 0, 0};
      const float rgba[4] = {0.55f, 0.57f, 0.60f, 1};
      mjv_initGeom(g, mjGEOM_PLANE, size, pos, nullptr, rgba);
      g->category = mjCAT_STATIC;
      g->specular = 0.1f;
    }
  }
  const int model_lights = scn_.nlight - (model_->vis.headlight.active ? 1 : 0);
  if (opts_.add_light_if_missing && model_lights <= 0 && scn_.nlight < mjMAXLIGHT) {
    mjvLight& l = scn_.lights[scn_.nlight++];
    std::memset(&l, 0, sizeof(l));
    // A spot light high above the human, so that shadows fall close under the feet.
    const float* look = nullptr;
    float lookat[3] = {float(cam_.lookat[0]), float(cam_.lookat[1]), 0};
    look = lookat;
    l.pos[0] = look[0] + 1.0f;
    l.pos[1] = look[1] - 1.0f;
    l.pos[2] = 6.0f;
    const float dir[3] = {look[0] - l.pos[0], look[1] - l.pos[1], -l.pos[2]};
    const float n = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
    for (int i = 0; i < 3; ++i) l.dir[i] = dir[i] / n;
    l.attenuation[0] = 1;
    l.cutoff = 45;
    l.exponent = 2;
    for (int i = 0; i < 3; ++i) {
      l.ambient[i] = 0.25f;
      l.diffuse[i] = 0.7f;
      l.specular[i] = 0.3f;
    }
    l.directional = 0;
    l.castshadow = 1;
  }
}

void ForecastRenderer::draw_overlay(const ForecastFrame* f, const mjData* state) {
  const mjrRect viewport = {0, 0, opts_.width, opts_.height};
  char left[256], right[256];
  if (f) {
    std::snprintf(left, sizeof(left), "time\nframe%s", f->label.empty() ? "" : "\n");
    std::snprintf(right, sizeof(right), "%.3f s\n%d%s%s", f->time_s, f->frame,
                  f->label.empty() ? "" : "\n", f->label.c_str());
  } else {
    std::snprintf(left, sizeof(left), "time");
    std::snprintf(right, sizeof(right), "%.3f s", state->time);
  }
  mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, left, right, &con_);
  if (!f) return;
  // The legend: one row at the bottom right, one small box per mode in the mode's colour with
  // its probability, after a grey box naming the horizons. Mixture weights are the same at
  // every horizon for Motron, so they are listed once; otherwise one row per horizon.
  std::vector<std::vector<std::pair<std::string, std::array<float, 3>>>> rows;
  auto same_weights = [&](const HorizonGhosts& a, const HorizonGhosts& b) {
    if (a.modes.size() != b.modes.size()) return false;
    for (size_t k = 0; k < a.modes.size(); ++k)
      if (a.modes[k].probability != b.modes[k].probability) return false;
    return true;
  };
  for (size_t i = 0; i < f->horizons.size();) {
    size_t j = i + 1;
    while (j < f->horizons.size() && same_weights(f->horizons[i], f->horizons[j])) ++j;
    std::string head = "+";
    for (size_t h = i; h < j; ++h) {
      char b[24];
      std::snprintf(b, sizeof b, "%s%.0f", h > i ? "/" : "", f->horizons[h].horizon_s * 1000);
      head += b;
    }
    head += " ms";
    std::vector<std::pair<std::string, std::array<float, 3>>> row;
    row.emplace_back(head, std::array<float, 3>{0.85f, 0.85f, 0.85f});
    for (size_t k = 0; k < f->horizons[i].modes.size(); ++k) {
      char b[32];
      std::snprintf(b, sizeof b, "%.2f", f->horizons[i].modes[k].probability);
      row.emplace_back(b, mode_colour(int(k)));
    }
    if (row.size() > 1) rows.push_back(std::move(row));
    i = j;
  }
  const int line_h = con_.charHeight + 6, pad = 5, margin = 6;
  for (size_t r = 0; r < rows.size(); ++r) {
    int x = opts_.width - margin;
    const int y = margin + int(rows.size() - 1 - r) * (line_h + 2);
    for (size_t c = rows[r].size(); c-- > 0;) {
      int w = 2 * pad;
      for (char ch : rows[r][c].first) w += con_.charWidth[int(ch) & 127];
      x -= w;
      const mjrRect rect = {x, y, w, line_h};
      const auto& col = rows[r][c].second;
      mjr_label(rect, mjFONT_NORMAL, rows[r][c].first.c_str(), 0.12f, 0.12f, 0.12f, 0.75f, col[0],
                col[1], col[2], &con_);
      x -= 2;
    }
  }
}

void ForecastRenderer::recolour_human() {
  // One neutral colour for the real human, whatever the model says, so that no ghost colour
  // can be mistaken for it.
  for (int i = 0; i < scn_.ngeom; ++i) {
    mjvGeom& g = scn_.geoms[i];
    if (g.objtype != mjOBJ_GEOM || !binding_.is_human_body(model_->geom_bodyid[g.objid]))
      continue;
    // Transparent as mjr_render will judge it (alpha below 0.995), not by g.transparent:
    // MuJoCo 2.2.2's mjv_updateScene never writes that field, only mjr_render does, so on a
    // scene's first frame it held whatever the malloc'd geom array held and some human geoms
    // kept the model's colour, differently from run to run (seen on quality-preset frames,
    // whose scene got recycled heap; the fast preset's happened to get zeroed memory).
    if (g.category != mjCAT_DYNAMIC || g.rgba[3] < 0.995f) continue;
    for (int c = 0; c < 4; ++c) g.rgba[c] = opts_.human_rgba[c];
    g.texid = -1;
  }
}

// The ghosts of every mode and horizon (opacity from the mode's probability), the sampled
// poses, the occlusion markers and the decorations.
void ForecastRenderer::add_forecast(const ForecastFrame* forecast, const mjData* state) {
  last_ghost_geoms_ = 0;
  if (!forecast) return;
  size_t slot = 0;
  for (const HorizonGhosts& h : forecast->horizons) {
    double pmin = 1e300, pmax = 0;
    for (const ModeGhost& g : h.modes) {
      pmin = std::min(pmin, g.probability);
      pmax = std::max(pmax, g.probability);
    }
    for (size_t k = 0; k < h.modes.size(); ++k) {
      const double o = visible_opacity(h.modes[k].probability, pmin, pmax, opts_.opacity_mapping,
                                       opts_.max_opacity);
      if (o <= 0) continue;  // probability 0: not a single geom
      add_ghost(h.modes[k].pose, mode_colour(int(k)), o, slot++, state);
    }
    add_samples(h, &slot, state);
  }
  add_occlusion_markers(*forecast, state);
  add_decorations(*forecast);
}

void ForecastRenderer::render(mjData* state, const ForecastFrame* forecast, Image* out) {
  gl_->make_current();
  // mj_kinematics alone leaves cameras and lights unplaced; mj_comPos + mj_camlight place them.
  mj_kinematics(model_, state);
  mj_comPos(model_, state);
  mj_camlight(model_, state);
  setup_camera(state, forecast);

  int extra = 16;  // floor, occlusion markers and slack
  if (forecast) {
    extra += int(forecast->occluded_joints.size());
    extra += int(forecast->markers.size() + forecast->segments.size());
    for (const HorizonGhosts& h : forecast->horizons) {
      extra += int(h.modes.size()) * human_geoms_;
      extra += int(h.samples.size()) * binding_.skeleton().num_joints();
    }
  }
  mjv_updateScene(model_, state, &opt_, &pert_, &cam_, mjCAT_ALL, &scn_);
  if (scn_.ngeom + extra > scn_.maxgeom) {
    ensure_capacity(extra);
    mjv_updateScene(model_, state, &opt_, &pert_, &cam_, mjCAT_ALL, &scn_);
  }
  if (opts_.recolour_human) recolour_human();
  const bool quality = opts_.preset == Preset::kQuality;
  scn_.flags[mjRND_SHADOW] = quality;
  scn_.flags[mjRND_REFLECTION] = quality;
  scn_.flags[mjRND_SKYBOX] = quality;
  add_floor_and_light();

  add_forecast(forecast, state);
  const mjrRect viewport = {0, 0, opts_.width, opts_.height};
  mjr_setBuffer(mjFB_OFFSCREEN, &con_);
  // Ghosts must not cast shadows, but MuJoCo 2.2.2's shadow pass draws every geom into the
  // shadow map. That pass writes depth with lighting off, so a fragment's alpha is its geom's
  // rgba alpha: with the alpha test on (mjr_render sets glAlphaFunc(GL_GEQUAL, 0.99)) the
  // transparent ghosts write no depth and cast nothing. mjr_render disables the alpha test itself
  // after the first shadow light's pass, so only that light may cast shadows, and the test is
  // enabled only when such a light exists (otherwise it would also hide the ghosts).
  bool shadow_light = false;
  if (scn_.flags[mjRND_SHADOW]) {
    for (int i = 0; i < scn_.nlight; ++i) {
      if (!scn_.lights[i].castshadow) continue;
      if (shadow_light) scn_.lights[i].castshadow = 0;
      shadow_light = true;
    }
  }
  if (shadow_light && last_ghost_geoms_ > 0) {
    glEnable(GL_ALPHA_TEST);
  } else {
    glDisable(GL_ALPHA_TEST);
  }
  mjr_render(viewport, &scn_, &con_);
  glDisable(GL_ALPHA_TEST);
  if (opts_.overlay) draw_overlay(forecast, state);
  mjr_readPixels(readback_.data(), nullptr, viewport, &con_);

  // OpenGL rows are bottom-up; images are top-down.
  out->width = opts_.width;
  out->height = opts_.height;
  out->rgb.resize(readback_.size());
  const size_t row = size_t(opts_.width) * 3;
  for (int y = 0; y < opts_.height; ++y) {
    std::memcpy(out->rgb.data() + size_t(y) * row,
                readback_.data() + size_t(opts_.height - 1 - y) * row, row);
  }
}

}  // namespace motron::render
