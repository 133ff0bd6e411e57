#include "anfis/report/plot.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "anfis/core/util/atomic_file.h"
#include "anfis/core/util/error.h"
#include "anfis/core/util/number_format.h"
#include "anfis/core/util/subprocess.h"
#include "anfis/runtime/membership.h"
#include "gnuplot_text.h"

namespace anfis {
namespace {

using report_internal::kNumColours;
using report_internal::kTitleBandPx;
using report_internal::Quote;

// Above this many curves a key hides the panel; the title gives the count instead.
constexpr size_t kMaxKeyEntries = 12;

std::string Lower(std::string text) {
  for (char& ch : text) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return text;
}

bool EndsWith(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

void ValidateOptions(const PlotOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw Error("PlotOptions", error);
}

// The shared settings, then a column of `panels` panels under one title.
std::string CommonPreamble(size_t panels, const std::string& title) {
  std::string s = report_internal::StylePreamble();
  s += "set lmargin 11\n";
  s += "set multiplot layout " + std::to_string(panels) + ",1 title " + Quote(title) +
       " font ',13'\n";
  return s;
}

std::string AxisLabel(const std::string& name) {
  const std::string unit = SignalUnit(name);
  return unit.empty() ? name : name + " (" + unit + ")";
}

// Where `program` would be executed from: itself when it contains '/', else the first PATH
// entry holding an executable of that name; empty when there is none.

// Removes the temporary files of one rendering however it ends.
class TemporaryFiles {
 public:
  ~TemporaryFiles() {
    for (const std::string& f : files_) std::remove(f.c_str());
  }
  std::string Add(std::string path) {
    files_.push_back(path);
    return path;
  }
  void Release(const std::string& path) {
    files_.erase(std::remove(files_.begin(), files_.end(), path), files_.end());
  }

 private:
  std::vector<std::string> files_;
};

std::string ReadIfPresent(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

}  // namespace

PlotFormat PlotFormatFromPath(const std::string& path) {
  const std::string lower = Lower(path);
  if (EndsWith(lower, ".png")) return PlotFormat::kPng;
  if (EndsWith(lower, ".svg")) return PlotFormat::kSvg;
  throw Error(path, "unknown picture format: the file name must end in .png or .svg");
}

bool PlotOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& what) {
    if (error != nullptr) *error = what;
    return false;
  };
  if (width_px < 200 || width_px > 10000) return fail("width_px must be in 200 ... 10000");
  if (panel_height_px < 100 || panel_height_px > 5000) {
    return fail("panel_height_px must be in 100 ... 5000");
  }
  if (mf_samples < 2 || mf_samples > 100000) return fail("mf_samples must be in 2 ... 100000");
  for (size_t i = 0; i < mf_ranges.size(); ++i) {
    const auto& [lo, hi] = mf_ranges[i];
    if (!(std::isfinite(lo) && std::isfinite(hi) && lo < hi)) {
      return fail("mf_ranges[" + std::to_string(i) + "] must be finite with lo < hi");
    }
  }
  if (gnuplot.empty()) return fail("gnuplot must name a program");
  return true;
}

std::string SignalUnit(const std::string& name) {
  std::string base = name.substr(0, name.find('['));
  // Longest suffixes first: "_cm3_s" must not read as "_s".
  static const std::pair<const char*, const char*> kSuffixes[] = {
      {"_cm3_per_s", "cm^3/s"},
      {"_cm3_s", "cm^3/s"},
      {"_cm2", "cm^2"},
      {"_pct", "%"},
      {"_cm", "cm"},
      {"_s", "s"},
  };
  for (const auto& [suffix, unit] : kSuffixes) {
    if (EndsWith(base, suffix) && base.size() > std::strlen(suffix)) return unit;
  }
  return "";
}

std::pair<double, double> MembershipPlotRange(const AnfisModel& model, size_t input,
                                              const PlotOptions& options) {
  if (input >= model.num_inputs()) {
    throw Error("MembershipPlotRange", "input " + std::to_string(input) + " of a model with " +
                                           std::to_string(model.num_inputs()) + " inputs");
  }
  if (!options.mf_ranges.empty()) {
    if (options.mf_ranges.size() != model.num_inputs()) {
      throw Error("PlotOptions", "mf_ranges has " + std::to_string(options.mf_ranges.size()) +
                                     " entries, the model has " +
                                     std::to_string(model.num_inputs()) + " inputs");
    }
    return options.mf_ranges[input];
  }
  double lo = HUGE_VAL;
  double hi = -HUGE_VAL;
  const double offset = model.offset(input);
  const double scale = model.scale(input);
  for (size_t j = 0; j < model.mf_count(input); ++j) {
    const MembershipFunction mf = model.mf(input, j);
    // Three widths: a Gaussian is down to 1 %, a bell with b = 2 to about 1 %.
    lo = std::min(lo, offset + scale * (mf.centre - 3.0 * mf.width));
    hi = std::max(hi, offset + scale * (mf.centre + 3.0 * mf.width));
  }
  return {lo, hi};
}

PlotScript MembershipPlotScript(const AnfisModel& model, const PlotOptions& options) {
  ValidateOptions(options);
  model.Validate();
  const size_t n = model.num_inputs();
  const std::string name = model.name().empty() ? std::string("model") : model.name();
  const std::string title =
      options.title.empty()
          ? name + ": membership functions (" +
                std::string(model.partition() == runtime::Partition::kGrid ? "grid" : "scatter") +
                " partition, " + std::to_string(model.num_rules()) + " rules)"
          : options.title;
  std::string s = "# anfis: membership functions of model " + Quote(name) + ", " +
                  std::to_string(n) + " inputs, x in signal units (x = offset + scale z)\n";
  // The data first: blocks must exist before the multiplot draws them.
  for (size_t i = 0; i < n; ++i) {
    const auto [lo, hi] = MembershipPlotRange(model, i, options);
    const size_t m = model.mf_count(i);
    s += "$input" + std::to_string(i + 1) + " << EOD\n";
    s += "# x";
    for (size_t j = 0; j < m; ++j) s += " mu" + std::to_string(j + 1);
    s += "\n";
    std::vector<std::array<double, runtime::kMembershipParamStride>> params(m);
    std::vector<runtime::MembershipKind> kinds(m);
    for (size_t j = 0; j < m; ++j) {
      const MembershipFunction mf = model.mf(i, j);
      kinds[j] = mf.kind;
      params[j][runtime::kMfCentre] = mf.centre;
      params[j][runtime::kMfWidth] = mf.width;
      params[j][runtime::kMfShape] = mf.shape;
    }
    for (size_t k = 0; k < options.mf_samples; ++k) {
      const double t = static_cast<double>(k) / static_cast<double>(options.mf_samples - 1);
      // The end point exactly, not lo + (hi - lo) * 1 rounded.
      const double x = k + 1 == options.mf_samples ? hi : lo + (hi - lo) * t;
      const double z = (x - model.offset(i)) / model.scale(i);
      s += FormatShortest(x);
      for (size_t j = 0; j < m; ++j) {
        double log_mu = 0.0;
        ANFIS_CHECK(runtime::LogMembership(kinds[j], params[j].data(), z, &log_mu))
            << "unknown MF kind";
        s += " " + FormatShortest(std::exp(log_mu));
      }
      s += "\n";
    }
    s += "EOD\n";
  }
  s += CommonPreamble(n, title);
  s += "set yrange [0:1.08]\n";
  s += "set ytics 0,0.25,1\n";
  s += "set ylabel 'membership degree'\n";
  for (size_t i = 0; i < n; ++i) {
    const ModelInput& input = model.inputs()[i];
    const auto [lo, hi] = MembershipPlotRange(model, i, options);
    const size_t m = model.mf_count(i);
    std::string panel = "input " + std::to_string(i + 1) + ": " + input.name + "  (" +
                        std::to_string(m) + (m == 1 ? " MF" : " MFs");
    if (model.offset(i) != 0.0 || model.scale(i) != 1.0) {
      panel +=
          ", z = (x - " + FormatShortest(model.offset(i)) + ") / " + FormatShortest(model.scale(i));
    }
    panel += ")";
    s += "set title " + Quote(panel) + "\n";
    s += "set xlabel " + Quote(AxisLabel(input.name)) + "\n";
    s += "set xrange [" + FormatShortest(lo) + ":" + FormatShortest(hi) + "]\n";
    // The right margin is kept without a key too, so that all panels are equally wide.
    s += "set rmargin 14\n";
    s += m <= kMaxKeyEntries
             ? "set key outside right top vertical Left reverse samplen 2 spacing 1.1\n"
             : "unset key\n";
    s += "plot ";
    for (size_t j = 0; j < m; ++j) {
      if (j > 0) s += ", \\\n     ";
      const MembershipFunction mf = model.mf(i, j);
      const std::string key =
          "mf" + std::to_string(j + 1) +
          (mf.kind == runtime::MembershipKind::kGeneralizedBell ? " (bell)" : "");
      s += "$input" + std::to_string(i + 1) + " using 1:" + std::to_string(j + 2) +
           " with lines lt " + std::to_string(j % kNumColours + 1) + " title " + Quote(key);
    }
    s += "\n";
  }
  s += "unset multiplot\n";
  PlotScript script;
  script.body = std::move(s);
  script.width_px = options.width_px;
  script.height_px = static_cast<int>(n) * options.panel_height_px + kTitleBandPx;
  return script;
}

PlotScript TracePlotScript(const Log& log, const std::vector<TracePanel>& panels,
                           const PlotOptions& options) {
  ValidateOptions(options);
  if (panels.empty()) throw Error("TracePlotScript", "no panel to draw");
  if (log.rows() < 2) throw Error("TracePlotScript", "the log has fewer than two rows");
  // Every column once, in the order first named.
  std::vector<std::string> columns;
  for (size_t p = 0; p < panels.size(); ++p) {
    if (panels[p].columns.empty()) {
      throw Error("TracePlotScript", "panel " + std::to_string(p + 1) + " names no column");
    }
    for (const std::string& c : panels[p].columns) {
      if (log.IndexOf(c) < 0) {
        throw Error("TracePlotScript", "the log has no column '" + c + "'");
      }
      if (std::find(columns.begin(), columns.end(), c) == columns.end()) columns.push_back(c);
    }
  }
  const std::vector<double>& t = log.Column("t_s");
  std::vector<const std::vector<double>*> data;
  for (const std::string& c : columns) data.push_back(&log.Column(c));

  std::string s = "# anfis: trace of " + std::to_string(columns.size()) +
                  " log columns against t_s, " + std::to_string(log.rows()) + " rows\n";
  s += "$log << EOD\n# t_s";
  for (const std::string& c : columns) s += " " + c;
  s += "\n";
  for (size_t r = 0; r < log.rows(); ++r) {
    s += FormatShortest(t[r]);
    for (const auto* column : data) s += " " + FormatShortest((*column)[r]);
    s += "\n";
  }
  s += "EOD\n";
  const std::string title =
      options.title.empty() ? std::string("estimate versus measurement") : options.title;
  s += CommonPreamble(panels.size(), title);
  // Fixed margins (character heights) keep the panels equally tall with or without a title.
  s += "set rmargin 4\n";
  s += "set tmargin 2.5\n";
  s += "set bmargin 3.5\n";
  // Above the graph, not over the curves: a trace has no empty corner to put a key in.
  s += "set key outside top right horizontal samplen 2 width 1\n";
  s += "set xrange [" + FormatShortest(t.front()) + ":" + FormatShortest(t.back()) + "]\n";
  s += "set offsets 0, 0, graph 0.05, graph 0.05\n";
  for (size_t p = 0; p < panels.size(); ++p) {
    const TracePanel& panel = panels[p];
    // The unit on the y axis when the panel's columns that have one agree on it.
    std::string unit;
    bool agree = true;
    for (const std::string& c : panel.columns) {
      const std::string u = SignalUnit(c);
      if (u.empty()) continue;
      if (unit.empty()) {
        unit = u;
      } else if (u != unit) {
        agree = false;
      }
    }
    // Top left, on the key's row: a title line of its own would make this panel shorter.
    if (panel.title.empty()) {
      s += "unset label 1\n";
    } else {
      s += "set label 1 " + Quote(panel.title) + " at graph 0, graph 1 offset 0, 1.2 left\n";
    }
    s += "set ylabel " + Quote(agree ? unit : std::string()) + "\n";
    s +=
        "set xlabel " + Quote(p + 1 == panels.size() ? std::string("t (s)") : std::string()) + "\n";
    s += "plot ";
    for (size_t k = 0; k < panel.columns.size(); ++k) {
      if (k > 0) s += ", \\\n     ";
      const size_t index = static_cast<size_t>(
          std::find(columns.begin(), columns.end(), panel.columns[k]) - columns.begin());
      // The first column (the measurement, by convention) in black, the others in colour.
      const std::string style = k == 0
                                    ? std::string("lc rgb '#000000' lw 1.5")
                                    : "lt " + std::to_string((k - 1) % kNumColours + 1) + " lw 1.5";
      s += "$log using 1:" + std::to_string(index + 2) + " with lines " + style + " title " +
           Quote(panel.columns[k]);
    }
    s += "\n";
  }
  s += "unset multiplot\n";
  PlotScript script;
  script.body = std::move(s);
  script.width_px = options.width_px;
  script.height_px = static_cast<int>(panels.size()) * options.panel_height_px + kTitleBandPx;
  return script;
}

std::string CompleteScript(const PlotScript& script, PlotFormat format,
                           const std::string& output_file) {
  const std::string size = std::to_string(script.width_px) + "," + std::to_string(script.height_px);
  std::string s;
  if (format == PlotFormat::kPng) {
    s += "set terminal pngcairo size " + size +
         " noenhanced font 'DejaVu Sans,10' linewidth 1 background rgb 'white'\n";
  } else {
    s += "set terminal svg size " + size +
         " noenhanced font 'DejaVu Sans,10' linewidth 1 background rgb 'white'\n";
  }
  s += "set output " + Quote(output_file) + "\n";
  s += script.body;
  s += "unset output\n";
  return s;
}

bool GnuplotAvailable(const PlotOptions& options) { return !FindProgram(options.gnuplot).empty(); }

void RenderPlot(const PlotScript& script, const std::string& path, const PlotOptions& options) {
  ValidateOptions(options);
  const PlotFormat format = PlotFormatFromPath(path);
  const std::string program = FindProgram(options.gnuplot);
  if (program.empty()) {
    throw Error(path, "cannot draw the picture: gnuplot ('" + options.gnuplot +
                          "') was not found; install it (Debian: apt-get install gnuplot-nox)");
  }
  static std::atomic<unsigned> counter{0};
  const std::string stem =
      path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
  TemporaryFiles temporaries;
  const std::string image = temporaries.Add(stem + (format == PlotFormat::kPng ? ".png" : ".svg"));
  const std::string script_file = temporaries.Add(stem + ".gp");
  const std::string messages = temporaries.Add(stem + ".log");
  // The script names the temporary picture; only a complete one is renamed over `path`.
  try {
    WriteFileAtomically(script_file, CompleteScript(script, format, image));
  } catch (const Error& e) {
    throw Error(path, "cannot write the gnuplot script: " + e.what_only());
  }

  const std::string failed = RunProgram(program, {script_file}, messages, path);
  if (!failed.empty()) {
    throw Error(path,
                "gnuplot failed (" + failed + "): " + MessageExcerpt(ReadIfPresent(messages)));
  }
  struct stat st {};
  if (::stat(image.c_str(), &st) != 0 || st.st_size == 0) {
    throw Error(path, "gnuplot wrote no picture: " + MessageExcerpt(ReadIfPresent(messages)));
  }
  // Flush the picture before it replaces the old one, as WriteFileAtomically does.
  const int fd = ::open(image.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
  if (std::rename(image.c_str(), path.c_str()) != 0) {
    throw Error(path, std::string("cannot rename the picture into place: ") + std::strerror(errno));
  }
  temporaries.Release(image);
}

void PlotMembershipFunctions(const AnfisModel& model, const std::string& path,
                             const PlotOptions& options) {
  PlotFormatFromPath(path);  // a wrong extension fails before any work
  RenderPlot(MembershipPlotScript(model, options), path, options);
}

void PlotTraces(const Log& log, const std::vector<TracePanel>& panels, const std::string& path,
                const PlotOptions& options) {
  PlotFormatFromPath(path);
  RenderPlot(TracePlotScript(log, panels, options), path, options);
}

}  // namespace anfis
