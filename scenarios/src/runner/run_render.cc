#include "motron/scenarios/runner/run_render.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "motron/render/humanoid_binding.h"
#include "motron/render/renderer.h"
#include "motron/render/video_writer.h"

namespace motron::scenarios {

namespace fs = std::filesystem;

namespace {

constexpr std::array<float, 4> kRobotCausedRgba = {0.95f, 0.0f, 0.0f, 1.0f};
constexpr std::array<float, 4> kHumanCausedRgba = {1.0f, 0.62f, 0.0f, 1.0f};
constexpr std::array<float, 4> kSeenRayRgba = {0.1f, 0.85f, 0.25f, 0.75f};
constexpr std::array<float, 4> kBlockedRayRgba = {0.9f, 0.1f, 0.1f, 0.75f};
constexpr std::array<float, 4> kSensorRgba = {0.15f, 0.35f, 0.95f, 1.0f};
constexpr std::array<float, 4> kConeRgba = {0.35f, 0.55f, 1.0f, 0.6f};
// Larger than the occlusion markers (0.085 m), so that a contact never reads as an occluded
// joint at the same place.
constexpr double kContactRadius = 0.13;

Vec3d vec(const mjtNum* p) {
  return Vec3d(p[0], p[1], p[2]);
}

// Any unit vector perpendicular to a (a unit vector).
Vec3d perpendicular(const Vec3d& a) {
  const Vec3d other = std::abs(a.z()) < 0.9 ? Vec3d::UnitZ() : Vec3d::UnitX();
  return a.cross(other).normalized();
}

}  // namespace

std::vector<ActiveContact> active_contacts(const Scene& scene, const mjData* d,
                                           double robot_caused_speed) {
  const mjModel* m = scene.model();
  std::vector<ActiveContact> out;
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    if (c.dist >= 0) continue;  // listed for its distance only: the human geoms' wide margin
    const int b1 = m->geom_bodyid[c.geom1], b2 = m->geom_bodyid[c.geom2];
    int robot_geom = -1;
    if (scene.is_human_body(b1) && scene.is_robot_body(b2)) robot_geom = c.geom2;
    if (scene.is_robot_body(b1) && scene.is_human_body(b2)) robot_geom = c.geom1;
    if (robot_geom < 0) continue;
    ActiveContact a;
    a.position = vec(c.pos);
    a.approach_speed = ContactLog::approach_speed(m, d, c, robot_geom);
    a.cls = classify_contact(a.approach_speed, robot_caused_speed);
    const int human = robot_geom == c.geom2 ? b1 : b2;
    const char* name = mj_id2name(m, mjOBJ_BODY, human);
    a.region = name ? name : std::to_string(human);
    out.push_back(a);
  }
  return out;
}

render::Marker contact_marker(const ActiveContact& c) {
  render::Marker k;
  k.position = c.position;
  k.radius = kContactRadius;
  k.rgba = c.cls == ContactClass::kRobotCaused ? kRobotCausedRgba : kHumanCausedRgba;
  return k;
}

void add_sensor_drawing(const LineOfSightParams& p, const Skeleton& skel, const Scene& scene,
                        const mjData* d, const std::vector<Vec3d>& joint_world,
                        render::ForecastFrame* f) {
  const SensorPose pose = sensor_pose(p, scene.model(), d);
  // The sensor's own verdict per joint, alone: a stack of several sensors hides a joint any of
  // them misses, so the observation's flags cannot say which sensor saw what.
  Observation o;
  o.local.assign(size_t(skel.num_joints()), quat_identity<double>());
  o.visible.assign(size_t(skel.num_joints()), 1);
  SensorContext ctx;
  ctx.skeleton = &skel;
  ctx.model = scene.model();
  ctx.data = d;
  ctx.joint_world = &joint_world;
  ctx.joint_body = &scene.joint_body();
  ctx.human_root_body = scene.human_root_body();
  ctx.robot_root_body = scene.robot().root_body;
  make_line_of_sight(p)->apply(ctx, &o);

  f->markers.push_back({pose.position, 0.07, kSensorRgba});
  for (int j = 0; j < skel.num_joints(); ++j) {
    if (skel.is_static[size_t(j)]) continue;  // end sites: as many rays again, nothing new
    render::Segment ray;
    ray.from = pose.position;
    ray.to = joint_world[size_t(j)];
    ray.radius = 0.006;
    ray.rgba = o.visible[size_t(j)] ? kSeenRayRgba : kBlockedRayRgba;
    f->segments.push_back(ray);
  }
  if (p.fov_deg >= 360) return;  // no cone to draw
  const Vec3d root = vec(d->xpos + 3 * scene.human_root_body());
  const double len = std::min(p.range_m, std::max(0.5, (root - pose.position).norm()));
  const double half = 0.5 * p.fov_deg * M_PI / 180;
  const Vec3d u = perpendicular(pose.axis), v = pose.axis.cross(u);
  for (int k = 0; k < 8; ++k) {
    const double phi = k * M_PI / 4;
    const Vec3d dir =
        std::cos(half) * pose.axis + std::sin(half) * (std::cos(phi) * u + std::sin(phi) * v);
    f->segments.push_back({pose.position, pose.position + len * dir, 0.004, kConeRgba});
  }
}

render::CameraSpec run_camera(const RenderSpec& spec, const Scene& scene) {
  render::CameraSpec c;
  if (spec.camera == "fixed") {
    c.kind = render::CameraSpec::Kind::kFixed;
    c.lookat = spec.look_at;
  } else if (spec.camera == "interaction") {
    c.kind = render::CameraSpec::Kind::kInteraction;
    c.lookat = spec.look_at;  // its height
    if (scene.robot().root_body > 0) c.frame_bodies.push_back(scene.robot().root_body);
    if (scene.robot().tool_site >= 0) c.frame_sites.push_back(scene.robot().tool_site);
  } else {
    c.kind = render::CameraSpec::Kind::kTracking;
  }
  c.distance = spec.distance;
  c.azimuth = spec.azimuth;
  c.elevation = spec.elevation;
  return c;
}

struct RunRenderer::Impl {
  const Scene* scene = nullptr;
  std::vector<LineOfSightParams> sensors;
  std::vector<Vec3d> joint_world;
  // The contacts grouped into events as the run's contact log does, so that a marker has its
  // event's class (robot-caused if any step of it was), not only this step's.
  std::unique_ptr<ContactEvents> events;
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
  r.scene = &scene;
  r.events = std::make_unique<ContactEvents>(s.safety.robot_caused_speed);
  for (const OcclusionSpec& o : s.occlusion)
    if (o.type == "line_of_sight") r.sensors.push_back(o.line_of_sight);
  r.binding =
      std::make_unique<render::HumanoidBinding>(scene.model(), skeleton, scene.human_prefix());
  render::RenderOptions o;
  o.width = s.render.width - s.render.width % 2;
  o.height = s.render.height - s.render.height % 2;
  o.preset = render::parse_preset(s.render.preset);
  o.opacity_mapping = render::OpacityMapping::kSqrtRelativeToMax;
  o.camera = run_camera(s.render, scene);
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
  add_scene_drawing(d, &ff);
  r.renderer->render(d, &ff, &r.img);
  r.video->write(r.img);
  // A contact sheet of 12 frames spread evenly over the scenario's duration.
  const int total = std::max(1, int(std::lround(r.s.duration_s * r.s.control_rate)));
  if (step % std::max(1, total / 12) == 0 && r.sheet.size() < 12) r.sheet.push_back(r.img);
  ++r.frames;
}

void RunRenderer::add_scene_drawing(const mjData* d, render::ForecastFrame* ff) {
  Impl& r = *impl_;
  std::vector<ActiveContact> contacts = active_contacts(*r.scene, d, r.s.safety.robot_caused_speed);
  std::vector<ContactSample> samples;
  for (const ActiveContact& c : contacts) {
    ContactSample k;
    k.region = c.region;
    k.approach_speed = c.approach_speed;
    k.dist = -1e-3;  // only the class is read back
    samples.push_back(k);
  }
  r.events->step(d->time, 1.0 / r.s.control_rate, samples);
  int robot_caused = 0;
  for (ActiveContact& c : contacts) {
    // The open event of this body is its last one.
    const std::vector<ContactEvent>& ev = r.events->events();
    for (size_t i = ev.size(); i-- > 0;)
      if (ev[i].region == c.region) {
        c.cls = ev[i].cls;
        break;
      }
    ff->markers.push_back(contact_marker(c));
    robot_caused += c.cls == ContactClass::kRobotCaused;
  }
  if (!contacts.empty())
    ff->label += robot_caused ? "\nCONTACT (robot-caused)" : "\nCONTACT (human-caused)";
  if (r.sensors.empty()) return;
  const int J = r.skel.num_joints();
  r.joint_world.resize(size_t(J));
  for (int j = 0; j < J; ++j) {
    const int b = r.scene->joint_body()[size_t(j)];
    r.joint_world[size_t(j)] = b >= 0 ? vec(d->xpos + 3 * b) : Vec3d::Zero();
  }
  for (const LineOfSightParams& p : r.sensors)
    add_sensor_drawing(p, r.skel, *r.scene, d, r.joint_world, ff);
}

const render::ForecastRenderer& RunRenderer::renderer() const {
  return *impl_->renderer;
}

const render::Image& RunRenderer::last_image() const {
  return impl_->img;
}

void RunRenderer::close() {
  Impl& r = *impl_;
  r.video->close();
  if (!r.sheet.empty())
    render::write_png((fs::path(r.out_dir) / "contact_sheet.png").string(),
                      render::contact_sheet(r.sheet, 4, 2));
}

}  // namespace motron::scenarios
