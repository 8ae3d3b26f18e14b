#include "motron/scenarios/occlusion/observation.h"

namespace motron::scenarios {

int Observation::visible_count() const {
  int n = 0;
  for (uint8_t v : visible) n += v != 0;
  return n;
}

}  // namespace motron::scenarios
