#include "motron/scenarios/scene/zone.h"

namespace motron::scenarios {

namespace {

int parent(const Skeleton& skel, int j) {
  return skel.parents[size_t(j)];
}
bool sided(const Skeleton& skel, int j) {
  return side_of(skel.joints[size_t(j)]) != 0;
}

// `top` and every joint below it, in index order.
std::vector<int> subtree(const Skeleton& skel, int top) {
  std::vector<int> out;
  for (int j = 0; j < skel.num_joints(); ++j)
    for (int a = j; a >= 0; a = parent(skel, a))
      if (a == top) {
        out.push_back(j);
        break;
      }
  return out;
}

}  // namespace

std::vector<int> handover_zone(const Skeleton& skel, int hand, ZoneExtent extent) {
  int top = hand;
  switch (extent) {
    case ZoneExtent::kNone:
      return {};
    case ZoneExtent::kHand:
      break;
    case ZoneExtent::kForearm:
      if (parent(skel, hand) >= 0 && sided(skel, parent(skel, hand))) top = parent(skel, hand);
      break;
    case ZoneExtent::kArm:
      while (parent(skel, top) >= 0 && sided(skel, parent(skel, top))) top = parent(skel, top);
      break;
  }
  return subtree(skel, top);
}

}  // namespace motron::scenarios
