// Line of sight from a fixed or mounted sensor through MuJoCo's ray caster (see occlusion.h).
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "motron/error.h"
#include "motron/scenarios/occlusion/occlusion.h"

namespace motron::scenarios {
namespace {

// A hit closer than this to the joint does not hide it: the joint sits on or in its own limb's
// surface, and a wall it touches should not read as in front of it.
constexpr double kSurfaceMargin = 0.02;
// After a hit that does not count, the ray restarts this far past it, so that it does not find
// the same surface again at distance ~0.
constexpr double kStepPast = 1e-4;
// Each skipped geom costs two casts (entry, then exit from inside); a ray through the whole
// body crosses a dozen or so capsules. Beyond this the joint counts as unseen.
constexpr int kMaxCasts = 64;

Vec3d body_pos(const mjData* d, int b) {
  return Vec3d(d->xpos[3 * b], d->xpos[3 * b + 1], d->xpos[3 * b + 2]);
}

Mat3d body_mat(const mjData* d, int b) {
  Mat3d R;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R(r, c) = d->xmat[9 * b + 3 * r + c];  // row-major
  return R;
}

// mj_ray skips the same geoms (see ray_eliminate in MuJoCo's engine_ray.c).
bool geom_visible(const mjModel* m, int g) {
  const int mat = m->geom_matid[g];
  return mat < 0 ? m->geom_rgba[4 * g + 3] != 0 : m->mat_rgba[4 * mat + 3] != 0;
}

// Whether p lies inside geom g inflated by `margin`; false for meshes and height fields.
bool point_in_geom(const mjModel* m, const mjData* d, int g, const Vec3d& p, double margin) {
  Vec3d rel = p - Vec3d(d->geom_xpos[3 * g], d->geom_xpos[3 * g + 1], d->geom_xpos[3 * g + 2]);
  Vec3d l;  // geom frame: geom_xmat' * rel
  for (int i = 0; i < 3; ++i)
    l[i] = d->geom_xmat[9 * g + i] * rel[0] + d->geom_xmat[9 * g + 3 + i] * rel[1] +
           d->geom_xmat[9 * g + 6 + i] * rel[2];
  const mjtNum* s = m->geom_size + 3 * g;
  switch (m->geom_type[g]) {
    case mjGEOM_PLANE:  // the half-space behind it, within the rectangle rays can hit
      return l.z() < margin && (s[0] <= 0 || std::abs(l.x()) <= s[0]) &&
             (s[1] <= 0 || std::abs(l.y()) <= s[1]);
    case mjGEOM_SPHERE:
      return l.norm() < s[0] + margin;
    case mjGEOM_CAPSULE: {
      const double z = std::max(-s[1], std::min(s[1], l.z()));
      return (l - Vec3d(0, 0, z)).norm() < s[0] + margin;
    }
    case mjGEOM_CYLINDER:
      return std::abs(l.z()) < s[1] + margin && l.head<2>().norm() < s[0] + margin;
    case mjGEOM_ELLIPSOID:
      return (l.array() / (Eigen::Array3d(s[0], s[1], s[2]) + margin)).matrix().squaredNorm() < 1;
    case mjGEOM_BOX:
      return std::abs(l.x()) < s[0] + margin && std::abs(l.y()) < s[1] + margin &&
             std::abs(l.z()) < s[2] + margin;
    default:
      return false;
  }
}

std::string geom_label(const mjModel* m, int g) {
  const char* n = mj_id2name(m, mjOBJ_GEOM, g);
  if (n && *n) return n;
  const char* b = mj_id2name(m, mjOBJ_BODY, m->geom_bodyid[g]);
  return "#" + std::to_string(g) + " of body '" + (b ? b : "") + "'";
}

class LineOfSight : public OcclusionModel {
 public:
  explicit LineOfSight(const LineOfSightParams& p) : p_(p) {
    cos_half_fov_ = p.fov_deg >= 360 ? -2.0 : std::cos(0.5 * p.fov_deg * M_PI / 180.0);
  }

  std::string name() const override { return "line_of_sight"; }

  void apply(const SensorContext& ctx, Observation* obs) override {
    if (!ctx.model || !ctx.data || !ctx.joint_world || !ctx.joint_body)
      throw Error("line_of_sight: the sensor context needs the MuJoCo scene and joint positions");
    const mjModel* m = ctx.model;
    const mjData* d = ctx.data;
    if (ctx.human_root_body <= 0 || ctx.human_root_body >= m->nbody)
      throw Error("line_of_sight: human root body id " + std::to_string(ctx.human_root_body) +
                  " is not a body of the scene");
    mark_human(m, ctx.human_root_body);
    const SensorPose pose = sensor_pose(p_, m, d);

    const int n = std::min(obs->joints(), static_cast<int>(ctx.joint_world->size()));
    for (int j = 0; j < n; ++j) {
      if (!obs->visible[j]) continue;
      const int body = j < static_cast<int>(ctx.joint_body->size()) ? (*ctx.joint_body)[j] : -1;
      if (!sees(m, d, pose, (*ctx.joint_world)[j], body)) obs->visible[j] = 0;
    }
  }

 private:
  void mark_human(const mjModel* m, int root) {
    human_.assign(m->nbody, 0);
    for (int b = 1; b < m->nbody; ++b)  // parents precede children in MuJoCo's body order
      human_[b] = b == root || human_[m->body_parentid[b]];
  }

  bool sees(const mjModel* m, const mjData* d, const SensorPose& pose, const Vec3d& joint,
            int joint_body) const {
    const Vec3d to = joint - pose.position;
    const double dist = to.norm();
    if (dist > p_.range_m) return false;
    if (dist < 1e-9) return true;  // at the sensor itself: nothing can be in between
    const Vec3d dir = to / dist;
    if (dir.dot(pose.axis) < cos_half_fov_) return false;

    // Human geoms that never hide this joint: its own body's and its parent's, whose capsules
    // meet at the joint.
    const int own = joint_body >= 0 && human_[joint_body] ? joint_body : -1;
    const int parent = own >= 0 && human_[m->body_parentid[own]] ? m->body_parentid[own] : -1;

    Vec3d start = pose.position;
    double travelled = 0;
    const mjtNum vec[3] = {dir.x(), dir.y(), dir.z()};
    for (int cast = 0; cast < kMaxCasts; ++cast) {
      const mjtNum pnt[3] = {start.x(), start.y(), start.z()};
      int geom = -1;
      const double hit = mj_ray(m, d, pnt, vec, nullptr, 1, pose.mount_body, &geom);
      if (hit < 0 || geom < 0) return true;
      if (travelled + hit >= dist - kSurfaceMargin) return true;
      if (!human_[m->geom_bodyid[geom]]) return false;  // robot, obstacle, floor
      if (p_.self_occlusion && !excused(m, d, geom, own, parent, joint)) return false;
      travelled += hit + kStepPast;
      start = pose.position + travelled * dir;
    }
    return false;
  }

  // A human geom that does not hide the joint even with self-occlusion on.
  static bool excused(const mjModel* m, const mjData* d, int geom, int own, int parent,
                      const Vec3d& joint) {
    const int b = m->geom_bodyid[geom];
    return b == own || b == parent || point_in_geom(m, d, geom, joint, kSurfaceMargin);
  }

  LineOfSightParams p_;
  double cos_half_fov_;
  std::vector<char> human_;  // per MuJoCo body: within the human's subtree
};

}  // namespace

SensorPose sensor_pose(const LineOfSightParams& p, const mjModel* m, const mjData* d) {
  SensorPose pose;
  if (p.mount_body.empty()) {
    pose.position = p.position;
    const Vec3d axis = p.look_at - p.position;
    if (axis.norm() < 1e-9)
      throw Error("line_of_sight: look_at equals the sensor position; the sensor faces nowhere");
    pose.axis = axis.normalized();
    return pose;
  }
  pose.mount_body = mj_name2id(m, mjOBJ_BODY, p.mount_body.c_str());
  if (pose.mount_body < 0)
    throw Error("line_of_sight: mount body '" + p.mount_body + "' is not in the scene");
  const Mat3d R = body_mat(d, pose.mount_body);
  pose.position = body_pos(d, pose.mount_body) + R * p.position;
  const Vec3d axis = R * p.forward_local;
  if (axis.norm() < 1e-9) throw Error("line_of_sight: forward_local must not be zero");
  pose.axis = axis.normalized();
  return pose;
}

void check_sensor_clear(const mjModel* m, const mjData* d, const Vec3d& sensor_pos,
                        int mount_body) {
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->geom_bodyid[g] == mount_body || !geom_visible(m, g)) continue;
    if (!point_in_geom(m, d, g, sensor_pos, 0.0)) continue;
    char where[96];
    std::snprintf(where, sizeof where, "(%.3f, %.3f, %.3f)", sensor_pos.x(), sensor_pos.y(),
                  sensor_pos.z());
    throw Error(std::string("sensor at ") + where + " is inside geom '" + geom_label(m, g) + "'");
  }
}

std::unique_ptr<OcclusionModel> make_line_of_sight(const LineOfSightParams& p) {
  if (!(p.fov_deg > 0)) throw Error("line_of_sight: fov_deg must be positive");
  if (!(p.range_m > 0)) throw Error("line_of_sight: range_m must be positive");
  if (!p.position.allFinite() || !p.look_at.allFinite() || !p.forward_local.allFinite())
    throw Error("line_of_sight: sensor position, look_at and forward_local must be finite");
  return std::make_unique<LineOfSight>(p);
}

}  // namespace motron::scenarios
