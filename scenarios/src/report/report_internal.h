// Pieces of the study report (report.cc): statistics, gnuplot, HTML helpers (report_plots.cc).
#pragma once

#include <string>
#include <vector>

#include "motron/io/file_bytes.h"

namespace motron::scenarios::report {

// Mean and 95% Student-t interval of a cell's values (n = 1: lo = hi = mean).
struct Cell {
  int n = 0;
  double mean = 0, lo = 0, hi = 0;
};
Cell summarize(const std::vector<double>& values);
double t_quantile_975(int df);

// The 95 % Wilson score interval (z = 1.959964) of a binomial proportion: `successes` of `n`
// runs, mean = successes / n. A share of runs is not a continuous metric: mean ± t·s/√n runs
// below 0 and above 1 and shrinks to nothing at 0 or n successes; Wilson's stays inside [0, 1]
// (0 of 10: [0, 0.2775]). n = 0: NaN.
Cell wilson_interval(double successes, int n);
// A 0/1-per-run metric (task_success): its finite values' mean with Wilson's interval.
Cell summarize_proportion(const std::vector<double>& values);

// One line (or bar group) of a plot: points at x with their interval.
struct Point {
  double x = 0;
  std::string xlabel;  // categorical axes: the tic label
  Cell cell;
};
struct Series {
  std::string label;  // the legend, in words ("zero velocity")
  // The row name in NAME.csv: ids as the study spells them ("zero-velocity, occlusion 0.3"),
  // stable for scripts whatever the wording of the page; "" = the label.
  std::string key;
  // The facet this series belongs to when a plot has too many series (an occlusion level in
  // words, "30 % joint dropout"); "" = none. The split plot's titles name it.
  std::string facet;
  int colour = -1;  // index into the palette; -1 = by the label's first part
  std::vector<Point> points;
};

struct PlotSpec {
  std::string name;  // file stem under DIR/report/
  std::string title, xlabel, ylabel;
  std::string series_title = "series";  // the legend's heading in the page's table
  bool categorical_x = false;           // x = 0..k-1 with the points' xlabel tics
  bool bars = false;                    // clustered bars with error bars instead of lines
  // The values are 0/1 per run and the points shares of runs, with Wilson intervals
  // (summarize_proportion) instead of t-intervals; the tables say so.
  bool proportion = false;
  std::vector<Series> series;
};

// At most this many series in one plot (more cannot be told apart by colour and dash).
constexpr size_t kMaxSeries = 6;

// The plots a figure is drawn as. Up to kMaxSeries series: the figure itself, each legend
// naming its facet too ("Motron, 30 % joint dropout"). More: one plot per facet ("..., 30 %
// joint dropout" in the title, the legend without it), in the facets' first-seen order; a facet
// (or an unfaceted figure) that still has more is cut into ceil(n / kMaxSeries) parts of nearly
// equal size, by the order of the labels over the whole figure, so that a series lands in the
// same part of every facet and keeps its colour in all of them. Names: NAME, NAME_FACET,
// NAME_FACET_partK (FACET as a file-name slug).
std::vector<PlotSpec> split_plot(const PlotSpec& plot);
std::string slug(const std::string& words);

// Words for the report's ids (docs/studies.md, "Words on the page").
std::string forecaster_words(const std::string& forecaster);  // none -> worst-case reachable set
std::string rule_words(const std::string& rule);              // iso -> ISO 13855 rule
// A run's cell: its forecaster under the forecast rule, else its rule.
std::string cell_words(const std::string& forecaster, const std::string& rule);
// A swept field as an axis label with its unit; `occlusion_type` is the occlusion model the
// field belongs to (for occlusion.N.*). occlusion.0.rate of random_dropout -> "joint dropout
// rate (%)"; an unknown field stays as it is.
std::string field_words(const std::string& field, const std::string& occlusion_type = "");
// A value of such a field in words: a rate as a percentage ("30 % joint dropout", 0 -> "no
// occlusion"), otherwise "LABEL VALUE".
std::string level_words(const std::string& field, const std::string& occlusion_type,
                        const std::string& value);
// A value of a rate field as the number on a percentage axis ("0.3" -> "30").
std::string percent_text(const std::string& value);
// A metric as an axis label with its unit (mae_l2 -> "Euler-angle error, mean L2 (rad)").
std::string metric_words(const std::string& metric);

// Runs gnuplot (svg terminal) through a pipe; writes DIR/report/NAME.svg. Throws motron::Error
// when gnuplot is missing or fails.
void gnuplot_svg(const PlotSpec& plot, const std::string& svg_path);
// The figure's table: series,x,n,mean,ci95_low,ci95_high.
std::string plot_table_csv(const PlotSpec& plot);
std::string plot_table_html(const PlotSpec& plot);

std::string base64(const std::string& bytes);
std::string html_escape(const std::string& s);
std::string number_text(double v);

}  // namespace motron::scenarios::report
