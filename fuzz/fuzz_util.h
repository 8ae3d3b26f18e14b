// What every harness shares: a per-process scratch folder for the file a path-based loader reads,
// and the rule the harnesses check. A motron::Error is the expected, clean rejection of a bad
// file; anything else (a crash, a sanitizer report, any other exception, a hang) reaches
// libFuzzer and is a failure.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "motron/error.h"

namespace motron::fuzz {

// A fresh folder under $TMPDIR (or /tmp), made once per process and removed at exit.
const std::string& scratch_dir();

// Makes scratch_dir() a small mirror of the project: symlinks to assets/, models/,
// humanoid_models/ and configs/'s files, the example scenarios as scenarios/examples/*.yaml, and
// empty configs/ and scenarios/examples/ folders for the input itself. A YAML input written to
// scratch_dir() + "/scenarios/examples/input.yaml" then resolves the examples' relative paths as
// the committed files do. Returns true (for use in a static initialiser).
bool make_project_mirror();

// The fuzz input as a file, written in place (the loaders read it back by path).
void write_input(const std::string& path, const uint8_t* data, size_t size);

// The input as a string (the in-memory parsers take one).
inline std::string as_string(const uint8_t* data, size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// Runs a loader; a motron::Error is swallowed, everything else propagates.
template <typename Load>
void expect_clean(Load&& load) {
  try {
    load();
  } catch (const motron::Error&) {
  }
}

}  // namespace motron::fuzz
