// anfis eval: one-step and free-run errors of an observer on a log, or the RMSE of a static model
// on a table.
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "anfis/core/log/log.h"
#include "anfis/core/log/table.h"
#include "anfis/core/model/model_json.h"
#include "anfis/core/model/observer_data.h"
#include "anfis/core/model/observer_eval.h"
#include "anfis/core/util/error.h"
#include "anfis/core/util/number_format.h"
#include "eval_command.h"

namespace anfis::cli {

namespace {

struct EvalArgs {
  std::string model;
  std::string log;
  std::string table;
  std::string reference = "measured";
  std::string initial = "measured";
  std::vector<std::string> inputs;
  std::string output;
  std::string trace;
  double band_min_cm = -10.0;
  double band_max_cm = 70.0;
  bool fail_on_divergence = false;
  bool quiet = false;
};

LevelSource ParseLevelSource(const std::string& s) {
  return s == "true" ? LevelSource::kTrueLevel : LevelSource::kMeasured;
}

// The estimates for the trace file: a failed or diverged sample holds the last good value and
// is marked 0 in the `*_ok` column, so that the trace stays a valid, finite log.
void HoldInvalid(const std::vector<double>& estimate, std::vector<double>* value,
                 std::vector<double>* ok) {
  value->resize(estimate.size());
  ok->resize(estimate.size());
  double last = 0.0;
  for (size_t k = 0; k < estimate.size(); ++k) {
    const bool good = std::isfinite(estimate[k]);
    if (good) last = estimate[k];
    (*value)[k] = last;
    (*ok)[k] = good ? 1.0 : 0.0;
  }
}

void EvalObserver(const EvalArgs& a, const AnfisModel& model, CLI::App* cmd) {
  if (a.log.empty()) {
    throw Error("--log", "observer " + model.name() + " is evaluated on a rig log (--log x.csv)");
  }
  if (cmd->count("--inputs") || cmd->count("--output")) {
    throw Error("--inputs/--output", "apply to static models; an observer reads its own signals");
  }
  const Log log = ReadLogCsv(a.log);
  ObserverEvalOptions options;
  options.reference = ParseLevelSource(a.reference);
  options.initial_level = ParseLevelSource(a.initial);
  options.band_min_cm = a.band_min_cm;
  options.band_max_cm = a.band_max_cm;
  std::string why;
  if (!options.IsValid(&why)) throw Error("--band-min/--band-max", why);
  const ObserverEvalResult r = EvaluateObserver(model, log, a.log, options);

  if (!a.trace.empty()) {
    Log trace;
    trace.columns = {"t_s",         r.reference_column, "one_step_cm",
                     "one_step_ok", "free_run_cm",      "free_run_ok"};
    trace.values.resize(trace.columns.size());
    trace.values[0] = log.values[0];
    trace.values[1] = r.reference;
    HoldInvalid(r.one_step, &trace.values[2], &trace.values[3]);
    HoldInvalid(r.free_run, &trace.values[4], &trace.values[5]);
    if (r.reference_column != model.output()) {  // against the true level: the sensor too
      trace.columns.push_back(model.output());
      trace.values.push_back(log.Column(model.output()));
    }
    WriteLogCsv(a.trace, trace);
  }
  if (a.quiet) {
    std::printf("%s one_step_rmse_cm=%s free_run_rmse_cm=%s free_run_max_abs_error_cm=%s %s\n",
                model.name().c_str(), FormatSignificant(r.one_step_rmse, 6).c_str(),
                FormatSignificant(r.free_run_rmse, 6).c_str(),
                FormatSignificant(r.free_run_max_abs_error, 6).c_str(),
                r.diverged ? ("diverged_at_row=" + std::to_string(r.divergence_row)).c_str()
                           : "diverged=no");
  } else {
    std::printf("model %s (observer of %s: %zu inputs, %zu rules) on %s\n", model.name().c_str(),
                model.output().c_str(), model.num_inputs(), model.num_rules(), a.log.c_str());
    const std::string start = options.initial_level == LevelSource::kTrueLevel
                                  ? TrueLevelColumn(model.output())
                                  : model.output();
    std::printf("free run: %s for the first %zu sample(s), then the model's own estimates\n",
                start.c_str(), r.first_row);
    std::printf("%s", r.BriefReport().c_str());
    if (!a.trace.empty()) std::printf("trace: %s\n", a.trace.c_str());
  }
  if (a.fail_on_divergence && r.diverged) {
    throw Error("--fail-on-divergence", "observer " + model.name() + " diverged at row " +
                                            std::to_string(r.divergence_row) + " of " + a.log +
                                            ": " + r.divergence_reason);
  }
}

void EvalStatic(const EvalArgs& a, const AnfisModel& model, CLI::App* cmd) {
  if (cmd->count("--reference") || cmd->count("--initial") || cmd->count("--band-min") ||
      cmd->count("--band-max") || a.fail_on_divergence) {
    throw Error("--reference/--initial/--band-*/--fail-on-divergence",
                "apply to observer models; " + model.name() + " is static");
  }
  const std::string source = a.table.empty() ? a.log : a.table;
  Table table;
  if (!a.table.empty()) {
    table = ReadTable(a.table);
  } else {
    LogReadOptions options;
    options.required_columns = {};
    Log log = ReadLogCsv(a.log, options);
    table.columns = std::move(log.columns);
    table.values = std::move(log.values);
    table.has_header = true;
  }
  std::vector<std::string> inputs = a.inputs;
  if (inputs.empty()) {
    for (const ModelInput& in : model.inputs()) inputs.push_back(in.name);
  }
  if (inputs.size() != model.num_inputs()) {
    throw Error("--inputs", std::to_string(inputs.size()) + " columns given, model " +
                                model.name() + " has " + std::to_string(model.num_inputs()) +
                                " inputs");
  }
  const std::string output = a.output.empty() ? model.output() : a.output;
  const RegressionData data = MakeStaticData(table, inputs, output, source);
  const StaticEvalResult r = EvaluateStatic(model, data, source);
  if (!a.trace.empty()) {
    Table trace;
    trace.columns = {"row", output, "prediction", "error"};
    trace.values.assign(4, std::vector<double>(data.num_rows));
    for (size_t i = 0; i < data.num_rows; ++i) {
      const double p = std::isfinite(r.prediction[i]) ? r.prediction[i] : 0.0;
      trace.values[0][i] = static_cast<double>(i + 1);
      trace.values[1][i] = data.y[i];
      trace.values[2][i] = p;
      trace.values[3][i] = p - data.y[i];
    }
    if (trace.columns[1] == "prediction" || trace.columns[1] == "error" ||
        trace.columns[1] == "row") {
      trace.columns[1] = "target";
    }
    WriteTableCsv(a.trace, trace);
  }
  if (a.quiet) {
    std::printf("%s rmse=%s max_abs_error=%s rows=%zu\n", model.name().c_str(),
                FormatSignificant(r.rmse, 6).c_str(), FormatSignificant(r.max_abs_error, 6).c_str(),
                data.num_rows);
  } else {
    std::printf("model %s (static: %zu inputs, %zu rules) on %s, output %s\n", model.name().c_str(),
                model.num_inputs(), model.num_rules(), source.c_str(), output.c_str());
    std::printf("%s", r.BriefReport().c_str());
    if (!a.trace.empty()) std::printf("trace: %s\n", a.trace.c_str());
  }
}

}  // namespace

void RegisterEval(CLI::App& app) {
  auto a = std::make_shared<EvalArgs>();
  CLI::App* cmd = app.add_subcommand(
      "eval",
      "evaluate a model: an observer on a log (one-step and free-run RMSE), a static "
      "model on a table (RMSE)");
  cmd->add_option("--model", a->model, "model file (docs/model-format.md)")->required();
  CLI::Option* log =
      cmd->add_option("--log", a->log, "rig log CSV (observer models; static models too)");
  CLI::Option* table = cmd->add_option(
      "--table", a->table, "table of numbers, CSV or whitespace, header optional (static models)");
  log->excludes(table);
  cmd->add_option("--reference", a->reference,
                  "observer: errors against the measured output or the true level "
                  "(<level>_true_cm, simulated logs)")
      ->check(CLI::IsMember({"measured", "true"}))
      ->capture_default_str();
  cmd->add_option("--initial", a->initial,
                  "observer: column that starts the free run and feeds self in one-step form")
      ->check(CLI::IsMember({"measured", "true"}))
      ->capture_default_str();
  cmd->add_option("--band-min", a->band_min_cm,
                  "observer: free-run estimates below this level (cm) are a divergence")
      ->capture_default_str();
  cmd->add_option("--band-max", a->band_max_cm,
                  "observer: free-run estimates above this level (cm) are a divergence")
      ->capture_default_str();
  cmd->add_flag("--fail-on-divergence", a->fail_on_divergence,
                "observer: exit with an error when the free run diverges");
  cmd->add_option("--inputs", a->inputs,
                  "static: input columns in model input order (default: the model's input names)")
      ->delimiter(',');
  cmd->add_option("--output", a->output, "static: target column (default: the model's output)");
  cmd->add_option("--trace", a->trace, "write the estimates (CSV)");
  cmd->add_flag("-q,--quiet", a->quiet, "print one line of figures");
  cmd->callback([a, cmd] {
    if (a->log.empty() && a->table.empty()) throw Error("--log/--table", "give the data to use");
    const AnfisModel model = LoadModel(a->model);
    if (model.kind() == ModelKind::kObserver) {
      EvalObserver(*a, model, cmd);
    } else {
      EvalStatic(*a, model, cmd);
    }
  });
}

}  // namespace anfis::cli
