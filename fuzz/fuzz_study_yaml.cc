// Study files (scenarios/examples/study_*.yaml, tests/data/study_tiny.yaml) through load_study:
// the sweep expansion and the validation of every run against its base scenario. The input sits
// next to the mirrored example scenarios (fuzz_util.h), so `base: handover_walk.yaml` resolves.
#include "fuzz_util.h"
#include "motron/scenarios/study/study.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = motron::fuzz::scratch_dir() + "/scenarios/examples/input.yaml";
  static const bool made = motron::fuzz::make_project_mirror();
  (void)made;
  motron::fuzz::write_input(path, data, size);
  motron::fuzz::expect_clean([&] { motron::scenarios::load_study(path); });
  return 0;
}
