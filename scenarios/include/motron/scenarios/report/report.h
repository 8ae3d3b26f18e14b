// The study report (docs/studies.md): DIR/report.html, one self-contained page (plots inlined as
// SVG, the representative run's contact sheet inlined, its video linked beside it), with
// DIR/report/ holding every plot as its own SVG file (with the gnuplot script that drew it, .gp)
// and every table as CSV.
//
// Figures: forecast error (mae_l2, joint_angle_error_rad) against horizon per occlusion level and
// forecaster; predicted rotation std of occluded against visible joints; NLL per occlusion level;
// minimum distance, protective stops and task time per forecaster and safety rule. Each figure's
// table gives the mean over the runs of a cell and its 95% Student-t confidence interval.
// Plots are drawn by gnuplot (svg terminal) fed through a pipe, at most six series each (a
// crowded figure is split per occlusion level, then into parts), every label in words with units
// (docs/studies.md). The representative run is rendered with the interaction camera.
#pragma once

#include <iosfwd>
#include <string>

namespace motron::scenarios {

struct ReportOptions {
  std::string dir;                   // the study folder (plan.yaml, results.csv, runs/)
  bool video = true;                 // render the representative run if it has no video yet
  std::string exe;                   // motron-sim for that render; "" = /proc/self/exe
  std::ostream* progress = nullptr;  // what it is doing
};

// Writes DIR/report.html and DIR/report/; returns the page's path. Throws motron::Error when the
// folder is not a study or gnuplot is missing.
std::string write_report(const ReportOptions& options);

// The report's headline table (per occlusion level, forecaster and safety rule: success, task
// time, runs with robot-caused and human-caused contacts, time below the separation distance,
// with 95% intervals) as fixed-width text, for a terminal.
std::string headline_table_text(const std::string& dir);

}  // namespace motron::scenarios
