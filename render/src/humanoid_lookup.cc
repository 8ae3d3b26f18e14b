#include "motron/render/humanoid_lookup.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <vector>

#include "motron/error.h"
#include "motron/sim/mjcf_humanoid.h"
#include "motron/sim/replay.h"

namespace motron::render {

namespace fs = std::filesystem;

std::string source_dir() {
  std::vector<std::string> candidates;
  if (const char* env = std::getenv("MOTRON_SOURCE_DIR")) candidates.push_back(env);
#ifdef MOTRON_SOURCE_DIR
  candidates.push_back(MOTRON_SOURCE_DIR);
#endif
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) candidates.push_back(exe.parent_path().parent_path().string());
  for (const std::string& c : candidates)
    if (!c.empty() && fs::is_directory(fs::path(c) / "humanoid_models")) return c;
  throw Error(
      "cannot find the motron-sim source directory (humanoid_models/, assets/); set "
      "MOTRON_SOURCE_DIR");
}

Humanoid resolve_humanoid(const Skeleton& skeleton, const std::string& xml_path) {
  if (!xml_path.empty()) return {sim::load_model_file(xml_path), xml_path};
  std::vector<fs::path> models;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(fs::path(source_dir()) / "humanoid_models", ec))
    if (e.path().extension() == ".xml") models.push_back(e.path());
  std::sort(models.begin(), models.end());
  for (const fs::path& p : models) {
    sim::ModelPtr m = sim::load_model_file(p.string());
    try {
      const sim::HumanoidReplay binding(m.get(), skeleton);
      if (binding.offset_mismatch() < 1e-6) return {std::move(m), p.string()};
    } catch (const Error&) {
      // Another skeleton's humanoid: try the next one.
    }
  }
  return {sim::load_model_string(sim::humanoid_mjcf(skeleton), "generated humanoid"),
          "generated in memory from the clip's skeleton"};
}

}  // namespace motron::render
