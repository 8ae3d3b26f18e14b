// Training/model configuration files (configs/*.yaml) through load_config_yaml: YAML syntax,
// sections, field kinds and the range checks of check_config.
#include "fuzz_util.h"
#include "motron/config/config_yaml.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = motron::fuzz::scratch_dir() + "/configs/input.yaml";
  static const bool made = motron::fuzz::make_project_mirror();
  (void)made;
  motron::fuzz::write_input(path, data, size);
  motron::fuzz::expect_clean([&] { motron::load_config_yaml(path); });
  return 0;
}
