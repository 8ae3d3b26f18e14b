// The hemisphere of input quaternions, decision 12.2 (revised 2026-12-16).
//
// q and -q are the same rotation, but the network sees the four numbers. Per window and per
// joint the sign is anchored at the present frame (the last observed one, s = H-1): w >= 0 there
// (if w = 0, the first non-zero component is made positive). From there signs are made
// continuous outwards: backwards through the history (flip q_s when dot(q_s, q_{s+1}) < 0) and
// forwards through the target future (flip q_s when dot(q_s, q_{s-1}) < 0).
//
// Why: anchoring at the clip's first frame (the first rule) left about 13 % of H3.6M frames with
// some joint stored as -q at the present frame, inputs the network rarely saw, for which it
// predicted variances 100x too large. Applied after node dropout / occlusion has put the
// identity (w = 1) into occluded entries, and before dq is formed.
#pragma once

namespace motron {

// Makes q[node] (4 floats, w first) satisfy the anchor condition in place: w > 0, or w = 0 and
// the first non-zero component positive.
template <typename S>
inline void anchor_hemisphere(S* q) {
  bool flip = q[0] < 0;
  if (q[0] == 0) {
    for (int c = 1; c < 4; ++c)
      if (q[c] != 0) {
        flip = q[c] < 0;
        break;
      }
  }
  if (flip)
    for (int c = 0; c < 4; ++c) q[c] = -q[c];
}

// hist: [H][N][4] (H >= 1), target: [T][N][4] or null (T may be 0). Both are changed in place.
template <typename S>
void anchor_window_signs(S* hist, int H, S* target, int T, int N) {
  auto dot = [](const S* a, const S* b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
  };
  auto negate = [](S* a) {
    for (int c = 0; c < 4; ++c) a[c] = -a[c];
  };
  for (int n = 0; n < N; ++n) {
    auto h = [&](int s) { return hist + (static_cast<long>(s) * N + n) * 4; };
    anchor_hemisphere(h(H - 1));
    for (int s = H - 2; s >= 0; --s)
      if (dot(h(s), h(s + 1)) < 0) negate(h(s));
    if (!target) continue;
    const S* prev = h(H - 1);
    for (int t = 0; t < T; ++t) {
      S* q = target + (static_cast<long>(t) * N + n) * 4;
      if (dot(q, prev) < 0) negate(q);
      prev = q;
    }
  }
}

}  // namespace motron
