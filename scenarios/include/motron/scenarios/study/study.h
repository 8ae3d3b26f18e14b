// Study files (docs/studies.md): a base scenario plus sweeps over any of its fields, expanded into
// an ordered list of runs. Every run is validated up front with the scenario loader's rules, so a
// bad sweep (unknown field, empty list, zip lists of different lengths, a value out of range) is
// refused before anything runs, naming the study file, the line and the field.
//
// Expansion order: the grid fields in file order, then the zip groups in file order, then the
// seeds; the last dimension varies fastest. Run i gets the id "r%04d-LABEL" (LABEL: the swept
// values, shortened), so ids depend on the study file only, never on scheduling.
//
// A study's output folder holds plan.yaml (the expansion, written by the first `study` on that
// folder and compared by every later one and by `merge`), runs/<id>/ (one `motron-sim run` each),
// runs.csv (status of every run) and results.csv (every finished run's rows, in run order, with
// the swept fields as columns).
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <string>
#include <vector>

namespace motron::scenarios {

struct StudyRun {
  int index = 0;
  std::string id;                      // "r0007-0.3_oracle_2"
  std::vector<std::string> values;     // one per swept field, as YAML flow text
  std::vector<std::string> overrides;  // fixed + swept "field=value", for `run --set`
  // Of the parsed scenario (for the report); forecaster is its type, "motron (last seen)" for
  // Motron with forecaster.occluded_input: last-seen.
  std::string forecaster, safety, task;
  unsigned long long seed = 0;
};

struct StudyReportSpec {
  std::string occlusion;  // swept field shown as the occlusion level ("" = none)
  std::string clip;       // swept field naming the clip/placement ("" = none)
  // Swept field naming the scenario family (the demo's `name`): every table and plot is split
  // by its values before the occlusion levels ("" = one family).
  std::string family;
  // Swept field whose values trace each forecaster's productivity-against-risk curve (for
  // example safety.separation_m or safety.stop_risk; "" = no such figure).
  std::string pareto;
  bool video = true;   // render a representative run for the report page
  int video_run = -1;  // its index; -1 = the first motron run at the highest occlusion level
};

// A file that runs read (clip, Motron checkpoint, humanoid and robot MJCF) as it was when the
// plan was written. A file replaced later (a re-exported model) would leave one study folder with
// runs of two versions, so a resumed study refuses to continue (input_difference).
struct InputFile {
  std::string path;    // absolute
  long long size = 0;  // bytes
  std::string mtime;   // last modification, UTC (informational: copies differ in it)
  uint32_t crc32 = 0;  // CRC-32 of the contents (what plans before `digest` compared)
  // 64-bit FNV-1a of the contents; with size, what is compared. A CRC-32 cannot tell our own
  // binary files apart: a checkpoint or .mclip ends with the CRC-32 of what precedes it, so the
  // CRC-32 of any such file is the same constant, 0x2144df1c (the CRC's residue), and by the
  // CRC's linearity no other seed or prefix helps. FNV-1a's multiplications are not linear.
  uint64_t digest = 0;
  bool has_digest = false;  // false for inputs read from older plans
};
// Reads the whole file; throws motron::Error naming it if it cannot be read.
InputFile fingerprint_file(const std::string& path);

struct Study {
  std::string name;
  std::string path;                 // the study file (as given)
  std::string base;                 // the base scenario as written in the study file
  std::string base_path;            // ... resolved (relative to the study file)
  std::vector<std::string> fields;  // swept fields, in column order
  std::vector<std::string> fixed;   // the study's fixed overrides "field=value"
  std::vector<StudyRun> runs;
  StudyReportSpec report;
  std::vector<InputFile> inputs;  // every file the runs read, in first-use order
};

// Reads and expands a study file; throws motron::Error "FILE:LINE: field ..." for any problem.
Study load_study(const std::string& path);

// plan.yaml: the expansion as text, and back. Two plans describe the same study when
// same_plan() holds (it ignores where the files were: paths differ between machines).
std::string study_plan_text(const Study& study);
Study parse_study_plan(const std::string& text, const std::string& where);
Study load_study_plan(const std::string& dir);  // DIR/plan.yaml
bool same_plan(const Study& a, const Study& b);
// The first input file whose fingerprint differs between `recorded` and `now`, as a message
// naming the file ("" when none does): a file in one plan and not the other, or one whose size or
// 64-bit FNV-1a digest (InputFile::digest) differs. Only when either plan predates the digest
// (has_digest false) are size and CRC-32 compared instead. Files are matched by their path
// relative to each study's base scenario folder, so plans from other machines compare too.
std::string input_difference(const Study& recorded, const Study& now);
// Fingerprints `study`'s inputs again (the files as they are now) and compares: "" when none
// changed, else the message of input_difference (or that a file cannot be read any more).
std::string inputs_changed_since(const Study& study);

// --shard I/N (1 <= I <= N) takes the runs with index % N == I - 1; "slurm" reads
// SLURM_ARRAY_TASK_ID (0-based, or from SLURM_ARRAY_TASK_MIN) and SLURM_ARRAY_TASK_COUNT.
struct Shard {
  int index = 1, count = 1;
  bool contains(int run_index) const { return run_index % count == index - 1; }
};
Shard parse_shard(const std::string& text);

// The combined results.csv of the finished runs under DIR/runs, in run order:
// run,<swept fields...>,metric,horizon_ms,joint_group,value.
std::string combined_results_csv(const Study& study, const std::string& dir);
// runs.csv: run,status,exit,detail,<swept fields...> with status done|failed|missing.
std::string runs_index_csv(const Study& study, const std::string& dir);
// Writes both atomically into DIR.
void write_study_tables(const Study& study, const std::string& dir);

// A run folder is finished when it holds results.csv (the runner writes it last, atomically).
bool run_finished(const std::string& dir, const StudyRun& run);
std::string run_dir(const std::string& dir, const StudyRun& run);

// A CSV field, quoted when it needs to be.
std::string csv_cell(const std::string& s);

}  // namespace motron::scenarios
