#include "motron/config/split.h"

namespace motron::config {

std::vector<std::string> split_fields(const std::string& text, char sep, char quote) {
  std::vector<std::string> out;
  std::string cur;
  bool quoted = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    // '\0' as `quote` means no quoting, even for a text that holds NUL characters.
    const bool is_quote = quote != '\0' && c == quote;
    if (quoted) {
      if (is_quote && i + 1 < text.size() && text[i + 1] == quote) {
        cur += c;
        ++i;
      } else if (is_quote) {
        quoted = false;
      } else {
        cur += c;
      }
    } else if (is_quote) {
      quoted = true;
    } else if (c == sep) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

}  // namespace motron::config
