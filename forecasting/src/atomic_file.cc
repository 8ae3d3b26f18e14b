#include "motron/atomic_file.h"

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>

#include "motron/error.h"

namespace motron {

void write_file_atomically(const std::string& path, const std::string& bytes) {
  namespace fs = std::filesystem;
  static std::atomic<unsigned> counter{0};
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  const auto stamp = std::chrono::steady_clock::now().time_since_epoch().count();
  const fs::path tmp = dir / ("." + target.filename().string() + ".tmp" + std::to_string(stamp) +
                              "_" + std::to_string(counter++));
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw file_error(path, 0, "cannot create temporary file " + tmp.string());
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.flush();
    if (!out) {
      out.close();
      std::error_code ec;
      fs::remove(tmp, ec);
      throw file_error(path, 0, "write failed (disk full?)");
    }
  }
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) {
    std::error_code ec2;
    fs::remove(tmp, ec2);
    throw file_error(path, 0, "cannot rename temporary file into place: " + ec.message());
  }
}

}  // namespace motron
