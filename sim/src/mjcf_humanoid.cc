#include "motron/sim/mjcf_humanoid.h"

#include <tinyxml2.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>

#include "motron/atomic_file.h"
#include "motron/error.h"
#include "motron/kinematics.h"

namespace motron::sim {

namespace {

// A descendant closer than this to its parent does not count as moved by the parent's rotation:
// the position error of ignoring it stays far below the replay tolerance (1e-5 m).
constexpr double kMovingOffset = 1e-6;
// Bones shorter than this get no capsule (H3.6M's Hips -> Spine is 0.1 mm).
constexpr double kMinBone = 0.005;
// Sibling bones ending within this distance of each other share one capsule (H3.6M's neck and
// both shoulders start at the same point).
constexpr double kSameBone = 0.001;
// Capsule radii, metres. A "torso" bone leads towards a joint with three or more children
// (chest, pelvis), a "girdle" bone leaves such a joint (hip, neck, clavicle), the rest are limbs
// whose radius follows their length.
constexpr double kTorsoRadius = 0.12;
constexpr double kGirdleRadius = 0.06;
constexpr double kLimbRadiusPerLength = 0.13;
constexpr double kLimbRadiusMin = 0.025;
constexpr double kLimbRadiusMax = 0.06;
constexpr double kHeadRadius = 0.1;
constexpr double kHeadCentreFromJoint = 0.08;  // along the neck -> head direction, if no child
constexpr double kMassSphereRadius = 0.02;
constexpr double kSiteRadius = 0.01;

// Fixed formatting so that output is byte-stable: 9 significant digits (nanometre resolution for
// limb-sized numbers), no negative zero.
std::string num(double v) {
  if (std::abs(v) < 5e-10) return "0";
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.9g", v);
  return buf;
}

std::string vec(const Vec3d& v) {
  return num(v[0]) + " " + num(v[1]) + " " + num(v[2]);
}

std::string quat_str(const Quatd& q) {
  return num(q[0]) + " " + num(q[1]) + " " + num(q[2]) + " " + num(q[3]);
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool is_head(const std::string& joint_name) {
  return lower(strip_side(joint_name)) == "head";
}

tinyxml2::XMLElement* child(tinyxml2::XMLNode* parent, const char* tag) {
  tinyxml2::XMLElement* e = parent->GetDocument()->NewElement(tag);
  parent->InsertEndChild(e);
  return e;
}

void set(tinyxml2::XMLElement* e, const char* attr, const std::string& value) {
  e->SetAttribute(attr, value.c_str());
}

// Humanoid geoms touch the floor and anything with MuJoCo's default bits, but not each other:
// the capsules overlap at every joint, and self-contacts would only cost solver time in replay.
// (Collision happens if (contype_a & conaffinity_b) || (contype_b & conaffinity_a).)
void set_collision_bits(tinyxml2::XMLElement* g) {
  set(g, "contype", "2");
  set(g, "conaffinity", "1");
}

struct Geometry {
  const Skeleton& s;
  std::vector<std::vector<int>> children;
  std::vector<bool> towards_branch;  // subtree holds a joint with >= 3 children

  explicit Geometry(const Skeleton& skel) : s(skel) {
    const int J = s.num_joints();
    children.resize(J);
    for (int j = 1; j < J; ++j) children[s.parents[j]].push_back(j);
    towards_branch.assign(J, false);
    for (int j = J - 1; j >= 0; --j) {
      if (children[j].size() >= 3) towards_branch[j] = true;
      if (j > 0 && towards_branch[j]) towards_branch[s.parents[j]] = true;
    }
  }

  double bone_radius(int c) const {
    const int p = s.parents[c];
    if (towards_branch[c]) return kTorsoRadius;
    if (children[p].size() >= 3) return kGirdleRadius;
    // Rounded to millimetres: a tidy file, and no last-bit noise from the offsets.
    const double r = std::round(1000.0 * kLimbRadiusPerLength * s.offsets[c].norm()) / 1000.0;
    return std::clamp(r, kLimbRadiusMin, kLimbRadiusMax);
  }

  // Children of j that get a capsule inside j's body.
  std::vector<int> capsule_children(int j) const {
    std::vector<int> out;
    if (is_head(s.joints[j])) return out;  // the head sphere replaces them
    for (int c : children[j]) {
      if (s.offsets[c].norm() < kMinBone) continue;
      bool duplicate = false;
      for (int d : out) duplicate |= (s.offsets[d] - s.offsets[c]).norm() < kSameBone;
      if (!duplicate) out.push_back(c);
    }
    return out;
  }
};

// Root body placement for the default pose (qpos0): the skeleton's frames are Y-up (importers
// fold the axis change into the root transform), so stand it up and put its lowest joint on the
// floor. Replay overwrites this on every frame.
void rest_root_pose(const Skeleton& s, Vec3d* pos, Quatd* quat) {
  *quat = quat_from_matrix<double>(y_up_to_z_up());
  const int J = s.num_joints();
  std::vector<Quatd> local(J, quat_identity<double>());
  local[0] = *quat;
  std::vector<Vec3d> wp(J);
  std::vector<Quatd> wr(J);
  forward_kinematics<double>(s, local.data(), Vec3d::Zero(), true, wp.data(), wr.data());
  double zmin = 0.0;
  for (const Vec3d& p : wp) zmin = std::min(zmin, p[2]);
  *pos = Vec3d(0, 0, -zmin);
}

void add_scene(tinyxml2::XMLElement* root, tinyxml2::XMLElement* worldbody,
               const std::string& prefix) {
  tinyxml2::XMLElement* visual = child(root, "visual");
  tinyxml2::XMLElement* global = child(visual, "global");
  global->SetAttribute("offwidth", 1280);
  global->SetAttribute("offheight", 720);
  set(child(visual, "quality"), "shadowsize", "4096");

  tinyxml2::XMLElement* asset = child(root, "asset");
  tinyxml2::XMLElement* sky = child(asset, "texture");
  set(sky, "name", prefix + "skybox");
  set(sky, "type", "skybox");
  set(sky, "builtin", "gradient");
  set(sky, "rgb1", "0.4 0.6 0.8");
  set(sky, "rgb2", "0 0 0");
  set(sky, "width", "512");
  set(sky, "height", "512");
  tinyxml2::XMLElement* grid = child(asset, "texture");
  set(grid, "name", prefix + "grid");
  set(grid, "type", "2d");
  set(grid, "builtin", "checker");
  set(grid, "rgb1", "0.1 0.2 0.3");
  set(grid, "rgb2", "0.2 0.3 0.4");
  set(grid, "width", "512");
  set(grid, "height", "512");
  tinyxml2::XMLElement* mat = child(asset, "material");
  set(mat, "name", prefix + "grid");
  set(mat, "texture", prefix + "grid");
  set(mat, "texrepeat", "8 8");
  set(mat, "reflectance", "0.2");

  tinyxml2::XMLElement* light = child(worldbody, "light");
  set(light, "name", prefix + "light");
  set(light, "pos", "0 0 4");
  set(light, "dir", "0 0 -1");
  set(light, "directional", "true");
  set(light, "diffuse", "0.8 0.8 0.8");
  set(light, "specular", "0.2 0.2 0.2");
  tinyxml2::XMLElement* floor = child(worldbody, "geom");
  set(floor, "name", prefix + "floor");
  set(floor, "type", "plane");
  set(floor, "size", "20 20 0.1");
  set(floor, "material", prefix + "grid");
}

}  // namespace

HumanoidLayout humanoid_layout(const Skeleton& s, const std::string& prefix) {
  s.validate();
  const int J = s.num_joints();
  std::map<std::string, int> count;
  for (const std::string& n : s.joints) ++count[n];
  HumanoidLayout out;
  out.names.resize(J);
  for (int j = 0; j < J; ++j)
    out.names[j] = prefix + s.joints[j] + (count[s.joints[j]] > 1 ? "_" + std::to_string(j) : "");
  // A joint with the "_<index>" suffix could collide with a real joint of that name.
  std::map<std::string, int> seen;
  for (int j = 0; j < J; ++j)
    if (!seen.emplace(out.names[j], j).second)
      throw Error("skeleton '" + s.name + "': joints " + std::to_string(seen[out.names[j]]) +
                  " and " + std::to_string(j) + " both map to MJCF name '" + out.names[j] + "'");

  // Dynamic joints always get one, even as leaves (Bandai's Head, Hand_*, Toes_* once their
  // zero-offset end sites are dropped), so that every forecast joint's orientation is replayed.
  out.has_joint.assign(J, false);
  out.has_joint[0] = true;
  for (int j = 1; j < J; ++j) out.has_joint[j] = !s.is_static[j];
  for (int j = J - 1; j >= 1; --j) {
    const int p = s.parents[j];
    if (p > 0 && (out.has_joint[j] || s.offsets[j].norm() > kMovingOffset)) out.has_joint[p] = true;
  }
  return out;
}

std::string humanoid_mjcf(const Skeleton& s, const HumanoidOptions& opt) {
  const HumanoidLayout layout = humanoid_layout(s, opt.prefix);
  const Geometry geo(s);
  const int J = s.num_joints();

  tinyxml2::XMLDocument doc;
  doc.InsertEndChild(doc.NewComment(
      (" Generated by motron-sim from skeleton '" + s.name + "' (" + std::to_string(J) +
       " joints). Regenerate with: motron-sim humanoid SOURCE --out FILE.xml ")
          .c_str()));
  tinyxml2::XMLElement* root = doc.NewElement("mujoco");
  doc.InsertEndChild(root);
  set(root, "model", opt.model_name.empty() ? s.name : opt.model_name);
  tinyxml2::XMLElement* compiler = child(root, "compiler");
  set(compiler, "angle", "radian");
  set(compiler, "inertiafromgeom", "true");
  tinyxml2::XMLElement* worldbody = doc.NewElement("worldbody");
  if (opt.scene) add_scene(root, worldbody, opt.prefix);
  root->InsertEndChild(worldbody);

  std::vector<tinyxml2::XMLElement*> body(J, nullptr);
  const std::string density = num(opt.density);
  for (int j = 0; j < J; ++j) {
    const int p = s.parents[j];
    tinyxml2::XMLElement* b = child(p < 0 ? worldbody : body[p], "body");
    body[j] = b;
    set(b, "name", layout.names[j]);
    if (p < 0) {
      Vec3d pos;
      Quatd quat;
      rest_root_pose(s, &pos, &quat);
      set(b, "pos", vec(pos));
      set(b, "quat", quat_str(quat));
      tinyxml2::XMLElement* free = child(b, "freejoint");
      set(free, "name", layout.names[j]);
    } else {
      set(b, "pos", vec(s.offsets[j]));
      if (layout.has_joint[j]) {
        tinyxml2::XMLElement* ball = child(b, "joint");
        set(ball, "name", layout.names[j]);
        set(ball, "type", "ball");
      }
    }
    int geoms = 0;
    if (is_head(s.joints[j])) {
      Vec3d centre = Vec3d::Zero();
      const std::vector<int>& ch = geo.children[j];
      if (!ch.empty() && s.offsets[ch[0]].norm() >= kMinBone)
        centre = 0.5 * s.offsets[ch[0]];
      else if (s.offsets[j].norm() >= kMinBone)
        centre = kHeadCentreFromJoint * s.offsets[j].normalized();
      tinyxml2::XMLElement* g = child(b, "geom");
      set(g, "type", "sphere");
      set(g, "pos", vec(centre));
      set(g, "size", num(kHeadRadius));
      set(g, "density", density);
      set_collision_bits(g);
      set(g, "rgba", "0.85 0.65 0.5 1");
      ++geoms;
    }
    for (int c : geo.capsule_children(j)) {
      tinyxml2::XMLElement* g = child(b, "geom");
      set(g, "type", "capsule");
      set(g, "fromto", "0 0 0 " + vec(s.offsets[c]));
      set(g, "size", num(geo.bone_radius(c)));
      set(g, "density", density);
      set_collision_bits(g);
      set(g, "rgba", "0.3 0.5 0.8 1");
      ++geoms;
    }
    if (geoms == 0 && layout.has_joint[j]) {
      tinyxml2::XMLElement* g = child(b, "geom");
      set(g, "type", "sphere");
      set(g, "size", num(kMassSphereRadius));
      set(g, "density", density);
      set_collision_bits(g);
      set(g, "rgba", "0.3 0.5 0.8 1");
    }
    tinyxml2::XMLElement* site = child(b, "site");
    set(site, "name", layout.names[j]);
    set(site, "size", num(kSiteRadius));
    set(site, "group", "3");
    set(site, "rgba", "1 0.2 0.2 1");
  }

  tinyxml2::XMLPrinter printer;
  doc.Print(&printer);
  return printer.CStr();
}

void write_humanoid_mjcf(const Skeleton& s, const std::string& path, const HumanoidOptions& opt) {
  const std::string xml = humanoid_mjcf(s, opt);
  write_file_atomically(path, xml);
}

}  // namespace motron::sim
