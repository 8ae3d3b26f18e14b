// The augmented-set writer of augment.h: transforms, masks, clip/mask files and the manifest.
#include "motron/scenarios/augment/augment.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <ostream>

#include "motron/clip_io.h"
#include "motron/clip_ops.h"
#include "motron/error.h"
#include "motron/model/train_rng.h"
#include "motron/sim/bvh_export.h"
#include "motron/sim/clip_npz.h"
#include "motron/sim/mocap_import.h"
#include "motron/sim/training_data.h"

namespace motron::scenarios {

namespace {

namespace fs = std::filesystem;

constexpr double kDeg = M_PI / 180.0;

std::string g9(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}

// Progress lines: as many digits as a reader needs (the manifest keeps them all).
std::string fixed(double v, int digits) {
  char b[40];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

std::string vec_text(const Vec3d& v) {
  return "[" + g9(v.x()) + ", " + g9(v.y()) + ", " + g9(v.z()) + "]";
}

// A YAML double-quoted scalar.
std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

// The item's files, relative to the set's folder. An .npz holds its mask (array `mask`).
std::string clip_file(AugmentFormat f, const std::string& id) {
  return "clips/" + id + "." + to_string(f);
}
std::string mask_file(AugmentFormat f, const std::string& id) {
  return f == AugmentFormat::kNpz ? clip_file(f, id) : "masks/" + id + ".mask.csv";
}

std::string manifest_text(const AugmentSpec& spec, const AugmentResult& r) {
  std::string t;
  t += "# motron-sim augmented training set (docs/augmentation.md). Written last: a folder\n";
  t += "# with this file is complete.\n";
  t += "format: motron-augment\n";
  t += "version: 1\n";
  t += "clip_format: " + std::string(to_string(spec.format)) + "\n";
  t += "spec_file: " + quoted(spec.path) + "\n";
  t += "overrides: [";
  for (size_t i = 0; i < spec.overrides.size(); ++i)
    t += (i ? ", " : "") + quoted(spec.overrides[i]);
  t += "]\n";
  t += "seed: " + std::to_string(spec.seed) + "\n";
  t += "items_count: " + std::to_string(r.items.size()) + "\n";
  t += "frames: " + std::to_string(r.frames) + "\n";
  t += "occluded_fraction: " + g9(r.occluded_fraction) + "\n";
  t += "spec: |\n";
  std::string line;
  for (size_t i = 0; i <= spec.text.size(); ++i) {
    if (i == spec.text.size() || spec.text[i] == '\n') {
      if (i < spec.text.size() || !line.empty()) t += (line.empty() ? "" : "  ") + line + "\n";
      line.clear();
    } else if (spec.text[i] != '\r') {
      line += spec.text[i];
    }
  }
  t += "items:\n";
  for (const AugmentItem& it : r.items) {
    t += "  - id: \"" + it.id + "\"\n";
    t += "    source: " + quoted(it.source) + "\n";
    t += "    clip: " + clip_file(spec.format, it.id) + "\n";
    t += "    mask: " + (it.has_mask ? mask_file(spec.format, it.id) : std::string("null")) + "\n";
    t += "    copy: " + std::to_string(it.copy) + "\n";
    t += "    mirrored: " + std::string(it.mirrored ? "true" : "false") + "\n";
    t += "    yaw_deg: " + g9(it.yaw_deg) + "\n";
    t += "    time_scale: " + g9(it.time_scale) + "\n";
    t += "    frames: " + std::to_string(it.frames) + "\n";
    t += "    fps: " + g9(it.fps) + "\n";
    t += "    occluded_fraction: " + g9(it.occluded_fraction) + "\n";
    t += "    mask_redraws: " + std::to_string(it.redraws) + "\n";
    t += "    sensors:" + std::string(it.sensors.empty() ? " []" : "") + "\n";
    for (const SensorPlacement& s : it.sensors)
      t += "      - {block: " + std::to_string(s.block) + ", position: " + vec_text(s.position) +
           "}\n";
    t += "    obstacles:" + std::string(it.obstacles.empty() ? " []" : "") + "\n";
    for (const ObstacleSpec& o : it.obstacles)
      t += "      - {name: " + o.name + ", shape: " + o.shape +
           ", position: " + vec_text(o.position) + ", size: " + vec_text(o.size) +
           ", yaw_deg: " + g9(o.yaw / kDeg) + "}\n";
  }
  return t;
}

bool is_augmented_set(const fs::path& dir) {
  std::error_code ec;
  return fs::is_regular_file(dir / "augment.yaml", ec);
}

// DIR as the folder to write: "DIR/" names DIR (without the trailing separator its
// filename() is the folder's own name, which the temporary and the swap are built from). Refuses
// a name that is no folder's and a folder that is neither empty nor an augmented set.
fs::path checked_destination(const std::string& out_dir) {
  fs::path out = fs::path(out_dir).lexically_normal();
  if (out.filename().empty()) out = out.parent_path();
  if (out.empty() || out.filename() == "." || out.filename() == "..")
    throw file_error(out_dir, 0, "is not a folder name the augmented set can be written to");
  std::error_code ec;
  if (fs::exists(out, ec) &&
      !(fs::is_directory(out, ec) && (fs::is_empty(out, ec) || is_augmented_set(out))))
    throw file_error(out_dir, 0,
                     "exists and is neither empty nor an augmented set (no augment.yaml): "
                     "refusing to replace it");
  return out;
}

// What the set's random stream drew for one item.
struct ItemDraw {
  int copy = 0;
  bool mirrored = false;
  double yaw_deg = 0, time_scale = 1;
  uint64_t seed = 0;  // the item's mask stream
};

// Item number `index` of the set: the transformed clip and its mask written under `tmp`.
AugmentItem write_item(const AugmentSpec& spec, const Clip& source, const std::string& file,
                       const ItemDraw& d, size_t index, const fs::path& tmp) {
  AugmentItem it;
  char id[16];
  std::snprintf(id, sizeof id, "%05zu", index);
  it.id = id;
  it.source = file;
  it.copy = d.copy;
  it.mirrored = d.mirrored;
  it.yaw_deg = d.yaw_deg;
  it.time_scale = d.time_scale;
  Clip clip = augment_transform(source, it.mirrored, d.time_scale, d.yaw_deg * kDeg);
  clip.source = it.source;
  it.frames = clip.num_frames();
  it.fps = clip.fps;
  const VisibilityMask mask = augment_mask(spec, clip, d.seed, &it);
  it.has_mask = !spec.occlusion.empty();
  const std::string clip_path = (tmp / clip_file(spec.format, it.id)).string();
  switch (spec.format) {
    case AugmentFormat::kMclip:
      save_clip(clip, clip_path);
      break;
    case AugmentFormat::kNpz:
      sim::save_clip_npz(clip, it.has_mask ? &mask : nullptr, clip_path);
      break;
    case AugmentFormat::kBvh:
      sim::save_bvh(clip, clip_path);
      break;
  }
  if (it.has_mask) {
    it.occluded_fraction = mask_occluded_fraction(mask, clip.skeleton);
    // An .npz holds its mask; the other formats write it beside the clip.
    if (spec.format != AugmentFormat::kNpz)
      write_file_atomically((tmp / mask_file(spec.format, it.id)).string(),
                            format_mask_csv(mask, clip.fps));
  }
  return it;
}

// The progress line of an item.
void log_item(std::ostream& log, const AugmentItem& it) {
  log << "augment " << it.id << ": " << fs::path(it.source).filename().string()
      << (it.mirrored ? " mirrored" : "") << ", yaw " << fixed(it.yaw_deg, 1) << " deg, time x"
      << fixed(it.time_scale, 3) << ", " << it.frames << " frames"
      << (it.has_mask
              ? ", occluded " + fixed(100 * it.occluded_fraction, 1) + " %" +
                    (it.redraws ? " (mask drawn " + std::to_string(it.redraws + 1) + " times)" : "")
              : "")
      << std::endl;
}

// Every item of the set and its manifest, written into the folder `tmp`.
AugmentResult write_items(const AugmentSpec& spec, const std::vector<std::string>& files,
                          const std::vector<Clip>& clips, const fs::path& tmp, std::ostream* log) {
  std::error_code ec;
  if (!fs::create_directories(tmp / "clips", ec) && ec)
    throw file_error(tmp.string(), 0, "cannot create the temporary folder: " + ec.message());
  const bool mask_csv = !spec.occlusion.empty() && spec.format != AugmentFormat::kNpz;
  if (mask_csv && !fs::create_directories(tmp / "masks", ec) && ec)
    throw file_error(tmp.string(), 0, "cannot create the temporary folder: " + ec.message());
  AugmentResult r;
  double fraction_sum = 0;
  int masked = 0;
  TrainRng rng(spec.seed);
  for (size_t s = 0; s < clips.size(); ++s) {
    for (int c = 0; c < spec.copies; ++c) {
      // The transform draws of a copy, then one item per variant (plain, mirrored).
      ItemDraw d;
      d.copy = c;
      d.yaw_deg = spec.yaw_deg.lo + (spec.yaw_deg.hi - spec.yaw_deg.lo) * rng.uniform01();
      d.time_scale =
          spec.time_scale.lo + (spec.time_scale.hi - spec.time_scale.lo) * rng.uniform01();
      for (int m = 0; m < (spec.mirror ? 2 : 1); ++m) {
        d.mirrored = m == 1;
        d.seed = rng.next_u64();
        AugmentItem it = write_item(spec, clips[s], files[s], d, r.items.size(), tmp);
        if (it.has_mask) {
          fraction_sum += it.occluded_fraction;
          ++masked;
        }
        r.frames += it.frames;
        if (log) log_item(*log, it);
        r.items.push_back(std::move(it));
      }
    }
  }
  r.occluded_fraction = masked ? fraction_sum / masked : 0.0;
  write_file_atomically((tmp / "augment.yaml").string(), manifest_text(spec, r));
  return r;
}

// Swaps the finished set `tmp` into place at `out`: an old set is moved aside first and
// removed after the rename; if the second rename fails, the old set is put back, so `out` is
// either the old or the new set.
void swap_into_place(const fs::path& tmp, const fs::path& out, const fs::path& parent) {
  std::error_code ec;
  const fs::path old = parent / (out.filename().string() + ".old-" + std::to_string(getpid()));
  const bool had_old = fs::exists(out, ec);
  if (had_old) {
    fs::rename(out, old, ec);
    if (ec) {
      const std::string why = ec.message();
      fs::remove_all(tmp, ec);
      throw file_error(out.string(), 0, "cannot move the previous set aside: " + why);
    }
  }
  fs::rename(tmp, out, ec);
  if (ec) {
    const std::string why = ec.message();
    if (had_old) fs::rename(old, out, ec);
    fs::remove_all(tmp, ec);
    throw file_error(out.string(), 0, "cannot move the new set into place: " + why);
  }
  fs::remove_all(old, ec);
}

}  // namespace

AugmentFormat parse_augment_format(const std::string& name) {
  if (name == "mclip") return AugmentFormat::kMclip;
  if (name == "npz") return AugmentFormat::kNpz;
  if (name == "bvh") return AugmentFormat::kBvh;
  throw Error("augment: --format must be mclip, npz or bvh, not '" + name + "'");
}

const char* to_string(AugmentFormat format) {
  switch (format) {
    case AugmentFormat::kNpz:
      return "npz";
    case AugmentFormat::kBvh:
      return "bvh";
    case AugmentFormat::kMclip:
      break;
  }
  return "mclip";
}

Clip augment_transform(const Clip& clip, bool mirror, double scale, double yaw) {
  Clip c = mirror ? mirror_clip(clip) : clip;
  if (std::abs(scale - 1.0) > 1e-12) c = time_scale(c, 1.0 / scale);
  if (yaw != 0) c = rotate_about_vertical(c, yaw, Vec3d::Zero());
  return c;
}

AugmentResult write_augmented_set(const AugmentSpec& spec, const std::string& out_dir,
                                  std::ostream* log) {
  const fs::path out = checked_destination(out_dir);
  // Every source is read before anything is written.
  const std::vector<std::string> files = sim::list_clip_files(spec.sources, spec.exclude);
  if (files.empty()) throw file_error(spec.path, 0, "sources hold no clip file");
  std::vector<Clip> clips;
  for (const std::string& f : files) clips.push_back(sim::import_clip(f));

  // Written under a temporary name beside the destination, then renamed into place.
  std::error_code ec;
  const fs::path parent = out.parent_path().empty() ? fs::path(".") : out.parent_path();
  fs::create_directories(parent, ec);
  const fs::path tmp = parent / (out.filename().string() + ".partial-" + std::to_string(getpid()));
  fs::remove_all(tmp, ec);
  AugmentResult r;
  try {
    r = write_items(spec, files, clips, tmp, log);
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
  swap_into_place(tmp, out, parent);
  return r;
}

}  // namespace motron::scenarios
