// Reads a scenario file (docs/scenarios.md) into a Scenario. Relative paths are resolved
// against the file's folder. Throws motron::Error "FILE:LINE: field ..." for unknown fields,
// wrong types, values out of range and missing files.
#pragma once

#include <string>
#include <vector>

#include "motron/config/yaml_fields.h"
#include "motron/scenarios/scenario/scenario.h"

namespace motron::scenarios {

Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides = {});
Scenario parse_scenario(YAML::Node root, const std::string& path,
                        const std::set<std::string>& overridden = {});

// One entry of a scenario's `occlusion` list (also read by the augmentation spec, augment.h,
// whose occlusion blocks share the scenario's field names).
void read_occlusion(YamlFields f, OcclusionSpec* o);
// The `obstacles` list of `f` (absent: none), the one reader of scenario files and augmentation
// specs. An obstacle without a name is named `default_prefix` + its list index: "obstacle" in a
// scenario (body "obstacle/obstacle0", docs/scenarios.md), "listed" in an augmentation spec,
// whose manifest tells the listed obstacles (listed0) from the drawn ones (b0s1o2) by name.
std::vector<ObstacleSpec> read_obstacles(YamlFields& f, const std::string& default_prefix);

// The folder of the project's committed robots (scenarios/robots).
std::string robots_dir();

}  // namespace motron::scenarios
