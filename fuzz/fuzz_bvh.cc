// BVH import (sim layer: assimp's BVH loader, then the root selection, bone offsets and clip
// conversion) through the public path loader, so gzip detection and decompression are fuzzed too.
#include "fuzz_util.h"
#include "motron/sim/mocap_import.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = motron::fuzz::scratch_dir() + "/input.bvh";
  motron::fuzz::write_input(path, data, size);
  motron::fuzz::expect_clean([&] { motron::sim::import_bvh(path); });
  return 0;
}
