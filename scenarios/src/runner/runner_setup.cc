// What a scenario run builds once (clip, scene, forecaster, occlusion models, safety layer, task
// controller) and the two helpers that touch the MuJoCo state outside the stages: the sensor
// placement check and the kinematic placement of the human.
#include <cmath>

#include <filesystem>
#include "motron/error.h"

#include "motron/clip_sequence.h"
#include "motron/model/checkpoint.h"
#include "motron/scenarios/runner/held_out.h"
#include "motron/scenarios/safety/iso_limits.h"
#include "motron/scenarios/scene/zone.h"
#include "motron/sim/mocap_import.h"
#include "runner_internal.h"

namespace motron::scenarios::runner {

uint64_t mix_seed(uint64_t seed, uint64_t salt) {
  uint64_t z = seed + 0x9E3779B97F4A7C15ull * (salt + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

namespace {

// The skeleton joint a handover reaches for: "right_hand" / "left_hand" by side and name, or
// an exact joint name.
int hand_joint(const Scenario& s, const Skeleton& skel) {
  const std::string& h = s.robot.hand_joint;
  if (h == "right_hand" || h == "left_hand") {
    const int side = h == "right_hand" ? -1 : 1;
    for (const char* base : {"Hand", "hand", "Wrist", "wrist"})
      for (int j = 0; j < skel.num_joints(); ++j)
        if (side_of(skel.joints[size_t(j)]) == side && strip_side(skel.joints[size_t(j)]) == base)
          return j;
  }
  const int j = skel.index_of(h);
  if (j < 0) throw file_error(s.path, 0, "robot.hand: the skeleton has no joint '" + h + "'");
  return j;
}

// The handover zone that the safety layer and the body-distance metric leave out is
// handover_zone(skeleton, hand, safety.zone) in motron/scenarios/scene/zone.h: by default only the
// hand (the wrist point and below), the collaborative zone in which ISO/TS 15066 lets contact be
// limited by power and force instead of separation. The task is to touch that hand, so
// separation cannot apply there; the rest of the arm stays under the separation rules.

std::unique_ptr<OcclusionModel> make_model(const OcclusionSpec& o, const Skeleton& skel,
                                           uint64_t seed) {
  if (o.type == "random_dropout") return make_random_dropout(o.dropout, seed);
  if (o.type == "limbs") return make_limb_occlusion(skel, o.limbs);
  if (o.type == "line_of_sight") return make_line_of_sight(o.line_of_sight);
  if (o.type == "rotation_noise") return make_rotation_noise(o.sigma, seed);
  return make_dropped_frames(o.rate, seed);
}

// The person's whole motion, before placement: the clip, or the sequence blended
// (motron/clip_sequence.h).
Clip human_motion(const Scenario& s) {
  if (s.human.sequence.empty()) {
    try {
      return sim::import_clip(s.human.clip);
    } catch (const Error& e) {
      throw file_error(s.path, 0, std::string("human.clip: ") + e.what());
    }
  }
  std::vector<ClipSegment> segments;
  for (size_t i = 0; i < s.human.sequence.size(); ++i) {
    const ClipSegmentSpec& g = s.human.sequence[i];
    try {
      segments.push_back({sim::import_clip(g.clip), g.from_s, g.to_s});
    } catch (const Error& e) {
      throw file_error(s.path, 0, "human.sequence." + std::to_string(i) + ".clip: " + e.what());
    }
  }
  try {
    return blend_sequence(segments, s.human.blend_s);
  } catch (const Error& e) {
    throw file_error(s.path, 0, std::string("human.sequence: ") + e.what());
  }
}

// A sequence is held out only if every clip in it is: one training clip makes it "training",
// else one unknown clip makes it "unknown".
ClipSplit human_split(const Scenario& s, const TrainConfig& train) {
  if (s.human.sequence.empty()) return clip_split(train, s.human.clip);
  ClipSplit out = ClipSplit::kValidation;
  for (const ClipSegmentSpec& g : s.human.sequence) {
    const ClipSplit c = clip_split(train, g.clip);
    if (c == ClipSplit::kTraining) return c;
    if (c == ClipSplit::kUnknown) out = c;
  }
  return out;
}

}  // namespace

Setup::Setup(const Scenario& scenario) : s(scenario) {
  clip = place_clip(s, human_motion(s));
  truth = std::make_unique<HumanTruth>(&clip, s.human.time_offset_s);
  scene = std::make_unique<Scene>(s, clip);
  fc = make_scenario_forecaster(s, clip, truth.get());
  for (size_t i = 0; i < s.occlusion.size(); ++i) {
    try {
      occlusion.add(make_model(s.occlusion[i], clip.skeleton, mix_seed(s.seed, 100 + i)));
    } catch (const Error& e) {
      throw file_error(s.path, 0, "occlusion." + std::to_string(i) + ": " + e.what());
    }
  }
  if (s.robot.task == Task::kHandover) {
    hand = hand_joint(s, clip.skeleton);
    exempt = handover_zone(clip.skeleton, hand, s.safety.zone);
  }
  intrusion_m = iso13855_intrusion_distance(s.safety.detection_capability_m);
  safety = std::make_unique<SafetyLayer>(s.safety, scene->model(), clip.skeleton,
                                         scene->robot().geoms, exempt, intrusion_m);
  task = make_task_controller(s, *scene);
  // The power-and-force-limiting speed near the zone: given, or ISO/TS 15066's transient limit
  // for the hand against the robot's effective mass.
  pfl_speed = s.safety.pfl_speed > 0 ? s.safety.pfl_speed
                                     : iso15066_transient_speed_limit(robot_effective_mass(
                                           scene->model(), scene->robot().root_body));
  // Held out or not: judged against the checkpoint named in the file, whichever forecaster runs,
  // so that every run of a study on one clip says the same.
  if (fc.checkpoint_train)
    clip_split = clip_split_name(human_split(s, *fc.checkpoint_train));
  else if (!s.forecaster.checkpoint.empty() && std::filesystem::exists(s.forecaster.checkpoint)) {
    // Only Motron runs need the file to be a checkpoint; the others just do without the check.
    try {
      clip_split = clip_split_name(human_split(s, load_checkpoint(s.forecaster.checkpoint).train));
    } catch (const Error&) {
      clip_split.clear();
    }
  }
  const double period = 1.0 / s.control_rate;
  latency_steps = int(std::ceil(s.safety.reaction_s / period - 1e-9));
  // Every checked instant must lie inside the forecast: its present is T_r old.
  if (s.safety.rule == SafetyRule::kForecast && fc.forecaster &&
      latency_steps * period + s.safety.horizon_s > fc.steps / fc.fps + 1e-9)
    throw file_error(
        s.path, 0,
        "safety.horizon_ms (" + format_value(s.safety.horizon_s * 1000) +
            ") plus the observation latency (" + format_value(latency_steps * period * 1000) +
            " ms) reaches past the forecast (" + format_value(fc.steps / fc.fps * 1000) +
            " ms): shorten the one or "
            "lengthen forecaster.horizon_ms");
}

// The sensor must not sit inside a body: checked with the robot at its start pose and the
// human at its first pose.
void check_sensors(const Setup& st, mjData* d) {
  for (size_t i = 0; i < st.s.occlusion.size(); ++i) {
    const OcclusionSpec& o = st.s.occlusion[i];
    if (o.type != "line_of_sight") continue;
    const mjModel* m = st.scene->model();
    SensorPose pose;
    try {
      pose = sensor_pose(o.line_of_sight, m, d);
    } catch (const Error& e) {
      throw file_error(st.s.path, 0, "occlusion." + std::to_string(i) + ": " + e.what());
    }
    const Vec3d pos = pose.position;
    const int mount = pose.mount_body;
    try {
      check_sensor_clear(m, d, pos, mount);
    } catch (const Error& e) {
      throw file_error(st.s.path, 0, "occlusion." + std::to_string(i) + ".position: " + e.what());
    }
  }
}

void place_human(const Setup& st, double t, mjData* d, std::vector<Quatd>* local, Vec3d* root) {
  st.truth->pose(t, local->data(), root);
  const sim::HumanoidReplay& h = st.scene->human();
  const Skeleton& sk = st.clip.skeleton;
  for (int j = 0; j < sk.num_joints(); ++j) {
    const int a = h.qpos_address(j);
    if (a < 0) continue;
    if (j == 0) {
      for (int c = 0; c < 3; ++c) d->qpos[a + c] = (*root)[c];
      for (int c = 0; c < 4; ++c) d->qpos[a + 3 + c] = (*local)[0][c];
    } else {
      for (int c = 0; c < 4; ++c) d->qpos[a + c] = (*local)[size_t(j)][c];
    }
  }
  // Kinematic: no velocity of its own enters the dynamics.
  const mjModel* m = st.scene->model();
  for (int j = 0; j < m->njnt; ++j)
    if (st.scene->is_human_body(m->jnt_bodyid[j])) {
      const int nd = m->jnt_type[j] == mjJNT_FREE ? 6 : m->jnt_type[j] == mjJNT_BALL ? 3 : 1;
      for (int k = 0; k < nd; ++k) d->qvel[m->jnt_dofadr[j] + k] = 0;
    }
}

}  // namespace motron::scenarios::runner
