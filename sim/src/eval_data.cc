#include "motron/sim/eval_data.h"

#include <cmath>
#include <filesystem>
#include <map>

#include "motron/clip_ops.h"
#include "motron/error.h"
#include "motron/sim/file_list.h"
#include "motron/sim/mocap_import.h"
#include "motron/sim/training_data.h"

namespace fs = std::filesystem;

namespace motron::sim {

namespace {
// The H3.6M file of one subaction: <action>_<sub>.txt or .txt.gz, "" if absent.
std::string h36m_file(const std::string& dir, const std::string& action, int sub) {
  for (const char* ext : {".txt.gz", ".txt"}) {
    const std::string p = dir + "/" + action + "_" + std::to_string(sub) + ext;
    if (fs::is_regular_file(p)) return p;
  }
  return "";
}
}  // namespace

Clip load_clip_at_rate(const std::string& path, double fps) {
  Clip clip = import_clip(path);
  if (std::abs(clip.fps - fps) > 1e-9 * fps) clip = resample(clip, fps, 0);
  return clip;
}

std::vector<const Clip*> EvalData::clip_pointers() const {
  std::vector<const Clip*> out;
  for (const auto& c : clips) out.push_back(c.get());
  return out;
}

std::vector<const VisibilityMask*> EvalData::mask_pointers() const {
  std::vector<const VisibilityMask*> out;
  bool any = false;
  for (const auto& m : masks) {
    out.push_back(m.get());
    any |= m != nullptr;
  }
  if (!any) out.clear();
  return out;
}

namespace {

// Reads a clip (and its stored mask, if it is an augmented set's) at `fps` into `d`; returns its
// index.
int add_clip(EvalData& d, const std::string& path, double fps) {
  Clip clip = import_clip(path);
  const std::string mask_path = augmented_clip_mask_path(path);
  std::unique_ptr<VisibilityMask> mask;
  if (!mask_path.empty())
    mask = std::make_unique<VisibilityMask>(
        load_mask_csv(mask_path, clip.num_joints(), clip.num_frames()));
  if (std::abs(clip.fps - fps) > 1e-9 * fps) {
    const double step = clip.fps / fps;
    clip = resample(clip, fps, 0);
    if (mask) *mask = resample_mask(*mask, 0, step, clip.num_frames());
  }
  d.clips.push_back(std::make_unique<Clip>(std::move(clip)));
  d.masks.push_back(std::move(mask));
  d.clip_paths.push_back(path);
  return int(d.clips.size()) - 1;
}

// H3.6M: the protocol's windows of every action with at least one subaction file.
void add_h36m_windows(EvalData& d, const std::string& data_dir, const std::string& protocol, int n,
                      double fps, int history, int horizon) {
  if (std::abs(fps - 25.0) > 1e-9)
    throw Error("--protocol " + protocol +
                " is defined on the 25 Hz H3.6M sequences; this "
                "model runs at " +
                std::to_string(fps) + " Hz (use stride:S or a WINDOWS.csv)");
  if (!fs::is_directory(data_dir)) throw Error(data_dir + ": not a folder");
  for (const std::string& action : h36m_actions()) {
    int idx[2] = {-1, -1}, len[2] = {0, 0};
    for (int sub = 1; sub <= 2; ++sub) {
      const std::string f = h36m_file(data_dir, action, sub);
      if (f.empty()) {
        d.missing.push_back(action + "_" + std::to_string(sub));
        continue;
      }
      idx[sub - 1] = add_clip(d, f, fps);
      len[sub - 1] = d.clips.back()->num_frames();
    }
    if (idx[0] < 0 && idx[1] < 0) continue;  // action skipped; "average" is over the rest
    const std::vector<EvalWindow> w =
        h36m_test_windows(action, idx[0], len[0], idx[1], len[1], n, history, horizon);
    d.windows.insert(d.windows.end(), w.begin(), w.end());
  }
  if (d.windows.empty()) throw Error(data_dir + ": no H3.6M files <action>_<1|2>.txt[.gz] found");
  d.average_over_actions = true;
}

// stride:S: windows every S frames of every clip file under data_dir (.bvh, .txt, each optionally
// .gz, and .mclip; sorted by path).
void add_stride_windows(EvalData& d, const std::string& data_dir, int stride, double fps,
                        int history, int horizon) {
  std::vector<int> lengths;
  std::vector<std::string> actions;
  for (const std::string& f : files_with_suffix(data_dir, clip_file_suffixes())) {
    add_clip(d, f, fps);
    lengths.push_back(d.clips.back()->num_frames());
    actions.push_back(action_from_clip_path(f));
  }
  if (d.clips.empty()) throw Error(data_dir + ": no clip files found");
  d.windows = stride_windows(lengths, actions, stride, history, horizon);
  if (d.windows.empty())
    throw Error(data_dir + ": no clip is long enough for " + std::to_string(history) +
                " history frames and " + std::to_string(horizon) + " steps");
  d.average_over_actions = false;
}

// WINDOWS.csv: the listed windows; each clip read once, its path kept as the CSV writes it.
void add_csv_windows(EvalData& d, const std::string& data_dir, const std::string& protocol,
                     double fps, int history, int horizon) {
  std::map<std::string, int> cache;
  const ClipResolver resolve = [&](const std::string& rel, int* frames) -> int {
    const auto it = cache.find(rel);
    if (it != cache.end()) {
      *frames = d.clips[it->second]->num_frames();
      return it->second;
    }
    const std::string path = (fs::path(data_dir) / rel).string();
    if (!fs::is_regular_file(path)) return -1;
    const int i = add_clip(d, path, fps);
    d.clip_paths.back() = rel;
    cache[rel] = i;
    *frames = d.clips[i]->num_frames();
    return i;
  };
  d.windows = read_windows_csv(protocol, history, horizon, resolve);
  if (d.windows.empty()) throw Error(protocol + ": no windows");
  d.average_over_actions = false;
}

}  // namespace

EvalData load_eval_data(const std::string& data_dir, const std::string& protocol, double fps,
                        int history, int horizon) {
  EvalData d;
  int n = 0, stride = 0;
  const ProtocolKind kind = parse_protocol(protocol, &n, &stride);
  if (kind == ProtocolKind::kH36m)
    add_h36m_windows(d, data_dir, protocol, n, fps, history, horizon);
  else if (kind == ProtocolKind::kStride)
    add_stride_windows(d, data_dir, stride, fps, history, horizon);
  else
    add_csv_windows(d, data_dir, protocol, fps, history, horizon);
  return d;
}

}  // namespace motron::sim
