// What the robot's sensor delivers about the human at one control step: a full-skeleton pose
// with a visibility flag per joint. The forecaster sees only this degraded observation; metrics
// always use the truth (the replayed clip).
#pragma once

#include <cstdint>
#include <vector>

#include "motron/quat.h"

namespace motron::scenarios {

struct Observation {
  double time_s = 0;                       // scenario time of the control step
  Vec3d root_translation = Vec3d::Zero();  // metres, world
  std::vector<Quatd> local;                // per skeleton joint; joint 0 = root world orientation
  std::vector<uint8_t> visible;            // per skeleton joint: 1 seen, 0 occluded
  bool dropped = false;  // the whole frame was lost: the observer holds the previous one

  int joints() const { return static_cast<int>(local.size()); }
  int visible_count() const;
};

}  // namespace motron::scenarios
