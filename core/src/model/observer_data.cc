#include "anfis/core/model/observer_data.h"

#include <algorithm>
#include <cmath>

#include "anfis/core/util/atomic_file.h"
#include "anfis/core/util/error.h"
#include "anfis/core/util/json_cursor.h"
#include "anfis/core/util/number_format.h"

namespace anfis {

namespace {

std::string ColumnList(const Log& log) {
  std::string list;
  for (size_t c = 0; c < log.columns.size(); ++c) list += (c ? ", " : "") + log.columns[c];
  return list;
}

// A regressor signal must be a plausible column name: what log.h accepts in a header.
void CheckSignalName(const JsonCursor& at, const std::string& name) {
  if (name.empty()) at.Fail("empty signal name");
  for (char c : name) {
    if (c == ',' || c == '\n' || c == '\r' || c == ' ' || c == '\t') {
      at.Fail("signal " + Quoted(name) + " contains a comma, a blank or a line break");
    }
  }
}

ObserverSpec ParseOne(const JsonCursor& o, const nlohmann::json& shared_training) {
  o.RejectUnknownKeys({"name", "output", "regressors", "training"});
  ObserverSpec spec;
  spec.name = o["name"].String();
  if (spec.name.empty()) o["name"].Fail("empty observer name");
  const JsonCursor out = o["output"];
  spec.output = out.String();
  CheckSignalName(out, spec.output);
  if (spec.output == kSelfSignal) out.Fail("the output cannot be \"self\"");
  const JsonCursor regs = o["regressors"];
  const size_t n = regs.Size();
  if (n == 0 || n > runtime::kMaxSugenoInputs) {
    regs.Fail("expected 1 to " + std::to_string(runtime::kMaxSugenoInputs) + " regressors, found " +
              std::to_string(n));
  }
  for (size_t i = 0; i < n; ++i) {
    const JsonCursor r = regs[i];
    r.RejectUnknownKeys({"signal", "lag", "premise"});
    ObserverRegressor reg;
    const JsonCursor sig = r["signal"];
    reg.signal = sig.String();
    CheckSignalName(sig, reg.signal);
    if (reg.signal == spec.output) {
      sig.Fail("the observer of " + Quoted(spec.output) + " may not read its own sensor; use " +
               "\"self\" for its previous estimate");
    }
    const size_t p = reg.signal.rfind("_true");
    if (p != std::string::npos &&
        TrueLevelColumn(reg.signal.substr(0, p) + reg.signal.substr(p + 5)) == reg.signal) {
      sig.Fail("signal " + Quoted(reg.signal) +
               " is the simulator's noise-free level, which no rig provides");
    }
    const bool self = reg.signal == kSelfSignal;
    const JsonCursor lag = r["lag"];
    const long long v = lag.Integer();
    if (v < (self ? 1 : 0) || v > kMaxObserverLag) {
      lag.Fail(std::to_string(v) + " is outside [" + std::to_string(self ? 1 : 0) + ", " +
               std::to_string(kMaxObserverLag) + "]" +
               (self ? " (the recurrent input \"self\" needs lag >= 1)" : ""));
    }
    reg.lag = static_cast<int>(v);
    if (r.Has("premise")) reg.premise = r["premise"].Bool();
    for (const ObserverRegressor& other : spec.regressors) {
      if (other.signal == reg.signal && other.lag == reg.lag) {
        r.Fail("regressor " + RegressorName(reg) + " is listed twice");
      }
    }
    spec.regressors.push_back(reg);
  }
  if (std::none_of(spec.regressors.begin(), spec.regressors.end(),
                   [](const ObserverRegressor& r) { return r.premise; })) {
    regs.Fail("every regressor has \"premise\": false; at least one must define the rules");
  }
  spec.training = shared_training;
  if (o.Has("training")) {
    const JsonCursor t = o["training"];
    t.RequireObject();
    spec.training.merge_patch(t.raw());
  }
  return spec;
}

}  // namespace

std::string RegressorName(const ObserverRegressor& regressor) {
  return regressor.signal +
         (regressor.lag == 0 ? std::string("[k]") : "[k-" + std::to_string(regressor.lag) + "]");
}

int ObserverSpec::MaxLag() const {
  int lag = 0;
  for (const ObserverRegressor& r : regressors) lag = r.lag > lag ? r.lag : lag;
  return lag;
}

std::vector<ModelInput> ObserverSpec::ModelInputs() const {
  std::vector<ModelInput> inputs;
  for (const ObserverRegressor& r : regressors)
    inputs.push_back({RegressorName(r), r.signal, r.lag, r.premise});
  return inputs;
}

int ObserverSpecSet::IndexOf(const std::string& name) const {
  for (size_t i = 0; i < observers.size(); ++i) {
    if (observers[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

ObserverSpecSet ParseObserverSpec(const std::string& text, const std::string& source) {
  const JsonCursor root = JsonCursor::Parse(text, source);
  root.RejectUnknownKeys({"schema", "description", "training", "search", "observers"});
  const JsonCursor schema = root["schema"];
  if (schema.String() != kObserverSpecSchema) {
    schema.Fail("unsupported schema " + Quoted(schema.String()) + " (this tool reads " +
                Quoted(kObserverSpecSchema) + ")");
  }
  ObserverSpecSet set;
  set.source = source;
  set.description = root.StringOr("description", "");
  nlohmann::json shared = nlohmann::json::object();
  if (root.Has("training")) {
    root["training"].RequireObject();
    shared = root["training"].raw();
  }
  if (root.Has("search")) {
    root["search"].RequireObject();
    set.search = root["search"].raw();
  }
  const JsonCursor list = root["observers"];
  const size_t n = list.Size();
  if (n == 0) list.Fail("no observers");
  for (size_t i = 0; i < n; ++i) {
    ObserverSpec spec = ParseOne(list[i], shared);
    if (set.IndexOf(spec.name) >= 0) {
      list[i]["name"].Fail("duplicate observer name " + Quoted(spec.name));
    }
    set.observers.push_back(std::move(spec));
  }
  return set;
}

ObserverSpecSet LoadObserverSpec(const std::string& path) {
  return ParseObserverSpec(ReadFile(path), path);
}

void CheckSpecAgainstLog(const ObserverSpecSet& specs, const Log& log,
                         const std::string& log_source, bool need_true_level) {
  for (size_t i = 0; i < specs.observers.size(); ++i) {
    const ObserverSpec& spec = specs.observers[i];
    const std::string at = specs.source + ": /observers/" + std::to_string(i);
    if (log.IndexOf(spec.output) < 0) {
      throw Error(at + "/output", "output " + Quoted(spec.output) + " of observer " +
                                      Quoted(spec.name) + " is not a column of " + log_source +
                                      " (columns: " + ColumnList(log) + ")");
    }
    if (need_true_level && log.IndexOf(TrueLevelColumn(spec.output)) < 0) {
      throw Error(at + "/output", "the true level " + Quoted(TrueLevelColumn(spec.output)) +
                                      " of observer " + Quoted(spec.name) + " is not a column of " +
                                      log_source + " (columns: " + ColumnList(log) + ")");
    }
    for (size_t r = 0; r < spec.regressors.size(); ++r) {
      const std::string& signal = spec.regressors[r].signal;
      if (signal == kSelfSignal || log.IndexOf(signal) >= 0) continue;
      throw Error(at + "/regressors/" + std::to_string(r) + "/signal",
                  "signal " + Quoted(signal) + " of observer " + Quoted(spec.name) +
                      " is not a column of " + log_source + " (columns: " + ColumnList(log) + ")");
    }
  }
}

std::string TrueLevelColumn(const std::string& measured_column) {
  const size_t us = measured_column.rfind('_');
  if (us == std::string::npos) return measured_column + "_true";
  return measured_column.substr(0, us) + "_true" + measured_column.substr(us);
}

std::vector<SourcedLog> ReadLogs(const std::vector<std::string>& paths) {
  std::vector<SourcedLog> logs;
  for (const std::string& path : paths) logs.push_back({path, ReadLogCsv(path)});
  return logs;
}

bool SeriesParallelOptions::IsValid(std::string* /*error*/) const { return true; }

SeriesParallelData MakeSeriesParallelData(const std::string& output,
                                          const std::vector<ObserverRegressor>& regressors,
                                          const std::vector<SourcedLog>& logs,
                                          const SeriesParallelOptions& options) {
  if (logs.empty()) throw Error("series-parallel data", "no logs given");
  if (regressors.empty()) throw Error("series-parallel data", "no regressors given");
  int max_lag = 0;
  for (const ObserverRegressor& r : regressors) {
    if (r.lag < (r.signal == kSelfSignal ? 1 : 0) || r.lag > kMaxObserverLag) {
      throw Error("series-parallel data", "regressor " + RegressorName(r) + ": lag outside [" +
                                              (r.signal == kSelfSignal ? "1" : "0") + ", " +
                                              std::to_string(kMaxObserverLag) + "]");
    }
    max_lag = r.lag > max_lag ? r.lag : max_lag;
  }
  const size_t lag_rows = static_cast<size_t>(max_lag);
  const std::string self_column = options.self_from_true_level ? TrueLevelColumn(output) : output;
  const std::string target_column =
      options.target_from_true_level ? TrueLevelColumn(output) : output;

  SeriesParallelData out;
  RegressionData& data = out.data;
  for (const ObserverRegressor& r : regressors) data.input_names.push_back(RegressorName(r));
  data.target_name = target_column;
  data.num_inputs = regressors.size();
  size_t total = 0;
  for (const SourcedLog& l : logs) {
    if (l.log.rows() > lag_rows) total += l.log.rows() - lag_rows;
  }
  data.x.reserve(total * data.num_inputs);
  data.y.reserve(total);

  std::vector<const std::vector<double>*> cols(regressors.size());
  std::vector<std::string> col_names(regressors.size());
  for (const SourcedLog& l : logs) {
    const Log& log = l.log;
    auto column = [&](const std::string& name, const std::string& role) {
      const int c = log.IndexOf(name);
      if (c < 0 || static_cast<size_t>(c) >= log.values.size()) {
        throw Error(l.source, "missing column " + Quoted(name) + " (" + role +
                                  "; columns: " + ColumnList(log) + ")");
      }
      return &log.values[static_cast<size_t>(c)];
    };
    const std::vector<double>* target = column(target_column, "the target of " + output);
    for (size_t i = 0; i < regressors.size(); ++i) {
      const bool self = regressors[i].signal == kSelfSignal;
      col_names[i] = self ? self_column : regressors[i].signal;
      cols[i] = column(col_names[i], "regressor " + data.input_names[i]);
    }
    const size_t n = log.rows();
    if (n <= lag_rows) {
      throw Error(l.source, "only " + std::to_string(n) + " rows; the largest lag (" +
                                std::to_string(max_lag) + " samples) needs at least " +
                                std::to_string(max_lag + 1));
    }
    if (out.segments.empty()) {
      out.sample_time_s = log.SampleTime();
    } else if (std::fabs(log.SampleTime() - out.sample_time_s) > 1e-6 * out.sample_time_s) {
      throw Error(l.source, "sample time " + FormatShortest(log.SampleTime()) + " s differs from " +
                                FormatShortest(out.sample_time_s) + " s of " +
                                out.segments.front().source);
    }
    const std::vector<double>* time = log.values.empty() ? nullptr : &log.values[0];
    auto check = [&](const std::vector<double>& col, const std::string& name, size_t row) {
      if (row >= col.size()) {
        throw Error(l.source, "column " + Quoted(name) + " has " + std::to_string(col.size()) +
                                  " rows, the log " + std::to_string(n));
      }
      if (!std::isfinite(col[row])) {
        std::string when;
        if (time != nullptr && row < time->size())
          when = " (t = " + FormatShortest((*time)[row]) + " s)";
        throw Error(l.source, "row " + std::to_string(row + 1) + when + " of column " +
                                  Quoted(name) + " is not finite");
      }
      return col[row];
    };
    out.segments.push_back({l.source, lag_rows, data.num_rows, n - lag_rows});
    for (size_t k = lag_rows; k < n; ++k) {
      for (size_t i = 0; i < regressors.size(); ++i) {
        data.x.push_back(check(*cols[i], col_names[i], k - static_cast<size_t>(regressors[i].lag)));
      }
      data.y.push_back(check(*target, target_column, k));
    }
    data.num_rows += n - lag_rows;
  }
  return out;
}

SeriesParallelData MakeSeriesParallelData(const ObserverSpec& spec,
                                          const std::vector<SourcedLog>& logs,
                                          const SeriesParallelOptions& options) {
  return MakeSeriesParallelData(spec.output, spec.regressors, logs, options);
}

std::vector<ObserverRegressor> ModelRegressors(const AnfisModel& model) {
  std::vector<ObserverRegressor> regressors;
  for (const ModelInput& in : model.inputs()) regressors.push_back({in.signal, in.lag});
  return regressors;
}

}  // namespace anfis
