#include <string>

#include "motron/clip_io.h"
#include "motron/error.h"
#include "motron/sim/file_reader.h"
#include "motron/sim/mocap_import.h"

namespace motron::sim {

namespace {

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

Clip import_clip(const std::string& path) {
  std::string name = path;
  for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ends_with(name, ".gz")) name.resize(name.size() - 3);
  if (ends_with(name, ".bvh")) return import_bvh(path);
  if (ends_with(name, ".txt")) return import_h36m(path);
  if (ends_with(name, ".mclip")) return decode_clip(read_file_contents(path), path);
  throw file_error(path, 0,
                   "unknown motion file type (expected .bvh, .txt (H3.6M expmap) or "
                   ".mclip, optionally gzip-compressed)");
}

}  // namespace motron::sim
