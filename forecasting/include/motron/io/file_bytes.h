// A whole file read into memory, as raw bytes (no decompression: sim/file_reader.h reads mocap
// files that may be gzip). One reader for the checkpoint loader, the scene's MJCF files and the
// study driver's logs and plans.
#pragma once

#include <string>

namespace motron {

// Throws motron::Error "PATH: cannot open WHAT" when the file cannot be opened.
std::string read_file_bytes(const std::string& path, const std::string& what = "the file");

// "" when the file is missing or cannot be opened: for outputs that a run may not have written
// (a run's error.txt, a plot's gnuplot log).
std::string read_file_bytes_if_present(const std::string& path);

}  // namespace motron
