#include "motron/clip_ops.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include <Eigen/Eigenvalues>

#include "motron/error.h"
#include "motron/kinematics.h"

namespace motron {

namespace {

std::string who(const Clip& c) {
  return c.source.empty() ? std::string("clip") : c.source;
}

// A clip with the same skeleton, rate and source and no frames.
Clip empty_like(const Clip& c) {
  Clip out;
  out.skeleton = c.skeleton;
  out.fps = c.fps;
  out.source = c.source;
  return out;
}

Clip finish(Clip c) {
  c.enforce_sign_continuity();
  c.validate();
  return c;
}

// All 3x3 signed permutation matrices with determinant -1 (24 of them).
const std::vector<Mat3d>& improper_signed_permutations() {
  static const std::vector<Mat3d> all = [] {
    std::vector<Mat3d> out;
    std::array<int, 3> perm = {0, 1, 2};
    do {
      for (int signs = 0; signs < 8; ++signs) {
        Mat3d P = Mat3d::Zero();
        for (int i = 0; i < 3; ++i) P(i, perm[i]) = (signs >> i) & 1 ? -1.0 : 1.0;
        if (P.determinant() < 0) out.push_back(P);
      }
    } while (std::next_permutation(perm.begin(), perm.end()));
    return out;
  }();
  return all;
}

}  // namespace

Clip subclip(const Clip& clip, int begin, int end) {
  if (begin < 0 || end > clip.num_frames() || begin >= end)
    throw Error(who(clip) + ": subclip [" + std::to_string(begin) + ", " + std::to_string(end) +
                ") is empty or outside the clip's " + std::to_string(clip.num_frames()) +
                " frames");
  Clip out = empty_like(clip);
  const int J = clip.num_joints();
  out.root_translation.assign(clip.root_translation.begin() + begin,
                              clip.root_translation.begin() + end);
  out.rotations.assign(clip.rotations.begin() + size_t(begin) * J,
                       clip.rotations.begin() + size_t(end) * J);
  return finish(std::move(out));
}

void sample_pose(const Clip& clip, double frame, Quatd* rotations, Vec3d* root_translation) {
  const int n = clip.num_frames(), J = clip.num_joints();
  if (n == 0) throw Error(who(clip) + ": cannot sample a clip without frames");
  frame = std::clamp(frame, 0.0, double(n - 1));
  const int i = std::min(static_cast<int>(std::floor(frame)), n - 1);
  const double a = frame - i;
  const int k = std::min(i + 1, n - 1);
  if (a < 1e-12 || k == i) {
    for (int j = 0; j < J; ++j) rotations[j] = clip.rotation(i, j);
    *root_translation = clip.root_translation[i];
    return;
  }
  for (int j = 0; j < J; ++j)
    rotations[j] = quat_normalized<double>(quat_slerp(clip.rotation(i, j), clip.rotation(k, j), a));
  *root_translation = (1 - a) * clip.root_translation[i] + a * clip.root_translation[k];
}

namespace {

// Poses at fractional source frames start, start + step, ... while inside the clip.
Clip sample_uniform(const Clip& clip, double start, double step, double out_fps) {
  Clip out = empty_like(clip);
  out.fps = out_fps;
  const int J = clip.num_joints();
  const double last = clip.num_frames() - 1;
  std::vector<Quatd> rot(J);
  for (long i = 0;; ++i) {
    const double t = start + i * step;
    if (t > last + 1e-9) break;
    Vec3d tr;
    sample_pose(clip, t, rot.data(), &tr);
    out.root_translation.push_back(tr);
    out.rotations.insert(out.rotations.end(), rot.begin(), rot.end());
  }
  if (out.num_frames() == 0) throw Error(who(clip) + ": resampling leaves no frames");
  return out;
}

}  // namespace

int integer_frame_ratio(double source_fps, double target_fps) {
  const double ratio = source_fps / target_fps;
  if (!std::isfinite(ratio)) return 0;
  const double k = std::round(ratio);
  return k >= 1 && k <= 1e6 && std::abs(ratio - k) < 1e-9 * k ? static_cast<int>(k) : 0;
}

Clip resample(const Clip& clip, double target_fps, int phase) {
  if (!(target_fps > 0) || !std::isfinite(target_fps))
    throw Error(who(clip) + ": target frame rate must be positive");
  if (phase < 0) throw Error(who(clip) + ": resampling phase must be >= 0");
  const double ratio = clip.fps / target_fps;
  if (const int step = integer_frame_ratio(clip.fps, target_fps)) {
    if (phase >= step)
      throw Error(who(clip) + ": phase " + std::to_string(phase) +
                  " must be below the decimation " + "factor " + std::to_string(step));
    Clip out = empty_like(clip);
    out.fps = target_fps;
    const int J = clip.num_joints();
    for (int f = phase; f < clip.num_frames(); f += step) {
      out.root_translation.push_back(clip.root_translation[f]);
      out.rotations.insert(out.rotations.end(), clip.rotations.begin() + size_t(f) * J,
                           clip.rotations.begin() + size_t(f + 1) * J);
    }
    if (out.num_frames() == 0) throw Error(who(clip) + ": resampling leaves no frames");
    return finish(std::move(out));
  }
  return finish(sample_uniform(clip, double(phase), ratio, target_fps));
}

Clip time_scale(const Clip& clip, double speed) {
  if (!(speed > 0) || !std::isfinite(speed))
    throw Error(who(clip) + ": time scale factor must be positive");
  return finish(sample_uniform(clip, 0.0, speed, clip.fps));
}

Clip rotate_about_vertical(const Clip& clip, double angle, const Vec3d& pivot) {
  Clip out = clip;
  const Quatd r = quat_axis_angle<double>(Vec3d::UnitZ(), angle);
  const Mat3d R = quat_to_matrix(r);
  for (int f = 0; f < out.num_frames(); ++f) {
    out.root_translation[f] = pivot + R * (clip.root_translation[f] - pivot);
    out.rotation(f, 0) = quat_normalized<double>(quat_mul(r, clip.rotation(f, 0)));
  }
  return finish(std::move(out));
}

void clip_frame_world(const Clip& clip, int frame, std::vector<Vec3d>* positions,
                      std::vector<Mat3d>* rotations) {
  const int J = clip.num_joints();
  std::vector<Vec3d> pos(J);
  std::vector<Quatd> rot(J);
  forward_kinematics<double>(clip.skeleton, &clip.rotations[size_t(frame) * J],
                             clip.root_translation[frame], true, pos.data(), rot.data());
  if (positions) *positions = pos;
  if (rotations) {
    rotations->resize(J);
    for (int j = 0; j < J; ++j) (*rotations)[j] = quat_to_matrix(quat_normalized<double>(rot[j]));
  }
}

MirrorFrames estimate_mirror_frames(const Clip& clip) {
  const Skeleton& s = clip.skeleton;
  const int J = s.num_joints();
  for (int j = 1; j < J; ++j)
    if (s.parents[s.mirror[j]] != s.mirror[s.parents[j]])
      throw Error(who(clip) + ": mirror map does not respect the tree at joint '" + s.joints[j] +
                  "' (its mirror's parent is not its parent's mirror)");
  std::vector<std::vector<int>> children(J);
  for (int j = 1; j < J; ++j) children[s.parents[j]].push_back(j);

  MirrorFrames mf;
  mf.reflection.assign(J, Mat3d::Identity());
  // Root: reflect the local axis along which its mirrored children are separated.
  Vec3d d = Vec3d::Zero();
  for (int c : children[0])
    if (s.mirror[c] > c) d += s.offsets[c] - s.offsets[s.mirror[c]];
  if (d.norm() < 1e-9)
    throw Error(who(clip) +
                ": cannot mirror: the root has no mirrored children with distinct "
                "offsets (check skeleton.mirror)");
  int axis;
  d.cwiseAbs().maxCoeff(&axis);
  mf.reflection[0] = Mat3d::Identity();
  mf.reflection[0](axis, axis) = -1;

  // A rig whose zero pose is mirror-symmetric under the root's reflection (every offset is the
  // reflection of its partner's, in direction) mirrors with that one reflection for every joint:
  // exact and independent of the motion (H3.6M: the spec's (w, x, -y, -z) rule).
  bool rest_symmetric = true;
  for (int j = 1; j < J && rest_symmetric; ++j) {
    const Vec3d a = s.offsets[j], b = mf.reflection[0] * s.offsets[s.mirror[j]];
    if (a.norm() < 1e-9 || b.norm() < 1e-9)
      rest_symmetric = a.norm() < 1e-9 && b.norm() < 1e-9;
    else
      rest_symmetric = a.normalized().dot(b.normalized()) > std::cos(10 * M_PI / 180);
  }
  mf.from_rest_pose = rest_symmetric;
  if (rest_symmetric) {
    mf.reflection.assign(J, mf.reflection[0]);
    return mf;
  }

  for (int j = 1; j < J; ++j) {
    const int m = s.mirror[j];
    if (m < j) continue;  // set with its partner
    const Mat3d& Sp = mf.reflection[s.parents[j]];
    Mat3d A = Mat3d::Zero();
    for (int f = 0; f < clip.num_frames(); ++f)
      A += quat_to_matrix(clip.rotation(f, j)).transpose() * Sp *
           quat_to_matrix(clip.rotation(f, m));
    double best = -1e300, best_any = -1e300;
    Mat3d pick = Mat3d::Identity(), pick_any = Mat3d::Identity();
    for (const Mat3d& P : improper_signed_permutations()) {
      if (m == j && !P.isApprox(P.transpose())) continue;  // a midline joint's S is an involution
      const double score = (P.transpose() * A).trace();
      if (score > best_any) {
        best_any = score;
        pick_any = P;
      }
      bool fits = true;
      for (int c : children[j]) {
        const double len = s.offsets[c].norm();
        if (len > 1e-6 && (P * s.offsets[s.mirror[c]] - s.offsets[c]).norm() > 0.25 * len)
          fits = false;
      }
      if (fits && score > best) {
        best = score;
        pick = P;
      }
    }
    mf.reflection[j] = best > -1e300 ? pick : pick_any;
    mf.reflection[m] = mf.reflection[j].transpose();
  }
  return mf;
}

MirrorPlane sagittal_plane(const Clip& clip, const MirrorFrames& frames) {
  if (clip.num_frames() == 0) throw Error(who(clip) + ": cannot mirror a clip without frames");
  const Mat3d& S0 = frames.reflection.at(0);
  Eigen::SelfAdjointEigenSolver<Mat3d> es(S0);  // eigenvalue -1 first: the reflected axis
  const Vec3d lateral_local = es.eigenvectors().col(0);
  Vec3d n = quat_to_matrix(clip.rotation(0, 0)) * lateral_local;
  n.z() = 0;
  MirrorPlane plane;
  plane.normal = n.norm() > 1e-6 ? Vec3d(n.normalized()) : Vec3d::UnitX();
  plane.point = clip.root_translation[0];
  return plane;
}

Clip mirror_clip(const Clip& clip, const MirrorFrames& frames, const MirrorPlane& plane) {
  const Skeleton& s = clip.skeleton;
  const int J = s.num_joints();
  if (static_cast<int>(frames.reflection.size()) != J)
    throw Error(who(clip) + ": mirror frames are for a different skeleton");
  const Vec3d n = plane.normal.normalized();
  const Mat3d M = Mat3d::Identity() - 2 * n * n.transpose();
  Clip out = clip;
  std::vector<Vec3d> pos;
  std::vector<Mat3d> rot, mrot(J);
  for (int f = 0; f < clip.num_frames(); ++f) {
    clip_frame_world(clip, f, &pos, &rot);
    for (int j = 0; j < J; ++j) mrot[s.mirror[j]] = M * rot[j] * frames.reflection[j];
    out.root_translation[f] = plane.point + M * (clip.root_translation[f] - plane.point);
    out.rotation(f, 0) = quat_from_matrix(mrot[0]);
    for (int k = 1; k < J; ++k)
      out.rotation(f, k) = quat_from_matrix(Mat3d(mrot[s.parents[k]].transpose() * mrot[k]));
  }
  return finish(std::move(out));
}

Clip mirror_clip(const Clip& clip) {
  const MirrorFrames frames = estimate_mirror_frames(clip);
  return mirror_clip(clip, frames, sagittal_plane(clip, frames));
}

}  // namespace motron
