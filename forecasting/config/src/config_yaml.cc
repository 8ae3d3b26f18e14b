#include "motron/config/config_yaml.h"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "motron/error.h"
#include "motron/model/config_fields.h"
#include "motron/config/yaml_fields.h"

namespace motron {

namespace {

long line_of(const YAML::Node& n) {
  return scenarios::yaml_line(n);
}

const char* kind_name(ConfigField::Kind k) {
  switch (k) {
    case ConfigField::kDouble:
      return "a number";
    case ConfigField::kInt:
    case ConfigField::kLong:
      return "an integer";
    case ConfigField::kUInt64:
      return "a non-negative integer";
    case ConfigField::kBool:
      return "true or false";
    case ConfigField::kString:
      return "a string";
    case ConfigField::kStringList:
      return "a list of strings";
  }
  return "?";
}

void set_field(const ConfigField& f, const YAML::Node& v, const std::string& section,
               const std::string& path) {
  const std::string where = section + "." + f.name;
  auto bad = [&]() {
    return file_error(path, line_of(v), where + " must be " + kind_name(f.kind));
  };
  try {
    switch (f.kind) {
      case ConfigField::kDouble:
        if (!v.IsScalar()) throw bad();
        *static_cast<double*>(f.ptr) = v.as<double>();
        break;
      case ConfigField::kInt:
        if (!v.IsScalar()) throw bad();
        *static_cast<int*>(f.ptr) = v.as<int>();
        break;
      case ConfigField::kLong:
        if (!v.IsScalar()) throw bad();
        *static_cast<long*>(f.ptr) = v.as<long>();
        break;
      case ConfigField::kUInt64:
        if (!v.IsScalar() || v.Scalar().find('-') != std::string::npos) throw bad();
        *static_cast<unsigned long long*>(f.ptr) = v.as<unsigned long long>();
        break;
      case ConfigField::kBool:
        if (!v.IsScalar()) throw bad();
        *static_cast<bool*>(f.ptr) = v.as<bool>();
        break;
      case ConfigField::kString:
        if (!v.IsScalar()) throw bad();
        *static_cast<std::string*>(f.ptr) = v.as<std::string>();
        break;
      case ConfigField::kStringList: {
        auto& out = *static_cast<std::vector<std::string>*>(f.ptr);
        out.clear();
        if (v.IsScalar()) {  // a single entry may be written without brackets
          out.push_back(v.as<std::string>());
        } else if (v.IsSequence()) {
          for (const YAML::Node& e : v) {
            if (!e.IsScalar())
              throw file_error(path, line_of(e), where + " entries must be strings");
            out.push_back(e.as<std::string>());
          }
        } else if (!v.IsNull()) {
          throw bad();
        }
        break;
      }
    }
  } catch (const YAML::BadConversion&) {
    throw bad();
  }
}

// A section or field name. A key that is a list, a mapping or null (`[a]: 1`, `~: 1`) is refused
// here; yaml-cpp's as<std::string>() would throw its own exception past the caller.
std::string key_name(const YAML::Node& key, const std::string& path, const std::string& what) {
  if (!key.IsScalar()) throw file_error(path, line_of(key), what + " must be a plain name");
  return key.Scalar();
}

// Relative paths are taken relative to the configuration file's folder.
std::string resolve(const std::string& p, const std::filesystem::path& base) {
  if (p.empty()) return p;
  std::filesystem::path fp(p);
  if (fp.is_absolute()) return p;
  return (base / fp).lexically_normal().string();
}

// Returns the node instead of assigning it to a default-constructed one: yaml-cpp 0.7's
// Node::operator= on a default node reads a destroyed temporary (AddressSanitizer reports
// stack-use-after-scope in Node::Type()).
YAML::Node load_yaml(const std::string& text, const std::string& path) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw file_error(path, e.mark.line >= 0 ? e.mark.line + 1 : 0, "YAML: " + e.msg);
  }
}

}  // namespace

ConfigFile parse_config_yaml(const std::string& text, const std::string& path) {
  const YAML::Node root = load_yaml(text, path);
  if (!root.IsMap()) throw file_error(path, 0, "expected the sections 'model:' and 'train:'");

  ConfigFile cfg;
  cfg.path = path;
  std::map<std::string, long> field_lines;  // "section.field" -> line, for range errors
  std::map<std::string, long> section_lines;
  bool seen_model = false, seen_train = false;

  for (auto it = root.begin(); it != root.end(); ++it) {
    const std::string section = key_name(it->first, path, "a section");
    std::vector<ConfigField> fields;
    if (section == "model") {
      fields = model_config_fields(cfg.model);
      seen_model = true;
    } else if (section == "train") {
      fields = train_config_fields(cfg.train);
      seen_train = true;
    } else {
      throw file_error(path, line_of(it->first),
                       "unknown section '" + section + "' (expected 'model' or 'train')");
    }
    section_lines[section] = line_of(it->first);
    // A copy: it->second belongs to a temporary the iterator hands out (a reference would dangle).
    const YAML::Node body = it->second;
    if (!body.IsMap())
      throw file_error(path, line_of(it->first), "section '" + section + "' must be a mapping");
    std::map<std::string, bool> present;
    for (auto kv = body.begin(); kv != body.end(); ++kv) {
      const std::string key = key_name(kv->first, path, "a field of section '" + section + "'");
      const ConfigField* f = nullptr;
      for (const ConfigField& c : fields)
        if (key == c.name) f = &c;
      if (!f) {
        std::string known;
        for (const ConfigField& c : fields)
          known += (known.empty() ? "" : ", ") + std::string(c.name);
        throw file_error(path, line_of(kv->first),
                         "unknown field '" + section + "." + key + "' (known: " + known + ")");
      }
      if (present[key])
        throw file_error(path, line_of(kv->first), "field '" + section + "." + key + "' repeated");
      present[key] = true;
      set_field(*f, kv->second, section, path);
      field_lines[section + "." + key] = line_of(kv->first);
    }
    for (const ConfigField& c : fields)
      if (c.required && !present[c.name])
        throw file_error(
            path, line_of(it->first),
            "missing required field '" + section + "." + c.name + "' (" + c.help + ")");
  }
  if (!seen_model) throw file_error(path, 0, "missing section 'model:'");
  if (!seen_train) throw file_error(path, 0, "missing section 'train:'");

  for (const ConfigProblem& p : check_config(cfg.model, cfg.train)) {
    const std::string key = p.section + "." + p.field;
    const auto fl = field_lines.find(key);
    const long line = fl != field_lines.end() ? fl->second : section_lines[p.section];
    throw file_error(path, line, key + " " + p.message);
  }

  const std::filesystem::path base = std::filesystem::path(path).parent_path();
  for (std::string& d : cfg.train.train_data) d = resolve(d, base);
  for (std::string& d : cfg.train.val_data) d = resolve(d, base);
  // A skeleton given as a file path is relative to the config too; built-in names stay.
  if (cfg.model.skeleton.find('/') != std::string::npos ||
      cfg.model.skeleton.find('.') != std::string::npos)
    cfg.model.skeleton = resolve(cfg.model.skeleton, base);
  return cfg;
}

ConfigFile load_config_yaml(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw file_error(path, 0, "cannot open configuration file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_config_yaml(ss.str(), path);
}

}  // namespace motron
