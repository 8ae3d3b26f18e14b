#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "motron/error.h"
#include "motron/scenarios/report/report.h"
#include "motron/scenarios/study/study.h"
#include "report_internal.h"

namespace motron::scenarios::report {

double t_quantile_975(int df) {
  static const double t[] = {0,     12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365,
                             2.306, 2.262,  2.228, 2.201, 2.179, 2.160, 2.145, 2.131,
                             2.120, 2.110,  2.101, 2.093, 2.086, 2.080, 2.074, 2.069,
                             2.064, 2.060,  2.056, 2.052, 2.048, 2.045, 2.042};
  if (df < 1) return NAN;
  if (df <= 30) return t[df];
  return 1.960 + 2.4 / df;  // within 0.002 of the exact quantile above 30
}

Cell summarize(const std::vector<double>& values) {
  Cell c;
  double sum = 0;
  for (double v : values)
    if (std::isfinite(v)) {
      sum += v;
      ++c.n;
    }
  if (c.n == 0) {
    c.mean = c.lo = c.hi = NAN;
    return c;
  }
  c.mean = sum / c.n;
  double ss = 0;
  for (double v : values)
    if (std::isfinite(v)) ss += (v - c.mean) * (v - c.mean);
  const double half = c.n > 1 ? t_quantile_975(c.n - 1) * std::sqrt(ss / (c.n - 1) / c.n) : 0;
  c.lo = c.mean - half;
  c.hi = c.mean + half;
  return c;
}

Cell wilson_interval(double successes, int n) {
  Cell c;
  c.n = n;
  if (n <= 0) {
    c.mean = c.lo = c.hi = NAN;
    return c;
  }
  constexpr double z = 1.959964;  // the normal distribution's 0.975 quantile
  const double z2n = z * z / n;
  const auto lower = [&](double p) {
    if (p <= 0) return 0.0;  // exactly: the formula gives 0 only up to rounding
    const double centre = (p + z2n / 2) / (1 + z2n);
    const double half = z / (1 + z2n) * std::sqrt(p * (1 - p) / n + z2n / (4 * n));
    return std::max(0.0, centre - half);
  };
  c.mean = successes / n;
  c.lo = lower(c.mean);
  // The upper bound is the lower one of the failures, so that n of n ends at exactly 1.
  c.hi = 1 - lower(1 - c.mean);
  return c;
}

Cell summarize_proportion(const std::vector<double>& values) {
  // The mean as summarize computes it (the tables' mean column stays the same number).
  const Cell m = summarize(values);
  if (m.n == 0) return m;
  Cell c = wilson_interval(m.mean * m.n, m.n);
  c.mean = m.mean;
  return c;
}

std::string number_text(double v) {
  if (!std::isfinite(v)) return "";
  char b[40];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

namespace {

std::string gp_quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '\n') {  // gnuplot reads \n in double quotes as a line break (tic labels)
      out += "\\n";
      continue;
    }
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

// A tic label broken into lines of about `width` characters at spaces, so that eight
// categories' names fit under a 960-pixel plot.
std::string wrap(const std::string& text, size_t width = 14) {
  std::string out, line;
  std::istringstream words(text);
  std::string w;
  while (words >> w) {
    if (!line.empty() && line.size() + 1 + w.size() > width) {
      out += (out.empty() ? "" : "\n") + line;
      line.clear();
    }
    line += (line.empty() ? "" : " ") + w;
  }
  return out + (out.empty() ? "" : "\n") + line;
}

const char* kColours[] = {"#1f6fe0", "#e07b00", "#1a9e3a", "#9b3fd9",
                          "#00a5b0", "#c9a400", "#d62728", "#555555"};

std::string gp_number(double v) {
  return std::isfinite(v) ? number_text(v) : "NaN";
}

// Categorical x: the union of the series' labels in first-seen order.
std::vector<std::string> categories(const PlotSpec& p) {
  std::vector<std::string> cats;
  for (const Series& s : p.series)
    for (const Point& pt : s.points) {
      bool seen = false;
      for (const std::string& c : cats) seen = seen || c == pt.xlabel;
      if (!seen) cats.push_back(pt.xlabel);
    }
  return cats;
}

std::string line_script(const PlotSpec& p) {
  std::ostringstream gp;
  const std::vector<std::string> cats = categories(p);
  for (size_t i = 0; i < p.series.size(); ++i) {
    gp << "$d" << i << " << EOD\n";
    for (const Point& pt : p.series[i].points) {
      double x = pt.x;
      if (p.categorical_x)
        for (size_t c = 0; c < cats.size(); ++c)
          if (cats[c] == pt.xlabel) x = double(c);
      gp << gp_number(x) << ' ' << gp_number(pt.cell.mean) << ' ' << gp_number(pt.cell.lo) << ' '
         << gp_number(pt.cell.hi) << '\n';
    }
    gp << "EOD\n";
  }
  if (p.categorical_x) {
    gp << "set xrange [-0.5:" << (double(cats.size()) - 0.5) << "]\nset xtics (";
    for (size_t c = 0; c < cats.size(); ++c)
      gp << (c ? ", " : "") << gp_quote(wrap(cats[c])) << ' ' << c;
    gp << ")\n";
  }
  // Colour by the series' palette index (the same forecaster in every facet), else by the
  // label's first part (the forecaster); dash and point type by the rest (the occlusion level):
  // gnuplot's default colour cycle repeats after 8 series, which made two of nine look alike.
  std::vector<std::string> heads, tails;
  auto index_of = [](std::vector<std::string>& v, const std::string& x) {
    for (size_t i = 0; i < v.size(); ++i)
      if (v[i] == x) return i;
    v.push_back(x);
    return v.size() - 1;
  };
  gp << "plot ";
  for (size_t i = 0; i < p.series.size(); ++i) {
    const std::string& label = p.series[i].label;
    const size_t comma = label.find(", ");
    const size_t head = index_of(heads, label.substr(0, comma));
    const size_t c = p.series[i].colour >= 0 ? size_t(p.series[i].colour) : head;
    const size_t t = index_of(tails, comma == std::string::npos ? "" : label.substr(comma + 2));
    gp << (i ? ", " : "") << "$d" << i << " using 1:2:3:4 with yerrorlines lw 1.5 lc rgb '"
       << kColours[c % 8] << "' dt " << (t % 5 + 1) << " pt " << (t % 6 + 5) << " ps 0.7 title "
       << gp_quote(label);
  }
  gp << '\n';
  return gp.str();
}

std::string bar_script(const PlotSpec& p) {
  std::ostringstream gp;
  const std::vector<std::string> cats = categories(p);
  gp << "$d << EOD\n";
  for (const std::string& c : cats) {
    gp << gp_quote(c);
    for (const Series& s : p.series) {
      Cell cell;
      cell.mean = cell.lo = cell.hi = NAN;
      for (const Point& pt : s.points)
        if (pt.xlabel == c) cell = pt.cell;
      gp << ' ' << gp_number(cell.mean) << ' ' << gp_number(cell.lo) << ' ' << gp_number(cell.hi);
    }
    gp << '\n';
  }
  gp << "EOD\n";
  // Bars grow from zero; a negative value (a penetration in min_distance_m) must stay visible.
  double low = 0;
  for (const Series& s : p.series)
    for (const Point& pt : s.points)
      for (double v : {pt.cell.mean, pt.cell.lo})
        if (std::isfinite(v)) low = std::min(low, v);
  // Room under the axis for labels wrapped onto three lines, and the axis title below them.
  gp << "set bmargin 7\nset xlabel offset 0,-2\n";
  gp << "set style data histograms\nset style histogram errorbars gap 2 lw 1\n"
        "set style fill solid 0.6 border -1\nset boxwidth 0.9\nset xzeroaxis lt -1\nset yrange ["
     << (low < 0 ? gp_number(1.15 * low) : std::string("0")) << ":*]\n";
  // Explicit tics (histogram slots are 0..k-1): a label in the data cannot be broken into lines.
  gp << "set xtics (";
  for (size_t c = 0; c < cats.size(); ++c)
    gp << (c ? ", " : "") << gp_quote(wrap(cats[c])) << ' ' << c;
  gp << ")\n";
  gp << "plot ";
  for (size_t i = 0; i < p.series.size(); ++i) {
    const int c = 2 + 3 * int(i);
    const int colour = p.series[i].colour >= 0 ? p.series[i].colour : int(i);
    gp << (i ? ", " : "") << "$d using " << c << ":" << c + 1 << ":" << c + 2 << " lc rgb '"
       << kColours[colour % 8] << "' title " << gp_quote(p.series[i].label);
  }
  gp << '\n';
  return gp.str();
}

}  // namespace

void gnuplot_svg(const PlotSpec& p, const std::string& svg_path) {
  std::ostringstream gp;
  // Bar charts get 130 px per category beside the 400 px of the outside key and the margins, so
  // that labels wrapped at 14 characters (about 100 px at 12 pt) never run into each other
  // (960 + 120 px per category beyond six let eight categories' labels overlap).
  const size_t n_cats = p.bars ? categories(p).size() : 0;
  const int width = std::max(960, 400 + 130 * int(n_cats));
  gp << "set terminal svg size " << width
     << ",500 noenhanced font 'sans,12' background rgb 'white'\n"
     << "set output " << gp_quote(svg_path) << "\n"
     << "set title " << gp_quote(p.title) << "\nset xlabel " << gp_quote(p.xlabel)
     << "\nset ylabel " << gp_quote(p.ylabel) << "\n"
     << "set grid ytics lc rgb '#dddddd'\nset key outside right top box\nset datafile missing "
        "'NaN'\n";
  gp << (p.bars ? bar_script(p) : line_script(p));
  gp << "set output\n";
  const std::string cmd = "gnuplot 2>'" + svg_path + ".log'";
  FILE* pipe = popen(cmd.c_str(), "w");
  if (!pipe) throw Error("report: cannot start gnuplot (install gnuplot-nox)");
  const std::string script = gp.str();
  fwrite(script.data(), 1, script.size(), pipe);
  const int st = pclose(pipe);
  std::ofstream(svg_path.substr(0, svg_path.size() - 4) + ".gp") << script;
  if (st != 0) {
    const std::string log = read_file_bytes_if_present(svg_path + ".log");
    throw Error(
        "report: gnuplot failed for " + svg_path +
        (st == 127 << 8 ? " (gnuplot is not installed: apt-get install gnuplot-nox)" : ": " + log));
  }
  std::remove((svg_path + ".log").c_str());
}

std::string plot_table_csv(const PlotSpec& p) {
  std::string out = "series," + csv_cell(p.xlabel) + ",n,mean,ci95_low,ci95_high\n";
  for (const Series& s : p.series)
    for (const Point& pt : s.points)
      out += csv_cell(s.key.empty() ? s.label : s.key) + "," +
             csv_cell(p.categorical_x || p.bars ? pt.xlabel : number_text(pt.x)) + "," +
             std::to_string(pt.cell.n) + "," + number_text(pt.cell.mean) + "," +
             (pt.cell.n > 1 ? number_text(pt.cell.lo) : "") + "," +
             (pt.cell.n > 1 ? number_text(pt.cell.hi) : "") + "\n";
  return out;
}

std::string plot_table_html(const PlotSpec& p) {
  std::ostringstream h;
  h << "<table><tr><th>" << html_escape(p.series_title) << "</th><th>" << html_escape(p.xlabel)
    << "</th><th>n</th><th>" << (p.proportion ? "share" : "mean") << "</th><th>"
    << (p.proportion ? "95 % Wilson interval" : "95% CI") << "</th></tr>\n";
  for (const Series& s : p.series)
    for (const Point& pt : s.points) {
      h << "<tr><td>" << html_escape(s.label) << "</td><td>"
        << html_escape(p.categorical_x || p.bars ? pt.xlabel : number_text(pt.x)) << "</td><td>"
        << pt.cell.n << "</td><td>" << number_text(pt.cell.mean) << "</td><td>";
      if (pt.cell.n > 1)
        h << "[" << number_text(pt.cell.lo) << ", " << number_text(pt.cell.hi) << "]";
      else
        h << "&ndash;";
      h << "</td></tr>\n";
    }
  h << "</table>\n";
  return h.str();
}

std::string slug(const std::string& words) {
  std::string out;
  for (char c : words) {
    const bool keep = std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-';
    if (keep)
      out += char(std::tolower(static_cast<unsigned char>(c)));
    else if (!out.empty() && out.back() != '_')
      out += '_';
  }
  while (!out.empty() && out.back() == '_') out.pop_back();
  return out;
}

namespace {

// The distinct labels of a plot in first-seen order: every series with the same label gets the
// same palette index and the same part, whichever facet it is in.
std::vector<std::string> distinct_labels(const std::vector<Series>& series) {
  std::vector<std::string> out;
  for (const Series& s : series)
    if (std::find(out.begin(), out.end(), s.label) == out.end()) out.push_back(s.label);
  return out;
}

size_t position(const std::vector<std::string>& v, const std::string& x) {
  return size_t(std::find(v.begin(), v.end(), x) - v.begin());
}

// Cuts one plot's series into parts of at most kMaxSeries by the labels' place in `order`.
std::vector<PlotSpec> cut_into_parts(const PlotSpec& p, const std::vector<std::string>& order) {
  const size_t parts = (order.size() + kMaxSeries - 1) / kMaxSeries;
  if (p.series.size() <= kMaxSeries || parts <= 1) return {p};
  const size_t per = (order.size() + parts - 1) / parts;  // nearly equal parts
  std::vector<PlotSpec> out;
  for (size_t k = 0; k < parts; ++k) {
    PlotSpec q = p;
    q.series.clear();
    for (const Series& s : p.series)
      if (position(order, s.label) / per == k) q.series.push_back(s);
    if (q.series.empty()) continue;
    q.name += "_part" + std::to_string(k + 1);
    q.title += " (part " + std::to_string(k + 1) + " of " + std::to_string(parts) + ")";
    out.push_back(q);
  }
  return out;
}

}  // namespace

std::vector<PlotSpec> split_plot(const PlotSpec& plot) {
  PlotSpec p = plot;
  std::vector<std::string> facets;
  for (const Series& s : p.series)
    if (!s.facet.empty() && std::find(facets.begin(), facets.end(), s.facet) == facets.end())
      facets.push_back(s.facet);
  if (p.series.size() <= kMaxSeries) {
    // One plot: a legend names the facet as well.
    if (facets.size() > 1)
      for (Series& s : p.series) s.label += s.facet.empty() ? "" : ", " + s.facet;
    return {p};
  }
  const std::vector<std::string> order = distinct_labels(p.series);
  for (Series& s : p.series) s.colour = int(position(order, s.label));
  if (facets.size() <= 1) {
    if (facets.size() == 1) p.title += ", " + facets[0];
    return cut_into_parts(p, order);
  }
  std::vector<PlotSpec> out;
  for (const std::string& f : facets) {
    PlotSpec q = p;
    q.series.clear();
    for (const Series& s : p.series)
      if (s.facet == f) q.series.push_back(s);
    q.name += "_" + slug(f);
    q.title += ", " + f;
    for (const PlotSpec& part : cut_into_parts(q, order)) out.push_back(part);
  }
  return out;
}

std::string forecaster_words(const std::string& f) {
  static const std::map<std::string, std::string> words = {
      {"motron", "Motron"},
      {"motron (last seen)", "Motron (occluded joints: last seen)"},
      {"zero-velocity", "zero velocity"},
      {"constant-velocity", "constant velocity"},
      {"none", "worst-case reachable set"},
      {"oracle", "oracle (true future)"}};
  const auto it = words.find(f);
  return it == words.end() ? f : it->second;
}

std::string rule_words(const std::string& r) {
  static const std::map<std::string, std::string> words = {
      {"forecast", "forecast rule"}, {"iso", "ISO 13855 rule"}, {"none", "no safety layer"}};
  const auto it = words.find(r);
  return it == words.end() ? r : it->second;
}

std::string cell_words(const std::string& forecaster, const std::string& rule) {
  return rule == "forecast" ? forecaster_words(forecaster) : rule_words(rule);
}

namespace {

// occlusion.N.FIELD -> FIELD ("" when the field is not of an occlusion model).
std::string occlusion_param(const std::string& field) {
  if (field.rfind("occlusion.", 0) != 0) return "";
  const size_t dot = field.find('.', 10);
  return dot == std::string::npos ? "" : field.substr(dot + 1);
}

std::string occlusion_noun(const std::string& type) {
  if (type == "random_dropout") return "joint dropout";
  if (type == "dropped_frames") return "dropped frames";
  return "occlusion";
}

}  // namespace

std::string field_words(const std::string& field, const std::string& type) {
  if (occlusion_param(field) == "rate") return occlusion_noun(type) + " rate (%)";
  if (occlusion_param(field) == "sigma") return "rotation noise (rad)";
  static const std::map<std::string, std::string> words = {
      {"occlusion", "occlusion"},
      {"human.clip", "clip"},
      {"human.position", "start position of the person (m)"},
      {"human.yaw_deg", "heading of the person (deg)"},
      {"human.time_offset_ms", "clip start offset (ms)"},
      {"human.cross_time_ms", "time the person reaches the crossing point (ms)"},
      {"forecaster.type", "forecaster"},
      {"forecaster.occluded_input", "input of occluded joints"},
      {"safety.rule", "safety rule"},
      {"safety.separation_m", "separation distance (m)"},
      {"safety.stop_risk", "risk at which the robot stops"},
      {"seed", "seed"}};
  const auto it = words.find(field);
  return it == words.end() ? field : it->second;
}

std::string percent_text(const std::string& value) {
  char* end = nullptr;
  const double v = std::strtod(value.c_str(), &end);
  if (end == value.c_str()) return value;
  return number_text(std::round(v * 1000) / 10);  // 0.3 -> 30, 0.125 -> 12.5
}

std::string level_words(const std::string& field, const std::string& type,
                        const std::string& value) {
  if (field.empty() || value == "-") return "";
  if (occlusion_param(field) == "rate") {
    const std::string pct = percent_text(value);
    return pct == "0" ? "no occlusion" : pct + " % " + occlusion_noun(type);
  }
  std::string label = field_words(field, type);
  const size_t unit = label.find(" (");
  if (unit != std::string::npos) label = label.substr(0, unit);
  return label + " " + value;
}

std::string metric_words(const std::string& metric) {
  static const std::map<std::string, std::string> words = {
      {"mae_l2", "Euler-angle error, mean L2 over joints (rad)"},
      {"joint_angle_error_rad", "joint angle error, geodesic (rad)"},
      {"nll", "negative log-likelihood of the true future (nats)"},
      {"min_distance_m", "minimum human-robot distance (m)"},
      {"protective_stops", "protective stops per run"},
      {"task_time_s", "task time of the successful runs (s)"},
      {"task_success", "share of runs that completed the task"},
      {"predicted_rotation_std_rad", "predicted rotation std (rad)"}};
  const auto it = words.find(metric);
  return it == words.end() ? metric : it->second;
}

std::string base64(const std::string& in) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const unsigned v =
        (unsigned char)in[i] << 16 | (unsigned char)in[i + 1] << 8 | (unsigned char)in[i + 2];
    out += k[v >> 18];
    out += k[(v >> 12) & 63];
    out += k[(v >> 6) & 63];
    out += k[v & 63];
  }
  if (i + 1 == in.size()) {
    const unsigned v = (unsigned char)in[i] << 16;
    out += k[v >> 18];
    out += k[(v >> 12) & 63];
    out += "==";
  } else if (i + 2 == in.size()) {
    const unsigned v = (unsigned char)in[i] << 16 | (unsigned char)in[i + 1] << 8;
    out += k[v >> 18];
    out += k[(v >> 12) & 63];
    out += k[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

std::string html_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '&')
      out += "&amp;";
    else if (c == '"')
      out += "&quot;";
    else
      out += c;
  }
  return out;
}

}  // namespace motron::scenarios::report
