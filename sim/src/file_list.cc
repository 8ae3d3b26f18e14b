#include "motron/sim/file_list.h"

#include <algorithm>
#include <filesystem>

#include "motron/error.h"

namespace motron::sim {

namespace fs = std::filesystem;

namespace {

bool has_suffix(const std::string& name, const std::vector<std::string>& suffixes) {
  for (const std::string& s : suffixes)
    if (name.size() > s.size() && name.compare(name.size() - s.size(), s.size(), s) == 0)
      return true;
  return false;
}

template <typename Iterator>
void collect(const std::string& dir, const std::vector<std::string>& suffixes,
             std::vector<std::string>* out) {
  for (const auto& e : Iterator(dir))
    if (e.is_regular_file() && has_suffix(e.path().filename().string(), suffixes))
      out->push_back(e.path().string());
}

}  // namespace

const std::vector<std::string>& clip_file_suffixes() {
  static const std::vector<std::string> suffixes = {".bvh", ".bvh.gz", ".txt", ".txt.gz", ".mclip"};
  return suffixes;
}

std::vector<std::string> files_with_suffix(const std::string& dir,
                                           const std::vector<std::string>& suffixes,
                                           bool recursive) {
  if (!fs::is_directory(dir)) throw Error(dir + ": not a folder");
  std::vector<std::string> out;
  if (recursive)
    collect<fs::recursive_directory_iterator>(dir, suffixes, &out);
  else
    collect<fs::directory_iterator>(dir, suffixes, &out);
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace motron::sim
