// `motron-sim augment`: an augmented training set written from mocap files (issue 8, item 4;
// docs/augmentation.md). Per source clip and copy: world-space mirroring, a rotation about the
// vertical axis, time scaling, and visibility masks from the scenario occlusion models (random
// dropout, limb windows, line of sight from fixed or randomly placed sensors in a scene with
// obstacles, ray cast with mj_ray against the kinematic replay of the clip on its generated
// humanoid). Every random choice comes from the spec's seed: the same spec gives byte-identical
// output. The folder is written under a temporary name and renamed into place, manifest
// (augment.yaml) last: DIR is either complete or untouched.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "motron/clip.h"
#include "motron/scenarios/scenario/scenario.h"
#include "motron/visibility_mask.h"

namespace motron::scenarios {

struct Range {
  double lo = 0, hi = 0;  // inclusive; lo == hi: a constant
};

// Randomly placed sensors of one line_of_sight block (`sensors: random`).
struct RandomSensors {
  int count = 1;                     // sensors per item; a joint is seen if any sensor sees it
  Range distance_m{2.0, 5.0};        // horizontal distance from the trajectory's centre
  Range height_m{0.5, 2.0};          // sensor height above the floor
  double fov_deg = 90, range_m = 8;  // as a scenario's line_of_sight
  bool self_occlusion = false;
  // Obstacles drawn per sensor between it and the human: boxes standing on the floor.
  int obstacles_min = 0, obstacles_max = 0;
  Range along{0.3, 0.7};          // where on the sensor -> centre segment (fraction)
  Range lateral_m{-0.3, 0.3};     // offset across that segment
  Range half_width_m{0.15, 0.4};  // horizontal half extents
  Range half_height_m{0.4, 1.0};  // half height (the box stands on the floor)
};

struct AugmentOcclusion {
  OcclusionSpec model;  // random_dropout, limbs or line_of_sight (a fixed sensor)
  bool random_sensors = false;
  RandomSensors sensors;  // with random_sensors
};

// File format of the written clips (`augment --format`, docs/augmentation.md): .mclip (what
// `train` reads), .npz (NumPy, the mask inside; sim/clip_npz.h) or .bvh (mask CSV beside it).
enum class AugmentFormat { kMclip, kNpz, kBvh };
AugmentFormat parse_augment_format(const std::string& name);  // "mclip", "npz", "bvh"; throws
const char* to_string(AugmentFormat format);

struct AugmentSpec {
  std::string path;  // the spec file (messages, manifest)
  std::string text;  // its text (copied into the manifest)
  std::vector<std::string> overrides;
  std::vector<std::string> sources;  // clip files/folders, resolved against the spec's folder
  std::vector<std::string> exclude;  // files/folders of `sources` left out (held-out clips)
  uint64_t seed = 1;
  int copies = 1;          // items per source (mirror: twice as many)
  bool mirror = false;     // each copy also mirrored
  Range yaw_deg{0, 0};     // uniform, degrees, about world +z through the origin
  Range time_scale{1, 1};  // duration factor: 1.25 = the motion lasts 1.25x as long
  std::vector<AugmentOcclusion> occlusion;
  std::vector<ObstacleSpec> obstacles;  // in every item's line-of-sight scene
  // With random sensors, an item whose mask hides more than this share of (frame, joint) pairs
  // is drawn again (a sensor behind a wall or out of range teaches nothing), at most
  // kMaxMaskDraws times. Fixed sensors are taken as given.
  double max_occluded_fraction = 0.9;
  AugmentFormat format = AugmentFormat::kMclip;  // set by --format, not a spec key
};

constexpr int kMaxMaskDraws = 32;

AugmentSpec load_augment_spec(const std::string& path,
                              const std::vector<std::string>& overrides = {});
AugmentSpec parse_augment_spec(const std::string& text, const std::string& path,
                               const std::vector<std::string>& overrides = {});

// What was drawn for one item.
struct SensorPlacement {
  int block = 0;  // index in spec.occlusion
  Vec3d position = Vec3d::Zero();
};
struct AugmentItem {
  std::string id;      // "00000"
  std::string source;  // the source file
  int copy = 0;
  bool mirrored = false;
  double yaw_deg = 0, time_scale = 1;
  std::vector<SensorPlacement> sensors;
  std::vector<ObstacleSpec> obstacles;  // listed ones first, then the drawn ones
  int frames = 0;
  double fps = 0;
  bool has_mask = false;
  double occluded_fraction = 0;  // over (frame, dynamic joint but the root)
  int redraws = 0;               // masks drawn again for exceeding max_occluded_fraction
};

// The share of (frame, dynamic joint other than the root) pairs that `mask` hides.
double mask_occluded_fraction(const VisibilityMask& mask, const Skeleton& skeleton);

// The transforms in their order: mirror (sagittal plane at frame 0), time scale (slerp
// resampling at the same frame rate: `scale` is the duration factor), rotation by `yaw` radians
// about the world vertical through the origin.
Clip augment_transform(const Clip& clip, bool mirror, double scale, double yaw);

// The visibility mask of `clip` (already transformed, world coordinates) under the spec's
// occlusion blocks, with the item's random draws from `seed`. Fills item->sensors/obstacles.
// Draws again (item->redraws) while the mask hides more than spec.max_occluded_fraction; throws
// motron::Error naming the item's source when kMaxMaskDraws draws all do.
VisibilityMask augment_mask(const AugmentSpec& spec, const Clip& clip, uint64_t seed,
                            AugmentItem* item);

struct AugmentResult {
  std::vector<AugmentItem> items;
  int64_t frames = 0;
  double occluded_fraction = 0;  // mean over items with masks
};

// Writes the set to `out_dir` (see the header comment). Throws motron::Error for a spec or
// source problem before anything is written, and for an `out_dir` that exists and is neither
// empty nor an augmented set. Progress lines go to `log` (may be null).
AugmentResult write_augmented_set(const AugmentSpec& spec, const std::string& out_dir,
                                  std::ostream* log = nullptr);

}  // namespace motron::scenarios
