// What the renderer draws on top of the replayed scene at one instant: a plain input struct, so
// that the renderer does not depend on the forecaster's types. Per chosen horizon, one pose and
// one probability per mixture mode, optionally sampled poses, and the occluded joints.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "motron/quat.h"

namespace motron::render {

// A full-body pose on the humanoid's skeleton: joint 0's rotation is the root's world
// orientation, the others are local rotations in the skeleton's joint frames (as in Clip).
// When the forecaster has no root motion, the caller copies the current root transform in.
struct Pose {
  Vec3d root_translation = Vec3d::Zero();
  std::vector<Quatd> local;  // one per skeleton joint
};

struct ModeGhost {
  Pose pose;
  double probability = 0;  // mixture weight pi_k; 0 adds nothing to the scene
};

struct SampledPose {
  Pose pose;
  int mode = -1;  // the mode it was drawn from (sets the colour); -1: grey
};

struct HorizonGhosts {
  double horizon_s = 0;              // how far ahead of `time_s` these poses are
  std::vector<ModeGhost> modes;      // index = mode k (sets the colour)
  std::vector<SampledPose> samples;  // optional cloud of sampled poses, drawn as small dots
};

// A sphere drawn into the frame, e.g. a contact point or a sensor (world position, metres).
struct Marker {
  Vec3d position = Vec3d::Zero();
  double radius = 0.05;
  std::array<float, 4> rgba = {1, 0, 0, 1};  // alpha < 1 draws it transparent
};

// A thin rod from `from` to `to`, e.g. a sensor's ray to a joint (world positions, metres).
struct Segment {
  Vec3d from = Vec3d::Zero(), to = Vec3d::Zero();
  double radius = 0.006;
  std::array<float, 4> rgba = {1, 1, 1, 1};
};

struct ForecastFrame {
  double time_s = 0;  // shown in the overlay
  int frame = 0;
  std::string label;  // e.g. "Motron h36m_gen" or "baseline: constant velocity"
  std::vector<HorizonGhosts> horizons;
  std::vector<int> occluded_joints;  // skeleton joints marked with a red sphere
  // Decorations the caller computes (the scenario renderer: contacts, sensor rays); drawn
  // unlit-ish (some emission) so that their colour reads the same in light and shadow.
  std::vector<Marker> markers;
  std::vector<Segment> segments;
};

// How a mode's probability becomes its visible opacity (the fraction of the ghost's colour that
// covers the background). Always 0 for probability <= 0 and at most `cap`, which stays below
// the opaque threshold so that ghosts never look like the real human.
enum class OpacityMapping {
  // opacity = cap * p / max_k p_k: proportional to the probability, the likeliest mode at `cap`.
  kRelativeToMax,
  // opacity = cap * sqrt(p / max_k p_k): still ordered by probability, but a mode at a quarter
  // of the likeliest one's weight shows at half its opacity instead of a quarter, so the second
  // and third modes stay visible behind the first (the scenario videos use it).
  kSqrtRelativeToMax,
  // opacity = cap * p: proportional to the probability on an absolute scale.
  kAbsolute,
  // The paper's figures (spec 5.6): p rescaled min -> 0, max -> 1, floored at 0.15, times cap.
  kSpecFigure,
};

// Visible opacity of a mode of probability `p` among modes whose probabilities span
// [p_min, p_max] (both over the same horizon).
double visible_opacity(double p, double p_min, double p_max, OpacityMapping mapping, double cap);

// MuJoCo 2.2.2 draws every transparent geom twice (front-to-back, then back-to-front), so a geom
// of alpha a shows with opacity 1 - (1 - a)^2. This returns the alpha that shows `opacity`:
// a = 1 - sqrt(1 - opacity). Alpha >= 0.995 would be drawn opaque; callers keep opacity <= 0.95.
double geom_alpha_for_opacity(double opacity);

// Colour of mode k (a fixed palette of clearly distinct hues, cycled).
std::array<float, 3> mode_colour(int k);

}  // namespace motron::render
