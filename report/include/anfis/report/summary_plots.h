// Pictures that summarise many runs (an FDI evaluation campaign): empirical distributions, e.g.
// of alarm delays per fault class; a matrix as a heat map, e.g. true against alarmed class; and
// events on an axis, e.g. false alarms over the cumulated fault-free hours.
//
// Like plot.h, each function is a pure script generator: one panel, the data inline as data
// blocks ($cdf1, $matrix, $events1, ...), numbers in their shortest round-trip form
// (FormatShortest), no terminal, no output name and no timestamp, so the same arguments give the
// same text byte for byte. RenderPlot (plot.h) draws the script to PNG or SVG.
//
// Every series appears in the key as "<name> (n = <number of values or events>)", an empty one
// too: it draws nothing, and a picture whose series are all empty still renders (empty axes).
// The picture is options.width_px wide and options.panel_height_px high, plus the title band
// when options.title is not empty (no title otherwise). Units are the caller's, named in the axis
// labels ("alarm delay (s)", "fault-free time (h)").
//
// Errors: anfis::Error (where = the function's name, or "PlotOptions") for invalid options, no
// series, a non-finite value, or sizes that do not match.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "anfis/report/plot.h"

namespace anfis {

// One sample drawn as its empirical cumulative distribution.
struct CdfSeries {
  std::string name;
  std::vector<double> values;  // any order; ties allowed
};

// One step curve per series: F(x) = (number of values <= x) / n, from 0 at the left end of the x
// range to 1 at the right end. Data block $cdf<k> (k = series index + 1, non-empty series only)
// holds the curve's corners "x F": the range's left end with 0, each distinct value with F at
// it, the range's right end with 1. The x range is the hull of all series' values widened by 5 %
// each side (a single value: +- half its magnitude, at least 0.5), not below 0 when no value is
// negative; [0, 1] when there is no value at all. y is the fraction in [0, 1].
PlotScript CdfPlotScript(const std::vector<CdfSeries>& series, const std::string& x_label,
                         const PlotOptions& options = {});

// values[r][c] as a grid of cells, row r (labelled row_labels[r]) from the top down, column c
// (column_labels[c]) from left to right; each cell coloured from white (min(0, smallest value))
// to dark blue (max(0, largest value)) and showing its number: an integral value as an integer,
// any other with 3 significant digits. For a confusion matrix: rows the true class (y_label
// "true class"), columns the alarmed class (x_label "alarmed class"). Data block $matrix has one
// line "column row value "text" text_colour" per cell. Throws Error when a label list is empty,
// the value grid is not row_labels.size() x column_labels.size() or a value is not finite.
PlotScript MatrixPlotScript(const std::vector<std::string>& row_labels,
                            const std::vector<std::string>& column_labels,
                            const std::vector<std::vector<double>>& values,
                            const std::string& x_label, const std::string& y_label,
                            const PlotOptions& options = {});

// Events as points (x[i], y[i]): e.g. x the cumulated fault-free time at which a false alarm was
// raised and y the alarm's observer or its running count.
struct EventSeries {
  std::string name;
  std::vector<double> x;
  std::vector<double> y;  // as many as x
};

// One colour of points per series; data block $events<k> (non-empty series only) holds "x y".
// `x_range` is the axis range shown (lo < hi), e.g. [0, total fault-free hours], so that the
// stretch without events is seen; without it the hull of all x widened as in CdfPlotScript (not
// clamped at 0). The y range is the hull of all y widened the same way. Throws Error when a
// series' x and y differ in length, a value is not finite or x_range is not finite with lo < hi.
PlotScript EventPlotScript(const std::vector<EventSeries>& series, const std::string& x_label,
                           const std::string& y_label,
                           std::optional<std::pair<double, double>> x_range = std::nullopt,
                           const PlotOptions& options = {});

}  // namespace anfis
