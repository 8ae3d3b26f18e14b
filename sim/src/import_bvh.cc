// BVH import through assimp (5.2.5 BVHLoader). What assimp does, checked against its source and
// proven by tests/sim/test_import_bvh.cc with an independent parse of a Bandai file:
//  * rotation channels are composed in the order they are listed, as intrinsic rotations:
//    "Zrotation Xrotation Yrotation" gives R = Rz(z) * Rx(x) * Ry(y) (degrees);
//  * a joint with 6 channels gets one position key per frame holding the position channels;
//    the key REPLACES the OFFSET (it is the node's whole local translation), it is not added;
//  * values are parsed as 32-bit floats.
// A node's local transform is therefore T(position key) * R(rotation key).
#include <assimp/config.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "motron/error.h"
#include "motron/sim/file_reader.h"
#include "motron/sim/mocap_import.h"

namespace motron::sim {

namespace {

// Non-root position channels must be constant: a skeleton has fixed bone offsets. Deviations
// below this (centimetres, the BVH unit here) are float noise and averaged away; larger ones
// mean stretchy bones, which the Skeleton cannot represent, so the file is refused.
constexpr double kMaxOffsetVariationCm = 0.5;

struct BvhNode {
  const aiNode* node = nullptr;
  const aiNodeAnim* anim = nullptr;  // nullptr for end sites
  int parent = -1;                   // index into the node list
  std::vector<int> children;
};

Vec3d to_vec(const aiVector3D& v) {
  return Vec3d(v.x, v.y, v.z);
}

Quatd to_quat(const aiQuaternion& q) {
  Quatd r(q.w, q.x, q.y, q.z);
  return r / r.norm();
}

// Local rotation and translation of a node at a frame (assimp keys, constant tracks allowed).
void local_transform(const BvhNode& n, int frame, Quatd* rot, Vec3d* pos) {
  if (!n.anim) {
    const aiMatrix4x4& m = n.node->mTransformation;
    *pos = Vec3d(m.a4, m.b4, m.c4);
    *rot = quat_identity<double>();
    return;
  }
  const unsigned np = n.anim->mNumPositionKeys, nr = n.anim->mNumRotationKeys;
  *pos = to_vec(n.anim->mPositionKeys[np == 1 ? 0 : frame].mValue);
  *rot = to_quat(n.anim->mRotationKeys[nr == 1 ? 0 : frame].mValue);
}

bool is_end_site(const BvhNode& n) {
  return n.anim == nullptr && n.children.empty() &&
         std::string(n.node->mName.C_Str()).rfind("EndSite_", 0) == 0;
}

// assimp names the in-memory file "$$$___magic___$$$.bvh"; put the real path in its message.
std::string assimp_message(const std::string& msg) {
  std::string m = msg;
  const std::string magic = "$$$___magic___$$$.bvh";
  const size_t at = m.find(magic);
  if (at != std::string::npos) m.erase(at, magic.size());
  if (m.rfind(":", 0) == 0) m = "line " + m.substr(1);
  return m;
}

// assimp 5.2.5 reads "Frames: N" as unsigned and reserves N frames of keys before reading any:
// "Frames: -2" asked for 48 GB (found by fuzz/fuzz_bvh). The count must be a whole number the
// text can hold (each frame is at least one byte).
void check_frame_count(const std::string& text, const std::string& path) {
  const size_t motion = text.find("MOTION");
  const size_t frames = motion == std::string::npos ? motion : text.find("Frames:", motion);
  if (frames == std::string::npos) return;  // assimp reports the missing motion section
  size_t begin = frames + 7;
  while (begin < text.size() && (text[begin] == ' ' || text[begin] == '\t')) ++begin;
  size_t end = begin;
  while (end < text.size() && text[end] >= '0' && text[end] <= '9') ++end;
  const long line = 1 + static_cast<long>(std::count(text.begin(), text.begin() + frames, '\n'));
  const std::string word = text.substr(
      begin, std::min<size_t>(text.find_first_of(" \t\r\n", begin), text.size()) - begin);
  if (end == begin || end - begin > 12 ||
      std::stoull(text.substr(begin, end - begin)) > text.size() - end)
    throw file_error(path, line,
                     "BVH 'Frames:' must be a frame count the file holds, not '" + word + "'");
}

// ---------------------------------------------------------------- stages of import_bvh_text

// assimp's node tree flattened in pre-order (parents before children), each node with its
// animation channel.
std::vector<BvhNode> flatten_nodes(const aiScene* scene, const aiAnimation* anim) {
  std::vector<BvhNode> nodes;
  std::function<void(const aiNode*, int)> visit = [&](const aiNode* n, int parent) {
    BvhNode b;
    b.node = n;
    b.parent = parent;
    for (unsigned c = 0; c < anim->mNumChannels; ++c)
      if (anim->mChannels[c]->mNodeName == n->mName) b.anim = anim->mChannels[c];
    const int self = static_cast<int>(nodes.size());
    nodes.push_back(b);
    if (parent >= 0) nodes[parent].children.push_back(self);
    for (unsigned c = 0; c < n->mNumChildren; ++c) visit(n->mChildren[c], self);
  };
  visit(scene->mRootNode, -1);
  return nodes;
}

// The number of frames: every animated joint must have one rotation key per frame and one
// position key per frame or a single constant one.
int count_frames(const std::vector<BvhNode>& nodes, const std::string& path) {
  int frames = -1;
  for (const BvhNode& n : nodes) {
    if (!n.anim) continue;
    const int nr = static_cast<int>(n.anim->mNumRotationKeys);
    const int np = static_cast<int>(n.anim->mNumPositionKeys);
    if (frames < 0) frames = nr;
    if (nr != frames || (np != 1 && np != frames))
      throw file_error(path, 0,
                       "BVH joint '" + std::string(n.node->mName.C_Str()) +
                           "' has an inconsistent number of keys");
  }
  if (frames <= 0) throw file_error(path, 0, "BVH has no motion frames");
  return frames;
}

// The clip root and the joints above it, whose transforms fold into the root's.
struct ClipRoot {
  int root = 0;
  std::vector<int> above;  // from the BVH root down, the clip root excluded
};

// Descend from the BVH root through joints with a single child joint (such as Bandai's
// joint_Root above Hips) to the first joint where the body branches. A chain that never
// branches keeps its root: there is no body to find.
ClipRoot find_clip_root(const std::vector<BvhNode>& nodes) {
  auto joint_children = [&](int i) {
    std::vector<int> out;
    for (int c : nodes[i].children)
      if (!is_end_site(nodes[c])) out.push_back(c);
    return out;
  };
  ClipRoot r;
  for (int i = 0;;) {
    const std::vector<int> jc = joint_children(i);
    if (jc.size() != 1) {
      r.root = i;
      break;
    }
    r.above.push_back(i);
    i = jc[0];
    if (joint_children(i).empty()) {  // unbranched chain
      r.root = 0;
      r.above.clear();
      break;
    }
  }
  return r;
}

// The clip's joints: the root's subtree in pre-order, minus end sites with zero offset (they
// add no bone).
struct JointSelection {
  std::vector<int> selected;    // node index per clip joint
  std::vector<int> clip_index;  // clip joint per node, -1 if not selected
};

JointSelection select_joints(const std::vector<BvhNode>& nodes, int root) {
  JointSelection s;
  s.clip_index.assign(nodes.size(), -1);
  std::function<void(int)> select = [&](int i) {
    const BvhNode& n = nodes[i];
    if (is_end_site(n)) {
      const aiMatrix4x4& m = n.node->mTransformation;
      if (Vec3d(m.a4, m.b4, m.c4).norm() == 0.0) return;
    }
    s.clip_index[i] = static_cast<int>(s.selected.size());
    s.selected.push_back(i);
    for (int c : n.children) select(c);
  };
  select(root);
  return s;
}

constexpr double kCm = 0.01;

// A non-root joint's bone offset in metres: its (constant) position channels averaged over the
// clip, or its OFFSET without them.
Vec3d bone_offset(const BvhNode& n, int frames, const std::string& name, const std::string& path) {
  Vec3d lo = Vec3d::Constant(1e300), hi = Vec3d::Constant(-1e300), sum = Vec3d::Zero();
  Quatd r;
  Vec3d p;
  for (int f = 0; f < frames; ++f) {
    local_transform(n, f, &r, &p);
    if (!p.allFinite())
      throw file_error(
          path, 0,
          "BVH joint '" + name + "': non-finite position channel at frame " + std::to_string(f));
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
    sum += p;
  }
  const double spread = (hi - lo).maxCoeff();
  if (!(spread <= kMaxOffsetVariationCm))
    throw file_error(path, 0,
                     "BVH joint '" + name + "': position channels vary by " +
                         std::to_string(spread) +
                         " cm over the clip; only a constant bone offset is supported");
  return sum / frames * kCm;
}

// The skeleton of the selected joints; Bandai files are recognised by their joint_Root.
void build_skeleton(const std::vector<BvhNode>& nodes, const JointSelection& sel, int frames,
                    const std::string& path, Skeleton& sk) {
  const std::string root_name = nodes[0].node->mName.C_Str();
  sk.name = root_name == "joint_Root" ? "bandai" : "bvh";
  const int J = static_cast<int>(sel.selected.size());
  for (int k = 0; k < J; ++k) {
    const BvhNode& n = nodes[sel.selected[k]];
    sk.joints.push_back(n.node->mName.C_Str());
    sk.parents.push_back(k == 0 ? -1 : sel.clip_index[n.parent]);
    sk.is_static.push_back(n.anim == nullptr);
    sk.offsets.push_back(k > 0 ? bone_offset(n, frames, sk.joints.back(), path) : Vec3d::Zero());
  }
  sk.infer_mirror_from_names();
}

// Per frame: the root's world transform in the BVH frame (every joint above the root, then the
// root itself), converted to Z-up metres, and every other joint's local rotation.
void fill_motion(const std::vector<BvhNode>& nodes, const ClipRoot& cr, const JointSelection& sel,
                 Clip& clip) {
  const Mat3d A = y_up_to_z_up();
  const Quatd qA = quat_from_matrix(A);
  const int J = static_cast<int>(sel.selected.size());
  for (int f = 0; f < clip.num_frames(); ++f) {
    Quatd wr = quat_identity<double>();
    Vec3d wp = Vec3d::Zero();
    std::vector<int> chain = cr.above;
    chain.push_back(cr.root);
    for (int i : chain) {
      Quatd r;
      Vec3d p;
      local_transform(nodes[i], f, &r, &p);
      wp += quat_rotate(wr, p);
      wr = quat_normalized<double>(quat_mul(wr, r));
    }
    clip.root_translation[f] = A * wp * kCm;
    clip.rotation(f, 0) = quat_normalized<double>(quat_mul(qA, wr));
    for (int k = 1; k < J; ++k) {
      Quatd r;
      Vec3d p;
      local_transform(nodes[sel.selected[k]], f, &r, &p);
      clip.rotation(f, k) = r;
    }
  }
}

// "Frame Time: 0.0333333" is 30 Hz written with 6 digits; snap to the integer rate.
double frame_rate(const aiAnimation* anim, const std::string& path) {
  const double tps = anim->mTicksPerSecond;
  if (!(tps > 0) || !std::isfinite(tps))
    throw file_error(path, 0, "BVH frame time must be positive");
  return std::abs(tps - std::round(tps)) < 1e-3 * tps ? std::round(tps) : tps;
}

}  // namespace

Clip import_bvh_text(const std::string& text, const std::string& path) {
  check_frame_count(text, path);
  Assimp::Importer importer;
  importer.SetPropertyInteger(AI_CONFIG_IMPORT_NO_SKELETON_MESHES, 1);
  const aiScene* scene = importer.ReadFileFromMemory(text.data(), text.size(), 0, "bvh");
  if (!scene)
    throw file_error(path, 0, "BVH parse error: " + assimp_message(importer.GetErrorString()));
  if (!scene->mRootNode || scene->mNumAnimations != 1)
    throw file_error(path, 0, "BVH has no hierarchy or no motion");
  const aiAnimation* anim = scene->mAnimations[0];

  const std::vector<BvhNode> nodes = flatten_nodes(scene, anim);
  const int frames = count_frames(nodes, path);
  const ClipRoot root = find_clip_root(nodes);
  const JointSelection sel = select_joints(nodes, root.root);

  Clip clip;
  clip.source = path;
  clip.fps = frame_rate(anim, path);
  build_skeleton(nodes, sel, frames, path, clip.skeleton);
  clip.resize(frames);
  fill_motion(nodes, root, sel, clip);
  clip.enforce_sign_continuity();
  clip.validate();  // its messages start with clip.source, the path
  return clip;
}

Clip import_bvh(const std::string& path) {
  return import_bvh_text(read_file_contents(path), path);
}

}  // namespace motron::sim
