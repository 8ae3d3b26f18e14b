// A JSON string literal (RFC 8259, section 7), shared by every JSON file the project writes
// (forecast.json, metric tables, a run's summary.json): one escaper, so that no writer can emit
// invalid JSON for a name holding a control character.
#pragma once

#include <string>

namespace motron {

// `s` quoted as a JSON string: `"` and `\` backslash-escaped, \b \f \n \r \t in their short
// form, every other character below U+0020 as \u00XX (lower-case hex). Every other byte,
// including UTF-8 sequences, is passed through unchanged (RFC 8259 requires no more).
std::string json_string(const std::string& s);

}  // namespace motron
