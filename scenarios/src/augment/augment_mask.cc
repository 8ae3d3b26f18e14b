// Visibility masks of an augmented item (augment.h): the scenario occlusion models run over the
// clip's frames, line of sight in a scene of the generated humanoid and the obstacles.
#include <tinyxml2.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "motron/error.h"
#include "motron/model/train_rng.h"
#include "motron/scenarios/augment/augment.h"
#include "motron/scenarios/scene/mjcf_text.h"
#include "motron/sim/mjcf_humanoid.h"
#include "motron/sim/mujoco_util.h"
#include "motron/sim/replay.h"

namespace motron::scenarios {

namespace {

double draw(TrainRng& rng, const Range& r) {
  return r.lo + (r.hi - r.lo) * rng.uniform01();
}

// Seed of stream `k` of an item: SplitMix64-style mixing, so that neighbouring indices give
// unrelated streams.
uint64_t mix(uint64_t seed, uint64_t k) {
  uint64_t z = seed + 0x9E3779B97F4A7C15ull * (k + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// The humanoid of the clip (prefix "human/", floor and light) plus the obstacles as static
// boxes/cylinders/spheres exactly as a scenario's (mjcf_text.h), which block the rays.
sim::ModelPtr compose_scene(const Clip& clip, const std::vector<ObstacleSpec>& obstacles) {
  sim::HumanoidOptions ho;
  ho.prefix = "human/";
  ho.model_name = "augment";
  ho.scene = true;
  tinyxml2::XMLDocument doc;
  doc.Parse(sim::humanoid_mjcf(clip.skeleton, ho).c_str());
  tinyxml2::XMLElement* worldbody = doc.FirstChildElement("mujoco")->FirstChildElement("worldbody");
  append_obstacles(&doc, worldbody, obstacles);
  tinyxml2::XMLPrinter printer;
  doc.Print(&printer);
  return sim::load_model_string(printer.CStr(), "augmentation scene");
}

// Centre of the human's trajectory: the mean root position in the horizontal plane.
Vec3d trajectory_centre(const Clip& clip) {
  Vec3d c = Vec3d::Zero();
  for (const Vec3d& p : clip.root_translation) c += p;
  c /= double(std::max(1, clip.num_frames()));
  c.z() = 0;
  return c;
}

// One randomly placed sensor of `block` and its obstacles.
void draw_sensor(const RandomSensors& rs, const Vec3d& centre, int block, int index, TrainRng& rng,
                 AugmentItem* item) {
  const double az = 2 * M_PI * rng.uniform01();
  const double d = draw(rng, rs.distance_m);
  SensorPlacement s;
  s.block = block;
  s.position = centre + d * Vec3d(std::cos(az), std::sin(az), 0);
  s.position.z() = draw(rng, rs.height_m);
  item->sensors.push_back(s);
  const int n =
      rs.obstacles_min + int(rng.uniform_int(uint64_t(rs.obstacles_max - rs.obstacles_min + 1)));
  const Vec3d axis = Vec3d(centre.x() - s.position.x(), centre.y() - s.position.y(), 0);
  const Vec3d across = Vec3d(-axis.y(), axis.x(), 0).normalized();
  for (int i = 0; i < n; ++i) {
    ObstacleSpec o;
    o.name = "b" + std::to_string(block) + "s" + std::to_string(index) + "o" + std::to_string(i);
    o.shape = "box";
    const double t = draw(rng, rs.along), lat = draw(rng, rs.lateral_m);
    o.size =
        Vec3d(draw(rng, rs.half_width_m), draw(rng, rs.half_width_m), draw(rng, rs.half_height_m));
    o.position = Vec3d(s.position.x(), s.position.y(), 0) + t * axis + lat * across;
    o.position.z() = o.size.z();
    o.yaw = std::atan2(axis.y(), axis.x());
    // Keep the sensor outside the box (its rays would start inside and see nothing): pull the
    // box towards the human until its footprint clears the sensor by 5 cm.
    const double reach = o.size.head<2>().norm() + 0.05;
    const Vec3d flat(o.position.x() - s.position.x(), o.position.y() - s.position.y(), 0);
    if (flat.norm() < reach && axis.norm() > 1e-9)
      o.position += (reach - flat.norm()) * axis.normalized();
    item->obstacles.push_back(o);
  }
}

// The visibility models of the spec's occlusion blocks, block b's randomness from stream
// mix(seed, b). A block of random sensors has no model of its own: its sensors and their
// obstacles are drawn into `item` here, and apply_random_sensors judges each frame by them.
// Sets *line_of_sight when some block needs the scene.
std::vector<std::unique_ptr<OcclusionModel>> make_models(const AugmentSpec& spec, const Clip& clip,
                                                         uint64_t seed, AugmentItem* item,
                                                         bool* line_of_sight) {
  const Vec3d centre = trajectory_centre(clip);
  std::vector<std::unique_ptr<OcclusionModel>> models(spec.occlusion.size());
  for (size_t b = 0; b < spec.occlusion.size(); ++b) {
    const AugmentOcclusion& a = spec.occlusion[b];
    const uint64_t stream = mix(seed, b);
    if (a.model.type == "random_dropout") {
      models[b] = make_random_dropout(a.model.dropout, stream);
    } else if (a.model.type == "limbs") {
      models[b] = make_limb_occlusion(clip.skeleton, a.model.limbs);
    } else if (a.model.type == "line_of_sight") {
      *line_of_sight = true;
      if (a.random_sensors) {
        TrainRng rng(stream);
        for (int i = 0; i < a.sensors.count; ++i)
          draw_sensor(a.sensors, centre, int(b), i, rng, item);
      } else {
        models[b] = make_line_of_sight(a.model.line_of_sight);
      }
    } else {
      throw Error(spec.path + ": occlusion." + std::to_string(b) + ": type '" + a.model.type +
                  "' is not a visibility model");
    }
  }
  return models;
}

// The line-of-sight scene of an item: the clip's humanoid among the item's obstacles.
struct SightScene {
  sim::ModelPtr model;
  sim::DataPtr data;
  std::unique_ptr<sim::HumanoidReplay> replay;
  std::vector<int> joint_body;
};

// Composes the scene and, with the human at frame 0, refuses a sensor (drawn or fixed) that
// stands inside a geom: its rays would start inside and see nothing.
SightScene make_sight_scene(const AugmentSpec& spec, const Clip& clip, const AugmentItem& item) {
  SightScene sc;
  sc.model = compose_scene(clip, item.obstacles);
  sc.data.reset(mj_makeData(sc.model.get()));
  sc.replay = std::make_unique<sim::HumanoidReplay>(sc.model.get(), clip.skeleton, "human/");
  for (int j = 0; j < clip.num_joints(); ++j) sc.joint_body.push_back(sc.replay->body_id(j));
  sc.replay->set_qpos(clip, 0, sc.data.get());
  mj_kinematics(sc.model.get(), sc.data.get());
  for (const SensorPlacement& s : item.sensors) try {
      check_sensor_clear(sc.model.get(), sc.data.get(), s.position, -1);
    } catch (const Error& e) {
      throw Error(spec.path + ": occlusion." + std::to_string(s.block) + ": " + e.what());
    }
  for (size_t b = 0; b < spec.occlusion.size(); ++b) {
    const AugmentOcclusion& a = spec.occlusion[b];
    if (a.model.type != "line_of_sight" || a.random_sensors) continue;
    try {
      check_sensor_clear(sc.model.get(), sc.data.get(), a.model.line_of_sight.position, -1);
    } catch (const Error& e) {
      throw Error(spec.path + ": occlusion." + std::to_string(b) + ".position: " + e.what());
    }
  }
  return sc;
}

// The sensor context of frame f. With a scene (null: none), the humanoid is posed at the frame
// and *joint_world holds its joints' world positions.
SensorContext frame_context(const Clip& clip, int f, SightScene* sc,
                            std::vector<Vec3d>* joint_world) {
  const double dt = 1.0 / clip.fps;
  SensorContext ctx;
  ctx.skeleton = &clip.skeleton;
  ctx.step = f;
  ctx.time_s = f * dt;
  ctx.dt_s = dt;
  if (!sc) return ctx;
  sc->replay->set_qpos(clip, f, sc->data.get());
  mj_kinematics(sc->model.get(), sc->data.get());
  for (int j = 0; j < clip.num_joints(); ++j)
    (*joint_world)[size_t(j)] = sc->replay->joint_position(sc->data.get(), j);
  ctx.model = sc->model.get();
  ctx.data = sc->data.get();
  ctx.joint_world = joint_world;
  ctx.joint_body = &sc->joint_body;
  ctx.human_root_body = sc->replay->body_id(0);
  return ctx;
}

// Frame f of the clip as an observation in which every joint is visible.
void reset_observation(const Clip& clip, int f, double time_s, Observation* obs) {
  obs->time_s = time_s;
  obs->root_translation = clip.root_translation[size_t(f)];
  obs->local.assign(clip.rotations.begin() + size_t(f) * clip.num_joints(),
                    clip.rotations.begin() + size_t(f + 1) * clip.num_joints());
  obs->visible.assign(size_t(clip.num_joints()), 1);
  obs->dropped = false;
}

// Block `block` of random sensors on one frame. They track the human's root (a pan-tilt
// sensor); a joint stays visible when at least one of the block's sensors sees it.
void apply_random_sensors(const AugmentOcclusion& a, int block, const AugmentItem& item,
                          const SensorContext& ctx, Observation* obs) {
  std::vector<uint8_t> seen(obs->visible.size(), 0);
  for (const SensorPlacement& s : item.sensors) {
    if (s.block != block) continue;
    LineOfSightParams p;
    p.position = s.position;
    p.look_at = (*ctx.joint_world)[0];
    if ((p.look_at - p.position).norm() < 1e-9) p.look_at.z() += 1;
    p.fov_deg = a.sensors.fov_deg;
    p.range_m = a.sensors.range_m;
    p.self_occlusion = a.sensors.self_occlusion;
    Observation one = *obs;
    make_line_of_sight(p)->apply(ctx, &one);
    for (size_t j = 0; j < seen.size(); ++j) seen[j] |= one.visible[j];
  }
  for (size_t j = 0; j < seen.size(); ++j) obs->visible[j] &= seen[j];
}

// One draw of the item's mask (augment_mask draws again when it hides too much).
VisibilityMask draw_mask(const AugmentSpec& spec, const Clip& clip, uint64_t seed,
                         AugmentItem* item) {
  VisibilityMask mask;
  mask.reset(clip.num_frames(), clip.num_joints());
  item->sensors.clear();
  item->obstacles = spec.obstacles;
  if (spec.occlusion.empty()) return mask;

  // Draws first (sensors, obstacles), then the scene they need.
  bool line_of_sight = false;
  const std::vector<std::unique_ptr<OcclusionModel>> models =
      make_models(spec, clip, seed, item, &line_of_sight);
  SightScene scene;
  if (line_of_sight) scene = make_sight_scene(spec, clip, *item);

  std::vector<Vec3d> joint_world(size_t(clip.num_joints()));
  Observation obs;
  for (int f = 0; f < clip.num_frames(); ++f) {
    const SensorContext ctx =
        frame_context(clip, f, line_of_sight ? &scene : nullptr, &joint_world);
    reset_observation(clip, f, ctx.time_s, &obs);
    for (size_t b = 0; b < spec.occlusion.size(); ++b) {
      const AugmentOcclusion& a = spec.occlusion[b];
      if (a.random_sensors)
        apply_random_sensors(a, int(b), *item, ctx, &obs);
      else
        models[b]->apply(ctx, &obs);
    }
    for (int j = 0; j < clip.num_joints(); ++j) mask.at(f, j) = obs.visible[size_t(j)];
  }
  return mask;
}

}  // namespace

double mask_occluded_fraction(const VisibilityMask& m, const Skeleton& sk) {
  int64_t total = 0, hidden = 0;
  for (int j : sk.dynamic_joints()) {
    if (j == 0) continue;
    for (int f = 0; f < m.frames; ++f) {
      ++total;
      hidden += m.at(f, j) ? 0 : 1;
    }
  }
  return total ? double(hidden) / double(total) : 0.0;
}

VisibilityMask augment_mask(const AugmentSpec& spec, const Clip& clip, uint64_t seed,
                            AugmentItem* item) {
  // Only random sensors are drawn again: fixed sensors and obstacles are the user's choice, and
  // random dropout alone never hides everything.
  bool random_sensors = false;
  for (const AugmentOcclusion& a : spec.occlusion) random_sensors |= a.random_sensors;
  if (!random_sensors) return draw_mask(spec, clip, seed, item);
  double worst = 0;
  for (int attempt = 0; attempt < kMaxMaskDraws; ++attempt) {
    // The first draw keeps the item's seed, so sets whose masks all pass are unchanged.
    const uint64_t s = attempt == 0 ? seed : mix(seed, uint64_t(1000 + attempt));
    VisibilityMask mask = draw_mask(spec, clip, s, item);
    const double hidden = mask_occluded_fraction(mask, clip.skeleton);
    item->redraws = attempt;
    if (hidden <= spec.max_occluded_fraction) return mask;
    worst = attempt == 0 ? hidden : std::min(worst, hidden);
  }
  const std::string what =
      item->id.empty() ? "an item" : "item " + item->id + " (" + item->source + ")";
  throw Error(spec.path + ": " + what + ": all " + std::to_string(kMaxMaskDraws) +
              " mask draws hide more than max_occluded_fraction " +
              std::to_string(spec.max_occluded_fraction) + " of the joints (the best hid " +
              std::to_string(worst) + "); place the sensors where they can see the person");
}

}  // namespace motron::scenarios
