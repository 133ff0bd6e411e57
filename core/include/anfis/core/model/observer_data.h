// Observer specifications and the series-parallel training data of the dedicated observers
// (paper section V).
//
// An observer spec (JSON, schema "anfis.observers/1", docs/observers.md) lists observers such as
// x23, the estimate of h2 from sensor 3: a name, the estimated (output) signal "h2_cm", and its
// regressors, each a log column delayed by a lag in samples ({"h3_cm", 1} is h3[k-1]) or "self",
// the observer's own previous estimate (recurrent, lag >= 1). Each observer also carries an opaque
// "training" object (the learning engine's options), kept as JSON for the caller. Parsing checks
// the spec on its own (types, ranges, unknown keys, duplicates) and names the JSON pointer of the
// problem; CheckSpecAgainstLog checks it against a log (every signal and the output are columns),
// so that a spec naming an unknown signal fails before any training.
//
// Series-parallel form (the training form): the sample at row k of a log is
//   x = (r_0[k - lag_0], ..., r_{n-1}[k - lag_{n-1}]),  y = output[k],
// where "self" reads the *true previous level*: the log's measured output column (or, as an
// option, the simulator's noise-free <level>_true_cm column). Rows k run from the largest lag L
// to the end of each log; several logs are concatenated without any lag crossing a log boundary
// (each log contributes rows L ... n-1 of its own). Units are those of the log columns (cm, %).
// The result owns its memory (table.h's RegressionData, row-major).
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "anfis/core/log/log.h"
#include "anfis/core/log/table.h"
#include "anfis/core/model/anfis_model.h"

namespace anfis {

inline constexpr char kObserverSpecSchema[] = "anfis.observers/1";

// One regressor: a log column (or kSelfSignal) delayed by `lag` samples.
struct ObserverRegressor {
  std::string signal;   // "h3_cm", "u1_pct", ... or kSelfSignal
  int lag = 0;          // 0 ... kMaxObserverLag; >= 1 for kSelfSignal
  bool premise = true;  // false: in the rule consequents only (ModelInput::premise)
};

// The model input name of a regressor: "h3_cm[k]", "h3_cm[k-1]", "self[k-2]".
std::string RegressorName(const ObserverRegressor& regressor);

struct ObserverSpec {
  std::string name;    // e.g. "x23"
  std::string output;  // the estimated signal, a log column, e.g. "h2_cm"
  std::vector<ObserverRegressor> regressors;
  // The engine's options: the spec's top-level "training" object with this observer's
  // "training" applied to it as a JSON merge patch (RFC 7386); {} when neither is given.
  nlohmann::json training = nlohmann::json::object();

  // Largest lag over the regressors (the first usable row of a log).
  int MaxLag() const;
  // The regressors as AnfisModel inputs (name from RegressorName, signal, lag), in order.
  std::vector<ModelInput> ModelInputs() const;
};

struct ObserverSpecSet {
  std::string source;  // the file (or text source) it came from, for messages
  std::string description;
  std::vector<ObserverSpec> observers;
  // The spec's "search" object (structure search, cli/search.cc, docs/observers.md), kept as JSON
  // for the caller; {} when absent.
  nlohmann::json search = nlohmann::json::object();

  // Index of the observer with this name, or -1.
  int IndexOf(const std::string& name) const;
};

// Parses and validates a spec. Errors name `source` and the JSON pointer, e.g.
// "models/observers.json: /observers/2/regressors/0/lag: 0 is outside [1, 86400] (...)".
ObserverSpecSet ParseObserverSpec(const std::string& text, const std::string& source);
ObserverSpecSet LoadObserverSpec(const std::string& path);

// Throws Error("<spec source>: /observers/<i>/...", "... not a column of <log_source> ...") when an
// observer's output or a regressor signal is not a column of the log, or when the output's true
// level column is needed (`need_true_level`) and absent.
void CheckSpecAgainstLog(const ObserverSpecSet& specs, const Log& log,
                         const std::string& log_source, bool need_true_level = false);

// The simulator's noise-free column of a measured level: "h2_cm" -> "h2_true_cm" (the suffix
// after the last '_' is kept as the unit; a name without '_' gets "_true" appended).
std::string TrueLevelColumn(const std::string& measured_column);

// A log and the name it is reported under (usually its path).
struct SourcedLog {
  std::string source;
  Log log;
};

// Reads logs with the strict reader (core/log/log.h, default options: the rig columns required).
std::vector<SourcedLog> ReadLogs(const std::vector<std::string>& paths);

struct SeriesParallelOptions {
  // "self" regressors read <output>_true_cm instead of the measured output (simulated logs).
  bool self_from_true_level = false;
  // The target y is <output>_true_cm instead of the measured output (simulated logs).
  bool target_from_true_level = false;

  bool IsValid(std::string* error) const;
};

// Which rows of the data set came from which log.
struct DataSegment {
  std::string source;    // the log
  size_t first_log_row;  // row k of the log that data row first_data_row holds (= max lag)
  size_t first_data_row;
  size_t num_rows;
};

struct SeriesParallelData {
  RegressionData data;  // input_names from RegressorName, target_name = the target column
  std::vector<DataSegment> segments;
  double sample_time_s = 0.0;  // common sample time of the logs
};

// The series-parallel data set of an output and regressors over one or more logs (see top).
// Errors name the log and the column: a missing column, a log with no more rows than the largest
// lag, a non-finite value (row and time), logs with different sample times, no logs.
SeriesParallelData MakeSeriesParallelData(const std::string& output,
                                          const std::vector<ObserverRegressor>& regressors,
                                          const std::vector<SourcedLog>& logs,
                                          const SeriesParallelOptions& options = {});
SeriesParallelData MakeSeriesParallelData(const ObserverSpec& spec,
                                          const std::vector<SourcedLog>& logs,
                                          const SeriesParallelOptions& options = {});

// The regressors of an observer model's inputs (signal and lag, in input order).
std::vector<ObserverRegressor> ModelRegressors(const AnfisModel& model);

}  // namespace anfis
