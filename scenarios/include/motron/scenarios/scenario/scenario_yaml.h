// Reads a scenario file (docs/scenarios.md) into a Scenario. Relative paths are resolved
// against the file's folder. Throws motron::Error "FILE:LINE: field ..." for unknown fields,
// wrong types, values out of range and missing files.
#pragma once

#include <string>
#include <vector>

#include "motron/scenarios/scenario/scenario.h"
#include "motron/config/yaml_fields.h"

namespace motron::scenarios {

Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides = {});
Scenario parse_scenario(YAML::Node root, const std::string& path,
                        const std::set<std::string>& overridden = {});

// One entry of a scenario's `occlusion` and `obstacles` lists (also read by the augmentation
// spec, augment.h, whose occlusion blocks share the scenario's field names).
void read_occlusion(YamlFields f, OcclusionSpec* o);
void read_obstacle(YamlFields f, ObstacleSpec* o);

// The folder of the project's committed robots (scenarios/robots).
std::string robots_dir();

}  // namespace motron::scenarios
