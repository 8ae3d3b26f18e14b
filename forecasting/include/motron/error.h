// One exception type for every user-facing failure (bad file, bad field, bad checkpoint).
// The message always names where the problem is; the CLI prints it and exits with code 2.
#pragma once

#include <stdexcept>
#include <string>

namespace motron {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};

// "file:line: message" when the line is known (line > 0), else "file: message".
inline Error file_error(const std::string& file, long line, const std::string& message) {
  return Error(line > 0 ? file + ":" + std::to_string(line) + ": " + message
                        : file + ": " + message);
}

}  // namespace motron
