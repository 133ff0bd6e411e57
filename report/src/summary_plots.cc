#include "anfis/report/summary_plots.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <string>

#include "anfis/core/util/error.h"
#include "anfis/core/util/number_format.h"
#include "gnuplot_text.h"

namespace anfis {
namespace {

using report_internal::kNumColours;
using report_internal::kTitleBandPx;
using report_internal::Quote;

// A filled circle, small enough that events a few pixels apart stay apart.
constexpr const char* kPointStyle = "pt 7 ps 0.8";

void ValidateOptions(const PlotOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw Error("PlotOptions", error);
}

void CheckFinite(const std::vector<double>& values, const char* where, const std::string& what) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      throw Error(where, what + "[" + std::to_string(i) + "] is " + FormatShortest(values[i]) +
                             "; every value must be finite");
    }
  }
}

// The smallest and largest of the values seen so far.
struct Hull {
  bool empty = true;
  double lo = 0.0;
  double hi = 0.0;
  void Add(const std::vector<double>& values) {
    for (const double v : values) {
      lo = empty ? v : std::min(lo, v);
      hi = empty ? v : std::max(hi, v);
      empty = false;
    }
  }
  // Widened by 5 % of the span each side; a single value by half its magnitude (at least 0.5);
  // [0, 1] without values.
  std::pair<double, double> Padded() const {
    if (empty) return {0.0, 1.0};
    const double pad =
        hi > lo ? 0.05 * (hi - lo) : 0.5 * std::max(1.0, std::max(std::fabs(lo), std::fabs(hi)));
    return {lo - pad, hi + pad};
  }
};

std::string Range(const std::pair<double, double>& range) {
  return "[" + FormatShortest(range.first) + ":" + FormatShortest(range.second) + "]";
}

std::string KeyTitle(const std::string& name, std::size_t n) {
  return Quote(name + " (n = " + std::to_string(n) + ")");
}

std::string LineType(std::size_t series) {
  return "lt " + std::to_string(series % kNumColours + 1);
}

// The shared style and the optional title of a one-panel picture.
std::string Preamble(const PlotOptions& options) {
  std::string s = report_internal::StylePreamble();
  if (!options.title.empty()) s += "set title " + Quote(options.title) + " font ',13'\n";
  return s;
}

PlotScript Finish(std::string body, const PlotOptions& options) {
  PlotScript script;
  script.body = std::move(body);
  script.width_px = options.width_px;
  script.height_px = options.panel_height_px + (options.title.empty() ? 0 : kTitleBandPx);
  return script;
}

// gnuplot needs one plotted element that is not a keyentry; with no data, an invisible one.
std::string PlotCommand(const std::vector<std::string>& elements, bool any_data) {
  std::string s = "plot ";
  if (!any_data) s += "NaN notitle" + std::string(elements.empty() ? "" : ", \\\n     ");
  for (std::size_t k = 0; k < elements.size(); ++k) {
    if (k > 0) s += ", \\\n     ";
    s += elements[k];
  }
  return s + "\n";
}

// The number a matrix cell shows.
std::string CellText(double v) {
  if (v == 0.0) return "0";  // also -0
  if (v == std::floor(v) && std::fabs(v) < 1e15) return FormatShortest(v);
  return FormatSignificant(v, 3);
}

}  // namespace

PlotScript CdfPlotScript(const std::vector<CdfSeries>& series, const std::string& x_label,
                         const PlotOptions& options) {
  ValidateOptions(options);
  if (series.empty()) throw Error("CdfPlotScript", "no series to draw");
  Hull hull;
  for (const CdfSeries& s : series) {
    CheckFinite(s.values, "CdfPlotScript", "series '" + s.name + "' value");
    hull.Add(s.values);
  }
  auto range = hull.Padded();
  if (!hull.empty && hull.lo >= 0.0) range.first = std::max(0.0, range.first);

  std::string s = "# anfis: empirical CDF of " + std::to_string(series.size()) +
                  " series, F(x) = (values <= x) / n\n";
  std::vector<std::string> elements;
  bool any_data = false;
  for (std::size_t k = 0; k < series.size(); ++k) {
    const std::vector<double>& values = series[k].values;
    const std::string style =
        "with steps " + LineType(k) + " title " + KeyTitle(series[k].name, values.size());
    if (values.empty()) {
      elements.push_back("keyentry " + style);
      continue;
    }
    any_data = true;
    std::vector<double> sorted = values;
    std::sort(sorted.begin(), sorted.end());
    const std::string block = "$cdf" + std::to_string(k + 1);
    const double n = static_cast<double>(sorted.size());
    s += block + " << EOD\n# x F\n";
    s += FormatShortest(range.first) + " 0\n";
    for (std::size_t i = 0; i < sorted.size(); ++i) {
      if (i + 1 < sorted.size() && sorted[i + 1] == sorted[i]) continue;  // the last of a tie
      s += FormatShortest(sorted[i]) + " " + FormatShortest(static_cast<double>(i + 1) / n) + "\n";
    }
    s += FormatShortest(range.second) + " 1\n";
    s += "EOD\n";
    elements.push_back(block + " using 1:2 " + style);
  }
  s += Preamble(options);
  s += "set xlabel " + Quote(x_label) + "\n";
  s += "set ylabel 'cumulative fraction'\n";
  s += "set xrange " + Range(range) + "\n";
  s += "set yrange [0:1.05]\n";
  s += "set ytics 0,0.1,1\n";
  // Bottom right: where CDF curves, which end at 1, leave room.
  s += "set key inside right bottom Left reverse samplen 2 spacing 1.1 opaque\n";
  s += PlotCommand(elements, any_data);
  return Finish(std::move(s), options);
}

PlotScript MatrixPlotScript(const std::vector<std::string>& row_labels,
                            const std::vector<std::string>& column_labels,
                            const std::vector<std::vector<double>>& values,
                            const std::string& x_label, const std::string& y_label,
                            const PlotOptions& options) {
  ValidateOptions(options);
  if (row_labels.empty() || column_labels.empty()) {
    throw Error("MatrixPlotScript", "the matrix needs at least one row and one column label");
  }
  if (values.size() != row_labels.size()) {
    throw Error("MatrixPlotScript", "values has " + std::to_string(values.size()) + " rows for " +
                                        std::to_string(row_labels.size()) + " row labels");
  }
  Hull hull;
  for (std::size_t r = 0; r < values.size(); ++r) {
    if (values[r].size() != column_labels.size()) {
      throw Error("MatrixPlotScript", "row " + std::to_string(r + 1) + " has " +
                                          std::to_string(values[r].size()) + " values for " +
                                          std::to_string(column_labels.size()) + " column labels");
    }
    CheckFinite(values[r], "MatrixPlotScript", "row " + std::to_string(r + 1) + " value");
    hull.Add(values[r]);
  }
  const double lo = std::min(0.0, hull.lo);
  double hi = std::max(0.0, hull.hi);
  if (hi == lo) hi = lo + 1.0;
  const std::size_t rows = row_labels.size();
  const std::size_t columns = column_labels.size();

  std::string s = "# anfis: matrix of " + std::to_string(rows) + " rows x " +
                  std::to_string(columns) + " columns, row 0 at the top\n";
  s += "$matrix << EOD\n# column row value text text_colour\n";
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < columns; ++c) {
      const double v = values[r][c];
      // White text on the darker half of the palette.
      const bool dark = (v - lo) / (hi - lo) > 0.55;
      s += std::to_string(c) + " " + std::to_string(r) + " " + FormatShortest(v) + " \"" +
           CellText(v) + "\" " + (dark ? "0xffffff" : "0x000000") + "\n";
    }
  }
  s += "EOD\n";
  s += Preamble(options);
  s += "unset grid\n";
  s += "unset key\n";
  s += "set border 15 lw 1\n";
  s += "set tics scale 0\n";
  s += "set xlabel " + Quote(x_label) + "\n";
  s += "set ylabel " + Quote(y_label) + "\n";
  s += "set xrange [-0.5:" + FormatShortest(static_cast<double>(columns) - 0.5) + "]\n";
  s += "set yrange [" + FormatShortest(static_cast<double>(rows) - 0.5) + ":-0.5]\n";
  auto tics = [](const std::vector<std::string>& labels) {
    std::string t = "(";
    for (std::size_t k = 0; k < labels.size(); ++k) {
      if (k > 0) t += ", ";
      t += Quote(labels[k]) + " " + std::to_string(k);
    }
    return t + ")";
  };
  // Many columns: slanted labels, so that long class names do not run into each other.
  s += "set xtics " + tics(column_labels) + (columns > 6 ? " rotate by 30 right" : "") + "\n";
  s += "set ytics " + tics(row_labels) + "\n";
  s += "set style fill solid 1.0 border lc rgb '#ffffff'\n";
  s += "set palette defined (0 '#ffffff', 1 '#08519c')\n";
  s += "set cbrange [" + FormatShortest(lo) + ":" + FormatShortest(hi) + "]\n";
  s += "plot $matrix using 1:2:(0.5):(0.5):3 with boxxyerror fillcolor palette notitle, \\\n";
  s += "     $matrix using 1:2:4:5 with labels textcolor rgb variable notitle\n";
  return Finish(std::move(s), options);
}

PlotScript EventPlotScript(const std::vector<EventSeries>& series, const std::string& x_label,
                           const std::string& y_label,
                           std::optional<std::pair<double, double>> x_range,
                           const PlotOptions& options) {
  ValidateOptions(options);
  if (series.empty()) throw Error("EventPlotScript", "no series to draw");
  if (x_range && !(std::isfinite(x_range->first) && std::isfinite(x_range->second) &&
                   x_range->first < x_range->second)) {
    throw Error("EventPlotScript", "x_range " + Range(*x_range) + " must be finite with lo < hi");
  }
  Hull x_hull;
  Hull y_hull;
  for (const EventSeries& e : series) {
    if (e.x.size() != e.y.size()) {
      throw Error("EventPlotScript", "series '" + e.name + "' has " + std::to_string(e.x.size()) +
                                         " x and " + std::to_string(e.y.size()) + " y values");
    }
    CheckFinite(e.x, "EventPlotScript", "series '" + e.name + "' x");
    CheckFinite(e.y, "EventPlotScript", "series '" + e.name + "' y");
    x_hull.Add(e.x);
    y_hull.Add(e.y);
  }
  std::string s =
      "# anfis: events of " + std::to_string(series.size()) + " series as points (x, y)\n";
  std::vector<std::string> elements;
  bool any_data = false;
  for (std::size_t k = 0; k < series.size(); ++k) {
    const EventSeries& e = series[k];
    const std::string style =
        "with points " + LineType(k) + " " + kPointStyle + " title " + KeyTitle(e.name, e.x.size());
    if (e.x.empty()) {
      elements.push_back("keyentry " + style);
      continue;
    }
    any_data = true;
    const std::string block = "$events" + std::to_string(k + 1);
    s += block + " << EOD\n# x y\n";
    for (std::size_t i = 0; i < e.x.size(); ++i) {
      s += FormatShortest(e.x[i]) + " " + FormatShortest(e.y[i]) + "\n";
    }
    s += "EOD\n";
    elements.push_back(block + " using 1:2 " + style);
  }
  s += Preamble(options);
  s += "set xlabel " + Quote(x_label) + "\n";
  s += "set ylabel " + Quote(y_label) + "\n";
  s += "set xrange " + Range(x_range ? *x_range : x_hull.Padded()) + "\n";
  s += "set yrange " + Range(y_hull.Padded()) + "\n";
  // Beside the graph: events may lie anywhere in it.
  s += "set key outside right top vertical Left reverse samplen 1\n";
  s += PlotCommand(elements, any_data);
  return Finish(std::move(s), options);
}

}  // namespace anfis
