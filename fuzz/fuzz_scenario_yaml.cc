// Scenario files (scenarios/examples/*.yaml) through load_scenario. The input sits in a mirror of
// the project (fuzz_util.h), so the examples' relative clip and checkpoint paths resolve and
// mutations get past the file checks into the rest of the scenario.
#include "fuzz_util.h"
#include "motron/scenarios/scenario/scenario_yaml.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = motron::fuzz::scratch_dir() + "/scenarios/examples/input.yaml";
  static const bool made = motron::fuzz::make_project_mirror();
  (void)made;
  motron::fuzz::write_input(path, data, size);
  motron::fuzz::expect_clean([&] { motron::scenarios::load_scenario(path); });
  return 0;
}
