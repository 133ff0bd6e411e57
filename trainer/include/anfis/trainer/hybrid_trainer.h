// Hybrid ANFIS learning (paper section IV; Jang 1993): every iteration refines the premise (MF
// centres, widths and bell slopes) with the consequents fixed, then re-solves the consequents by
// least squares (least_squares.h) with the premise fixed, and measures the training and checking
// RMSE (units of y). Iteration 0 is the initial model after its least-squares fit.
//
// Premise step, two optimizers:
//  - kCeres (default): a few Levenberg-Marquardt iterations of Ceres Solver on the residuals
//    y_hat(x_k) - y_k; the Jacobian is exact, never by finite differences: by default
//    (premise_jacobian = kAnalytic) the closed form of runtime/sugeno_gradient.h, or by
//    automatic differentiation through the shared forward pass (runtime::SugenoEvaluate
//    instantiated with ceres::Jet, kAutodiff); both agree to about 1e-10 relative. Widths (sigma,
//    bell a) and bell slopes b are bounded below. By default (ceres_joint_consequents) the LM step
//    moves the consequents together with the premise (their Jacobian columns are the regressor rows
//    of eqs. (14)-(15)), and the least-squares fit that follows re-solves them exactly: with the
//    consequents frozen during the LM step the two halves zig-zag (Mackey-Glass, 2 Gaussian MFs per
//    input: check RMSE 0.00229 after 100 iterations frozen, 0.00148 after 76 joint).
//    ceres_joint_consequents = false is the paper's strict alternation. The LM trust-region radius
//    is carried from one iteration to the next.
//  - kJang: Jang's original step as in MATLAB's anfis: one gradient step per iteration on
//    E = sum_k (y_hat_k - y_k)^2, of length `step` along -g / ||g|| (normalised), with the
//    step-size rule: x increase_factor after four consecutive reductions of the training error,
//    x decrease_factor after two consecutive (increase, reduction) pairs.
//
// Model selection: the returned model is the one with the lowest checking RMSE seen (the
// training RMSE when no checking set is given), as MATLAB's anfis does with checking data;
// training stops after `patience` iterations without improvement. A premise step that fails
// (Ceres error, non-finite output, a divergence) never yields a broken model: the best model so
// far is returned and the Summary says what happened.
//
// Memory: the data sets are read, not copied. The Ceres step holds the N x P Jacobian (P =
// premise parameters, plus the consequents in joint mode; 8 N P bytes) and Ceres' own copies:
// measured peak 4.1 GB for N = 10^6 with 20 rules on 4 inputs (P = 260), 0.4 GB for N = 10^5.
// premise_max_samples caps N for that step. Least squares and RMSE use O(block) memory.
//
// Determinism: no randomness; work is split over fixed blocks of rows and reduced in block order,
// and Ceres runs single-threaded (the parallelism is inside the Jacobian evaluation), so the same
// data and options give a bit-identical model for any num_threads. Nothing here prints.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "anfis/core/model/anfis_model.h"
#include "anfis/trainer/dataset.h"
#include "anfis/trainer/least_squares.h"

namespace anfis::trainer {

enum class PremiseOptimizer {
  kCeres,  // Levenberg-Marquardt (Ceres Solver), autodiff Jacobian
  kJang,   // normalised gradient descent with MATLAB anfis's step-size rule
};

// How the premise steps get dy / d theta (both exact, never finite differences).
enum class PremiseJacobian {
  kAnalytic,  // runtime/sugeno_gradient.h, eqs. (13)'-(15)': about two forward passes per sample
  kAutodiff,  // ceres::Jet<double, 8> through runtime::SugenoEvaluate: one pass per 8 parameters
};

// What one iteration produced; passed to the progress callback and kept in the Summary.
struct IterationInfo {
  int iteration = 0;           // 0 = the initial model
  double train_rmse = 0.0;     // after this iteration's least-squares fit, units of y
  double check_rmse = 0.0;     // NaN when there is no checking set
  double step_size = 0.0;      // kJang: the step length used; kCeres: 0
  int premise_iterations = 0;  // kCeres: LM iterations taken in this iteration's premise step
  bool is_best = false;        // this model is the best so far
  double elapsed_s = 0.0;      // wall time since training started, s
};

enum class TerminationReason {
  kMaxIterations,   // max_iterations reached
  kNoImprovement,   // `patience` iterations without a better selection RMSE
  kConverged,       // the premise step changed nothing (the optimum, to the tolerances)
  kPremiseFailure,  // the premise optimizer failed or the forward pass became non-finite
  kDiverged,        // the training error grew beyond divergence_factor times its best
  kTargetReached,   // the selection RMSE reached target_rmse
};
const char* TerminationReasonString(TerminationReason reason);

struct TrainOptions {
  PremiseOptimizer optimizer = PremiseOptimizer::kCeres;          // premise step, see above
  PremiseJacobian premise_jacobian = PremiseJacobian::kAnalytic;  // derivatives of both steps
  int max_iterations = 100;           // hybrid iterations after the initial fit (>= 0)
  int patience = 20;                  // stop after this many iterations without improvement (>= 1)
  double target_rmse = 0.0;           // stop once the selection RMSE is <= this (0: never)
  int num_threads = 2;                // worker threads (>= 1); results do not depend on it
  size_t block_rows = 2048;           // rows per block for LS, RMSE and Jacobian work
  LeastSquaresOptions least_squares;  // consequent fit (its num_threads / block_rows are replaced)

  // kCeres.
  int ceres_iterations_per_step = 3;        // LM iterations per hybrid iteration (>= 1)
  double ceres_function_tolerance = 1e-10;  // Ceres relative cost-change tolerance
  double ceres_initial_trust_region = 1e4;  // LM initial trust-region radius (1 / mu)
  bool ceres_joint_consequents = true;      // LM over premise AND consequents, then LS (see above)
  size_t premise_max_samples = 0;  // 0: all; else an evenly strided subset for the Ceres step

  // kJang.
  double jang_initial_step = 0.01;    // MATLAB anfis's initial step size (z units)
  double jang_increase_factor = 1.1;  // after four consecutive reductions
  double jang_decrease_factor = 0.9;  // after two consecutive (increase, reduction) pairs

  // Both.
  double min_width = 1e-3;         // lower bound of sigma and bell a, z units (> 0)
  double min_bell_shape = 0.05;    // lower bound of the bell slope b (> 0)
  double divergence_factor = 1e3;  // stop when train RMSE > factor * best train RMSE (> 1)

  // Called once per iteration (0 included), on the calling thread.
  std::function<void(const IterationInfo&)> progress;

  bool IsValid(std::string* error) const;
};

struct TrainSummary {
  std::vector<IterationInfo> iterations;  // iteration 0 ... last: both RMSE curves
  TerminationReason termination = TerminationReason::kMaxIterations;
  std::string message;           // what happened, e.g. the Ceres failure text
  int best_iteration = 0;        // the iteration whose model was returned
  double best_train_rmse = 0.0;  // of the returned model, units of y
  double best_check_rmse = 0.0;  // of the returned model; NaN without a checking set
  double total_time_s = 0.0;     // wall time, s
  size_t num_rules = 0;
  size_t num_premise_parameters = 0;     // centres, widths and bell slopes
  size_t num_consequent_parameters = 0;  // R (n + 1)
  bool has_check = false;

  std::vector<double> TrainCurve() const;
  std::vector<double> CheckCurve() const;
  // A few lines: rules, parameters, iterations, best RMSE, termination, time.
  std::string BriefReport() const;
};

// Number of premise parameters the optimizers adjust: 2 per Gaussian MF, 3 per bell MF.
size_t NumPremiseParameters(const AnfisModel& model);

// Trains *model (an initial model, e.g. from InitGrid / InitScatter, with data.num_inputs()
// inputs) on `train`, selecting on `check` when it is not null, and leaves the selected model in
// *model. Throws Error before any training on invalid options, a model that does not fit the
// data, NaN in the data, or fewer training samples than parameters.
TrainSummary TrainHybrid(const Dataset& train, const Dataset* check, const TrainOptions& options,
                         AnfisModel* model);

}  // namespace anfis::trainer
