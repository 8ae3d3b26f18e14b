#include "motron/scenarios/scene/scene.h"

#include <tinyxml2.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "motron/clip_ops.h"
#include "motron/error.h"
#include "motron/io/file_bytes.h"
#include "motron/io/number_text.h"
#include "motron/scenarios/scene/mjcf_text.h"
#include "motron/sim/mjcf_humanoid.h"

namespace motron::scenarios {

namespace {

tinyxml2::XMLElement* child_or_new(tinyxml2::XMLElement* parent, const char* tag) {
  if (tinyxml2::XMLElement* e = parent->FirstChildElement(tag)) return e;
  tinyxml2::XMLElement* e = parent->GetDocument()->NewElement(tag);
  parent->InsertEndChild(e);
  return e;
}

// MuJoCo (2.2.2, mj_collideGeoms) lists a pair closer than max(margin) and makes it active only
// when dist < max(margin) - max(gap). A gap this much larger than the margin keeps every
// human–robot contact inactive whatever its depth (no geom of a scene is remotely this thick),
// so a penetration never pushes the robot, and the pair still sits in mjData.contact with its
// signed distance.
constexpr double kInactiveDepth = 1000;  // metres

// Human geoms: kinematic, detected against the robot only, never pushing (see scene.h).
void make_human_geoms_kinematic(tinyxml2::XMLElement* e) {
  for (tinyxml2::XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
    if (std::string(c->Name()) == "geom") {
      c->SetAttribute("contype", "2");
      c->SetAttribute("conaffinity", "0");
      c->SetAttribute("margin", mjcf_number(kProximityMargin).c_str());
      c->SetAttribute("gap", mjcf_number(kProximityMargin + kInactiveDepth).c_str());
    }
    make_human_geoms_kinematic(c);
  }
}

// True when `body` is `root` or below it in the kinematic tree (body 0, the world, is below
// nothing).
bool in_subtree(const mjModel* m, int body, int root) {
  for (int b = body; b > 0; b = m->body_parentid[b])
    if (b == root) return true;
  return false;
}

// ---- composing the MJCF text ----

// The humanoid's document into `doc`: generated from the clip's skeleton ("auto") or the
// scenario's own file. Returns the prefix of its names.
std::string load_human(const Scenario& s, const Clip& clip, tinyxml2::XMLDocument* doc) {
  if (s.human.humanoid == "auto") {
    sim::HumanoidOptions ho;
    ho.prefix = "human/";
    ho.model_name = "scenario " + s.name;
    ho.scene = true;
    const std::string xml = sim::humanoid_mjcf(clip.skeleton, ho);
    doc->Parse(xml.c_str());
    return ho.prefix;
  }
  const std::string xml = read_file_bytes(s.human.humanoid);
  if (doc->Parse(xml.c_str()) != tinyxml2::XML_SUCCESS)
    throw file_error(s.human.humanoid, doc->ErrorLineNum(),
                     std::string("human.humanoid: ") + doc->ErrorStr());
  return "";
}

// The scene-wide settings on the humanoid's document, its geoms made kinematic; returns its
// <worldbody>.
tinyxml2::XMLElement* prepare_scene(const Scenario& s, tinyxml2::XMLDocument* doc) {
  tinyxml2::XMLElement* root = doc->FirstChildElement("mujoco");
  if (!root) throw file_error(s.path, 0, "human.humanoid: not an MJCF document");
  tinyxml2::XMLElement* option = child_or_new(root, "option");
  option->SetAttribute("timestep", mjcf_number(s.timestep).c_str());
  // Every human–robot geom pair within the proximity margin is a (mostly inactive) contact.
  tinyxml2::XMLElement* size = child_or_new(root, "size");
  size->SetAttribute("nconmax", "800");
  size->SetAttribute("njmax", "600");
  tinyxml2::XMLElement* worldbody = child_or_new(root, "worldbody");
  for (tinyxml2::XMLElement* b = worldbody->FirstChildElement("body"); b;
       b = b->NextSiblingElement("body"))
    make_human_geoms_kinematic(b);
  return worldbody;
}

// Copies the robot model's sections into `doc` (scene.h), its first body placed at the
// scenario's base pose for the arm's tasks. Returns that body's name, the robot's base.
std::string merge_robot(const Scenario& s, tinyxml2::XMLDocument* doc) {
  tinyxml2::XMLDocument rdoc;
  const std::string rtext = read_file_bytes(s.robot.model);
  if (rdoc.Parse(rtext.c_str()) != tinyxml2::XML_SUCCESS)
    throw file_error(s.robot.model, rdoc.ErrorLineNum(),
                     std::string("robot.model: ") + rdoc.ErrorStr());
  tinyxml2::XMLElement* rroot = rdoc.FirstChildElement("mujoco");
  if (!rroot) throw file_error(s.robot.model, 0, "robot.model: not an MJCF document");
  tinyxml2::XMLElement* root = doc->FirstChildElement("mujoco");
  std::string robot_base;
  for (const char* section : {"default", "asset", "custom", "worldbody", "contact", "actuator"}) {
    tinyxml2::XMLElement* src = rroot->FirstChildElement(section);
    if (!src) continue;
    tinyxml2::XMLElement* dst = child_or_new(root, section);
    for (tinyxml2::XMLElement* c = src->FirstChildElement(); c; c = c->NextSiblingElement()) {
      tinyxml2::XMLNode* copy = c->DeepClone(doc);
      dst->InsertEndChild(copy);
      if (std::string(section) == "worldbody" && std::string(c->Name()) == "body" &&
          robot_base.empty()) {
        tinyxml2::XMLElement* body = copy->ToElement();
        robot_base = body->Attribute("name") ? body->Attribute("name") : "";
        if (arm_task(s.robot.task)) {
          body->SetAttribute("pos", mjcf_vec(s.robot.base_position).c_str());
          body->SetAttribute("quat", mjcf_yaw_quat(s.robot.base_yaw).c_str());
        }
      }
    }
  }
  if (robot_base.empty())
    throw file_error(s.robot.model, 0, "robot.model has no named body in <worldbody>");
  return robot_base;
}

// ---- binding the robot's parts in the compiled model ----

// The robot's hinge and slide joints, each with the actuator that drives it.
void bind_joints(const mjModel* m, const Scenario& s, RobotBinding* r) {
  for (int j = 0; j < m->njnt; ++j) {
    if (!in_subtree(m, m->jnt_bodyid[j], r->root_body)) continue;
    const int type = m->jnt_type[j];
    if (type != mjJNT_HINGE && type != mjJNT_SLIDE)
      throw file_error(s.robot.model, 0, "robot.model: only hinge and slide joints are supported");
    r->joints.push_back(j);
    r->qpos.push_back(m->jnt_qposadr[j]);
    r->dof.push_back(m->jnt_dofadr[j]);
    const bool limited = m->jnt_limited[j];
    r->range_lo.push_back(limited ? m->jnt_range[2 * j] : -std::numeric_limits<double>::infinity());
    r->range_hi.push_back(limited ? m->jnt_range[2 * j + 1]
                                  : std::numeric_limits<double>::infinity());
    int act = -1;
    for (int a = 0; a < m->nu; ++a)
      if (m->actuator_trntype[a] == mjTRN_JOINT && m->actuator_trnid[2 * a] == j) act = a;
    if (act < 0)
      throw file_error(s.path, 0,
                       std::string("robot.model: joint '") + mj_id2name(m, mjOBJ_JOINT, j) +
                           "' has no actuator (" + s.robot.model + ")");
    r->actuators.push_back(act);
  }
  if (r->joints.empty())
    throw file_error(s.path, 0,
                     "robot.model: the robot has no actuated joints (" + s.robot.model + ")");
}

// The per-joint limits of the robot's <custom> numerics NAME/velocity_limit (optional) and
// NAME/deceleration_limit (required), NAME the base body's name up to its first '/'.
void read_limits(const mjModel* m, const Scenario& s, const std::string& robot_base,
                 RobotBinding* r) {
  r->velocity_limit.assign(r->joints.size(), std::numeric_limits<double>::infinity());
  const std::string vl_name = robot_base.substr(0, robot_base.find('/')) + "/velocity_limit";
  const int vl = mj_name2id(m, mjOBJ_NUMERIC, vl_name.c_str());
  if (vl >= 0 && m->numeric_size[vl] == int(r->joints.size()))
    for (size_t i = 0; i < r->joints.size(); ++i)
      r->velocity_limit[i] = m->numeric_data[m->numeric_adr[vl] + int(i)];
  // The braking model is what both safety rules charge: a robot without one cannot be judged.
  const std::string dl_name = robot_base.substr(0, robot_base.find('/')) + "/deceleration_limit";
  const int dl = mj_name2id(m, mjOBJ_NUMERIC, dl_name.c_str());
  if (dl < 0 || m->numeric_size[dl] != int(r->joints.size()))
    throw file_error(s.path, 0,
                     "robot.model: needs <numeric name=\"" + dl_name +
                         "\"> with one positive "
                         "deceleration per joint (the braking model, docs/scenarios.md) (" +
                         s.robot.model + ")");
  for (size_t i = 0; i < r->joints.size(); ++i) {
    r->deceleration_limit.push_back(m->numeric_data[m->numeric_adr[dl] + int(i)]);
    if (!(r->deceleration_limit.back() > 0))
      throw file_error(s.path, 0,
                       "robot.model: " + dl_name + " must be positive (" + s.robot.model + ")");
  }
}

// The robot's collision geoms, and what its task needs: the arm's tool site, or the crossing's
// planar base.
void bind_task_parts(const mjModel* m, const Scenario& s, RobotBinding* r) {
  for (int g = 0; g < m->ngeom; ++g)
    if (in_subtree(m, m->geom_bodyid[g], r->root_body) &&
        (m->geom_contype[g] || m->geom_conaffinity[g]))
      r->geoms.push_back(g);
  if (arm_task(s.robot.task)) {
    for (int i = 0; i < m->nsite; ++i) {
      const std::string n = mj_id2name(m, mjOBJ_SITE, i) ? mj_id2name(m, mjOBJ_SITE, i) : "";
      if (in_subtree(m, m->site_bodyid[i], r->root_body) && n.size() >= 4 &&
          n.substr(n.size() - 4) == "tool")
        r->tool_site = i;
    }
    if (r->tool_site < 0)
      throw file_error(
          s.path, 0,
          "robot.model: the arm's tasks (handover, workcell) need a site named '<robot>/tool' (" +
              s.robot.model + ")");
    return;
  }
  bool planar = r->joints.size() == 3;
  if (planar)
    for (size_t i = 0; i < 3; ++i)
      planar = planar && m->jnt_type[r->joints[i]] == (i < 2 ? mjJNT_SLIDE : mjJNT_HINGE) &&
               m->actuator_gaintype[r->actuators[i]] == mjGAIN_FIXED;
  if (!planar)
    throw file_error(s.path, 0,
                     "robot.model: the crossing task needs a planar base (slide x, slide y, "
                     "hinge yaw, each with a velocity actuator) (" +
                         s.robot.model + ")");
}

}  // namespace

Clip place_clip(const Scenario& s, const Clip& clip) {
  if (clip.num_frames() < 2) throw file_error(s.path, 0, "human.clip has fewer than 2 frames");
  // Rotate about the first frame's root, then move that root to human.position (x, y) and
  // raise by human.position.z.
  const Vec3d first = clip.root_translation[0];
  Clip out = rotate_about_vertical(clip, s.human.yaw, Vec3d(first.x(), first.y(), 0));
  const Vec3d shift(s.human.position.x() - first.x(), s.human.position.y() - first.y(),
                    s.human.position.z());
  for (Vec3d& p : out.root_translation) p += shift;
  if (s.human.cross_time_s >= 0) {
    // Crossing by design: the root passes cross_point at scenario time cross_time_s.
    const double frame = (s.human.cross_time_s + s.human.time_offset_s) * out.fps;
    if (frame < 0 || frame > out.num_frames() - 1)
      throw file_error(s.path, 0,
                       "human.cross_time_ms: the clip plays from " +
                           format_g(-s.human.time_offset_s, 9) + " to " +
                           format_g(out.duration() - s.human.time_offset_s, 9) +
                           " s of the scenario; the crossing must fall inside");
    std::vector<Quatd> local(size_t(out.num_joints()));
    Vec3d at;
    sample_pose(out, frame, local.data(), &at);
    const Vec3d move(s.human.cross_point.x() - at.x(), s.human.cross_point.y() - at.y(), 0);
    for (Vec3d& p : out.root_translation) p += move;
  }
  return out;
}

Scene::Scene(const Scenario& s, const Clip& clip) {
  sim::install_mujoco_error_handler();
  // The MJCF text: the humanoid's document, the robot merged in, the obstacles (static bodies
  // that block the robot and the line of sight, not the human).
  tinyxml2::XMLDocument doc;
  prefix_ = load_human(s, clip, &doc);
  tinyxml2::XMLElement* worldbody = prepare_scene(s, &doc);
  const std::string robot_base = merge_robot(s, &doc);
  append_obstacles(&doc, worldbody, s.obstacles);
  tinyxml2::XMLPrinter printer;
  doc.Print(&printer);
  xml_ = printer.CStr();

  try {
    model_ = sim::load_model_string(xml_, "scenario " + s.path);
  } catch (const Error& e) {
    throw file_error(s.path, 0, std::string("the composed scene does not compile: ") + e.what());
  }
  const mjModel* m = model_.get();
  try {
    replay_ = std::make_unique<sim::HumanoidReplay>(m, clip.skeleton, prefix_);
  } catch (const Error& e) {
    throw file_error(s.path, 0, std::string("human.humanoid does not fit the clip: ") + e.what());
  }
  human_root_ = replay_->body_id(0);
  joint_body_.resize(size_t(clip.num_joints()));
  for (int j = 0; j < clip.num_joints(); ++j) joint_body_[size_t(j)] = replay_->body_id(j);

  robot_.root_body = mj_name2id(m, mjOBJ_BODY, robot_base.c_str());
  bind_joints(m, s, &robot_);
  read_limits(m, s, robot_base, &robot_);
  bind_task_parts(m, s, &robot_);
}

bool Scene::is_human_body(int body) const {
  return in_subtree(model_.get(), body, human_root_);
}

bool Scene::is_robot_body(int body) const {
  return in_subtree(model_.get(), body, robot_.root_body);
}

}  // namespace motron::scenarios
