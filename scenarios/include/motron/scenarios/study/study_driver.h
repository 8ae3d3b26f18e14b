// Running a study (study.h) into a folder: every run of the selected shard is one
// `motron-sim run BASE --out DIR/runs/<id> --set ...` in its own worker process (fork + exec,
// at most `jobs` at once, killed with the driver through PR_SET_PDEATHSIG), so a crash fails only
// that run. Finished runs (results.csv present) are skipped, so running the same study on the
// same folder again continues where it stopped; failed and missing runs are (re)tried. A failed
// run leaves runs/<id>/error.txt (exit status, last output lines) and log.txt.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "motron/scenarios/study/study.h"

namespace motron::scenarios {

struct StudyOptions {
  std::string out_dir;
  int jobs = 1;
  Shard shard;
  std::string exe;                   // the motron-sim to run runs with; "" = /proc/self/exe
  std::ostream* progress = nullptr;  // progress output
  bool tty = false;                  // one updating line instead of plain lines
};

struct StudyOutcome {
  int total = 0;               // runs in the study
  int selected = 0;            // ... in this shard
  int already = 0;             // finished before this call
  int finished = 0;            // finished by this call
  int failed = 0;              // failed in this call
  bool interrupted = false;    // SIGINT/SIGTERM: stopped early (rerun to continue)
  std::string inputs_changed;  // an input file changed during the study ("" = none), see study.h
  double wall_s = 0;
};

// Creates DIR and DIR/plan.yaml, or checks that an existing plan describes the same study and
// that none of its input files (clip, checkpoint, ...) has changed since.
void prepare_study_dir(const Study& study, const std::string& dir);

// For a folder that a program owns (the demo's): if DIR holds a plan of a study of the same name
// that prepare_study_dir would refuse (another version of the study file, or changed inputs such
// as a new shipped model), removes that study's files (runs/, runs.csv, results.csv,
// report.html, report/, then plan.yaml) and returns why; if the plan matches or there is none,
// returns "" and removes nothing. Other files in DIR are kept. Throws motron::Error, removing
// nothing, when DIR holds a study of another name or a plan that does not parse.
std::string remove_stale_study(const Study& study, const std::string& dir);

// Runs the shard's unfinished runs, then writes runs.csv and results.csv.
StudyOutcome run_study(const Study& study, const StudyOptions& options);

// Combines study folders (shards) into `out`: copies every run folder (a finished one wins over a
// failed one), checks that all folders hold the same plan, rebuilds runs.csv and results.csv.
// Returns the number of runs still missing or failed.
int merge_studies(const std::vector<std::string>& dirs, const std::string& out);

}  // namespace motron::scenarios
