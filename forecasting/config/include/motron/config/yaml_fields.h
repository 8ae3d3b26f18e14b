// Strict reading of YAML configuration files (scenario and study files): every key must be
// known, every value of the right type and range, and every error names the file, the line and
// the field ("scenario.yaml:12: safety.samples must be an integer >= 1").
//
// Command-line overrides (`--set safety.samples=64`) are applied to the parsed tree first; an
// error in an overridden value names the override instead of a line.
#pragma once

#include <yaml-cpp/yaml.h>

#include <memory>
#include <set>
#include <string>
#include <vector>

#include "motron/quat.h"

namespace motron::scenarios {

// Loads a YAML file; throws motron::Error "FILE:LINE: ..." on syntax errors.
YAML::Node load_yaml_file(const std::string& path);
YAML::Node parse_yaml_text(const std::string& text, const std::string& path);

// Applies "a.b.c=value" (list elements by index: "occlusion.0.rate=0.3"); the value is parsed
// as YAML. Throws motron::Error naming the override if it is malformed or its parent path does
// not exist. Returns the dotted keys that were set.
std::set<std::string> apply_overrides(YAML::Node root, const std::vector<std::string>& overrides);

// A mapping being read. Each getter marks its key as used; finish() refuses any key left over.
class YamlFields {
 public:
  YamlFields(YAML::Node node, std::string file, std::string prefix,
             std::shared_ptr<const std::set<std::string>> overridden = nullptr);

  bool has(const std::string& key) const;
  // Optional fields: leave *out unchanged when absent. Ranges are inclusive.
  void number(const std::string& key, double* out, double min = -1e300, double max = 1e300);
  void integer(const std::string& key, int* out, int min = -2147483647, int max = 2147483647);
  void uint64(const std::string& key, uint64_t* out);
  void boolean(const std::string& key, bool* out);
  void string(const std::string& key, std::string* out);
  // One of `choices`.
  void choice(const std::string& key, std::string* out, const std::vector<std::string>& choices);
  void vec3(const std::string& key, Vec3d* out);                    // [x, y, z]; [x, y] sets z = 0
  void vec3_list(const std::string& key, std::vector<Vec3d>* out);  // [[x, y, z], ...]
  void numbers(const std::string& key, std::vector<double>* out, double min = -1e300,
               double max = 1e300, bool allow_empty = false);
  // A path relative to the file's folder; must exist when `must_exist`.
  void file_path(const std::string& key, std::string* out, bool must_exist = true);
  // Required variants: throw "... is required" when absent.
  void require(const std::string& key) const;

  YamlFields map(const std::string& key);  // a nested mapping (must be one)
  std::vector<YamlFields> list_of_maps(const std::string& key);

  // Throws for the first unknown key, listing the known ones.
  void finish() const;

  // An error about `key` ("" = this mapping) with its location.
  [[noreturn]] void fail(const std::string& key, const std::string& message) const;
  std::string where(const std::string& key) const;  // "FILE:LINE: prefix.key" or "--set ..."
  const std::string& file() const { return file_; }
  std::string dotted(const std::string& key) const;
  YAML::Node node() const { return node_; }

 private:
  YAML::Node get(const std::string& key);
  YAML::Node node_;
  std::string file_, prefix_;
  std::shared_ptr<const std::set<std::string>> overridden_;
  std::set<std::string> used_;
};

// "FILE:LINE" of a node (line 0 when unknown).
long yaml_line(const YAML::Node& n);

}  // namespace motron::scenarios
