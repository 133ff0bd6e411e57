// Pictures with gnuplot (issue 3 section 3.7): the membership functions of a model, one panel per
// input like the paper's Figs. 7-8, and estimate-versus-measured traces from a rig log.
//
// Two steps, so that the picture can be tested without running anything:
//  1. *Script generation* is pure and deterministic: a gnuplot script body with the data inline
//     as data blocks ($input1 << EOD ... EOD), numbers in their shortest round-trip form, no
//     timestamps and no file names. The same model or log gives the same text byte for byte.
//  2. *Rendering* adds the terminal (PNG through pngcairo or SVG, chosen by the output file's
//     extension) and the output name, runs gnuplot with posix_spawn and renames the picture into
//     place: gnuplot writes to a temporary name in the output's folder, so an existing picture is
//     replaced only by a complete new one. A missing gnuplot, a gnuplot error or an empty result
//     throws anfis::Error whose where() is the output file.
//
// MF panels: x in the input's signal units, x = offset + scale z (the model's input scaling is
// undone, sugeno.h), membership mu = exp(log mu) from runtime/membership.h, i.e. eq. (11) for
// Gaussians and 1 / (1 + |(z - c) / a|^(2 b)) for bells. Trace panels: log columns against t_s.
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "anfis/core/log/log.h"
#include "anfis/core/model/anfis_model.h"

namespace anfis {

enum class PlotFormat { kPng, kSvg };

// From the extension of `path`, ".png" or ".svg" (any case); throws Error(path, ...) otherwise.
PlotFormat PlotFormatFromPath(const std::string& path);

struct PlotOptions {
  // Picture width in pixels (SVG: user units of the same size).
  int width_px = 1000;
  // Height of one panel in pixels; the picture is panels * panel_height_px plus a title band.
  int panel_height_px = 300;
  // Points per MF curve, evenly spaced over the panel's x range (>= 2).
  size_t mf_samples = 401;
  // x range per input in signal units (the input's units, e.g. cm), one pair per model input,
  // lo < hi; empty: each MF's centre +- 3 widths, over all MFs of the input.
  std::vector<std::pair<double, double>> mf_ranges;
  // Overall title; empty: derived from the model or log.
  std::string title;
  // The gnuplot program: a name looked up in PATH, or a path.
  std::string gnuplot = "gnuplot";

  bool IsValid(std::string* error) const;
};

// A gnuplot script without terminal and output (those depend on the file written), and the
// picture size it is laid out for.
struct PlotScript {
  std::string body;
  int width_px = 0;
  int height_px = 0;
};

// The unit of a signal from its name's suffix ("h2_cm" -> "cm", "u1_pct" -> "%", "t_s" -> "s",
// "q23_cm3_s" -> "cm^3/s", "h2_cm[k-1]" -> "cm"); empty when the name carries none.
std::string SignalUnit(const std::string& name);

// The x range in signal units shown for `input`: options.mf_ranges[input] when given, else the
// hull of offset + scale (c +- 3 width) over the input's MFs. Throws Error for a bad index.
std::pair<double, double> MembershipPlotRange(const AnfisModel& model, size_t input,
                                              const PlotOptions& options = {});

// One panel per input; data block $input<i+1> has columns x, mu_1 ... mu_m (m = mf_count(i)) at
// options.mf_samples points. Throws Error when the model or the options are invalid.
PlotScript MembershipPlotScript(const AnfisModel& model, const PlotOptions& options = {});

struct TracePanel {
  std::vector<std::string> columns;  // log columns drawn against t_s, the first one in black
  std::string title;                 // empty: none (the key names the columns)
};

// One data block $log with t_s and every column named (each once), then one panel per entry of
// `panels`. Throws Error naming the column when one is missing from the log, when a panel is
// empty, or when the log has fewer than two rows.
PlotScript TracePlotScript(const Log& log, const std::vector<TracePanel>& panels,
                           const PlotOptions& options = {});

// The script gnuplot runs: terminal for `format` at the script's size, `set output` to
// output_file, the body, `unset output`.
std::string CompleteScript(const PlotScript& script, PlotFormat format,
                           const std::string& output_file);

// True when options.gnuplot names an executable (a path, or a name found in PATH).
bool GnuplotAvailable(const PlotOptions& options = {});

// Runs gnuplot on `script` and puts the picture at `path` atomically (format by extension).
// Throws Error(path, ...) when gnuplot is missing, fails (its messages are quoted) or writes
// nothing; `path` is then left as it was and no temporary file remains.
void RenderPlot(const PlotScript& script, const std::string& path, const PlotOptions& options = {});

// MembershipPlotScript + RenderPlot.
void PlotMembershipFunctions(const AnfisModel& model, const std::string& path,
                             const PlotOptions& options = {});
// TracePlotScript + RenderPlot.
void PlotTraces(const Log& log, const std::vector<TracePanel>& panels, const std::string& path,
                const PlotOptions& options = {});

}  // namespace anfis
