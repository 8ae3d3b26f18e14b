// The project's one way to print a number as text: printf's "%.Ng" (N significant digits, the
// shortest of fixed and exponent form), with NaN always "nan" (printf may write "-nan").
// results.csv, summary.json and forecast.json use 9 digits (a float round-trips), the evaluation
// tables printf's default 6.
#pragma once

#include <string>

namespace motron {

std::string format_g(double v, int significant_digits);

}  // namespace motron
