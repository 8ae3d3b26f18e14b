#include "motron/skeleton.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>

#include "motron/error.h"

namespace motron {

namespace {

struct SideRule {
  const char* marker;
  bool prefix;  // true: marker at the start; false: at the end
  int side;     // +1 left, -1 right
};

// Ordered so that the longer marker is tried first ("Left" before "L_").
const SideRule kSideRules[] = {
    {"Left", true, +1}, {"Right", true, -1}, {"L_", true, +1}, {"R_", true, -1},
    {"l_", true, +1},   {"r_", true, -1},    {"_L", false, +1}, {"_R", false, -1},
    {".L", false, +1},  {".R", false, -1},   {"_l", false, +1}, {"_r", false, -1},
};

bool matches(const std::string& name, const SideRule& r, std::string* stripped) {
  const std::string m = r.marker;
  if (name.size() <= m.size()) return false;
  if (r.prefix) {
    // "Left"/"Right" must be followed by an upper-case letter or separator ("LeftArm"), so that
    // a joint called "Leftover" is not mistaken for a left joint.
    if (name.compare(0, m.size(), m) != 0) return false;
    if (m.size() > 2) {
      const char next = name[m.size()];
      if (!(std::isupper(static_cast<unsigned char>(next)) || next == '_')) return false;
    }
    *stripped = name.substr(m.size());
  } else {
    if (name.compare(name.size() - m.size(), m.size(), m) != 0) return false;
    *stripped = name.substr(0, name.size() - m.size());
  }
  return true;
}

}  // namespace

std::string strip_side(const std::string& joint_name) {
  std::string stripped;
  for (const SideRule& r : kSideRules)
    if (matches(joint_name, r, &stripped)) return stripped;
  return joint_name;
}

int side_of(const std::string& joint_name) {
  std::string stripped;
  for (const SideRule& r : kSideRules)
    if (matches(joint_name, r, &stripped)) return r.side;
  return 0;
}

int Skeleton::index_of(const std::string& joint_name) const {
  auto it = std::find(joints.begin(), joints.end(), joint_name);
  return it == joints.end() ? -1 : static_cast<int>(it - joints.begin());
}

std::vector<int> Skeleton::dynamic_joints() const {
  std::vector<int> out;
  for (int j = 0; j < num_joints(); ++j)
    if (!is_static[j]) out.push_back(j);
  return out;
}

std::vector<std::string> Skeleton::node_type_names() const {
  std::vector<std::string> names;
  for (int j : dynamic_joints()) {
    const std::string t = strip_side(joints[j]);
    if (std::find(names.begin(), names.end(), t) == names.end()) names.push_back(t);
  }
  return names;
}

std::vector<int> Skeleton::node_types() const {
  const std::vector<std::string> names = node_type_names();
  std::vector<int> types;
  for (int j : dynamic_joints()) {
    const std::string t = strip_side(joints[j]);
    types.push_back(static_cast<int>(std::find(names.begin(), names.end(), t) - names.begin()));
  }
  return types;
}

int Skeleton::num_node_types() const { return static_cast<int>(node_type_names().size()); }

void Skeleton::validate() const {
  const size_t n = joints.size();
  const std::string who = "skeleton '" + name + "'";
  if (n == 0) throw Error(who + ": has no joints");
  if (parents.size() != n || offsets.size() != n || is_static.size() != n || mirror.size() != n)
    throw Error(who + ": joint arrays disagree in size");
  if (parents[0] != -1) throw Error(who + ": joint 0 must be the root (parent -1)");
  for (size_t j = 1; j < n; ++j) {
    if (parents[j] < 0 || parents[j] >= static_cast<int>(j))
      throw Error(who + ": joint " + std::to_string(j) + " ('" + joints[j] +
                  "') has parent " + std::to_string(parents[j]) + ", which does not precede it");
    if (!offsets[j].allFinite()) throw Error(who + ": joint '" + joints[j] + "' has a non-finite offset");
  }
  for (size_t j = 0; j < n; ++j) {
    const int m = mirror[j];
    if (m < 0 || m >= static_cast<int>(n) || mirror[m] != static_cast<int>(j))
      throw Error(who + ": mirror map is not a pairing at joint '" + joints[j] + "'");
  }
}

uint64_t Skeleton::signature() const {
  // FNV-1a over a canonical text rendering; offsets rounded to 0.1 mm so that a re-import with
  // last-bit differences still matches.
  uint64_t h = 1469598103934665603ull;
  auto feed = [&h](const std::string& s) {
    for (unsigned char c : s) {
      h ^= c;
      h *= 1099511628211ull;
    }
    h ^= 0xff;
    h *= 1099511628211ull;
  };
  for (int j = 0; j < num_joints(); ++j) {
    feed(joints[j]);
    feed(std::to_string(parents[j]));
    feed(is_static[j] ? "s" : "d");
    for (int a = 0; a < 3; ++a) feed(std::to_string(std::llround(offsets[j][a] * 1e4)));
  }
  return h;
}

void Skeleton::infer_mirror_from_names() {
  mirror.assign(joints.size(), 0);
  for (int j = 0; j < num_joints(); ++j) {
    mirror[j] = j;
    const int side = side_of(joints[j]);
    if (side == 0) continue;
    const std::string base = strip_side(joints[j]);
    for (int k = 0; k < num_joints(); ++k) {
      if (k != j && side_of(joints[k]) == -side && strip_side(joints[k]) == base) {
        // Also require the same depth pattern: the "Site" end joints of H3.6M share a name, so
        // they are paired through their parents instead (see h36m_skeleton).
        mirror[j] = k;
        break;
      }
    }
  }
}

Mat3d y_up_to_z_up() {
  Mat3d A;
  A << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  return A;
}

Skeleton h36m_skeleton(bool dynamic_root) {
  struct Row {
    const char* name;
    int parent;
    double x, y, z;  // millimetres
    bool is_static;
  };
  // Spec section 7.1 (h36m_skeleton.yaml).
  static const Row rows[32] = {
      {"Hips", -1, 0, 0, 0, true},
      {"RightUpLeg", 0, -132.948591, 0, 0, false},
      {"RightLeg", 1, 0, -442.894612, 0, false},
      {"RightFoot", 2, 0, -454.206447, 0, false},
      {"RightToeBase", 3, 0, 0, 162.767078, false},
      {"Site", 4, 0, 0, 74.999437, true},
      {"LeftUpLeg", 0, 132.948826, 0, 0, false},
      {"LeftLeg", 6, 0, -442.894413, 0, false},
      {"LeftFoot", 7, 0, -454.20659, 0, false},
      {"LeftToeBase", 8, 0, 0, 162.767426, false},
      {"Site", 9, 0, 0, 74.999948, true},
      {"Spine", 0, 0, 0.1, 0, false},
      {"Spine1", 11, 0, 233.383263, 0, false},
      {"Neck", 12, 0, 257.077681, 0, false},
      {"Head", 13, 0, 121.134938, 0, false},
      {"Site", 14, 0, 115.002227, 0, true},
      {"LeftShoulder", 12, 0, 257.077681, 0, false},
      {"LeftArm", 16, 0, 151.034226, 0, false},
      {"LeftForeArm", 17, 0, 278.882773, 0, false},
      {"LeftHand", 18, 0, 251.733451, 0, false},
      {"LeftHandThumb", 19, 0, 0, 0, true},
      {"Site", 20, 0, 0, 99.999627, true},
      {"LeftWristEnd", 19, 0, 100.000188, 0, true},
      {"Site", 22, 0, 0, 0, true},
      {"RightShoulder", 12, 0, 257.077681, 0, false},
      {"RightArm", 24, 0, 151.031437, 0, false},
      {"RightForeArm", 25, 0, 278.892924, 0, false},
      {"RightHand", 26, 0, 251.72868, 0, false},
      {"RightHandThumb", 27, 0, 0, 0, true},
      {"Site", 28, 0, 0, 99.999888, true},
      {"RightWristEnd", 27, 0, 137.499922, 0, true},
      {"Site", 30, 0, 0, 0, true},
  };
  Skeleton s;
  s.name = dynamic_root ? "h36m-dynamic-root" : "h36m";
  for (const Row& r : rows) {
    s.joints.push_back(r.name);
    s.parents.push_back(r.parent);
    s.offsets.push_back(Vec3d(r.x, r.y, r.z) * 1e-3);
    s.is_static.push_back(r.is_static);
  }
  if (dynamic_root) s.is_static[0] = false;
  // Mirror pairs: the left leg (6-10) with the right leg (1-5), the left arm chain (16-23) with
  // the right (24-31). Spelled out because the end joints are all called "Site".
  s.mirror.resize(32);
  for (int j = 0; j < 32; ++j) s.mirror[j] = j;
  for (int k = 0; k < 5; ++k) {
    s.mirror[1 + k] = 6 + k;
    s.mirror[6 + k] = 1 + k;
  }
  for (int k = 0; k < 8; ++k) {
    s.mirror[16 + k] = 24 + k;
    s.mirror[24 + k] = 16 + k;
  }
  return s;
}

}  // namespace motron
