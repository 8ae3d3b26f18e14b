// Named limb groups resolved from joint names, and their occlusion over time windows.
#include <algorithm>
#include <cctype>
#include <cmath>

#include "motron/error.h"
#include "motron/scenarios/occlusion/occlusion.h"

namespace motron::scenarios {
namespace {

// Lower case, letters and digits only: "Upper_Arm" and "UpperArm" compare equal.
std::string normalised(const std::string& name) {
  std::string out;
  for (char c : name)
    if (std::isalnum(static_cast<unsigned char>(c)))
      out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

int depth_of(const Skeleton& sk, int j) {
  int d = 0;
  for (; sk.parents[j] >= 0; j = sk.parents[j]) ++d;
  return d;
}

// The shallowest joint on `side` whose side-stripped name is one of `keys`; -1 if none. The
// shallowest wins so that e.g. "LeftArm" under "LeftShoulder" does not start the arm.
int find_limb_root(const Skeleton& sk, int side, const std::vector<std::string>& keys) {
  int best = -1, best_depth = 0;
  for (int j = 0; j < sk.num_joints(); ++j) {
    if (side_of(sk.joints[j]) != side) continue;
    const std::string n = normalised(strip_side(sk.joints[j]));
    if (std::find(keys.begin(), keys.end(), n) == keys.end()) continue;
    const int d = depth_of(sk, j);
    if (best < 0 || d < best_depth) best = j, best_depth = d;
  }
  return best;
}

// The neck, or the head for skeletons without one; -1 if neither. Side-less names only.
int find_neck(const Skeleton& sk) {
  for (const char* key : {"neck", "head"}) {
    int best = -1, best_depth = 0;
    for (int j = 1; j < sk.num_joints(); ++j) {
      if (side_of(sk.joints[j]) != 0) continue;
      if (normalised(sk.joints[j]).rfind(key, 0) != 0) continue;  // "Neck", "Neck1", "neck_01"
      const int d = depth_of(sk, j);
      if (best < 0 || d < best_depth) best = j, best_depth = d;
    }
    if (best >= 0) return best;
  }
  return -1;
}

// Membership flags of `root` and all its descendants (parents precede children).
std::vector<bool> subtree(const Skeleton& sk, int root) {
  std::vector<bool> in(sk.num_joints(), false);
  if (root < 0) return in;
  in[root] = true;
  for (int j = root + 1; j < sk.num_joints(); ++j)
    if (sk.parents[j] >= 0 && in[sk.parents[j]]) in[j] = true;
  return in;
}

std::vector<int> indices(const std::vector<bool>& flags) {
  std::vector<int> out;
  for (size_t j = 0; j < flags.size(); ++j)
    if (flags[j]) out.push_back(static_cast<int>(j));
  return out;
}

std::string valid_names() {
  std::string s;
  for (const std::string& n : limb_group_names()) s += (s.empty() ? "" : ", ") + n;
  return s;
}

[[noreturn]] void no_limb(const Skeleton& sk, const std::string& group, const std::string& what) {
  throw Error("limb group '" + group + "': skeleton '" + sk.name + "' has no " + what +
              " joint (valid groups: " + valid_names() + ")");
}

// Side-stripped, normalised names that can start a limb; the shallowest match wins.
const std::vector<std::string> kArmKeys = {"shoulder", "clavicle", "collar",
                                           "upperarm", "uparm",    "arm"};
const std::vector<std::string> kLegKeys = {"upleg", "upperleg", "hip", "thigh", "femur", "leg"};

std::vector<bool> side_limb(const Skeleton& sk, const std::string& group, int side, bool arm) {
  const int root = find_limb_root(sk, side, arm ? kArmKeys : kLegKeys);
  if (root < 0)
    no_limb(sk, group,
            std::string(side > 0 ? "left " : "right ") +
                (arm ? "shoulder/clavicle/upper-arm" : "hip/upper-leg"));
  return subtree(sk, root);
}

std::vector<bool> both(std::vector<bool> a, const std::vector<bool>& b) {
  for (size_t j = 0; j < a.size(); ++j) a[j] = a[j] || b[j];
  return a;
}

class LimbOcclusion : public OcclusionModel {
 public:
  struct Window {
    std::vector<int> joints;
    double start_ms, end_ms;
  };
  explicit LimbOcclusion(std::vector<Window> w) : windows_(std::move(w)) {}

  std::string name() const override { return "limb_occlusion"; }

  void apply(const SensorContext& ctx, Observation* obs) override {
    constexpr double kTolMs = 1e-6;  // 1 ns: absorbs step * dt rounding, far below any period
    const double t_ms = ctx.time_s * 1e3 + kTolMs;
    for (const Window& w : windows_) {
      if (!(w.start_ms <= t_ms && t_ms < w.end_ms)) continue;
      for (int j : w.joints)
        if (j < obs->joints()) obs->visible[j] = 0;
    }
  }

 private:
  std::vector<Window> windows_;
};

}  // namespace

const std::vector<std::string>& limb_group_names() {
  static const std::vector<std::string> names = {"left_arm", "right_arm", "left_leg", "right_leg",
                                                 "head",     "torso",     "arms",     "legs"};
  return names;
}

std::vector<int> limb_group_joints(const Skeleton& sk, const std::string& group) {
  if (group == "left_arm") return indices(side_limb(sk, group, +1, true));
  if (group == "right_arm") return indices(side_limb(sk, group, -1, true));
  if (group == "left_leg") return indices(side_limb(sk, group, +1, false));
  if (group == "right_leg") return indices(side_limb(sk, group, -1, false));
  if (group == "arms")
    return indices(both(side_limb(sk, group, +1, true), side_limb(sk, group, -1, true)));
  if (group == "legs")
    return indices(both(side_limb(sk, group, +1, false), side_limb(sk, group, -1, false)));
  if (group == "head" || group == "torso") {
    const int neck = find_neck(sk);
    if (neck < 0) no_limb(sk, group, "neck or head");
    if (group == "torso") {
      std::vector<bool> in(sk.num_joints(), false);
      for (int j = sk.parents[neck]; j > 0; j = sk.parents[j]) in[j] = true;
      if (std::none_of(in.begin(), in.end(), [](bool b) { return b; }))
        no_limb(sk, group, "spine (between the root and the neck)");
      return indices(in);
    }
    // Some rigs hang the clavicles from the neck; those belong to the arms, not the head.
    std::vector<bool> in = subtree(sk, neck);
    for (int side : {+1, -1}) {
      const std::vector<bool> arm = subtree(sk, find_limb_root(sk, side, kArmKeys));
      for (size_t j = 0; j < in.size(); ++j) in[j] = in[j] && !arm[j];
    }
    return indices(in);
  }
  throw Error("unknown limb group '" + group + "' (valid: " + valid_names() + ")");
}

std::unique_ptr<OcclusionModel> make_limb_occlusion(const Skeleton& skeleton,
                                                    const std::vector<LimbWindow>& windows) {
  std::vector<LimbOcclusion::Window> resolved;
  for (const LimbWindow& w : windows) {
    if (std::isnan(w.start_ms) || std::isnan(w.end_ms))
      throw Error("limb window for '" + w.group + "': start_ms and end_ms must be numbers");
    resolved.push_back({limb_group_joints(skeleton, w.group), w.start_ms, w.end_ms});
  }
  return std::make_unique<LimbOcclusion>(std::move(resolved));
}

}  // namespace motron::scenarios
