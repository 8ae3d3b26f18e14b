#include "fuzz_util.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <vector>

namespace motron::fuzz {

const std::string& scratch_dir() {
  // Never destroyed: the exit handler below still needs it.
  static const std::string* dir = [] {
    const char* tmp = std::getenv("TMPDIR");
    std::string tmpl = std::string(tmp && *tmp ? tmp : "/tmp") + "/motron-fuzz-XXXXXX";
    std::vector<char> buf(tmpl.begin(), tmpl.end());
    buf.push_back('\0');
    if (!mkdtemp(buf.data())) {
      std::perror("motron fuzz: mkdtemp");
      std::abort();
    }
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(scratch_dir(), ec);
    });
    return new std::string(buf.data());
  }();
  return *dir;
}

bool make_project_mirror() {
  namespace fs = std::filesystem;
  const fs::path src = MOTRON_SOURCE_DIR, dst = scratch_dir();
  for (const char* dir : {"assets", "models", "humanoid_models"})
    fs::create_directory_symlink(src / dir, dst / dir);
  for (const char* dir : {"configs", "scenarios/examples"}) {
    fs::create_directories(dst / dir);
    for (const fs::directory_entry& e : fs::directory_iterator(src / dir))
      if (e.path().filename() != "input.yaml")  // the harnesses' own file, never a link
        fs::create_symlink(e.path(), dst / dir / e.path().filename());
  }
  return true;
}

void write_input(const std::string& path, const uint8_t* data, size_t size) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f || (size > 0 && std::fwrite(data, 1, size, f) != size) || std::fclose(f) != 0) {
    std::perror(("motron fuzz: writing " + path).c_str());
    std::abort();  // the harness's own failure, not the loader's
  }
}

}  // namespace motron::fuzz
