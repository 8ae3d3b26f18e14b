#include "motron/io/number_text.h"

#include <cmath>
#include <cstdio>

namespace motron {

std::string format_g(double v, int significant_digits) {
  if (std::isnan(v)) return "nan";
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", significant_digits, v);
  return b;
}

}  // namespace motron
