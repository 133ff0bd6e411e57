// anfis export --to fis|fll <model.json> -o <file> [--ranges-from <log.csv> ...]: the model as a
// static Sugeno system in the other tool's format; what the format cannot hold (input scaling,
// folded in; observer lags and recurrence; provenance) is listed on stderr and as comments in the
// file. The input ranges written are the span of an observer's regressors over the series-parallel
// rows of the given logs (core/model/observer_data.h; e.g. its training logs), else the MFs' c +- 3
// sigma hull (core/imex/static_model.h).
//
// anfis import <file.fis|.fll> -o <model.json> [--observer <signal> ...]: a static model, or with
// --observer one wrapped as a dedicated observer (each input a regressor: from --regressors, or
// parsed from input names of the form signal[k] / signal[k-N], which is how `anfis export` names
// an observer's inputs), ready for `anfis emit`. The output file is written atomically and only
// when the model is valid.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cctype>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "anfis/core/imex/fis_format.h"
#include "anfis/core/imex/fll_format.h"
#include "anfis/core/model/model_json.h"
#include "anfis/core/model/observer_data.h"
#include "anfis/core/util/error.h"
#include "exchange_command.h"

namespace anfis::cli {
namespace {

std::string FormatOf(const std::string& explicit_format, const std::string& path,
                     const char* option) {
  if (!explicit_format.empty()) return explicit_format;
  const auto dot = path.rfind('.');
  const std::string ext = dot == std::string::npos ? "" : path.substr(dot + 1);
  if (ext == "fis" || ext == "fll") return ext;
  throw Error(option, "cannot tell the format of \"" + path + "\" (.fis or .fll); say it with " +
                          std::string(option[2] == 't' ? "--to" : "--from"));
}

struct ExportArgs {
  std::string model;
  std::string to;
  std::string out;
  std::vector<std::string> ranges_from;
  bool quiet = false;
};

// The span of each regressor of an observer model over the series-parallel rows of `logs`.
std::vector<std::pair<double, double>> DataRanges(const AnfisModel& model,
                                                  const std::vector<std::string>& logs,
                                                  size_t* rows) {
  if (model.kind() != ModelKind::kObserver) {
    throw Error("--ranges-from", "\"" + model.name() +
                                     "\" is a static model: only an observer's regressors name "
                                     "the log columns to take ranges from");
  }
  const SeriesParallelData d =
      MakeSeriesParallelData(model.output(), ModelRegressors(model), ReadLogs(logs));
  std::vector<std::pair<double, double>> ranges;
  for (size_t i = 0; i < d.data.num_inputs; ++i) {
    double lo = d.data.X(0, i), hi = lo;
    for (size_t k = 1; k < d.data.num_rows; ++k) {
      lo = std::min(lo, d.data.X(k, i));
      hi = std::max(hi, d.data.X(k, i));
    }
    ranges.emplace_back(lo, hi);
  }
  *rows = d.data.num_rows;
  return ranges;
}

void RunExport(const ExportArgs& a) {
  const AnfisModel model = LoadModel(a.model);
  const std::string format = FormatOf(a.to, a.out, "--to");
  imex::ExportOptions options;
  size_t rows = 0;
  if (!a.ranges_from.empty()) options.input_ranges = DataRanges(model, a.ranges_from, &rows);
  const std::vector<std::string> dropped = format == "fis"
                                               ? imex::WriteFisFile(model, a.out, options).dropped
                                               : imex::WriteFllFile(model, a.out, options).dropped;
  if (a.quiet) return;
  std::fprintf(stderr, "export: %s -> %s (%s)\n", a.model.c_str(), a.out.c_str(),
               format == "fis" ? "MATLAB .fis" : "fuzzylite FLL");
  if (a.ranges_from.empty()) {
    std::fprintf(stderr, "export: input ranges: the MFs' centre +- 3 widths (no --ranges-from)\n");
  } else {
    std::fprintf(stderr, "export: input ranges: the span of %zu rows of %zu log(s)\n", rows,
                 a.ranges_from.size());
  }
  for (const std::string& d : dropped) std::fprintf(stderr, "export: left out: %s\n", d.c_str());
}

struct ImportArgs {
  std::string file;
  std::string from;
  std::string out;
  std::string name;
  std::string observer;  // output signal; empty: a static model
  std::vector<std::string> regressors;
  double sample_time_s = 1.0;
  bool quiet = false;
};

bool IsSignalName(const std::string& s) {
  if (s.empty() || std::isdigit(static_cast<unsigned char>(s[0]))) return false;
  for (const char c : s) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') return false;
  }
  return true;
}

// A lag of 1 to 6 digits.
bool ParseLag(const std::string& s, int* lag) {
  if (s.empty() || s.size() > 6) return false;
  for (const char c : s) {
    if (!std::isdigit(static_cast<unsigned char>(c))) return false;
  }
  *lag = std::stoi(s);
  return true;
}

// "signal:lag" (as_name false) or an input name "signal[k]" / "signal[k-N]" (as_name true).
bool ParseRegressor(const std::string& text, bool as_name, ModelInput* in) {
  std::string signal, lag_text;
  if (as_name) {
    const size_t open = text.find("[k");
    if (open == std::string::npos || text.back() != ']') return false;
    signal = text.substr(0, open);
    const std::string inner = text.substr(open + 2, text.size() - open - 3);  // "" or "-N"
    if (!inner.empty() && (inner[0] != '-' || inner.size() < 2)) return false;
    lag_text = inner.empty() ? "0" : inner.substr(1);
  } else {
    const size_t colon = text.find(':');
    if (colon == std::string::npos) return false;
    signal = text.substr(0, colon);
    lag_text = text.substr(colon + 1);
  }
  int lag = 0;
  if (!IsSignalName(signal) || !ParseLag(lag_text, &lag)) return false;
  in->signal = signal;
  in->lag = lag;
  return true;
}

void WrapAsObserver(const ImportArgs& a, AnfisModel* model) {
  const size_t n = model->num_inputs();
  if (!a.regressors.empty() && a.regressors.size() != n) {
    throw Error("--regressors", std::to_string(a.regressors.size()) + " given, the model has " +
                                    std::to_string(n) + " inputs");
  }
  for (size_t i = 0; i < n; ++i) {
    ModelInput in = model->inputs()[i];
    if (!a.regressors.empty()) {
      if (!ParseRegressor(a.regressors[i], false, &in)) {
        throw Error("--regressors", "\"" + a.regressors[i] + "\" is not signal:lag");
      }
    } else if (!ParseRegressor(in.name, true, &in)) {
      throw Error("--observer", "input " + std::to_string(i + 1) + " \"" + in.name +
                                    "\" does not name a regressor (signal[k] or signal[k-N]); "
                                    "give --regressors signal:lag,...");
    }
    ModelInput& target = model->mutable_input(i);
    target.signal = in.signal;
    target.lag = in.lag;
  }
  model->set_kind(ModelKind::kObserver);
  model->set_output(a.observer);
  model->set_sample_time_s(a.sample_time_s);
}

void RunImport(const ImportArgs& a) {
  const std::string format = FormatOf(a.from, a.file, "--from");
  std::vector<std::string> notes;
  AnfisModel model;
  if (format == "fis") {
    imex::FisImport r = imex::ReadFisFile(a.file);
    model = std::move(r.model);
    notes = std::move(r.notes);
  } else {
    imex::FllImport r = imex::ReadFllFile(a.file);
    model = std::move(r.model);
    notes = std::move(r.notes);
  }
  if (!a.name.empty()) model.set_name(a.name);
  if (!a.observer.empty()) WrapAsObserver(a, &model);
  std::string why;
  if (!model.IsValid(&why)) throw Error(a.out, "the imported model is not valid: " + why);
  SaveModel(model, a.out);
  if (a.quiet) return;
  std::fprintf(stderr, "import: %s -> %s (%s, %zu inputs, %zu rules%s)\n", a.file.c_str(),
               a.out.c_str(), model.partition() == runtime::Partition::kGrid ? "grid" : "scatter",
               model.num_inputs(), model.num_rules(),
               a.observer.empty() ? ", static" : (", observer of " + a.observer).c_str());
  for (const std::string& note : notes) std::fprintf(stderr, "import: note: %s\n", note.c_str());
}

}  // namespace

void RegisterExport(CLI::App& app) {
  auto args = std::make_shared<ExportArgs>();
  CLI::App* cmd = app.add_subcommand(
      "export", "write a model as a MATLAB .fis or a fuzzylite FLL file (static Sugeno system)");
  cmd->add_option("model", args->model, "model JSON (anfis.model/1)")->required();
  cmd->add_option("-o,--out", args->out, "output file (.fis or .fll)")->required();
  cmd->add_option("--to", args->to, "format (default: from the output's extension)")
      ->check(CLI::IsMember({"fis", "fll"}));
  cmd->add_option("--ranges-from", args->ranges_from,
                  "observer models: write as input ranges the span of the regressors over these "
                  "logs (e.g. the training logs); default: the MFs' centre +- 3 widths")
      ->delimiter(',');
  cmd->add_flag("-q,--quiet", args->quiet, "print nothing on success");
  cmd->callback([args]() { RunExport(*args); });
}

void RegisterImport(CLI::App& app) {
  auto args = std::make_shared<ImportArgs>();
  CLI::App* cmd = app.add_subcommand(
      "import", "read a MATLAB .fis or fuzzylite FLL file into a model JSON (static or observer)");
  cmd->add_option("file", args->file, ".fis or .fll file")->required();
  cmd->add_option("-o,--out", args->out, "model JSON to write")->required();
  cmd->add_option("--from", args->from, "format (default: from the file's extension)")
      ->check(CLI::IsMember({"fis", "fll"}));
  cmd->add_option("--name", args->name, "model name (default: the file's system name)");
  cmd->add_option("--observer", args->observer,
                  "wrap as a dedicated observer estimating this signal (e.g. h1_cm)");
  cmd->add_option("--regressors", args->regressors,
                  "with --observer: signal:lag per input, in order (default: parsed from input "
                  "names signal[k-N])")
      ->delimiter(',');
  cmd->add_option("--sample-time-s", args->sample_time_s, "with --observer: sample time, s")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_flag("-q,--quiet", args->quiet, "print nothing on success");
  cmd->callback([args]() { RunImport(*args); });
}

}  // namespace anfis::cli
