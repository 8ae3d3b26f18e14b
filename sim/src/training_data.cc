#include "motron/sim/training_data.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <filesystem>
#include <fstream>
#include <memory>
#include <regex>
#include <thread>

#include "motron/clip_ops.h"
#include "motron/error.h"
#include "motron/model/model_setup.h"
#include "motron/sim/mocap_import.h"
#include "motron/visibility_mask.h"

namespace motron::sim {

namespace fs = std::filesystem;

namespace {

bool is_clip_file_name(const std::string& file_name) {
  std::string n = file_name;
  for (char& c : n) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (n.size() > 3 && n.compare(n.size() - 3, 3, ".gz") == 0) n.resize(n.size() - 3);
  auto ends = [&n](const char* s) {
    const size_t k = std::char_traits<char>::length(s);
    return n.size() > k && n.compare(n.size() - k, k, s) == 0;
  };
  if (ends(".bvh") || ends(".mclip")) return true;
  // H3.6M expmap files are ACTION_SUBACTION.txt; other .txt files are labels and notes.
  static const std::regex h36m(R"(^[a-z]+_[0-9]+\.txt$)");
  return std::regex_match(n, h36m);
}

// An augmented set's manifest starts with "format: motron-augment" and "version: N" lines
// (written by scenarios/src/augment/augment.cc); only version 1 is known.
void check_augment_manifest(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  bool format = false;
  long line_no = 0;
  while (std::getline(in, line) && line_no < 50) {
    ++line_no;
    if (line == "format: motron-augment") format = true;
    if (line.rfind("version: ", 0) == 0) {
      if (!format) break;
      if (line != "version: 1")
        throw file_error(path, line_no,
                         "augmented set " + line + " is not known to this build (version 1)");
      return;
    }
  }
  throw file_error(path, 0,
                   "not an augmented-set manifest (expected 'format: motron-augment' and "
                   "'version: 1' lines)");
}

// Sequence of the skeleton's dynamic joints; signs made continuous per joint in float. `mask`
// (may be null) is the clip's visibility at its own frames, reduced here to the dynamic joints.
TrainingSequence to_sequence(const Clip& clip, const std::vector<int>& dyn, std::string name,
                             const VisibilityMask* mask = nullptr) {
  TrainingSequence s;
  s.name = std::move(name);
  s.frames = clip.num_frames();
  const size_t N = dyn.size();
  s.q.resize(size_t(s.frames) * N * 4);
  s.p.resize(size_t(s.frames) * 3);
  for (int f = 0; f < s.frames; ++f) {
    for (size_t n = 0; n < N; ++n) {
      const Quatd& q = clip.rotation(f, dyn[n]);
      float* out = &s.q[(size_t(f) * N + n) * 4];
      float v[4] = {float(q[0]), float(q[1]), float(q[2]), float(q[3])};
      if (f > 0) {
        const float* prev = out - N * 4;
        const float d = v[0] * prev[0] + v[1] * prev[1] + v[2] * prev[2] + v[3] * prev[3];
        if (d < 0)
          for (float& x : v) x = -x;
      }
      std::copy(v, v + 4, out);
    }
    for (int a = 0; a < 3; ++a) s.p[size_t(f) * 3 + a] = float(clip.root_translation[f][a]);
  }
  if (mask) {
    s.visible.resize(size_t(s.frames) * N);
    for (int f = 0; f < s.frames; ++f)
      for (size_t n = 0; n < N; ++n) s.visible[size_t(f) * N + n] = mask->at(f, dyn[n]);
  }
  return s;
}

// The stored mask of a clip of an augmented set (docs/augmentation.md): a clip
// DIR/clips/NAME.mclip (or NAME.bvh, a BVH set) whose DIR holds an augment.yaml of a known format has the mask
// DIR/masks/NAME.mask.csv if that file exists. Returns "" for every other clip. Throws for an
// augment.yaml of another format or version.
std::string stored_mask_path(const std::string& clip_path) {
  const fs::path p(clip_path);
  if (p.parent_path().filename() != "clips" ||
      (p.extension() != ".mclip" && p.extension() != ".bvh"))
    return "";
  const fs::path dir = p.parent_path().parent_path();
  const fs::path manifest = dir / "augment.yaml";
  std::error_code ec;
  if (!fs::is_regular_file(manifest, ec)) return "";
  check_augment_manifest(manifest.string());
  const fs::path mask = dir / "masks" / (p.stem().string() + ".mask.csv");
  return fs::is_regular_file(mask, ec) ? mask.string() : "";
}

void check_same_joints(const Clip& clip, const Skeleton& skeleton, const std::string& path) {
  const Skeleton& c = clip.skeleton;
  if (c.joints != skeleton.joints || c.parents != skeleton.parents)
    throw file_error(path, 0,
                     "its skeleton ('" + c.name + "', " + std::to_string(c.num_joints()) +
                         " joints) is not the model's ('" + skeleton.name + "', " +
                         std::to_string(skeleton.num_joints()) + " joints)");
}

// The sequences of one file (see the header for phases and mirroring). A stored mask follows
// the clip through mirroring (columns swapped like the joints) and resampling (nearest frame).
// With `skip_other_skeletons`, a clip of another hierarchy gives no sequences and sets *skipped.
std::vector<TrainingSequence> file_sequences(const std::string& path, const Skeleton& skeleton,
                                             double fps, bool mirror, bool skip_other_skeletons,
                                             bool* skipped) {
  Clip clip = import_clip(path);
  if (skip_other_skeletons &&
      (clip.skeleton.joints != skeleton.joints || clip.skeleton.parents != skeleton.parents)) {
    *skipped = true;
    return {};
  }
  check_same_joints(clip, skeleton, path);
  clip.skeleton.is_static = skeleton.is_static;
  const std::string mask_path = stored_mask_path(path);
  std::vector<VisibilityMask> masks;
  if (!mask_path.empty())
    masks.push_back(load_mask_csv(mask_path, clip.num_joints(), clip.num_frames()));
  const std::vector<int> dyn = skeleton.dynamic_joints();
  const std::string stem =
      fs::path(path).parent_path().filename().string() + "/" + fs::path(path).filename().string();
  std::vector<Clip> variants{clip};
  if (mirror) {
    variants.push_back(mirror_clip(clip));
    if (!masks.empty()) masks.push_back(mirror_mask(masks[0], clip.skeleton));
  }
  const double ratio = clip.fps / fps;
  const int k = integer_frame_ratio(clip.fps, fps);
  const bool integer = k >= 1;
  std::vector<TrainingSequence> out;
  for (size_t v = 0; v < variants.size(); ++v) {
    const std::string tag = v ? " mirrored" : "";
    const VisibilityMask* mask = masks.empty() ? nullptr : &masks[v];
    // The mask at the output frames of a resampling from (start, step) in source frames.
    auto resampled = [&](const Clip& c, double start, double step) {
      if (!mask) return to_sequence(c, dyn, "", nullptr);
      const VisibilityMask m = resample_mask(*mask, start, step, c.num_frames());
      return to_sequence(c, dyn, "", &m);
    };
    if (integer && k == 1) {
      out.push_back(to_sequence(variants[v], dyn, stem + tag, mask));
    } else if (integer) {
      for (int phase = 0; phase < k; ++phase) {
        out.push_back(resampled(resample(variants[v], fps, phase), phase, k));
        out.back().name = stem + " phase " + std::to_string(phase) + tag;
      }
    } else {
      out.push_back(resampled(resample(variants[v], fps, 0), 0, ratio));
      out.back().name = stem + tag;
    }
  }
  return out;
}

}  // namespace

namespace {

std::string canonical_text(const std::string& p) {
  std::error_code ec;
  const fs::path c = fs::weakly_canonical(p, ec);
  return ec ? fs::path(p).lexically_normal().string() : c.string();
}

// True if `file` (canonical) is one of `excluded` or lies in one of its folders.
bool is_excluded(const std::string& file, const std::vector<std::string>& excluded) {
  for (const std::string& e : excluded) {
    if (file == e) return true;
    if (file.size() > e.size() && file.compare(0, e.size(), e) == 0 && file[e.size()] == '/')
      return true;
  }
  return false;
}

}  // namespace

std::string augmented_clip_mask_path(const std::string& clip_path) {
  return stored_mask_path(clip_path);
}

std::vector<std::string> list_clip_files(const std::vector<std::string>& paths,
                                         const std::vector<std::string>& exclude, int* excluded) {
  std::vector<std::string> canon_exclude;
  for (const std::string& e : exclude) canon_exclude.push_back(canonical_text(e));
  if (excluded) *excluded = 0;
  std::vector<std::string> out;
  auto take = [&](const std::string& f) {
    if (!canon_exclude.empty() && is_excluded(canonical_text(f), canon_exclude)) {
      if (excluded) ++*excluded;
      return;
    }
    out.push_back(f);
  };
  for (const std::string& p : paths) {
    std::error_code ec;
    if (fs::is_directory(p, ec)) {
      std::vector<std::string> found;
      for (const fs::directory_entry& e : fs::recursive_directory_iterator(p))
        if (e.is_regular_file() && is_clip_file_name(e.path().filename().string()))
          found.push_back(e.path().string());
      std::sort(found.begin(), found.end());
      for (const std::string& f : found) take(f);
    } else if (fs::is_regular_file(p, ec)) {
      take(p);
    } else {
      throw file_error(p, 0, "training data path does not exist");
    }
  }
  return out;
}

Skeleton resolve_model_skeleton(const ModelConfig& model, const TrainConfig& train) {
  Skeleton s;
  if (builtin_model_skeleton(model.skeleton, &s)) return s;
  if (model.skeleton == "from-data") {
    const std::vector<std::string> files = list_clip_files(train.train_data);
    if (files.empty())
      throw Error("model.skeleton is 'from-data' but train_data holds no clip file");
    return import_clip(files.front()).skeleton;
  }
  if (!fs::exists(model.skeleton))
    throw Error("model.skeleton '" + model.skeleton +
                "' is neither h36m, h36m-dynamic-root, amass-smplh22, from-data nor a clip file");
  return import_clip(model.skeleton).skeleton;
}

SequenceSet load_training_sequences(const std::vector<std::string>& paths, const Skeleton& skeleton,
                                    double fps, bool mirror, int threads, DataReport* report,
                                    const std::vector<std::string>& exclude,
                                    bool skip_other_skeletons) {
  int excluded = 0;
  const std::vector<std::string> files = list_clip_files(paths, exclude, &excluded);
  std::vector<std::vector<TrainingSequence>> per_file(files.size());
  std::unique_ptr<bool[]> skipped(new bool[files.size()]());
  std::vector<std::exception_ptr> errors(files.size());
  std::atomic<size_t> next{0};
  auto work = [&] {
    for (size_t i; (i = next.fetch_add(1)) < files.size();) {
      try {
        per_file[i] =
            file_sequences(files[i], skeleton, fps, mirror, skip_other_skeletons, &skipped[i]);
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  };
  const int nt = std::max(1, std::min<int>(threads, static_cast<int>(files.size())));
  std::vector<std::thread> pool;
  for (int t = 1; t < nt; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);  // the first failing file in path order

  SequenceSet set;
  set.nodes = static_cast<int>(skeleton.dynamic_joints().size());
  set.root_is_node = !skeleton.is_static[0];
  for (auto& v : per_file)
    for (TrainingSequence& s : v) set.sequences.push_back(std::move(s));
  if (report) {
    report->files = static_cast<int>(files.size());
    report->sequences = static_cast<int>(set.sequences.size());
    report->frames = set.total_frames();
    report->excluded = excluded;
    report->skipped =
        static_cast<int>(std::count(skipped.get(), skipped.get() + files.size(), true));
  }
  return set;
}

}  // namespace motron::sim
