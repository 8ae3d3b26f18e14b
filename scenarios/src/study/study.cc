#include "motron/scenarios/study/study.h"

#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "motron/atomic_file.h"
#include "motron/config/yaml_fields.h"
#include "motron/error.h"
#include "motron/io/file_bytes.h"
#include "motron/model/checkpoint.h"
#include "motron/scenarios/scenario/scenario_yaml.h"

namespace motron::scenarios {

namespace fs = std::filesystem;

namespace {

// One sweep dimension: a grid field, a zip group (several fields stepping together) or the
// seeds. `values[k][j]` is field k's j-th value.
struct Dim {
  std::vector<std::string> keys;
  std::vector<long> lines;
  std::vector<std::string> where;  // "grid.KEY", "zip.0.KEY", "seeds"
  std::vector<std::vector<std::string>> values;
  size_t size() const { return values.empty() ? 0 : values[0].size(); }
};

std::string flow_text(const YAML::Node& n) {
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

std::string loc(const std::string& file, long line) {
  return line > 0 ? file + ":" + std::to_string(line) : file;
}

// A list of sweep values; refuses scalars, mappings and empty lists.
std::vector<std::string> sweep_values(const YAML::Node& v, const std::string& file, long line,
                                      const std::string& what) {
  if (!v.IsSequence())
    throw Error(loc(file, line) + ": " + what + " must be a list of values, e.g. [0.1, 0.3]");
  if (v.size() == 0) throw Error(loc(file, line) + ": " + what + " must not be an empty list");
  std::vector<std::string> out;
  for (const YAML::Node& e : v) out.push_back(flow_text(e));
  return out;
}

Dim read_grid_field(const YAML::Node& key, const YAML::Node& value, const std::string& file) {
  Dim d;
  d.keys.push_back(key.Scalar());
  d.lines.push_back(yaml_line(key));
  d.where.push_back("grid." + key.Scalar());
  d.values.push_back(sweep_values(value, file, yaml_line(key), d.where.back()));
  return d;
}

Dim read_zip_group(const YAML::Node& group, const std::string& file, const std::string& prefix) {
  if (!group.IsMap() || group.size() == 0)
    throw Error(loc(file, yaml_line(group)) + ": " + prefix +
                " must be a mapping of fields to equally long lists");
  Dim d;
  for (auto it = group.begin(); it != group.end(); ++it) {
    const std::string key = it->first.Scalar(), where = prefix + "." + key;
    const long line = yaml_line(it->first);
    std::vector<std::string> vals = sweep_values(it->second, file, line, where);
    if (!d.values.empty() && vals.size() != d.size())
      throw Error(loc(file, line) + ": " + where + " has " + std::to_string(vals.size()) +
                  " values but " + d.where[0] + " has " + std::to_string(d.size()) +
                  " (zipped lists must have the same length)");
    d.keys.push_back(key);
    d.lines.push_back(line);
    d.where.push_back(where);
    d.values.push_back(std::move(vals));
  }
  return d;
}

std::vector<Dim> read_dims(YamlFields& f, const std::string& file) {
  std::vector<Dim> dims;
  YAML::Node grid = f.map("grid").node();
  if (grid.IsMap())
    for (auto it = grid.begin(); it != grid.end(); ++it)
      dims.push_back(read_grid_field(it->first, it->second, file));
  if (f.has("zip")) {
    const std::vector<YamlFields> groups = f.list_of_maps("zip");
    for (size_t i = 0; i < groups.size(); ++i)
      dims.push_back(read_zip_group(groups[i].node(), file, "zip." + std::to_string(i)));
  }
  if (f.has("seeds")) {
    const YAML::Node s = f.node()["seeds"];
    Dim d;
    d.keys = {"seed"};
    d.lines = {yaml_line(s)};
    d.where = {"seeds"};
    d.values = {sweep_values(s, file, yaml_line(s), "seeds")};
    std::vector<double> check;
    f.numbers("seeds", &check, 0);  // marks the key used; numbers only
    for (const std::string& v : d.values[0])
      if (v.empty() || v.find_first_not_of("0123456789") != std::string::npos)
        throw Error(loc(file, yaml_line(s)) + ": seeds must be non-negative integers, not '" + v +
                    "'");
    dims.push_back(d);
  }
  return dims;
}

// Short file-name-safe text for a value: a path becomes its stem, other characters '_'.
std::string label_part(std::string v) {
  if (v.size() >= 2 && (v.front() == '"' || v.front() == '\'')) v = v.substr(1, v.size() - 2);
  if (v.find('/') != std::string::npos) {
    v = fs::path(v).filename().string();
    v = v.substr(0, v.find('.'));
  }
  std::string out;
  for (char c : v) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '.' || c == '-' || c == '+';
    if (ok)
      out += c;
    else if (!out.empty() && out.back() != '_')
      out += '_';
  }
  while (!out.empty() && out.back() == '_') out.pop_back();
  return out;
}

std::string run_id(int index, int total, const std::vector<std::string>& values) {
  int width = 4;
  for (int n = total - 1; n >= 10000; n /= 10) ++width;
  std::string num = std::to_string(index);
  std::string id = "r" + std::string(size_t(std::max(0, width - int(num.size()))), '0') + num;
  std::string label;
  for (const std::string& v : values) {
    const std::string p = label_part(v);
    if (!p.empty()) label += (label.empty() ? "" : "_") + p;
  }
  if (label.size() > 48) label.resize(48);
  while (!label.empty() && (label.back() == '_' || label.back() == '.')) label.pop_back();
  return label.empty() ? id : id + "-" + label;
}

// Where in the study file a scenario error comes from: the longest study field named in it.
struct FieldLoc {
  std::string key, where;
  long line = 0;
};

const FieldLoc* blame(const std::vector<FieldLoc>& fields, const std::string& message) {
  const FieldLoc* best = nullptr;
  for (const FieldLoc& f : fields) {
    size_t pos = message.find(f.key);
    while (pos != std::string::npos) {
      const size_t end = pos + f.key.size();
      const bool bounded = end == message.size() || message[end] == ':' || message[end] == ' ' ||
                           message[end] == '=';
      if (bounded && (!best || f.key.size() > best->key.size())) best = &f;
      pos = message.find(f.key, pos + 1);
    }
  }
  return best;
}

void read_report(YamlFields f, StudyReportSpec* r) {
  f.string("occlusion", &r->occlusion);
  f.string("clip", &r->clip);
  f.string("family", &r->family);
  f.string("pareto", &r->pareto);
  f.boolean("video", &r->video);
  f.integer("video_run", &r->video_run, -1);
  f.finish();
}

void check_report_field(YamlFields& f, const Study& st, const std::string& key,
                        const std::string& value) {
  if (value.empty()) return;
  for (const std::string& s : st.fields)
    if (s == value) return;
  throw Error(f.where("report") + "." + key + " names '" + value +
              "', which is not a swept field of the study");
}

std::string default_field(const Study& st, const std::string& contains, bool prefix) {
  for (const std::string& s : st.fields)
    if (prefix ? s.rfind(contains, 0) == 0 : s.find(contains) != std::string::npos) return s;
  return "";
}

// The study file's top-level keys: all known (the nested ones are checked as they are read).
void check_study_keys(const YAML::Node& root, const std::string& path) {
  for (auto it = root.begin(); it != root.end(); ++it) {
    const std::string k = it->first.Scalar();
    if (k != "name" && k != "base" && k != "overrides" && k != "grid" && k != "zip" &&
        k != "seeds" && k != "report")
      throw Error(loc(path, yaml_line(it->first)) + ": " + k +
                  " is not a known field (known here: base, grid, name, overrides, report, seeds, "
                  "zip)");
  }
}

// The fixed overrides into st->fixed, with their lines for messages.
void read_fixed(YamlFields& f, Study* st, std::vector<FieldLoc>* locs) {
  YAML::Node ov = f.map("overrides").node();
  if (!ov.IsMap()) return;
  for (auto it = ov.begin(); it != ov.end(); ++it) {
    st->fixed.push_back(it->first.Scalar() + "=" + flow_text(it->second));
    locs->push_back({it->first.Scalar(), "overrides." + it->first.Scalar(), yaml_line(it->first)});
  }
}

// The swept fields into st->fields, in column order; a field set twice (fixed and swept, or
// swept twice) is refused, naming both places.
void add_swept_fields(const std::vector<Dim>& dims, const std::string& path,
                      std::vector<FieldLoc>* locs, Study* st) {
  for (const Dim& d : dims)
    for (size_t k = 0; k < d.keys.size(); ++k) {
      for (const FieldLoc& l : *locs)
        if (l.key == d.keys[k])
          throw Error(loc(path, d.lines[k]) + ": " + d.where[k] + ": " + d.keys[k] +
                      " is already set by " + l.where + " (line " + std::to_string(l.line) + ")");
      locs->push_back({d.keys[k], d.where[k], d.lines[k]});
      st->fields.push_back(d.keys[k]);
    }
}

// Run i of the full product (last dimension fastest): its values, overrides and id.
StudyRun expand_run(size_t i, size_t total, const std::vector<Dim>& dims, const Study& st) {
  StudyRun r;
  r.index = int(i);
  r.overrides = st.fixed;
  size_t rest = i;
  std::vector<size_t> pick(dims.size());
  for (size_t d = dims.size(); d-- > 0;) {
    pick[d] = rest % dims[d].size();
    rest /= dims[d].size();
  }
  for (size_t d = 0; d < dims.size(); ++d)
    for (size_t k = 0; k < dims[d].keys.size(); ++k) {
      r.values.push_back(dims[d].values[k][pick[d]]);
      r.overrides.push_back(dims[d].keys[k] + "=" + dims[d].values[k][pick[d]]);
    }
  r.id = run_id(int(i), int(total), r.values);
  return r;
}

// `file` among the inputs, absolute, once (first use first).
void add_input(const std::string& file, std::vector<std::string>* inputs) {
  const std::string p = fs::absolute(file).lexically_normal().string();
  if (std::find(inputs->begin(), inputs->end(), p) == inputs->end()) inputs->push_back(p);
}

// Reads run r's scenario (the base with the run's overrides): its forecaster, rule, task and
// seed, and the files it reads into *inputs. A scenario error is rethrown at the study field it
// names (blame), else at the run.
void describe_run(const YAML::Node& base, const Study& st, const std::vector<FieldLoc>& locs,
                  StudyRun* r, std::vector<std::string>* inputs) {
  try {
    YAML::Node tree = YAML::Clone(base);
    const std::set<std::string> keys = apply_overrides(tree, r->overrides);
    const Scenario s = parse_scenario(tree, st.base_path, keys);
    r->forecaster = forecaster_name(s.forecaster.kind);
    // Motron's two occluded-input conventions are different forecasters in the report.
    if (s.forecaster.kind == ForecasterKind::kMotron &&
        s.forecaster.occluded_input == OccludedInput::kHoldLastVisible)
      r->forecaster += " (last seen)";
    r->safety = safety_rule_name(s.safety.rule);
    r->task = task_name(s.robot.task);
    r->seed = s.seed;
    add_input(s.human.clip, inputs);
    for (const ClipSegmentSpec& g : s.human.sequence) add_input(g.clip, inputs);
    if (s.human.humanoid != "auto") add_input(s.human.humanoid, inputs);
    add_input(s.robot.model, inputs);
    if (s.forecaster.kind == ForecasterKind::kMotron) add_input(s.forecaster.checkpoint, inputs);
  } catch (const Error& e) {
    const std::string msg = e.what();
    const FieldLoc* b = blame(locs, msg);
    std::string value;
    for (size_t k = 0; b && k < st.fields.size(); ++k)
      if (st.fields[k] == b->key) value = " = " + r->values[k];
    if (b)
      throw Error(loc(st.path, b->line) + ": " + b->where + value + " (run " + r->id + "): " + msg);
    throw Error(st.path + ": run " + r->id + ": " + msg);
  }
}

// The report's fields: defaults from the swept fields, then (when the study has a report
// mapping) every named field checked against them.
void finish_report(YamlFields& f, size_t total, Study* st) {
  if (st->report.occlusion.empty()) st->report.occlusion = default_field(*st, "occlusion", false);
  if (st->report.clip.empty()) st->report.clip = default_field(*st, "human.", true);
  if (!f.has("report")) return;
  check_report_field(f, *st, "occlusion", st->report.occlusion);
  check_report_field(f, *st, "clip", st->report.clip);
  check_report_field(f, *st, "family", st->report.family);
  check_report_field(f, *st, "pareto", st->report.pareto);
  if (st->report.video_run >= int(total))
    throw Error(f.where("report") + ".video_run must be below the number of runs (" +
                std::to_string(total) + ")");
}

}  // namespace

std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

Study load_study(const std::string& path) {
  YAML::Node root = load_yaml_file(path);
  check_study_keys(root, path);
  YamlFields f(root, path, "");
  Study st;
  st.path = path;
  st.name = fs::path(path).stem().string();
  f.string("name", &st.name);
  f.require("base");
  f.string("base", &st.base);
  f.file_path("base", &st.base_path);
  st.base_path = fs::absolute(st.base_path).lexically_normal().string();

  // Fixed overrides and the swept fields, with their lines for messages.
  std::vector<FieldLoc> locs;
  read_fixed(f, &st, &locs);
  const std::vector<Dim> dims = read_dims(f, path);
  if (f.has("report")) read_report(f.map("report"), &st.report);
  add_swept_fields(dims, path, &locs, &st);

  // The full product, each run's scenario read to know what it runs and reads.
  size_t total = 1;
  for (const Dim& d : dims) total *= d.size();
  if (total > 1000000) throw Error(path + ": the study expands to more than a million runs");
  const YAML::Node base = load_yaml_file(st.base_path);
  std::vector<std::string> inputs;  // the files the runs read, first use first
  for (size_t i = 0; i < total; ++i) {
    StudyRun r = expand_run(i, total, dims, st);
    describe_run(base, st, locs, &r, &inputs);
    st.runs.push_back(std::move(r));
  }

  finish_report(f, total, &st);
  f.finish();
  for (const std::string& p : inputs) st.inputs.push_back(fingerprint_file(p));
  return st;
}

// ---- input fingerprints ----

InputFile fingerprint_file(const std::string& path) {
  InputFile f;
  f.path = path;
  struct stat sb {};
  std::FILE* in = std::fopen(path.c_str(), "rb");
  if (!in || fstat(fileno(in), &sb) != 0) {
    if (in) std::fclose(in);
    throw Error(path + ": cannot read this input file of the study");
  }
  f.digest = 0xcbf29ce484222325ull;  // FNV-1a 64 offset basis
  f.has_digest = true;
  std::vector<unsigned char> buf(size_t(1) << 20);
  size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), in)) > 0) {
    f.crc32 = crc32(buf.data(), n, f.crc32);
    for (size_t i = 0; i < n; ++i) f.digest = (f.digest ^ buf[i]) * 0x100000001b3ull;
    f.size += static_cast<long long>(n);
  }
  const bool bad = std::ferror(in) != 0;
  std::fclose(in);
  if (bad) throw Error(path + ": read error while fingerprinting this input file of the study");
  std::tm tm{};
  gmtime_r(&sb.st_mtim.tv_sec, &tm);
  char when[64];
  std::snprintf(when, sizeof when, "%04d-%02d-%02dT%02d:%02d:%02d.%09ldZ", tm.tm_year + 1900,
                tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec,
                static_cast<long>(sb.st_mtim.tv_nsec));
  f.mtime = when;
  return f;
}

namespace {

// An input's path relative to the study's base scenario folder: the same file on another
// machine (or the study folder moved with its inputs) has the same key.
std::string input_key(const Study& st, const InputFile& f) {
  if (st.base_path.empty()) return f.path;
  return fs::path(f.path).lexically_relative(fs::path(st.base_path).parent_path()).string();
}

std::string crc_text(uint32_t c) {
  char b[16];
  std::snprintf(b, sizeof b, "%08x", c);
  return b;
}

std::string digest_text(uint64_t d) {
  char b[24];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(d));
  return b;
}

// The inverse of crc_text and digest_text: a field of `min` to `max` hexadecimal digits and
// nothing else (std::stoul alone took "12ab zz" as 0x12ab).
uint64_t parse_hex_field(const std::string& text, const char* field, size_t min, size_t max,
                         const std::string& where) {
  const bool hex =
      text.size() >= min && text.size() <= max &&
      std::all_of(text.begin(), text.end(), [](unsigned char c) { return std::isxdigit(c) != 0; });
  if (!hex)
    throw Error(
        where + ": not a study plan (an input's " + field + " '" + text + "' is not " +
        (min == max ? std::to_string(max) : std::to_string(min) + " to " + std::to_string(max)) +
        " hexadecimal digits)");
  return std::stoull(text, nullptr, 16);
}

}  // namespace

std::string input_difference(const Study& recorded, const Study& now) {
  // Plans written before inputs were recorded have none: nothing to compare.
  if (recorded.inputs.empty()) return "";
  for (const InputFile& a : recorded.inputs) {
    const InputFile* match = nullptr;
    for (const InputFile& b : now.inputs)
      if (input_key(recorded, a) == input_key(now, b)) match = &b;
    if (!match)
      return a.path +
             " is an input of the recorded study plan but not of this one: the runs "
             "would not read the same files";
    const InputFile& b = *match;
    // Plans from before the digest compare the plain CRC-32 (blind to our own binary files).
    const bool digests = a.has_digest && b.has_digest;
    const bool same = a.size == b.size && (digests ? a.digest == b.digest : a.crc32 == b.crc32);
    if (same) continue;
    const auto hash = [&](const InputFile& f) {
      return digests ? ", FNV-1a " + digest_text(f.digest) : ", CRC-32 " + crc_text(f.crc32);
    };
    return b.path + " has changed since the study plan recorded it (" + std::to_string(a.size) +
           " bytes" + hash(a) + ", modified " + a.mtime + "; now " + std::to_string(b.size) +
           " bytes" + hash(b) + ", modified " + b.mtime +
           "): the folder's runs would mix two versions of it";
  }
  for (const InputFile& b : now.inputs) {
    bool recorded_too = false;
    for (const InputFile& a : recorded.inputs)
      recorded_too = recorded_too || input_key(recorded, a) == input_key(now, b);
    if (!recorded_too)
      return b.path +
             " is an input of this study but not of the recorded study plan: the runs "
             "would not read the same files";
  }
  return "";
}

std::string inputs_changed_since(const Study& study) {
  Study now;
  now.base_path = study.base_path;
  for (const InputFile& f : study.inputs) {
    try {
      now.inputs.push_back(fingerprint_file(f.path));
    } catch (const Error& e) {
      return std::string(e.what()) + " (it was there when the study started)";
    }
  }
  return input_difference(study, now);
}

// ---- plan.yaml ----

namespace {

std::string plan_text(const Study& st, bool with_paths) {
  YAML::Emitter e;
  e << YAML::BeginMap;
  e << YAML::Key << "study" << YAML::Value << st.name;
  e << YAML::Key << "base" << YAML::Value << st.base;
  e << YAML::Key << "fields" << YAML::Value << YAML::Flow << st.fields;
  e << YAML::Key << "fixed" << YAML::Value << YAML::Flow << st.fixed;
  e << YAML::Key << "report" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "occlusion" << YAML::Value << st.report.occlusion;
  e << YAML::Key << "clip" << YAML::Value << st.report.clip;
  if (!st.report.family.empty()) e << YAML::Key << "family" << YAML::Value << st.report.family;
  if (!st.report.pareto.empty()) e << YAML::Key << "pareto" << YAML::Value << st.report.pareto;
  e << YAML::Key << "video" << YAML::Value << st.report.video;
  e << YAML::Key << "video_run" << YAML::Value << st.report.video_run;
  e << YAML::EndMap;
  e << YAML::Key << "runs" << YAML::Value << YAML::BeginSeq;
  for (const StudyRun& r : st.runs) {
    e << YAML::BeginMap;
    e << YAML::Key << "id" << YAML::Value << r.id;
    e << YAML::Key << "values" << YAML::Value << YAML::Flow << r.values;
    e << YAML::Key << "overrides" << YAML::Value << YAML::Flow << r.overrides;
    e << YAML::Key << "forecaster" << YAML::Value << r.forecaster;
    e << YAML::Key << "safety" << YAML::Value << r.safety;
    e << YAML::Key << "task" << YAML::Value << r.task;
    e << YAML::Key << "seed" << YAML::Value << r.seed;
    e << YAML::EndMap;
  }
  e << YAML::EndSeq;
  if (with_paths) {
    e << YAML::Key << "paths" << YAML::Value << YAML::BeginMap;
    e << YAML::Key << "study_file" << YAML::Value << st.path;
    e << YAML::Key << "base_file" << YAML::Value << st.base_path;
    e << YAML::EndMap;
    // Compared apart from the plan (input_difference), with a message naming the file.
    e << YAML::Key << "inputs" << YAML::Value << YAML::BeginSeq;
    for (const InputFile& f : st.inputs) {
      e << YAML::BeginMap;
      e << YAML::Key << "file" << YAML::Value << f.path;
      e << YAML::Key << "size" << YAML::Value << f.size;
      e << YAML::Key << "mtime" << YAML::Value << f.mtime;
      e << YAML::Key << "crc32" << YAML::Value << crc_text(f.crc32);
      if (f.has_digest) e << YAML::Key << "fnv1a64" << YAML::Value << digest_text(f.digest);
      e << YAML::EndMap;
    }
    e << YAML::EndSeq;
  }
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

std::vector<std::string> strings(const YAML::Node& n) {
  std::vector<std::string> out;
  for (const YAML::Node& e : n) out.push_back(e.Scalar());
  return out;
}

}  // namespace

std::string study_plan_text(const Study& study) {
  return plan_text(study, true);
}

bool same_plan(const Study& a, const Study& b) {
  return plan_text(a, false) == plan_text(b, false);
}

Study parse_study_plan(const std::string& text, const std::string& where) {
  try {
    const YAML::Node n = YAML::Load(text);
    Study st;
    st.name = n["study"].Scalar();
    st.base = n["base"].Scalar();
    st.fields = strings(n["fields"]);
    st.fixed = strings(n["fixed"]);
    const YAML::Node rep = n["report"];
    st.report.occlusion = rep["occlusion"].Scalar();
    st.report.clip = rep["clip"].Scalar();
    if (rep["family"]) st.report.family = rep["family"].Scalar();
    if (rep["pareto"]) st.report.pareto = rep["pareto"].Scalar();
    st.report.video = rep["video"].as<bool>();
    st.report.video_run = rep["video_run"].as<int>();
    int i = 0;
    for (const YAML::Node& r : n["runs"]) {
      StudyRun run;
      run.index = i++;
      run.id = r["id"].Scalar();
      run.values = strings(r["values"]);
      run.overrides = strings(r["overrides"]);
      run.forecaster = r["forecaster"].Scalar();
      run.safety = r["safety"].Scalar();
      run.task = r["task"].Scalar();
      run.seed = r["seed"].as<unsigned long long>();
      st.runs.push_back(run);
    }
    if (n["paths"]) {
      st.path = n["paths"]["study_file"].Scalar();
      st.base_path = n["paths"]["base_file"].Scalar();
    }
    // Plans written before inputs were recorded have none: nothing to compare.
    for (const YAML::Node& f : n["inputs"]) {
      InputFile in;
      in.path = f["file"].Scalar();
      in.size = f["size"].as<long long>();
      in.mtime = f["mtime"].Scalar();
      in.crc32 = static_cast<uint32_t>(parse_hex_field(f["crc32"].Scalar(), "crc32", 1, 8, where));
      if (f["fnv1a64"]) {
        in.digest = parse_hex_field(f["fnv1a64"].Scalar(), "fnv1a64", 16, 16, where);
        in.has_digest = true;
      }
      st.inputs.push_back(in);
    }
    return st;
  } catch (const YAML::Exception& e) {
    throw Error(where + ": not a study plan (" + e.msg + ")");
  } catch (const std::logic_error& e) {
    throw Error(where + ": not a study plan (" + e.what() + ")");
  }
}

Study load_study_plan(const std::string& dir) {
  const std::string p = (fs::path(dir) / "plan.yaml").string();
  if (!fs::exists(p))
    throw Error(dir + ": not a study folder (no plan.yaml; `motron-sim study` writes it)");
  return parse_study_plan(read_file_bytes_if_present(p), p);
}

// ---- shards ----

Shard parse_shard(const std::string& text) {
  Shard s;
  if (text.empty()) return s;
  if (text == "slurm") {
    const char* id = std::getenv("SLURM_ARRAY_TASK_ID");
    const char* count = std::getenv("SLURM_ARRAY_TASK_COUNT");
    const char* min = std::getenv("SLURM_ARRAY_TASK_MIN");
    if (!id || !count)
      throw Error(
          "--shard slurm: SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT are not set "
          "(run it inside an sbatch --array job)");
    const long i = std::strtol(id, nullptr, 10) - (min ? std::strtol(min, nullptr, 10) : 0);
    s.count = int(std::strtol(count, nullptr, 10));
    s.index = int(i) + 1;
  } else {
    const size_t slash = text.find('/');
    char* end = nullptr;
    if (slash == std::string::npos) throw Error("--shard " + text + ": expected I/N or slurm");
    // Named strings: strtol's end pointer must point into storage that is still alive.
    const std::string a = text.substr(0, slash), b = text.substr(slash + 1);
    s.index = int(std::strtol(a.c_str(), &end, 10));
    if (a.empty() || *end) throw Error("--shard " + text + ": expected I/N or slurm");
    s.count = int(std::strtol(b.c_str(), &end, 10));
    if (b.empty() || *end) throw Error("--shard " + text + ": expected I/N or slurm");
  }
  if (s.count < 1 || s.index < 1 || s.index > s.count)
    throw Error("--shard " + text + ": need 1 <= I <= N (got " + std::to_string(s.index) + "/" +
                std::to_string(s.count) + ")");
  return s;
}

// ---- tables ----

std::string run_dir(const std::string& dir, const StudyRun& run) {
  return (fs::path(dir) / "runs" / run.id).string();
}

bool run_finished(const std::string& dir, const StudyRun& run) {
  return fs::exists(fs::path(run_dir(dir, run)) / "results.csv");
}

namespace {

// The rest of a CSV line after its first field (which may be quoted).
std::string after_first_field(const std::string& line) {
  size_t i = 0;
  if (!line.empty() && line[0] == '"') {
    for (i = 1; i < line.size(); ++i) {
      if (line[i] == '"' && i + 1 < line.size() && line[i + 1] == '"')
        ++i;
      else if (line[i] == '"')
        break;
    }
    ++i;
  } else {
    i = line.find(',');
  }
  return i == std::string::npos || i >= line.size() ? std::string() : line.substr(i + 1);
}

std::string swept_cells(const StudyRun& r) {
  std::string out;
  for (const std::string& v : r.values) out += "," + csv_cell(v);
  return out;
}

// key: value lines of error.txt.
std::string error_field(const std::string& text, const std::string& key) {
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(key + ": ", 0) == 0) return line.substr(key.size() + 2);
  return "";
}

}  // namespace

std::string combined_results_csv(const Study& study, const std::string& dir) {
  std::string out = "run";
  for (const std::string& f : study.fields) out += "," + csv_cell(f);
  out += ",metric,horizon_ms,joint_group,value\n";
  for (const StudyRun& r : study.runs) {
    if (!run_finished(dir, r)) continue;
    std::istringstream in(
        read_file_bytes_if_present((fs::path(run_dir(dir, r)) / "results.csv").string()));
    std::string line;
    std::getline(in, line);  // header
    const std::string prefix = csv_cell(r.id) + swept_cells(r) + ",";
    while (std::getline(in, line))
      if (!line.empty()) out += prefix + after_first_field(line) + "\n";
  }
  return out;
}

std::string runs_index_csv(const Study& study, const std::string& dir) {
  std::string out = "run,status,exit,detail";
  for (const std::string& f : study.fields) out += "," + csv_cell(f);
  out += "\n";
  for (const StudyRun& r : study.runs) {
    std::string status = "missing", exit, detail;
    const fs::path err = fs::path(run_dir(dir, r)) / "error.txt";
    if (run_finished(dir, r)) {
      status = "done";
      exit = "0";
    } else if (fs::exists(err)) {
      const std::string text = read_file_bytes_if_present(err.string());
      status = "failed";
      exit = error_field(text, "exit");
      detail = error_field(text, "error");
    }
    out += csv_cell(r.id) + "," + status + "," + csv_cell(exit) + "," + csv_cell(detail) +
           swept_cells(r) + "\n";
  }
  return out;
}

void write_study_tables(const Study& study, const std::string& dir) {
  write_file_atomically((fs::path(dir) / "runs.csv").string(), runs_index_csv(study, dir));
  write_file_atomically((fs::path(dir) / "results.csv").string(), combined_results_csv(study, dir));
}

}  // namespace motron::scenarios
