// BVH writer, the inverse of import_bvh.cc (see bvh_export.h).
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "motron/atomic_file.h"
#include "motron/error.h"
#include "motron/sim/bvh_export.h"

namespace motron::sim {

namespace {

constexpr double kCm = 100.0;  // metres -> BVH centimetres
constexpr double kRadToDeg = 180.0 / M_PI;

void add_g9(std::string* out, double v) {
  char b[32];
  if (v == 0) v = 0;  // no "-0"
  std::snprintf(b, sizeof b, "%.9g", v);
  *out += b;
}

std::string vec_cm(const Vec3d& v) {
  std::string s;
  add_g9(&s, v.x() * kCm);
  s += ' ';
  add_g9(&s, v.y() * kCm);
  s += ' ';
  add_g9(&s, v.z() * kCm);
  return s;
}

struct Writer {
  const Clip& clip;
  std::vector<std::vector<int>> children;
  std::vector<int> channel_joints;  // clip joints with rotation channels, in file order
  std::string text;

  bool written_as_end_site(int j) const {
    const Skeleton& sk = clip.skeleton;
    return j > 0 && sk.is_static[size_t(j)] && children[size_t(j)].empty();
  }
  int joint_child_count(int j) const {
    int n = 0;
    for (int c : children[j]) n += written_as_end_site(c) ? 0 : 1;
    return n;
  }

  void joint(int j, int depth) {
    const Skeleton& sk = clip.skeleton;
    const std::string pad(size_t(depth), '\t');
    if (j == 0) {
      text += pad + (depth == 0 ? "ROOT " : "JOINT ") + sk.joints[0] + "\n" + pad + "{\n";
      text += pad + "\tOFFSET 0 0 0\n";
      text += pad + "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n";
    } else if (written_as_end_site(j)) {
      text += pad + "End Site\n" + pad + "{\n" + pad + "\tOFFSET " + vec_cm(sk.offsets[j]) + "\n" +
              pad + "}\n";
      return;
    } else {
      text += pad + "JOINT " + sk.joints[j] + "\n" + pad + "{\n";
      text += pad + "\tOFFSET " + vec_cm(sk.offsets[j]) + "\n";
      text += pad + "\tCHANNELS 3 Zrotation Xrotation Yrotation\n";
    }
    channel_joints.push_back(j);
    for (int c : children[j]) joint(c, depth + 1);
    if (children[j].empty())  // dropped again by the importer (zero offset)
      text += pad + "\tEnd Site\n" + pad + "\t{\n" + pad + "\t\tOFFSET 0 0 0\n" + pad + "\t}\n";
    text += pad + "}\n";
  }
};

}  // namespace

Vec3d quat_to_euler_zxy(const Quatd& q_in) {
  const Mat3d R = quat_to_matrix(quat_normalized(q_in));
  // Rz Rx Ry = [[cz cy - sz sx sy, -sz cx, cz sy + sz sx cy],
  //             [sz cy + cz sx sy,  cz cx, sz sy - cz sx cy],
  //             [-cx sy,            sx,    cx cy]]
  const double x = std::atan2(R(2, 1), std::hypot(R(2, 0), R(2, 2)));
  double z, y;
  if (std::hypot(R(0, 1), R(1, 1)) < 1e-12) {  // gimbal lock (cx = 0): put it all in z
    y = 0;
    z = std::atan2(R(1, 0), R(0, 0));
  } else {
    z = std::atan2(-R(0, 1), R(1, 1));
    y = std::atan2(-R(2, 0), R(2, 2));
  }
  return Vec3d(z, x, y);
}

std::string format_bvh(const Clip& clip) {
  clip.validate();
  const Skeleton& sk = clip.skeleton;
  const int J = clip.num_joints();
  for (const std::string& n : sk.joints)
    if (n.empty() || n.find_first_of(" \t\r\n{}") != std::string::npos)
      throw Error(clip.source + ": joint name '" + n +
                  "' cannot be written to BVH (empty, or white space or braces in it)");
  Writer w{clip, std::vector<std::vector<int>>(size_t(J)), {}, {}};
  for (int j = 1; j < J; ++j) w.children[size_t(sk.parents[j])].push_back(j);
  // The importer descends from the file's root through joints with one child joint to the first
  // that branches: that must be joint 0 itself (or the chain must never branch).
  // assimp matches animation channels to nodes by name.
  for (int j = 0; j < J; ++j)
    for (int k = 0; k < j; ++k)
      if (!w.written_as_end_site(j) && !w.written_as_end_site(k) && sk.joints[j] == sk.joints[k])
        throw Error(clip.source + ": joint name '" + sk.joints[j] +
                    "' is used twice; BVH joints need distinct names");
  bool folds = false;
  for (int i = 0; w.joint_child_count(i) == 1;) {
    int next = -1;
    for (int c : w.children[size_t(i)])
      if (!w.written_as_end_site(c)) next = c;
    if (w.joint_child_count(next) == 0) break;  // an unbranched chain: joint 0 stays the root
    if (w.joint_child_count(next) >= 2) folds = true;
    if (folds) break;
    i = next;
  }
  if (folds)
    throw Error(clip.source + ": the root '" + sk.joints[0] +
                "' has a single chain of children that branches further down; the BVH importer "
                "would take the branching joint as the root");

  const bool bandai =
      sk.name == "bandai" && sk.joints[0] != "joint_Root" && w.joint_child_count(0) >= 2;
  w.text = "HIERARCHY\n";
  if (bandai) {
    w.text += "ROOT joint_Root\n{\n\tOFFSET 0 0 0\n\tCHANNELS 3 Zrotation Xrotation Yrotation\n";
    w.joint(0, 1);
    w.text += "}\n";
  } else {
    w.joint(0, 0);
  }
  const int F = clip.num_frames();
  w.text += "MOTION\nFrames: " + std::to_string(F) + "\nFrame Time: ";
  add_g9(&w.text, 1.0 / clip.fps);
  w.text += "\n";

  // The root's world transform back in the BVH frame (import: t = A p / 100, q0 = qA wr).
  const Mat3d At = y_up_to_z_up().transpose();
  const Quatd qA_inv = quat_conj(quat_from_matrix(y_up_to_z_up()));
  for (int f = 0; f < F; ++f) {
    std::string& t = w.text;
    if (bandai) t += "0 0 0 ";
    const Vec3d p = At * clip.root_translation[size_t(f)];
    t += vec_cm(p);
    for (int j : w.channel_joints) {
      const Quatd q = j == 0 ? quat_mul(qA_inv, clip.rotation(f, 0)) : clip.rotation(f, j);
      const Vec3d e = quat_to_euler_zxy(q) * kRadToDeg;
      for (int k = 0; k < 3; ++k) {
        t += ' ';
        add_g9(&t, e[k]);
      }
    }
    t += '\n';
  }
  return w.text;
}

void save_bvh(const Clip& clip, const std::string& path) {
  write_file_atomically(path, format_bvh(clip));
}

}  // namespace motron::sim
