// Helpers shared by the test binaries.
#pragma once

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace motron::test {

inline std::string source_path(const std::string& rel) {
  return std::string(MOTRON_SOURCE_DIR) + "/" + rel;
}

// The one place that decides what a missing prerequisite (the shared data, ffmpeg, the built
// motron-sim) means. On a user's machine the test skips; under CI (CI set to anything but "",
// "0" or "false", as CI services do) or with MOTRON_REQUIRE_DATA=1 (exported by .ci/run) it
// fails, so that a mistyped data path or a missing install step cannot pass as green.
inline bool env_flag_set(const char* name) {
  const char* v = std::getenv(name);
  if (!v) return false;
  const std::string s = v;
  return !(s.empty() || s == "0" || s == "false" || s == "FALSE" || s == "False" || s == "no");
}
inline bool prerequisites_required() {
  return env_flag_set("MOTRON_REQUIRE_DATA") || env_flag_set("CI");
}

// Use in a TEST body (it returns from it): skips, or fails under CI, with the reason.
#define MOTRON_SKIP_OR_FAIL(reason)                                                        \
  do {                                                                                     \
    if (::motron::test::prerequisites_required())                                          \
      GTEST_FAIL() << "missing prerequisite (required under CI / MOTRON_REQUIRE_DATA=1): " \
                   << reason;                                                              \
    else                                                                                   \
      GTEST_SKIP() << "missing prerequisite: " << reason;                                  \
  } while (0)

// Skip-or-fail unless `present` holds.
#define MOTRON_REQUIRE(present, what)          \
  do {                                         \
    if (!(present)) MOTRON_SKIP_OR_FAIL(what); \
  } while (0)

// Path inside ../shared/data, or "" when it is not present.
inline std::string shared_data(const std::string& rel) {
  const std::string p = std::string(MOTRON_SHARED_DATA) + "/" + rel;
  return std::filesystem::exists(p) ? p : std::string();
}

#define MOTRON_REQUIRE_SHARED(var, rel)                     \
  const std::string var = ::motron::test::shared_data(rel); \
  MOTRON_REQUIRE(!var.empty(), "shared data " << MOTRON_SHARED_DATA << "/" << (rel))

// The built motron-sim (test targets that run it depend on it in tests/CMakeLists.txt).
inline std::string cli_path() {
  return std::string(MOTRON_BINARY_DIR) + "/motron-sim";
}

#define MOTRON_REQUIRE_CLI() \
  MOTRON_REQUIRE(std::filesystem::exists(::motron::test::cli_path()), ::motron::test::cli_path())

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
  const std::string cmd = cli_path() + " " + args + " 2>&1";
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
