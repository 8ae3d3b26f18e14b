// One person's motion told by several clips in a row: approach (a walk), act (a clip that holds a
// hand out), leave (a backwards walk). Each segment is a cut of a clip; consecutive segments are
// root-aligned and cross-faded so the person neither jumps nor spins at a join.
#pragma once

#include <vector>

#include "motron/clip.h"

namespace motron {

struct ClipSegment {
  Clip clip;
  double from_s = 0;  // clip time where the segment starts
  double to_s = -1;   // clip time where it ends; < 0 = the clip's end
};

// Plays the segments in order at the first segment's frame rate and with its skeleton (bone
// lengths: one person does not change size; every segment must have the same joint names and
// parents). Segment i + 1 is root-aligned to segment i at the moment its blend starts: rotated
// about the vertical so that the body's heading (clip_heading) matches,
// and moved so that the root's horizontal position matches (its height stays its own). Over the
// last `blend_s` of segment i and the first `blend_s` of segment i + 1 the two are cross-faded
// with the smoothstep weight w = 3u^2 - 2u^3 (u from 0 to 1): every local rotation by slerp, the
// root translation linearly. So the result lasts sum(segment durations) - (n - 1) blend_s, and a
// walk blended into a standing clip decelerates over the blend instead of stopping dead.
// Throws motron::Error (naming the clip) for an empty list, a segment outside its clip or
// shorter than the blend, or a skeleton that differs.
Clip blend_sequence(const std::vector<ClipSegment>& segments, double blend_s);

// The body's heading at a frame (radians about +z, up to a constant per skeleton): the direction
// of the line from the root's right child to its left mirror partner (the hips), projected on
// the horizontal plane and averaged over the frames within 0.5 s (a walk's hips swing with each
// step). That line stays level whatever the rig's rest frame, unlike the root
// rotation's own twist about +z. A root without a mirrored pair of children falls back to that
// twist, 2 atan2(q_z, q_w).
double clip_heading(const Clip& clip, int frame);

}  // namespace motron
