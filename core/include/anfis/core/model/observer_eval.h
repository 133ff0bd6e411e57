// Evaluation of trained models on data: a dedicated observer (paper section V) on a rig log, in
// one-step (series-parallel) and free-run (parallel, output-error) form, and a static model on a
// regression data set.
//
// For an observer with inputs r_i[k - lag_i] and largest lag L, on a log of n rows:
//  - one-step: yhat1[k] = F(x[k]) where "self" inputs read the log's level (measured output, or
//    the true level as an option) at k - lag: the form the observer is trained in;
//  - free run: xhat[k] = level[k] for k < L (initialisation from the log, as an observer is
//    started from a sensor reading), then for k = L ... n-1
//        xhat[k] = F(x[k]),  "self" inputs = xhat[k - lag],
//    so the estimate runs on its own past and on the other signals only: how the observer runs in
//    the firmware and in the multiple-model observers.
// Errors are against a reference column: the measured output or the true level, over k = L...n-1.
// Divergence: when a free-run estimate leaves [band_min_cm, band_max_cm] or the forward pass fails
// (non-finite), the run stops there; the sample index is reported, the remaining estimates are
// NaN, and the free-run RMSE and max error are +inf (the figures over the samples before it are
// reported separately), so a consumer that minimises them can never prefer a diverging model.
// Nothing throws inside the loop: bad input (missing column, NaN in a used column, a log with no
// more rows than L, a model that is not a valid observer) throws anfis::Error before it starts.
// The inner loop does not allocate: it runs the one runtime forward pass (runtime/sugeno.h) over
// the model's View() with a workspace sized once.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "anfis/core/log/log.h"
#include "anfis/core/log/table.h"
#include "anfis/core/model/anfis_model.h"

namespace anfis {

enum class LevelSource {
  kMeasured,   // the log's output column, e.g. "h2_cm"
  kTrueLevel,  // the simulator's noise-free column, e.g. "h2_true_cm" (observer_data.h)
};

struct ObserverEvalOptions {
  // The column errors are measured against.
  LevelSource reference = LevelSource::kMeasured;
  // The column that feeds "self" in one-step form and initialises the free run.
  LevelSource initial_level = LevelSource::kMeasured;
  // Band of plausible estimates, cm: a free-run estimate outside it is a divergence.
  double band_min_cm = -10.0;
  double band_max_cm = 70.0;

  bool IsValid(std::string* error) const;
};

struct ObserverEvalResult {
  std::string model_name;
  std::string reference_column;         // e.g. "h2_cm" or "h2_true_cm"
  size_t first_row = 0;                 // L: the first evaluated row
  size_t num_evaluated = 0;             // n - L samples in the RMSEs
  std::vector<double> reference;        // [n] the reference column
  std::vector<double> one_step;         // [n] one-step estimates; rows < L hold the initial level
  std::vector<double> free_run;         // [n] free-run estimates; rows < L hold the initial level
  double one_step_rmse = 0.0;           // cm
  double one_step_max_abs_error = 0.0;  // cm
  bool one_step_failed = false;         // a one-step forward pass failed (then its errors are inf)
  double free_run_rmse = 0.0;           // cm; +inf when diverged
  double free_run_max_abs_error = 0.0;  // cm; +inf when diverged
  bool diverged = false;
  size_t divergence_row = 0;      // first row whose estimate left the band or was not finite
  double divergence_time_s = 0;   // its time
  std::string divergence_reason;  // e.g. "estimate 71.2 cm is outside [-10, 70] cm"
  // Over rows L ... divergence_row - 1 (the whole run when it did not diverge), cm.
  double free_run_rmse_before_divergence = 0.0;
  size_t free_run_samples_before_divergence = 0;

  // A few lines: one-step and free-run RMSE and max error, divergence.
  std::string BriefReport() const;
};

// Evaluates an observer model (kind observer) on a log; `source` names the log in errors.
ObserverEvalResult EvaluateObserver(const AnfisModel& model, const Log& log,
                                    const std::string& source,
                                    const ObserverEvalOptions& options = {});

struct StaticEvalResult {
  std::vector<double> prediction;  // [rows]
  double rmse = 0.0;               // units of the output
  double max_abs_error = 0.0;
  bool failed = false;    // some forward pass failed (non-finite result); errors are inf
  size_t failed_row = 0;  // the first such row
  std::string BriefReport() const;
};

// Applies a model (either kind: an observer's regressors are then plain columns) row by row to a
// data set whose inputs are in the model's input order. Throws Error(source, ...) on a mismatch of
// the number of inputs or an invalid model.
StaticEvalResult EvaluateStatic(const AnfisModel& model, const RegressionData& data,
                                const std::string& source);

}  // namespace anfis
