// Helpers shared by the test binaries.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace motron::test {

inline std::string source_path(const std::string& rel) {
  return std::string(MOTRON_SOURCE_DIR) + "/" + rel;
}

// Path inside ../shared/data, or "" when the shared data is not present (tests then skip, so
// that the suite also runs on a machine without the research data).
inline std::string shared_data(const std::string& rel) {
  const std::string p = std::string(MOTRON_SHARED_DATA) + "/" + rel;
  return std::filesystem::exists(p) ? p : std::string();
}

#define MOTRON_REQUIRE_SHARED(var, rel)                                   \
  const std::string var = ::motron::test::shared_data(rel);               \
  if (var.empty()) GTEST_SKIP() << "shared data not present: " << (rel)

// A fresh empty directory under the build tree for one test's files.
inline std::string scratch_dir(const std::string& name) {
  const std::string d = std::string(MOTRON_BINARY_DIR) + "/test_scratch/" + name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

}  // namespace motron::test
