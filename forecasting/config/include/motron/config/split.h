// Splitting one line of text into fields: dotted keys of --set overrides (yaml_fields.cc) and the
// cells of a CSV line (the study report reads results.csv back).
#pragma once

#include <string>
#include <vector>

namespace motron::config {

// The fields of `text` between the separators `sep`, in order; n separators give n + 1 fields
// (empty ones kept: "a..b" -> "a", "", "b"; "" -> one empty field). With a `quote` character
// ('\0' = none), a field may be quoted as in RFC 4180 CSV: separators inside quotes belong to the
// field, a doubled quote inside stands for one, and the quotes themselves are dropped
// ("x,\"a,\"\"b\"\"\"" -> "x", "a,\"b\"").
std::vector<std::string> split_fields(const std::string& text, char sep, char quote = '\0');

}  // namespace motron::config
