// Pieces of the study report (report.cc): statistics, gnuplot, HTML helpers (report_plots.cc).
#pragma once

#include <string>
#include <vector>

namespace motron::scenarios::report {

// Mean and 95% Student-t interval of a cell's values (n = 1: lo = hi = mean).
struct Cell {
  int n = 0;
  double mean = 0, lo = 0, hi = 0;
};
Cell summarize(const std::vector<double>& values);
double t_quantile_975(int df);

// One line (or bar group) of a plot: points at x with their interval.
struct Point {
  double x = 0;
  std::string xlabel;  // categorical axes: the tic label
  Cell cell;
};
struct Series {
  std::string label;
  std::vector<Point> points;
};

struct PlotSpec {
  std::string name;  // file stem under DIR/report/
  std::string title, xlabel, ylabel;
  bool categorical_x = false;  // x = 0..k-1 with the points' xlabel tics
  bool bars = false;           // clustered bars with error bars instead of lines
  std::vector<Series> series;
};

// Runs gnuplot (svg terminal) through a pipe; writes DIR/report/NAME.svg. Throws motron::Error
// when gnuplot is missing or fails.
void gnuplot_svg(const PlotSpec& plot, const std::string& svg_path);
// The figure's table: series,x,n,mean,ci95_low,ci95_high.
std::string plot_table_csv(const PlotSpec& plot);
std::string plot_table_html(const PlotSpec& plot);

std::string base64(const std::string& bytes);
std::string html_escape(const std::string& s);
std::string read_file_bytes(const std::string& path);
std::string number_text(double v);

}  // namespace motron::scenarios::report
