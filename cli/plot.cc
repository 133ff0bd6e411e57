// anfis plot: the membership functions of a model (like the paper's Figs. 7-8) and traces of log
// columns against time (estimate versus measurement), drawn by gnuplot as PNG or SVG.
#include "anfis/report/plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "anfis/core/log/log.h"
#include "anfis/core/model/anfis_model.h"
#include "anfis/core/model/model_json.h"
#include "anfis/core/util/error.h"
#include "anfis/core/util/number_format.h"
#include "plot_command.h"

namespace anfis::cli {
namespace {

// Options every picture has.
struct PictureArgs {
  std::string out;
  PlotOptions options;
  bool quiet = false;

  void Add(CLI::App& cmd) {
    cmd.add_option("-o,--out", out, "picture to write (.png or .svg)")->required();
    cmd.add_option("--title", options.title, "overall title (default: derived)");
    cmd.add_option("--width", options.width_px, "width in pixels")
        ->check(CLI::Range(200, 10000))
        ->capture_default_str();
    cmd.add_option("--panel-height", options.panel_height_px, "height of one panel in pixels")
        ->check(CLI::Range(100, 5000))
        ->capture_default_str();
    cmd.add_option("--gnuplot", options.gnuplot, "gnuplot program")->capture_default_str();
    cmd.add_flag("-q,--quiet", quiet, "print nothing on success");
  }
};

Log ReadAnyLog(const std::string& path) {
  LogReadOptions read;
  read.required_columns = {"t_s"};
  read.allow_irregular_time = true;
  return ReadLogCsv(path, read);
}

// The log column that input `i` of `model` reads: an observer's signal (its own estimate is the
// output signal), a static model's input name.
std::string InputColumn(const AnfisModel& model, size_t i) {
  const ModelInput& input = model.inputs()[i];
  if (model.kind() == ModelKind::kObserver) {
    return input.signal == kSelfSignal ? model.output() : input.signal;
  }
  return input.name;
}

// Per input, the range its signal covers in the log, so the MFs are shown over the operating
// range (as in the paper's figures) rather than over their own tails.
std::vector<std::pair<double, double>> RangesFromLog(const AnfisModel& model,
                                                     const std::string& log_path) {
  const Log log = ReadAnyLog(log_path);
  std::vector<std::pair<double, double>> ranges;
  for (size_t i = 0; i < model.num_inputs(); ++i) {
    const std::string column = InputColumn(model, i);
    if (log.IndexOf(column) < 0) {
      throw Error(log_path,
                  "no column '" + column + "' for model input '" + model.inputs()[i].name + "'");
    }
    const std::vector<double>& v = log.Column(column);
    const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
    // A constant signal still gets a readable axis: 1 unit either side.
    ranges.emplace_back(*lo < *hi ? *lo : *lo - 1.0, *lo < *hi ? *hi : *hi + 1.0);
  }
  return ranges;
}

std::vector<std::string> SplitColumns(const std::string& list, const std::string& option) {
  std::vector<std::string> columns;
  size_t begin = 0;
  while (begin <= list.size()) {
    const size_t end = std::min(list.find(',', begin), list.size());
    const std::string name = list.substr(begin, end - begin);
    if (name.empty()) throw Error(option, "empty column name in '" + list + "'");
    columns.push_back(name);
    begin = end + 1;
  }
  return columns;
}

// The rows with from_s <= t <= to_s.
Log TimeWindow(const Log& log, double from_s, double to_s, const std::string& path) {
  Log window;
  window.columns = log.columns;
  window.values.resize(log.columns.size());
  const std::vector<double>& t = log.values[0];
  for (size_t r = 0; r < log.rows(); ++r) {
    if (t[r] < from_s || t[r] > to_s) continue;
    for (size_t c = 0; c < log.columns.size(); ++c) window.values[c].push_back(log.values[c][r]);
  }
  if (window.rows() < 2) {
    throw Error(path, "fewer than two rows between --from " + FormatFixedPrintf(from_s, 6) +
                          " s and --to " + FormatFixedPrintf(to_s, 6) + " s");
  }
  return window;
}

void RegisterMfs(CLI::App& plot) {
  struct Args {
    PictureArgs picture;
    std::string model;
    std::string log;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = plot.add_subcommand(
      "mfs", "membership functions of a model, one panel per input, x in signal units");
  cmd->add_option("-m,--model", args->model, "model file (JSON)")->required();
  cmd->add_option("--log", args->log,
                  "rig log whose signal ranges set the x axes (default: the MFs' own extent)");
  cmd->add_option("--samples", args->picture.options.mf_samples, "points per curve")
      ->check(CLI::Range(2, 100000))
      ->capture_default_str();
  args->picture.Add(*cmd);
  cmd->callback([args] {
    const AnfisModel model = LoadModel(args->model);
    PlotOptions options = args->picture.options;
    if (!args->log.empty()) options.mf_ranges = RangesFromLog(model, args->log);
    PlotMembershipFunctions(model, args->picture.out, options);
    if (!args->picture.quiet) std::printf("picture: %s\n", args->picture.out.c_str());
  });
}

void RegisterTrace(CLI::App& plot) {
  struct Args {
    PictureArgs picture;
    std::string log;
    std::string columns;
    std::vector<std::string> panels;
    double from_s = -HUGE_VAL;
    double to_s = HUGE_VAL;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd =
      plot.add_subcommand("trace", "log columns against t_s, e.g. estimate versus measurement");
  cmd->add_option("--log", args->log, "log (CSV with t_s first)")->required();
  cmd->add_option("--columns", args->columns,
                  "first panel: comma-separated columns, the measurement first (drawn in black)")
      ->required();
  cmd->add_option("--panel", args->panels,
                  "a further panel of comma-separated columns; repeatable");
  cmd->add_option("--from", args->from_s, "first time shown (s)");
  cmd->add_option("--to", args->to_s, "last time shown (s)");
  args->picture.Add(*cmd);
  cmd->callback([args] {
    if (!(args->from_s < args->to_s)) throw Error("--from", "must be less than --to");
    const Log log = TimeWindow(ReadAnyLog(args->log), args->from_s, args->to_s, args->log);
    std::vector<TracePanel> panels;
    panels.push_back({SplitColumns(args->columns, "--columns"), ""});
    for (const std::string& p : args->panels) panels.push_back({SplitColumns(p, "--panel"), ""});
    for (const TracePanel& panel : panels) {
      for (const std::string& c : panel.columns) {
        if (log.IndexOf(c) < 0) throw Error(args->log, "no column '" + c + "'");
      }
    }
    PlotOptions options = args->picture.options;
    if (options.title.empty()) options.title = args->log;
    PlotTraces(log, panels, args->picture.out, options);
    if (!args->picture.quiet) std::printf("picture: %s\n", args->picture.out.c_str());
  });
}

}  // namespace

void RegisterPlot(CLI::App& app) {
  CLI::App* plot = app.add_subcommand("plot", "pictures with gnuplot (PNG or SVG)");
  plot->require_subcommand(1);
  RegisterMfs(*plot);
  RegisterTrace(*plot);
}

}  // namespace anfis::cli
