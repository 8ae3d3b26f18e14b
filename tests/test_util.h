// Helpers shared by the test binaries.
#pragma once

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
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

// Runs the built motron-sim with `args` (stderr folded into stdout), as a user would.
struct CliRun {
  int status = -1;  // exit code, -1 if the program did not exit normally
  std::string out;
};

inline CliRun run_cli(const std::string& args) {
  const std::string cmd = std::string(MOTRON_BINARY_DIR) + "/motron-sim " + args + " 2>&1";
  CliRun r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof(buf), p)) > 0) r.out.append(buf, n);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

inline std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace motron::test
