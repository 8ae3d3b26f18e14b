// Reads a training/model configuration file: one YAML document with the sections `model:` and
// `train:` whose keys are the fields of motron::ModelConfig and motron::TrainConfig
// (forecasting/include/motron/model/config_fields.h). It lives in the motron_config library
// (with the strict reader of scenario and study files, yaml_fields.h), which both the CLI and
// scenarios/ use, because yaml-cpp must stay out of the embeddable forecasting library.
//
// Relative paths in train_data, val_data and a skeleton file are resolved against the folder of
// the configuration file, so a config works from any working directory. out_dir stays relative
// to the working directory (where runs are usually wanted).
#pragma once

#include <string>

#include "motron/model/config.h"

namespace motron {

struct ConfigFile {
  std::string path;  // as given
  ModelConfig model;
  TrainConfig train;
};

// Throws motron::Error "FILE:LINE: ..." for YAML syntax errors, unknown sections or keys, missing
// required fields, values of the wrong type and out-of-range values (check_config).
ConfigFile load_config_yaml(const std::string& path);

// The same from text (`path` is used for messages and for resolving relative paths).
ConfigFile parse_config_yaml(const std::string& text, const std::string& path);

}  // namespace motron
