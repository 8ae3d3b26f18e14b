// Human3.6M exponential-map text import (parse, root integration, floor levelling) through the
// public path loader, gzip detection included.
#include "fuzz_util.h"
#include "motron/sim/mocap_import.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = motron::fuzz::scratch_dir() + "/input.txt";
  motron::fuzz::write_input(path, data, size);
  motron::fuzz::expect_clean([&] {
    motron::sim::H36mLevelling levelling;
    motron::sim::import_h36m(path, &levelling);
  });
  return 0;
}
