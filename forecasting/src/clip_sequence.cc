#include "motron/clip_sequence.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "motron/clip_ops.h"
#include "motron/error.h"

namespace motron {

namespace {

std::string who(const Clip& c) {
  return c.source.empty() ? std::string("clip") : c.source;
}

std::string seconds(double s) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3f s", s);
  return b;
}

// The segment cut from its clip and resampled to `fps` (exact when the rates agree).
Clip cut_segment(const ClipSegment& seg, double fps, double blend_s, size_t index) {
  const Clip& c = seg.clip;
  const double end = seg.to_s < 0 ? c.duration() : seg.to_s;
  const std::string name = "sequence segment " + std::to_string(index) + " (" + who(c) + ")";
  if (seg.from_s < 0 || end > c.duration() + 1e-9 || end <= seg.from_s)
    throw Error(name + ": the cut " + seconds(seg.from_s) + " to " + seconds(end) +
                " is not inside the clip (0 to " + seconds(c.duration()) + ")");
  const int begin = std::max(0, int(std::floor(seg.from_s * c.fps + 1e-9)));
  const int stop = std::min(c.num_frames(), int(std::ceil(end * c.fps - 1e-9)) + 1);
  Clip cut = subclip(c, begin, stop);
  if (std::fabs(cut.fps - fps) > 1e-9) cut = resample(cut, fps);
  const double length = (cut.num_frames() - 1) / fps;
  if (length + 1e-9 < blend_s)
    throw Error(name + ": " + seconds(length) + " long, shorter than the blend (" +
                seconds(blend_s) + ")");
  return cut;
}

void require_same_tree(const Clip& first, const Clip& c, size_t index) {
  if (c.skeleton.joints != first.skeleton.joints || c.skeleton.parents != first.skeleton.parents)
    throw Error("sequence segment " + std::to_string(index) + " (" + who(c) +
                "): its skeleton's joints differ from the first segment's (" + who(first) +
                "); a sequence plays one skeleton");
}

double smoothstep(double u) {
  return u * u * (3 - 2 * u);
}

}  // namespace

double clip_heading(const Clip& clip, int frame) {
  const Skeleton& sk = clip.skeleton;
  for (int j = 1; j < sk.num_joints(); ++j) {
    const int m = sk.mirror.empty() ? j : sk.mirror[size_t(j)];
    if (sk.parents[size_t(j)] != 0 || m == j || sk.parents[size_t(m)] != 0) continue;
    // Averaged over half a second either side: the hips swing with every step of a walk.
    const int half = int(std::lround(0.5 * clip.fps));
    Vec3d sum = Vec3d::Zero();
    std::vector<Vec3d> p;
    for (int f = std::max(0, frame - half); f <= std::min(clip.num_frames() - 1, frame + half);
         ++f) {
      clip_frame_world(clip, f, &p, nullptr);
      // The lower index first, so that a mirrored pair gives one direction whichever is found.
      Vec3d d = p[size_t(std::max(j, m))] - p[size_t(std::min(j, m))];
      d.z() = 0;
      if (d.norm() > 1e-9) sum += d.normalized();
    }
    if (sum.norm() > 1e-6) return std::atan2(sum.y(), sum.x());
  }
  const Quatd& q = clip.rotation(frame, 0);
  return 2 * std::atan2(q[3], q[0]);
}

Clip blend_sequence(const std::vector<ClipSegment>& segments, double blend_s) {
  if (segments.empty()) throw Error("a clip sequence needs at least one segment");
  if (!(blend_s >= 0)) throw Error("a clip sequence's blend must be >= 0 s");
  const Clip& first = segments[0].clip;
  const double fps = first.fps;
  const int J = first.num_joints();
  const int blend = int(std::lround(blend_s * fps));
  Clip out = cut_segment(segments[0], fps, blend_s, 0);
  out.skeleton = first.skeleton;
  for (size_t i = 1; i < segments.size(); ++i) {
    require_same_tree(first, segments[i].clip, i);
    Clip next = cut_segment(segments[i], fps, blend_s, i);
    // The blend starts `blend` frames before the end of what is played so far.
    const int start = out.num_frames() - 1 - blend;
    const double turn = clip_heading(out, start) - clip_heading(next, 0);
    const Vec3d b0 = next.root_translation[0];
    next = rotate_about_vertical(next, turn, Vec3d(b0.x(), b0.y(), 0));
    const Vec3d a0 = out.root_translation[size_t(start)];
    const Vec3d move(a0.x() - b0.x(), a0.y() - b0.y(), 0);
    for (Vec3d& p : next.root_translation) p += move;
    // Cross-fade frames start .. start + blend, then the rest of `next`.
    Clip joined;
    joined.skeleton = out.skeleton;
    joined.fps = fps;
    joined.source = out.source;
    joined.resize(start + next.num_frames());
    for (int f = 0; f < start; ++f) {
      joined.root_translation[size_t(f)] = out.root_translation[size_t(f)];
      for (int j = 0; j < J; ++j) joined.rotation(f, j) = out.rotation(f, j);
    }
    for (int k = 0; k < next.num_frames(); ++k) {
      const int f = start + k;
      const double w = blend > 0 && k < blend ? smoothstep(double(k) / blend) : 1.0;
      if (w >= 1.0) {
        joined.root_translation[size_t(f)] = next.root_translation[size_t(k)];
        for (int j = 0; j < J; ++j) joined.rotation(f, j) = next.rotation(k, j);
        continue;
      }
      joined.root_translation[size_t(f)] =
          (1 - w) * out.root_translation[size_t(f)] + w * next.root_translation[size_t(k)];
      for (int j = 0; j < J; ++j)
        joined.rotation(f, j) = quat_slerp(out.rotation(f, j), next.rotation(k, j), w);
    }
    joined.enforce_sign_continuity();
    joined.validate();
    out = std::move(joined);
  }
  return out;
}

}  // namespace motron
