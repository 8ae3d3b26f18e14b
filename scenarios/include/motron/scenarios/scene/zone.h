// The collaborative zone of a handover: the human joints that the separation rules (and the
// body-distance metric) leave out, because the task is to touch that hand and ISO/TS 15066
// limits contact there by power and force instead of separation (docs/scenarios.md,
// "Collaborative zone and ISO figures").
#pragma once

#include <vector>

#include "motron/scenarios/scenario/scenario.h"
#include "motron/skeleton.h"

namespace motron::scenarios {

// The joints of `skel` in the zone of the given extent around joint `hand`, in index order:
//   kNone:    nothing.
//   kHand:    `hand` and every joint below it. In BVH a joint sits at its segment's proximal
//             end, so the hand joint is the wrist point and its children are the hand and
//             fingers (Bandai: Hand_R alone, its zero-offset end site is not imported, so the
//             body_radius_m sphere round the wrist stands for the hand; H3.6M: RightHand,
//             RightHandThumb, RightWristEnd and their sites).
//   kForearm: from the hand's parent (the elbow point: LowerArm_R, RightForeArm) down. If that
//             parent is not on a side (a hand hung directly on the spine), the hand zone.
//   kArm:     from the first sided joint below the body's midline (the clavicle or shoulder:
//             Shoulder_R, RightShoulder) down.
std::vector<int> handover_zone(const Skeleton& skel, int hand, ZoneExtent extent);

}  // namespace motron::scenarios
