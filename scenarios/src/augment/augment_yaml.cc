// Reads an augmentation spec (docs/augmentation.md) with the strict YAML helpers: unknown keys,
// wrong types and values out of range are errors naming FILE:LINE and the field.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "motron/error.h"
#include "motron/scenarios/augment/augment.h"
#include "motron/scenarios/scenario/scenario_yaml.h"

namespace motron::scenarios {

namespace {

namespace fs = std::filesystem;

// A number or [lo, hi] with lo <= hi, both in [min, max].
void read_range(YamlFields& f, const std::string& key, Range* r, double min, double max) {
  std::vector<double> v;
  f.numbers(key, &v, min, max);
  if (v.empty()) return;
  if (v.size() > 2) f.fail(key, "must be a number or a range [lo, hi]");
  const Range out{v.front(), v.back()};
  if (out.hi < out.lo) f.fail(key, "range must be [lo, hi] with lo <= hi");
  *r = out;
}

void read_random_sensors(YamlFields& f, RandomSensors* s) {
  f.integer("count", &s->count, 1, 64);
  read_range(f, "distance_m", &s->distance_m, 0.1, 1000);
  read_range(f, "height_m", &s->height_m, 0.0, 100);
  f.number("fov_deg", &s->fov_deg, 1, 360);
  f.number("range_m", &s->range_m, 0.1, 1000);
  f.boolean("self_occlusion", &s->self_occlusion);
  if (f.has("obstacles")) {
    YamlFields o = f.map("obstacles");
    Range count{0, 0};
    read_range(o, "count", &count, 0, 32);
    if (count.lo != std::floor(count.lo) || count.hi != std::floor(count.hi))
      o.fail("count", "must be whole numbers");
    s->obstacles_min = int(count.lo);
    s->obstacles_max = int(count.hi);
    read_range(o, "along", &s->along, 0.05, 0.95);
    read_range(o, "lateral_m", &s->lateral_m, -100, 100);
    read_range(o, "half_width_m", &s->half_width_m, 0.01, 10);
    read_range(o, "half_height_m", &s->half_height_m, 0.01, 10);
    o.finish();
  }
}

void read_block(YamlFields f, AugmentOcclusion* a) {
  const YAML::Node type = f.node()["type"];
  const std::string t = type.IsDefined() && type.IsScalar() ? type.Scalar() : "";
  if (t == "rotation_noise" || t == "dropped_frames")
    f.fail("type", "'" + t +
                       "' is not a visibility model: augment writes masks only (random_dropout, "
                       "limbs, line_of_sight)");
  if (t == "line_of_sight" && f.has("sensors")) {
    std::string sensors;
    f.string("type", &a->model.type);
    f.choice("sensors", &sensors, {"random"});
    a->random_sensors = true;
    read_random_sensors(f, &a->sensors);
    f.finish();
    return;
  }
  if (t == "line_of_sight" && f.has("mount_body"))
    f.fail("mount_body", "is not available here: the augmentation scene has no robot");
  read_occlusion(f, &a->model);  // the scenario's reader; finishes the mapping
}

// A path or a list of paths under `key`, each resolved against the spec's folder and required
// to exist; the key is removed from `root`. Absent: an error if `required`, else empty.
std::vector<std::string> read_paths(YAML::Node& root, const char* key, const std::string& path,
                                    bool required) {
  const YAML::Node node = root[key];
  const std::string where = path + ":" + std::to_string(yaml_line(node.IsDefined() ? node : root));
  std::vector<std::string> out;
  if (!node.IsDefined() || node.IsNull()) {
    if (required) throw Error(where + ": " + key + " is required");
    root.remove(key);
    return out;
  }
  if (!node.IsSequence() && !node.IsScalar())
    throw Error(where + ": " + key + " must be a path or a list of paths");
  std::vector<YAML::Node> entries;
  if (node.IsScalar())
    entries.push_back(node);
  else
    for (const YAML::Node& n : node) entries.push_back(n);
  if (entries.empty() && required) throw Error(where + ": " + key + " must not be empty");
  for (size_t i = 0; i < entries.size(); ++i) {
    const YAML::Node& n = entries[i];
    const std::string at =
        path + ":" + std::to_string(yaml_line(n)) + ": " + key + "." + std::to_string(i);
    if (!n.IsScalar() || n.Scalar().empty()) throw Error(at + " must be a path");
    fs::path p(n.Scalar());
    if (p.is_relative()) p = fs::path(path).parent_path() / p;
    const std::string resolved = p.lexically_normal().string();
    if (!fs::exists(resolved)) throw Error(at + " names a path that does not exist: " + resolved);
    out.push_back(resolved);
  }
  root.remove(key);
  return out;
}

}  // namespace

AugmentSpec parse_augment_spec(const std::string& text, const std::string& path,
                               const std::vector<std::string>& overrides) {
  YAML::Node root = parse_yaml_text(text, path);
  std::set<std::string> keys;
  try {
    keys = apply_overrides(root, overrides);
  } catch (const Error& e) {
    throw Error(path + ": " + e.what());
  }
  AugmentSpec s;
  s.path = path;
  s.text = text;
  s.overrides = overrides;
  // `sources` and `exclude` are lists of paths, which YamlFields has no reader for: they are
  // read here and removed before the rest of the mapping is checked.
  s.sources = read_paths(root, "sources", path, true);
  s.exclude = read_paths(root, "exclude", path, false);

  YamlFields f(root, path, "", std::make_shared<const std::set<std::string>>(keys));
  f.uint64("seed", &s.seed);
  f.integer("copies", &s.copies, 1, 10000);
  f.boolean("mirror", &s.mirror);
  read_range(f, "yaw_deg", &s.yaw_deg, -360, 360);
  read_range(f, "time_scale", &s.time_scale, 0.1, 10);
  f.number("max_occluded_fraction", &s.max_occluded_fraction, 0, 1);
  for (YamlFields o : f.list_of_maps("occlusion")) {
    AugmentOcclusion a;
    read_block(o, &a);
    s.occlusion.push_back(a);
  }
  s.obstacles = read_obstacles(f, "listed");
  f.finish();
  return s;
}

AugmentSpec load_augment_spec(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw file_error(path, 0, "cannot open the file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_augment_spec(ss.str(), path, overrides);
}

}  // namespace motron::scenarios
