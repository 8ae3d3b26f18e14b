// Operations on whole clips: cutting, resampling, time scaling and the training augmentations
// (rotation about the vertical axis, left/right mirroring; spec 6.5 and 13.9). Every function
// returns a new validated clip with per-joint sign continuity; the input is not changed.
#pragma once

#include <vector>

#include "motron/clip.h"
#include "motron/quat.h"

namespace motron {

// Frames [begin, end). Throws motron::Error if the range is empty or outside the clip.
Clip subclip(const Clip& clip, int begin, int end);

// Resamples to `target_fps`. If clip.fps / target_fps is an integer k, this is exact decimation:
// frames phase, phase + k, ... (0 <= phase < k; H3.6M 50 -> 25 Hz has phases 0 and 1). Otherwise
// poses are interpolated (slerp of every local rotation, linear root translation) at times
// phase / clip.fps + i / target_fps that lie inside the clip (e.g. Bandai 30 -> 25 Hz).
Clip resample(const Clip& clip, double target_fps, int phase = 0);

// The decimation factor k when source_fps / target_fps is an integer (within 1e-9 k), else 0:
// the test resample() uses, shared so that callers that enumerate phases agree with it.
int integer_frame_ratio(double source_fps, double target_fps);

// The motion played `speed` times faster (speed > 0), at the same frame rate: the pose at output
// frame i is the input pose at time i * speed / fps (interpolated as in resample).
Clip time_scale(const Clip& clip, double speed);

// Interpolated pose at a fractional frame index in [0, frames - 1]: local rotations
// (joints entries) and root translation.
void sample_pose(const Clip& clip, double frame, Quatd* rotations, Vec3d* root_translation);

// Rotates the whole motion by `angle` (radians) about the world vertical axis (+z) through
// `pivot`: q_root <- r (x) q_root, p <- pivot + R(r)(p - pivot). Other joints are unchanged.
Clip rotate_about_vertical(const Clip& clip, double angle, const Vec3d& pivot = Vec3d::Zero());

// ---- Mirroring in world space -------------------------------------------------------------
// A pose is mirrored by reflecting every world position and orientation across a vertical
// plane (M = I - 2 n n^T) and swapping each joint with its skeleton.mirror partner. A reflected
// orientation is improper, so each joint j needs a constant local reflection S_j (a signed
// permutation matrix with det -1) relating its frame to its partner's:
//   W'_{mirror(j)} = M W_j S_j,  P'_{mirror(j)} = c + M (P_j - c),
// and the new local rotations follow from the parents' new world rotations. H3.6M's joint frames
// are all parallel, S_j = diag(-1, 1, 1), which reproduces the spec's (w, x, -y, -z) rule; Bandai's
// left and right chains have different local axes (bones along +x on one side, -x on the other),
// so S_j differs per joint there.
struct MirrorFrames {
  std::vector<Mat3d> reflection;  // S_j per joint; S_{mirror(j)} = S_j^T
  bool from_rest_pose = false;    // true: one reflection for all joints, no data used
};

struct MirrorPlane {
  Vec3d normal = Vec3d::UnitX();  // horizontal unit normal
  Vec3d point = Vec3d::Zero();    // a point on the plane
};

// Estimates S_j for a skeleton. The root's S reflects the root axis along which its mirrored
// children are separated. If the skeleton's zero pose is mirror-symmetric under that reflection
// (every offset is, in direction, the reflection of its partner's; true for H3.6M), every joint
// gets the root's S: exact, the clip's motion is not used. Otherwise (Bandai) each joint's S is
// the signed permutation that maps its partner's child offsets onto its own and best fits
// S_j ~ L_j^T S_parent L_{mirror(j)} summed over the clip's frames (L = local rotation matrix),
// i.e. a mirror-symmetric pose on average; rounding absorbs asymmetries below 45 degrees per
// joint. For such skeletons estimate once from a neutral clip (a walk) and reuse the frames.
// Throws motron::Error if the mirror map does not respect the tree (parent of a mirror must be
// the mirror of the parent).
MirrorFrames estimate_mirror_frames(const Clip& clip);

// The body's sagittal plane at frame 0: vertical, through the root, normal along the root's
// left-right axis projected to the horizontal.
MirrorPlane sagittal_plane(const Clip& clip, const MirrorFrames& frames);

// Mirrors with given frames and plane (use the same ones to undo a mirror exactly).
Clip mirror_clip(const Clip& clip, const MirrorFrames& frames, const MirrorPlane& plane);
// Mirrors with frames estimated from this clip and its frame-0 sagittal plane.
Clip mirror_clip(const Clip& clip);

// World joint positions and rotation matrices of one frame (helper for the above and tests).
void clip_frame_world(const Clip& clip, int frame, std::vector<Vec3d>* positions,
                      std::vector<Mat3d>* rotations);

}  // namespace motron
