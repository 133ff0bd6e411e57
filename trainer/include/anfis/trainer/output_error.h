// Output-error (free-run) refinement of a recurrent observer (issue 3, section 3.2): after hybrid
// learning in series-parallel form (the measured previous level as the recurrent input), the
// premise and consequent parameters are refined together by Levenberg-Marquardt (Ceres Solver) on
// the error of the observer running on its own past estimates, the form it runs in the firmware
// and in the multiple-model observers of the paper's section V.
//
// Why. Series-parallel (equation-error) training fits y[k] from the *measured* y[k-1]: the model
// is never asked what happens when its own error is fed back, so a small one-step error can grow
// in free run, up to divergence (x23 on the open-loop test log with the default structure). With
// measurement noise on the recurrent input the one-step fit is also biased; the output-error fit
// is the consistent one for noise on the output.
//
// Problem. A trajectory is a run of consecutive rows of a series-parallel Dataset (observer_data.h:
// row k holds the regressors r_i[k - lag_i], y = output[k]); `recurrent` names the model inputs
// that are the observer's own estimate ("self") and their lags. Each trajectory is cut into windows
// of window_samples rows; in a window starting at row s the estimate runs free:
//   xhat[k] = F(x~[k]),  x~[k]_c = xhat[k - lag_c] if k - lag_c >= s, else x[k]_c (the log's level)
// for every recurrent column c, the other columns as in the data. Windows bound the horizon over
// which an error may grow during training (a model that diverges over a long run still gives
// finite, informative residuals), while the checking criterion below is the whole-log free run.
// The fed-back estimate is saturated to [band_min, band_max] (its derivative is then 0) so that no
// iterate can overflow; the checking run treats leaving the band as divergence (+inf).
//
// Derivatives are exact (no finite differences): forward sensitivities through the recurrence,
//   dxhat[k]/dtheta = dF/dtheta (x~[k]) + sum_c dF/dx_c (x~[k]) dxhat[k - lag_c]/dtheta,
// with dF/dtheta the analytic row of runtime/sugeno_gradient.h (eqs. (13)'-(15)') and the input
// derivative from the same quantities: since log mu depends on z - c only,
//   dF/dz_c = sum_r wbar_r p_{r,c} - sum_{MFs k on input c} dF/dc_k,   dF/dx_c = dF/dz_c / scale_c.
// The residuals xhat[k] - y[k] over all windows are one Ceres cost; the N x P Jacobian (8 N P
// bytes) is filled window by window on num_threads threads (bit-identical for any count).
//
// Model selection: with a checking problem, after every LM iteration the observer runs free over
// each checking trajectory whole (one window per trajectory, no saturation: leaving the band is a
// divergence and makes the RMSE +inf); the parameters with the lowest checking free-run RMSE are
// returned (the starting model included, so refinement can only improve that figure), and the run
// stops after `patience` iterations without improvement. With require_stable_training_run, an
// iterate whose whole-run free run diverges on a training trajectory is not eligible: windows
// alone cannot see a drift that takes longer than a window to build up. Without checking data the
// lowest windowed training cost is returned. A Ceres failure never yields a broken model.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "anfis/core/model/anfis_model.h"
#include "anfis/trainer/dataset.h"

namespace anfis::trainer {

// A model input that reads the observer's own estimate `lag` samples back.
struct RecurrentInput {
  size_t column = 0;  // model input index
  int lag = 1;        // >= 1
};

// Consecutive rows [first_row, first_row + num_rows) of the data set: one log's run.
struct Trajectory {
  size_t first_row = 0;
  size_t num_rows = 0;
};

// The data the refinement reads (not owned: `data` must outlive the call).
struct OutputErrorProblem {
  const Dataset* data = nullptr;
  std::vector<RecurrentInput> recurrent;  // at least one
  std::vector<Trajectory> trajectories;   // disjoint, inside the data set

  // Checks the fields against the data set (and a model's input count when num_inputs > 0).
  bool IsValid(size_t num_inputs, std::string* error) const;
};

struct OutputErrorIteration {
  int iteration = 0;            // 0 = the starting model
  double train_rmse = 0.0;      // windowed free-run RMSE on the training problem, units of y
  double check_rmse = 0.0;      // whole-run free-run RMSE on the checking problem; NaN without one
  bool train_diverged = false;  // the whole-run free run over the training trajectories diverged
  bool is_best = false;
  double elapsed_s = 0.0;
};

struct OutputErrorOptions {
  size_t window_samples = 600;  // rows per free-run window (>= 2)
  size_t max_residuals = 0;  // 0: every window; else evenly strided windows, at most this many rows
  int max_iterations = 30;   // LM iterations (>= 0)
  int patience = 8;          // stop after this many iterations without a better check (>= 1)
  double band_min = -10.0;   // saturation of the fed-back estimate, units of y (< band_max)
  double band_max = 70.0;
  double min_width = 1e-3;            // lower bound of sigma and bell a, z units (> 0)
  double min_bell_shape = 0.05;       // lower bound of the bell slope b (> 0)
  double initial_trust_region = 1e3;  // LM initial trust-region radius (> 0)
  double function_tolerance = 1e-9;   // Ceres relative cost-change tolerance (> 0)
  int num_threads = 2;                // >= 1; results do not depend on it
  // Only parameters whose whole-run free run over every *training* trajectory stays in the band
  // can be selected (a model that diverges on its own training logs is fragile, whatever its
  // checking error).
  bool require_stable_training_run = true;
  // Training windows run once from the log's level and once more from the level + each of these
  // offsets (units of y, e.g. {-5, 5} cm): an observer must converge from a wrong initial
  // estimate, and these windows are the data that teach it to (the states off the logged
  // trajectory are otherwise never visited, and a free run that leaves it has nothing to pull it
  // back). The selection then also measures the checking (and the training-stability) run from
  // each offset, pooled with the run from the level.
  std::vector<double> start_offsets;
  // Called once per iteration (0 included), on the calling thread.
  std::function<void(const OutputErrorIteration&)> progress;

  bool IsValid(std::string* error) const;
};

struct OutputErrorSummary {
  std::vector<OutputErrorIteration> iterations;
  int best_iteration = 0;         // 0: the starting model was kept
  double initial_train_rmse = 0;  // windowed, units of y
  double best_train_rmse = 0;     // of the returned model
  double initial_check_rmse = 0;  // whole-run; +inf if it diverged; NaN without checking data
  double best_check_rmse = 0;
  std::string termination;    // e.g. "no improvement for 8 iterations", Ceres' message
  bool ceres_failed = false;  // Ceres reported an unusable result (the best model is kept)
  size_t num_residuals = 0;   // training rows used
  size_t num_parameters = 0;  // premise + consequents
  double total_time_s = 0.0;
};

// Free-run estimates over a problem, `window_samples` rows per window (0: each trajectory whole),
// without saturation; rows outside every trajectory are NaN. Returns false at the first estimate
// that leaves [band_min, band_max] or is not finite (the rest of that trajectory is NaN).
bool RunFree(const AnfisModel& model, const OutputErrorProblem& problem, size_t window_samples,
             double band_min, double band_max, std::vector<double>* estimate);

// RMSE of RunFree against y over every trajectory row; +inf on a divergence. With start_offsets
// every window also runs from the level + each offset, all runs pooled.
double FreeRunRmse(const AnfisModel& model, const OutputErrorProblem& problem,
                   size_t window_samples, double band_min, double band_max,
                   const std::vector<double>& start_offsets = {});

// Refines *model (an observer trained in series-parallel form) in place; see above. Throws Error
// before any work on invalid options or problems, or a model that does not match the data.
OutputErrorSummary RefineOutputError(const OutputErrorProblem& train,
                                     const OutputErrorProblem* check,
                                     const OutputErrorOptions& options, AnfisModel* model);

// Windowed residuals xhat[k] - y[k] (training form, saturated) and their Jacobian with respect
// to the joint parameter vector (premise vector of premise.h, then every consequent), row-major
// N x P with N = total trajectory rows: what the Ceres cost evaluates, exposed for tests.
void OutputErrorJacobian(const AnfisModel& model, const OutputErrorProblem& problem,
                         const OutputErrorOptions& options, Eigen::VectorXd* residuals,
                         RowMatrix* jacobian);

}  // namespace anfis::trainer
