#include "motron/config/yaml_fields.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "motron/config/split.h"
#include "motron/error.h"

namespace motron::scenarios {

namespace fs = std::filesystem;

long yaml_line(const YAML::Node& n) {
  return n.IsDefined() && n.Mark().line >= 0 ? n.Mark().line + 1 : 0;
}

YAML::Node parse_yaml_text(const std::string& text, const std::string& path) {
  try {
    YAML::Node n = YAML::Load(text);
    if (!n.IsMap()) throw file_error(path, yaml_line(n), "the file must be a YAML mapping");
    return n;
  } catch (const YAML::Exception& e) {
    throw file_error(path, e.mark.line >= 0 ? e.mark.line + 1 : 0, "YAML: " + e.msg);
  }
}

YAML::Node load_yaml_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw file_error(path, 0, "cannot open the file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_yaml_text(ss.str(), path);
}

namespace {

bool all_digits(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s)
    if (c < '0' || c > '9') return false;
  return true;
}

}  // namespace

std::set<std::string> apply_overrides(YAML::Node root, const std::vector<std::string>& overrides) {
  std::set<std::string> keys;
  for (const std::string& o : overrides) {
    const size_t eq = o.find('=');
    if (eq == std::string::npos || eq == 0)
      throw Error("--set " + o + ": expected FIELD=VALUE (for example safety.samples=64)");
    const std::string key = o.substr(0, eq), text = o.substr(eq + 1);
    YAML::Node value;
    try {
      value = YAML::Load(text);
    } catch (const YAML::Exception& e) {
      throw Error("--set " + o + ": the value is not valid YAML: " + e.msg);
    }
    const std::vector<std::string> parts = config::split_fields(key, '.');
    // Walk with fresh node handles: yaml-cpp's operator= on a handle would rebind, not assign.
    std::vector<YAML::Node> chain{root};
    for (size_t i = 0; i + 1 < parts.size(); ++i) {
      YAML::Node cur = chain.back();
      YAML::Node next;
      if (cur.IsSequence() && all_digits(parts[i])) {
        const size_t idx = std::stoul(parts[i]);
        if (idx >= cur.size())
          throw Error("--set " + o + ": " + parts[i] + " is past the end of the list");
        next = cur[idx];
      } else if (cur.IsMap() || !cur.IsDefined() || cur.IsNull()) {
        next = cur[parts[i]];
      } else {
        throw Error("--set " + o + ": " + parts[i] + " is not inside a mapping");
      }
      chain.push_back(next);
    }
    YAML::Node parent = chain.back();
    const std::string& last = parts.back();
    if (parent.IsSequence() && all_digits(last)) {
      const size_t idx = std::stoul(last);
      if (idx >= parent.size())
        throw Error("--set " + o + ": " + last + " is past the end of the list");
      parent[idx] = value;
    } else if (parent.IsMap() || !parent.IsDefined() || parent.IsNull()) {
      parent[last] = value;
    } else {  // yaml-cpp would throw BadSubscript (found by fuzz/fuzz_study_yaml)
      throw Error("--set " + o + ": " + last + " is not inside a mapping");
    }
    keys.insert(key);
  }
  return keys;
}

YamlFields::YamlFields(YAML::Node node, std::string file, std::string prefix,
                       std::shared_ptr<const std::set<std::string>> overridden)
    : node_(node),
      file_(std::move(file)),
      prefix_(std::move(prefix)),
      overridden_(std::move(overridden)) {
  if (node_.IsDefined() && !node_.IsNull() && !node_.IsMap())
    fail("", "must be a mapping of fields");
  // yaml-cpp keeps one of two equal keys silently; a repeated field is a mistake to report.
  if (node_.IsMap()) {
    std::set<std::string> seen;
    for (auto it = node_.begin(); it != node_.end(); ++it) {
      const std::string k = it->first.Scalar();
      if (!seen.insert(k).second)
        throw Error(file_ +
                    (yaml_line(it->first) > 0 ? ":" + std::to_string(yaml_line(it->first)) : "") +
                    ": " + dotted(k) + " is given twice");
    }
  }
}

std::string YamlFields::dotted(const std::string& key) const {
  if (key.empty()) return prefix_.empty() ? "(top level)" : prefix_;
  return prefix_.empty() ? key : prefix_ + "." + key;
}

std::string YamlFields::where(const std::string& key) const {
  const std::string d = dotted(key);
  if (overridden_)
    for (const std::string& o : *overridden_)
      if (d == o || d.rfind(o + ".", 0) == 0 || o.rfind(d + ".", 0) == 0)
        return file_ + ": --set " + o + ": " + d;
  long line = 0;
  if (!key.empty() && node_.IsMap() && node_[key].IsDefined()) line = yaml_line(node_[key]);
  if (line == 0) line = yaml_line(node_);
  return (line > 0 ? file_ + ":" + std::to_string(line) : file_) + ": " + d;
}

void YamlFields::fail(const std::string& key, const std::string& message) const {
  throw Error(where(key) + " " + message);
}

bool YamlFields::has(const std::string& key) const {
  return node_.IsMap() && node_[key].IsDefined() && !node_[key].IsNull();
}

YAML::Node YamlFields::get(const std::string& key) {
  used_.insert(key);
  if (!node_.IsMap()) return YAML::Node();
  return node_[key];
}

void YamlFields::require(const std::string& key) const {
  if (!has(key)) fail(key, "is required");
}

void YamlFields::number(const std::string& key, double* out, double min, double max) {
  YAML::Node v = get(key);
  if (!v.IsDefined() || v.IsNull()) return;
  double x = 0;
  if (!v.IsScalar() || !YAML::convert<double>::decode(v, x) || !std::isfinite(x))
    fail(key, "must be a number");
  if (x < min || x > max) {
    std::ostringstream os;
    os << "must be in [" << min << ", " << max << "], not " << x;
    fail(key, os.str());
  }
  *out = x;
}

void YamlFields::integer(const std::string& key, int* out, int min, int max) {
  YAML::Node v = get(key);
  if (!v.IsDefined() || v.IsNull()) return;
  long long x = 0;
  if (!v.IsScalar() || !YAML::convert<long long>::decode(v, x)) fail(key, "must be an integer");
  if (x < min || x > max)
    fail(key, "must be an integer in [" + std::to_string(min) + ", " + std::to_string(max) +
                  "], not " + std::to_string(x));
  *out = int(x);
}

void YamlFields::uint64(const std::string& key, uint64_t* out) {
  YAML::Node v = get(key);
  if (!v.IsDefined() || v.IsNull()) return;
  unsigned long long x = 0;
  if (!v.IsScalar() || v.Scalar().find('-') != std::string::npos ||
      !YAML::convert<unsigned long long>::decode(v, x))
    fail(key, "must be a non-negative integer");
  *out = x;
}

void YamlFields::boolean(const std::string& key, bool* out) {
  YAML::Node v = get(key);
  if (!v.IsDefined() || v.IsNull()) return;
  bool x = false;
  if (!v.IsScalar() || !YAML::convert<bool>::decode(v, x)) fail(key, "must be true or false");
  *out = x;
}

void YamlFields::string(const std::string& key, std::string* out) {
  YAML::Node v = get(key);
  if (!v.IsDefined() || v.IsNull()) return;
  if (!v.IsScalar()) fail(key, "must be a string");
  *out = v.Scalar();
}

void YamlFields::choice(const std::string& key, std::string* out,
                        const std::vector<std::string>& choices) {
  std::string s = *out;
  string(key, &s);
  for (const std::string& c : choices)
    if (s == c) {
      *out = s;
      return;
    }
  std::string list;
  for (const std::string& c : choices) list += (list.empty() ? "" : ", ") + c;
  fail(key, "must be one of " + list + ", not '" + s + "'");
}

void YamlFields::vec3(const std::string& key, Vec3d* out) {
  YAML::Node v = get(key);
  if (!v.IsDefined() || v.IsNull()) return;
  if (!v.IsSequence() || (v.size() != 2 && v.size() != 3))
    fail(key, "must be a list of 2 or 3 numbers [x, y, z] (metres)");
  Vec3d x = Vec3d::Zero();
  for (size_t i = 0; i < v.size(); ++i)
    if (!v[i].IsScalar() || !YAML::convert<double>::decode(v[i], x[int(i)]) ||
        !std::isfinite(x[int(i)]))
      fail(key, "must be a list of numbers");
  *out = x;
}

void YamlFields::vec3_list(const std::string& key, std::vector<Vec3d>* out) {
  YAML::Node v = get(key);
  if (!v.IsDefined() || v.IsNull()) return;
  if (!v.IsSequence()) fail(key, "must be a list of points [[x, y, z], ...] (metres)");
  std::vector<Vec3d> pts;
  for (size_t k = 0; k < v.size(); ++k) {
    const YAML::Node& e = v[k];
    Vec3d x = Vec3d::Zero();
    if (!e.IsSequence() || e.size() != 3)
      fail(key, "entry " + std::to_string(k) + " must be a list of 3 numbers [x, y, z] (metres)");
    for (size_t i = 0; i < 3; ++i)
      if (!e[i].IsScalar() || !YAML::convert<double>::decode(e[i], x[int(i)]) ||
          !std::isfinite(x[int(i)]))
        fail(key, "entry " + std::to_string(k) + " must be a list of numbers");
    pts.push_back(x);
  }
  *out = pts;
}

void YamlFields::numbers(const std::string& key, std::vector<double>* out, double min, double max,
                         bool allow_empty) {
  YAML::Node v = get(key);
  if (!v.IsDefined() || v.IsNull()) return;
  std::vector<double> x;
  if (v.IsScalar()) {
    double d = 0;
    if (!YAML::convert<double>::decode(v, d)) fail(key, "must be a number or a list of numbers");
    x.push_back(d);
  } else if (v.IsSequence()) {
    for (const YAML::Node& e : v) {
      double d = 0;
      if (!e.IsScalar() || !YAML::convert<double>::decode(e, d) || !std::isfinite(d))
        fail(key, "must be a list of numbers");
      x.push_back(d);
    }
  } else {
    fail(key, "must be a list of numbers");
  }
  if (x.empty() && !allow_empty) fail(key, "must not be empty");
  for (double d : x)
    if (d < min || d > max) {
      std::ostringstream os;
      os << "entries must be in [" << min << ", " << max << "], not " << d;
      fail(key, os.str());
    }
  *out = x;
}

void YamlFields::file_path(const std::string& key, std::string* out, bool must_exist) {
  std::string s;
  string(key, &s);
  if (s.empty()) return;
  fs::path p(s);
  if (p.is_relative()) p = fs::path(file_).parent_path() / p;
  const std::string resolved = p.lexically_normal().string();
  // The error_code form: a name the system cannot even look up (too long, a loop of links) is a
  // bad field like a missing file, not a std::filesystem exception.
  std::error_code ec;
  if (must_exist && !fs::exists(resolved, ec))
    fail(key, ec ? "names a file that cannot be looked up (" + ec.message() + "): " + resolved
                 : "names a file that does not exist: " + resolved);
  *out = resolved;
}

YamlFields YamlFields::map(const std::string& key) {
  YAML::Node v = get(key);
  if (v.IsDefined() && !v.IsNull() && !v.IsMap()) fail(key, "must be a mapping of fields");
  return YamlFields(v, file_, dotted(key), overridden_);
}

std::vector<YamlFields> YamlFields::list_of_maps(const std::string& key) {
  YAML::Node v = get(key);
  std::vector<YamlFields> out;
  if (!v.IsDefined() || v.IsNull()) return out;
  if (!v.IsSequence()) fail(key, "must be a list");
  for (size_t i = 0; i < v.size(); ++i) {
    if (!v[i].IsMap())
      throw Error(file_ + ":" + std::to_string(yaml_line(v[i])) + ": " + dotted(key) + "." +
                  std::to_string(i) + " must be a mapping of fields");
    out.emplace_back(v[i], file_, dotted(key) + "." + std::to_string(i), overridden_);
  }
  return out;
}

void YamlFields::finish() const {
  if (!node_.IsMap()) return;
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const std::string k = it->first.Scalar();
    if (used_.count(k)) continue;
    std::string known;
    for (const std::string& u : used_) known += (known.empty() ? "" : ", ") + u;
    throw Error(
        (yaml_line(it->first) > 0 ? file_ + ":" + std::to_string(yaml_line(it->first)) : file_) +
        ": " + dotted(k) + " is not a known field" +
        (known.empty() ? std::string() : " (known here: " + known + ")"));
  }
}

}  // namespace motron::scenarios
