// A table of the fields of ModelConfig and TrainConfig: name, kind and address. One list serves
// the YAML loader (motron/config/config_yaml.h, motron_config), the checkpoint format
// (key/value, so new fields do not break old files) and model-info, so a field added to config.h
// needs only one line here.
#pragma once

#include <string>
#include <vector>

#include "motron/model/config.h"

namespace motron {

struct ConfigField {
  enum Kind { kDouble, kInt, kLong, kUInt64, kBool, kString, kStringList };
  const char* name;
  Kind kind;
  void* ptr;      // points into the config object the table was built for
  bool required;  // must appear in a YAML file
  const char* help;
};

std::vector<ConfigField> model_config_fields(ModelConfig& c);
std::vector<ConfigField> train_config_fields(TrainConfig& c);

// The value of a field as text ("25", "true", "[a, b]"), for printing.
std::string config_field_text(const ConfigField& f);

// A range problem in a configuration: the field and what is wrong with it.
struct ConfigProblem {
  std::string section;  // "model" or "train"
  std::string field;
  std::string message;
};

// Range checks: history >= 2, horizon >= 1, sizes >= 1, fps > 0, batch >= 1, rates >= 0,
// 0 < beta < 1, probabilities in [0, 1], ... Empty when everything is valid.
std::vector<ConfigProblem> check_config(const ModelConfig& m, const TrainConfig& t);

}  // namespace motron
