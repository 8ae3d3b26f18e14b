#include "motron/sim/file_list.h"

#include <algorithm>
#include <filesystem>

#include "motron/error.h"

namespace motron::sim {

namespace fs = std::filesystem;

namespace {

bool has_suffix(const std::string& name, const std::vector<std::string>& suffixes) {
  for (const std::string& s : suffixes)
    if (ends_with(name, s)) return true;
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

bool ends_with(const std::string& name, const std::string& suffix) {
  return name.size() > suffix.size() &&
         name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0;
}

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
