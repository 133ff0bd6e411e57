#include "anfis/core/model/observer_eval.h"

#include <cmath>
#include <limits>

#include "anfis/core/model/observer_data.h"
#include "anfis/core/util/error.h"
#include "anfis/core/util/number_format.h"
#include "anfis/runtime/sugeno.h"

namespace anfis {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string ColumnList(const Log& log) {
  std::string list;
  for (size_t c = 0; c < log.columns.size(); ++c) list += (c ? ", " : "") + log.columns[c];
  return list;
}

const std::vector<double>& RequireColumn(const Log& log, const std::string& name,
                                         const std::string& source, const std::string& role) {
  const int c = log.IndexOf(name);
  if (c < 0 || static_cast<size_t>(c) >= log.values.size()) {
    throw Error(source, "missing column " + Quoted(name) + " (" + role +
                            "; columns: " + ColumnList(log) + ")");
  }
  const std::vector<double>& col = log.values[static_cast<size_t>(c)];
  if (col.size() != log.rows()) {
    throw Error(source, "column " + Quoted(name) + " has " + std::to_string(col.size()) +
                            " rows, the log " + std::to_string(log.rows()));
  }
  for (size_t r = 0; r < col.size(); ++r) {
    if (!std::isfinite(col[r])) {
      throw Error(source,
                  "row " + std::to_string(r + 1) + " of column " + Quoted(name) + " is not finite");
    }
  }
  return col;
}

struct ErrorAccumulator {
  double sum_sq = 0.0;
  double max_abs = 0.0;
  size_t count = 0;
  void Add(double e) {
    sum_sq += e * e;
    max_abs = std::fabs(e) > max_abs ? std::fabs(e) : max_abs;
    ++count;
  }
  double Rmse() const { return count == 0 ? 0.0 : std::sqrt(sum_sq / static_cast<double>(count)); }
};

}  // namespace

bool ObserverEvalOptions::IsValid(std::string* error) const {
  if (!(std::isfinite(band_min_cm) && std::isfinite(band_max_cm) && band_min_cm < band_max_cm)) {
    if (error) *error = "the divergence band needs finite band_min_cm < band_max_cm";
    return false;
  }
  return true;
}

std::string ObserverEvalResult::BriefReport() const {
  std::string s = "observer " + model_name + ": " + std::to_string(num_evaluated) +
                  " samples from row " + std::to_string(first_row) + ", reference " +
                  reference_column + "\n";
  s += "  one-step RMSE " + FormatSignificant(one_step_rmse, 6) + " cm, max |error| " +
       FormatSignificant(one_step_max_abs_error, 6) + " cm" +
       (one_step_failed ? " (a forward pass failed)" : "") + "\n";
  if (diverged) {
    s += "  free run DIVERGED at row " + std::to_string(divergence_row) +
         " (t = " + FormatSignificant(divergence_time_s, 6) + " s): " + divergence_reason + "\n";
    s += "  free-run RMSE before the divergence " +
         FormatSignificant(free_run_rmse_before_divergence, 6) + " cm over " +
         std::to_string(free_run_samples_before_divergence) + " samples\n";
  } else {
    s += "  free-run RMSE " + FormatSignificant(free_run_rmse, 6) + " cm, max |error| " +
         FormatSignificant(free_run_max_abs_error, 6) + " cm, no divergence\n";
  }
  return s;
}

ObserverEvalResult EvaluateObserver(const AnfisModel& model, const Log& log,
                                    const std::string& source, const ObserverEvalOptions& options) {
  {
    std::string error;
    if (!options.IsValid(&error)) throw Error("ObserverEvalOptions", error);
  }
  {
    std::string error;
    if (!model.IsValid(&error)) throw Error("model " + model.name(), error);
  }
  if (model.kind() != ModelKind::kObserver) {
    throw Error("model " + model.name(),
                "is a static model; free-run evaluation needs an observer (kind \"observer\")");
  }
  const std::string level_column = options.initial_level == LevelSource::kTrueLevel
                                       ? TrueLevelColumn(model.output())
                                       : model.output();
  const std::string reference_column = options.reference == LevelSource::kTrueLevel
                                           ? TrueLevelColumn(model.output())
                                           : model.output();
  const size_t n_in = model.num_inputs();
  std::vector<const double*> signal(n_in, nullptr);  // null for "self"
  std::vector<size_t> lag(n_in);
  size_t max_lag = 0;
  for (size_t i = 0; i < n_in; ++i) {
    const ModelInput& in = model.inputs()[i];
    lag[i] = static_cast<size_t>(in.lag);
    max_lag = lag[i] > max_lag ? lag[i] : max_lag;
    if (in.signal != kSelfSignal) {
      signal[i] = RequireColumn(log, in.signal, source, "input " + in.name).data();
    }
  }
  const std::vector<double>& level =
      RequireColumn(log, level_column, source, "the initial level of " + model.name());
  const std::vector<double>& reference =
      RequireColumn(log, reference_column, source, "the reference of " + model.name());
  const size_t n = log.rows();
  if (n <= max_lag) {
    throw Error(source, "only " + std::to_string(n) + " rows; the largest lag of " + model.name() +
                            " (" + std::to_string(max_lag) + " samples) needs at least " +
                            std::to_string(max_lag + 1));
  }
  const std::vector<double>* time = log.values.empty() ? nullptr : &log.values[0];

  ObserverEvalResult result;
  result.model_name = model.name();
  result.reference_column = reference_column;
  result.first_row = max_lag;
  result.num_evaluated = n - max_lag;
  result.reference = reference;
  result.one_step.assign(n, kNaN);
  result.free_run.assign(n, kNaN);
  for (size_t k = 0; k < max_lag; ++k) result.one_step[k] = result.free_run[k] = level[k];

  const runtime::SugenoView<double> view = model.View();
  std::vector<double> workspace(
      runtime::SugenoWorkspaceSize(n_in, model.num_mfs(), model.num_rules()));
  std::vector<double> x(n_in);
  double* const ws = workspace.data();
  double* const xp = x.data();

  // One-step (series-parallel): "self" reads the log's level.
  ErrorAccumulator one;
  for (size_t k = max_lag; k < n; ++k) {
    for (size_t i = 0; i < n_in; ++i) xp[i] = (signal[i] ? signal[i] : level.data())[k - lag[i]];
    double y = kNaN;
    if (runtime::SugenoEvaluate(view, xp, ws, &y) != runtime::SugenoStatus::kOk) {
      result.one_step_failed = true;
      continue;
    }
    result.one_step[k] = y;
    one.Add(y - reference[k]);
  }
  result.one_step_rmse = result.one_step_failed ? kInf : one.Rmse();
  result.one_step_max_abs_error = result.one_step_failed ? kInf : one.max_abs;

  // Free run: "self" reads the model's own past estimates.
  ErrorAccumulator run;
  double* const estimate = result.free_run.data();
  for (size_t k = max_lag; k < n; ++k) {
    for (size_t i = 0; i < n_in; ++i) xp[i] = (signal[i] ? signal[i] : estimate)[k - lag[i]];
    double y = kNaN;
    const runtime::SugenoStatus status = runtime::SugenoEvaluate(view, xp, ws, &y);
    const bool ok = status == runtime::SugenoStatus::kOk;
    if (!ok || !(y >= options.band_min_cm && y <= options.band_max_cm)) {
      result.diverged = true;
      result.divergence_row = k;
      result.divergence_time_s = time != nullptr && k < time->size() ? (*time)[k] : 0.0;
      result.divergence_reason =
          ok ? "estimate " + FormatSignificant(y, 6) + " cm is outside [" +
                   FormatSignificant(options.band_min_cm, 6) + ", " +
                   FormatSignificant(options.band_max_cm, 6) + "] cm"
             : std::string("the forward pass failed: ") + runtime::SugenoStatusString(status);
      break;
    }
    estimate[k] = y;
    run.Add(y - reference[k]);
  }
  result.free_run_rmse_before_divergence = run.Rmse();
  result.free_run_samples_before_divergence = run.count;
  result.free_run_rmse = result.diverged ? kInf : run.Rmse();
  result.free_run_max_abs_error = result.diverged ? kInf : run.max_abs;
  return result;
}

std::string StaticEvalResult::BriefReport() const {
  std::string s = "RMSE " + FormatSignificant(rmse, 6) + ", max |error| " +
                  FormatSignificant(max_abs_error, 6) + " over " +
                  std::to_string(prediction.size()) + " rows";
  if (failed) s += " (the forward pass failed at row " + std::to_string(failed_row + 1) + ")";
  return s + "\n";
}

StaticEvalResult EvaluateStatic(const AnfisModel& model, const RegressionData& data,
                                const std::string& source) {
  {
    std::string error;
    if (!model.IsValid(&error)) throw Error("model " + model.name(), error);
  }
  if (data.num_inputs != model.num_inputs()) {
    throw Error(source, "the data has " + std::to_string(data.num_inputs) + " inputs, model " +
                            model.name() + " " + std::to_string(model.num_inputs()));
  }
  if (data.x.size() != data.num_rows * data.num_inputs || data.y.size() != data.num_rows) {
    throw Error(source, "inconsistent data set sizes");
  }
  const runtime::SugenoView<double> view = model.View();
  std::vector<double> workspace(
      runtime::SugenoWorkspaceSize(model.num_inputs(), model.num_mfs(), model.num_rules()));
  StaticEvalResult result;
  result.prediction.assign(data.num_rows, kNaN);
  ErrorAccumulator acc;
  for (size_t r = 0; r < data.num_rows; ++r) {
    double y = kNaN;
    if (runtime::SugenoEvaluate(view, data.Row(r), workspace.data(), &y) !=
        runtime::SugenoStatus::kOk) {
      if (!result.failed) result.failed_row = r;
      result.failed = true;
      continue;
    }
    result.prediction[r] = y;
    acc.Add(y - data.y[r]);
  }
  result.rmse = result.failed ? kInf : acc.Rmse();
  result.max_abs_error = result.failed ? kInf : acc.max_abs;
  return result;
}

}  // namespace anfis
