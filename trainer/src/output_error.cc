// Output-error refinement: free-run windows, forward sensitivities through the recurrence and
// the Ceres Levenberg-Marquardt loop with checking-set selection (output_error.h).
#include "anfis/trainer/output_error.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "anfis/core/util/error.h"
#include "anfis/runtime/sugeno.h"
#include "anfis/runtime/sugeno_gradient.h"
#include "anfis/trainer/premise.h"
#include "parallel.h"

namespace anfis::trainer {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

// A window: rows [begin, begin + size) of the data set, whose Jacobian rows start at `offset` of
// the stacked residual vector; its free run starts from the log's level + start_offset.
struct Window {
  size_t begin = 0;
  size_t size = 0;
  size_t offset = 0;
  double start_offset = 0.0;
};

// Windows of `window` rows (0: whole trajectories), each once from the log's level and once more
// per entry of start_offsets, then, when max_rows > 0 and they hold more, an evenly strided
// subset of them holding at most max_rows rows (whole windows only).
std::vector<Window> MakeWindows(const OutputErrorProblem& problem, size_t window, size_t max_rows,
                                const std::vector<double>& start_offsets = {}) {
  std::vector<Window> all;
  for (const Trajectory& t : problem.trajectories) {
    const size_t w = window == 0 ? t.num_rows : window;
    for (size_t b = 0; b < t.num_rows; b += w) {
      all.push_back({t.first_row + b, std::min(w, t.num_rows - b), 0, 0.0});
    }
  }
  const size_t unperturbed = all.size();
  for (double d : start_offsets) {
    for (size_t i = 0; i < unperturbed; ++i) {
      Window copy = all[i];
      copy.start_offset = d;
      all.push_back(copy);
    }
  }
  size_t total = 0;
  for (const Window& w : all) total += w.size;
  std::vector<Window> chosen;
  if (max_rows == 0 || total <= max_rows) {
    chosen = all;
  } else {
    // Keep windows at a stride so that the kept rows fit: round(k * all / keep) for k < keep.
    const size_t typical = std::max<size_t>(1, (total + all.size() - 1) / all.size());
    const size_t keep = std::max<size_t>(1, std::min(all.size(), max_rows / typical));
    for (size_t k = 0; k < keep; ++k) chosen.push_back(all[(k * all.size()) / keep]);
  }
  size_t offset = 0;
  for (Window& w : chosen) {
    w.offset = offset;
    offset += w.size;
  }
  return chosen;
}

size_t TotalRows(const std::vector<Window>& windows) {
  return windows.empty() ? 0 : windows.back().offset + windows.back().size;
}

// The joint parameter vector: premise (premise.h order), then every consequent.
struct JointLayout {
  std::vector<size_t> premise_slots;
  size_t num_consequents = 0;
  size_t size() const { return premise_slots.size() + num_consequents; }
};

JointLayout LayoutOf(const AnfisModel& model) {
  return {PremiseSlots(model), model.consequents().size()};
}

std::vector<double> GetJoint(const AnfisModel& model, const JointLayout& layout) {
  std::vector<double> theta;
  theta.reserve(layout.size());
  for (size_t slot : layout.premise_slots) theta.push_back(model.mf_params()[slot]);
  theta.insert(theta.end(), model.consequents().begin(), model.consequents().end());
  return theta;
}

void SetJoint(const double* theta, const JointLayout& layout, AnfisModel* model) {
  double* mf = model->mutable_mf_params();
  for (size_t p = 0; p < layout.premise_slots.size(); ++p) mf[layout.premise_slots[p]] = theta[p];
  std::copy(theta + layout.premise_slots.size(), theta + layout.size(),
            model->mutable_consequents());
}

// Runs one window free. Training form (`saturate`): the estimate is clamped into the band and a
// clamped estimate has zero sensitivity; checking form: leaving the band is a failure. Writes
// xhat[0, size) and, when not null, residual[0, size) and the Jacobian rows jac[size x P].
// Returns false when the forward pass fails, or (checking form) at the first estimate out of band.
bool RunWindow(const AnfisModel& model, const OutputErrorProblem& problem, const Window& window,
               bool saturate, double band_min, double band_max, const JointLayout& layout,
               double* xhat, double* residual, double* jac) {
  const runtime::SugenoView<double> view = model.View();
  const size_t n = model.num_inputs();
  const size_t num_rules = model.num_rules();
  const size_t num_mfs = model.num_mfs();
  const size_t stride = runtime::SugenoConsequentStride(n);
  const size_t p_size = layout.size();
  const size_t p_premise = layout.premise_slots.size();
  std::vector<double> workspace(runtime::SugenoGradientWorkspaceSize(n, num_mfs, num_rules));
  std::vector<double> premise_gradient(num_mfs * runtime::kMembershipParamStride);
  std::vector<double> consequent_gradient(num_rules * stride);
  std::vector<double> x(n);
  // First MF of every recurrent input (MFs are stored input by input).
  std::vector<size_t> first_mf(problem.recurrent.size());
  for (size_t j = 0; j < problem.recurrent.size(); ++j) {
    size_t first = 0;
    for (size_t i = 0; i < problem.recurrent[j].column; ++i) first += model.mf_count(i);
    first_mf[j] = first;
  }
  std::vector<double> input_derivative(problem.recurrent.size());
  const Dataset& data = *problem.data;

  for (size_t m = 0; m < window.size; ++m) {
    const size_t k = window.begin + m;
    for (size_t i = 0; i < n; ++i)
      x[i] = data.x(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(i));
    for (const RecurrentInput& r : problem.recurrent) {
      const size_t lag = static_cast<size_t>(r.lag);
      x[r.column] = m >= lag ? xhat[m - lag] : x[r.column] + window.start_offset;
    }
    double y = 0.0;
    const runtime::SugenoStatus status =
        jac == nullptr ? runtime::SugenoEvaluate(view, x.data(), workspace.data(), &y)
                       : runtime::SugenoEvaluateWithGradient(view, x.data(), workspace.data(), &y,
                                                             premise_gradient.data(),
                                                             consequent_gradient.data());
    if (status != runtime::SugenoStatus::kOk || !std::isfinite(y)) return false;
    bool clamped = false;
    if (y < band_min || y > band_max) {
      if (!saturate) return false;
      y = std::clamp(y, band_min, band_max);
      clamped = true;
    }
    xhat[m] = y;
    if (residual != nullptr) residual[m] = y - data.y(static_cast<Eigen::Index>(k));
    if (jac == nullptr) continue;

    double* row = jac + m * p_size;
    if (clamped) {
      std::fill(row, row + p_size, 0.0);
      continue;
    }
    // dF/dx_c of every recurrent input, before the workspace is reused.
    const double* wbar = workspace.data() + n;
    for (size_t j = 0; j < problem.recurrent.size(); ++j) {
      const size_t c = problem.recurrent[j].column;
      double dz = 0.0;
      for (size_t r = 0; r < num_rules; ++r) dz += wbar[r] * model.consequents()[r * stride + c];
      for (size_t q = 0; q < model.mf_count(c); ++q) {
        dz -= premise_gradient[(first_mf[j] + q) * runtime::kMembershipParamStride +
                               runtime::kMfCentre];
      }
      input_derivative[j] = dz / model.scale(c);
    }
    for (size_t p = 0; p < p_premise; ++p) row[p] = premise_gradient[layout.premise_slots[p]];
    std::copy(consequent_gradient.begin(), consequent_gradient.end(), row + p_premise);
    for (size_t j = 0; j < problem.recurrent.size(); ++j) {
      const size_t lag = static_cast<size_t>(problem.recurrent[j].lag);
      if (m < lag || input_derivative[j] == 0.0) continue;
      const double g = input_derivative[j];
      const double* past = jac + (m - lag) * p_size;
      for (size_t p = 0; p < p_size; ++p) row[p] += g * past[p];
    }
  }
  return true;
}

// Every window in parallel; false when any failed.
bool RunWindows(const AnfisModel& model, const OutputErrorProblem& problem,
                const std::vector<Window>& windows, bool saturate, double band_min, double band_max,
                const JointLayout& layout, int num_threads, double* residuals, double* jac,
                double* xhat_all) {
  std::vector<char> ok(windows.size(), 0);
  const size_t p = layout.size();
  internal::ParallelFor(windows.size(), num_threads, [&](size_t w) {
    const Window& win = windows[w];
    std::vector<double> own;
    double* xhat = xhat_all;
    if (xhat == nullptr) {
      own.resize(win.size);
      xhat = own.data();
    } else {
      xhat += win.offset;
    }
    ok[w] = RunWindow(model, problem, win, saturate, band_min, band_max, layout, xhat,
                      residuals == nullptr ? nullptr : residuals + win.offset,
                      jac == nullptr ? nullptr : jac + win.offset * p)
                ? 1
                : 0;
  });
  return std::all_of(ok.begin(), ok.end(), [](char c) { return c != 0; });
}

class OutputErrorCost final : public ceres::CostFunction {
 public:
  OutputErrorCost(const AnfisModel& model, const OutputErrorProblem& problem,
                  std::vector<Window> windows, const OutputErrorOptions& options)
      : model_(model),
        problem_(problem),
        windows_(std::move(windows)),
        layout_(LayoutOf(model)),
        options_(options) {
    set_num_residuals(static_cast<int>(TotalRows(windows_)));
    mutable_parameter_block_sizes()->push_back(static_cast<int32_t>(layout_.size()));
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    SetJoint(parameters[0], layout_, &model_);
    return RunWindows(model_, problem_, windows_, /*saturate=*/true, options_.band_min,
                      options_.band_max, layout_, options_.num_threads, residuals,
                      jacobians == nullptr ? nullptr : jacobians[0], nullptr);
  }

 private:
  mutable AnfisModel model_;
  const OutputErrorProblem& problem_;
  std::vector<Window> windows_;
  JointLayout layout_;
  OutputErrorOptions options_;
};

// After every LM iteration: the checking free run, the best parameters so far, patience.
class SelectionCallback final : public ceres::IterationCallback {
 public:
  SelectionCallback(const AnfisModel& model, const OutputErrorProblem& train,
                    const OutputErrorProblem* check, const OutputErrorOptions& options,
                    const double* theta, size_t num_residuals, Clock::time_point start,
                    OutputErrorSummary* summary)
      : model_(model),
        layout_(LayoutOf(model)),
        train_(train),
        check_(check),
        options_(options),
        theta_(theta),
        num_residuals_(num_residuals),
        start_(start),
        summary_(summary) {}

  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    SetJoint(theta_, layout_, &model_);
    OutputErrorIteration it;
    it.iteration = s.iteration;
    it.train_rmse = std::sqrt(2.0 * s.cost / static_cast<double>(num_residuals_));
    it.check_rmse = check_ == nullptr
                        ? std::numeric_limits<double>::quiet_NaN()
                        : FreeRunRmse(model_, *check_, 0, options_.band_min, options_.band_max,
                                      options_.start_offsets);
    it.train_diverged =
        options_.require_stable_training_run &&
        !std::isfinite(FreeRunRmse(model_, train_, 0, options_.band_min, options_.band_max,
                                   options_.start_offsets));
    const double criterion = it.train_diverged   ? std::numeric_limits<double>::infinity()
                             : check_ == nullptr ? it.train_rmse
                                                 : it.check_rmse;
    if (summary_->iterations.empty() || criterion < best_criterion_) {
      best_criterion_ = criterion;
      best_theta_.assign(theta_, theta_ + layout_.size());
      summary_->best_iteration = it.iteration;
      summary_->best_train_rmse = it.train_rmse;
      summary_->best_check_rmse = it.check_rmse;
      it.is_best = true;
      since_best_ = 0;
    } else {
      ++since_best_;
    }
    if (summary_->iterations.empty()) {
      summary_->initial_train_rmse = it.train_rmse;
      summary_->initial_check_rmse = it.check_rmse;
    }
    it.elapsed_s = Seconds(start_);
    summary_->iterations.push_back(it);
    if (options_.progress) options_.progress(it);
    if (since_best_ >= options_.patience) {
      stopped_for_patience_ = true;
      return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
    }
    return ceres::SOLVER_CONTINUE;
  }

  const std::vector<double>& best_theta() const { return best_theta_; }
  bool stopped_for_patience() const { return stopped_for_patience_; }

 private:
  AnfisModel model_;
  JointLayout layout_;
  const OutputErrorProblem& train_;
  const OutputErrorProblem* check_;
  const OutputErrorOptions& options_;
  const double* theta_;
  size_t num_residuals_;
  Clock::time_point start_;
  OutputErrorSummary* summary_;
  double best_criterion_ = std::numeric_limits<double>::infinity();
  std::vector<double> best_theta_;
  int since_best_ = 0;
  bool stopped_for_patience_ = false;
};

void CheckProblem(const OutputErrorProblem& problem, const AnfisModel& model, const char* what) {
  std::string error;
  if (!problem.IsValid(model.num_inputs(), &error)) throw Error(what, error);
}

}  // namespace

bool OutputErrorProblem::IsValid(size_t num_inputs, std::string* error) const {
  auto fail = [error](const std::string& e) {
    if (error != nullptr) *error = e;
    return false;
  };
  if (data == nullptr) return fail("no data set");
  if (num_inputs > 0 && data->num_inputs() != num_inputs) {
    return fail("the data set has " + std::to_string(data->num_inputs()) + " inputs, the model " +
                std::to_string(num_inputs));
  }
  if (recurrent.empty()) return fail("no recurrent (self) input: not an observer");
  for (const RecurrentInput& r : recurrent) {
    if (r.column >= data->num_inputs())
      return fail("recurrent column " + std::to_string(r.column) + " is not an input");
    if (r.lag < 1) return fail("recurrent lag " + std::to_string(r.lag) + " is not >= 1");
  }
  if (trajectories.empty()) return fail("no trajectories");
  std::vector<Trajectory> sorted = trajectories;
  std::sort(sorted.begin(), sorted.end(),
            [](const Trajectory& a, const Trajectory& b) { return a.first_row < b.first_row; });
  size_t end = 0;
  for (const Trajectory& t : sorted) {
    if (t.num_rows == 0) return fail("an empty trajectory");
    if (t.first_row < end) return fail("trajectories overlap");
    end = t.first_row + t.num_rows;
    if (end > data->num_samples()) {
      return fail("a trajectory ends at row " + std::to_string(end) + " past the " +
                  std::to_string(data->num_samples()) + " rows of the data set");
    }
  }
  for (Eigen::Index k = 0; k < data->x.size(); ++k) {
    if (!std::isfinite(data->x.data()[k])) return fail("a non-finite input value");
  }
  for (Eigen::Index k = 0; k < data->y.size(); ++k) {
    if (!std::isfinite(data->y[k])) return fail("a non-finite target value");
  }
  return true;
}

bool OutputErrorOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& e) {
    if (error != nullptr) *error = e;
    return false;
  };
  if (window_samples < 2) return fail("window_samples must be >= 2");
  if (max_iterations < 0) return fail("max_iterations must be >= 0");
  if (patience < 1) return fail("patience must be >= 1");
  if (!(std::isfinite(band_min) && std::isfinite(band_max) && band_min < band_max))
    return fail("the band must be finite with band_min < band_max");
  if (!(min_width > 0.0) || !(min_bell_shape > 0.0))
    return fail("min_width and min_bell_shape must be > 0");
  if (!(initial_trust_region > 0.0)) return fail("initial_trust_region must be > 0");
  if (!(function_tolerance > 0.0)) return fail("function_tolerance must be > 0");
  if (num_threads < 1) return fail("num_threads must be >= 1");
  for (double d : start_offsets) {
    if (!std::isfinite(d)) return fail("start_offsets must be finite");
  }
  return true;
}

bool RunFree(const AnfisModel& model, const OutputErrorProblem& problem, size_t window_samples,
             double band_min, double band_max, std::vector<double>* estimate) {
  estimate->assign(problem.data->num_samples(), std::numeric_limits<double>::quiet_NaN());
  const JointLayout layout = LayoutOf(model);
  for (const Window& w : MakeWindows(problem, window_samples, 0)) {
    // A failing window leaves its estimates from the failure on NaN.
    const bool ok = RunWindow(model, problem, w, /*saturate=*/false, band_min, band_max, layout,
                              estimate->data() + w.begin, nullptr, nullptr);
    if (!ok) return false;
  }
  return true;
}

double FreeRunRmse(const AnfisModel& model, const OutputErrorProblem& problem,
                   size_t window_samples, double band_min, double band_max,
                   const std::vector<double>& start_offsets) {
  const JointLayout layout = LayoutOf(model);
  const std::vector<Window> windows = MakeWindows(problem, window_samples, 0, start_offsets);
  std::vector<double> residuals(TotalRows(windows));
  if (!RunWindows(model, problem, windows, /*saturate=*/false, band_min, band_max, layout, 1,
                  residuals.data(), nullptr, nullptr)) {
    return std::numeric_limits<double>::infinity();
  }
  double sum = 0.0;
  for (double r : residuals) sum += r * r;
  return residuals.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(residuals.size()));
}

void OutputErrorJacobian(const AnfisModel& model, const OutputErrorProblem& problem,
                         const OutputErrorOptions& options, Eigen::VectorXd* residuals,
                         RowMatrix* jacobian) {
  CheckProblem(problem, model, "output-error Jacobian");
  const JointLayout layout = LayoutOf(model);
  const std::vector<Window> windows =
      MakeWindows(problem, options.window_samples, options.max_residuals, options.start_offsets);
  const size_t n = TotalRows(windows);
  residuals->resize(static_cast<Eigen::Index>(n));
  jacobian->resize(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(layout.size()));
  if (!RunWindows(model, problem, windows, true, options.band_min, options.band_max, layout,
                  options.num_threads, residuals->data(), jacobian->data(), nullptr)) {
    throw Error("output-error Jacobian", "the forward pass failed on a sample");
  }
}

OutputErrorSummary RefineOutputError(const OutputErrorProblem& train,
                                     const OutputErrorProblem* check,
                                     const OutputErrorOptions& options, AnfisModel* model) {
  const Clock::time_point start = Clock::now();
  std::string error;
  if (!options.IsValid(&error)) throw Error("output-error options", error);
  model->Validate();
  CheckProblem(train, *model, "output-error training data");
  if (check != nullptr) CheckProblem(*check, *model, "output-error checking data");

  OutputErrorSummary summary;
  const JointLayout layout = LayoutOf(*model);
  std::vector<Window> windows =
      MakeWindows(train, options.window_samples, options.max_residuals, options.start_offsets);
  summary.num_residuals = TotalRows(windows);
  summary.num_parameters = layout.size();

  std::vector<double> theta = GetJoint(*model, layout);
  std::vector<double> lower = PremiseLowerBounds(*model, options.min_width, options.min_bell_shape);
  lower.resize(theta.size(), -std::numeric_limits<double>::infinity());
  for (size_t p = 0; p < theta.size(); ++p) theta[p] = std::max(theta[p], lower[p]);

  ceres::Problem problem;
  problem.AddResidualBlock(new OutputErrorCost(*model, train, windows, options), nullptr,
                           theta.data());
  for (size_t p = 0; p < theta.size(); ++p) {
    if (std::isfinite(lower[p])) {
      problem.SetParameterLowerBound(theta.data(), static_cast<int>(p), lower[p]);
    }
  }
  SelectionCallback selection(*model, train, check, options, theta.data(), summary.num_residuals,
                              start, &summary);
  ceres::Solver::Options solver;
  solver.minimizer_type = ceres::TRUST_REGION;
  solver.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  solver.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  solver.max_num_iterations = options.max_iterations;
  solver.function_tolerance = options.function_tolerance;
  solver.gradient_tolerance = 1e-14;
  // Not Ceres' default 1e-8: with widths on their lower bounds the projected LM step can be tiny
  // for one iteration and the next still make progress (x23: stopped at a cost 2x its optimum).
  solver.parameter_tolerance = std::numeric_limits<double>::min();
  solver.initial_trust_region_radius = options.initial_trust_region;
  solver.num_threads = 1;
  solver.logging_type = ceres::SILENT;
  solver.minimizer_progress_to_stdout = false;
  solver.update_state_every_iteration = true;
  solver.callbacks.push_back(&selection);
  ceres::Solver::Summary result;
  ceres::Solve(solver, &problem, &result);

  if (!result.IsSolutionUsable()) {
    summary.ceres_failed = true;
    summary.termination = "Ceres: " + result.message;
  } else if (selection.stopped_for_patience()) {
    summary.termination = "no improvement for " + std::to_string(options.patience) + " iterations";
  } else {
    summary.termination = result.message;
  }
  if (summary.iterations.empty()) {
    // Ceres stopped before its first callback (e.g. the starting point failed to evaluate).
    summary.termination = "Ceres: " + result.message;
    summary.ceres_failed = true;
    summary.initial_train_rmse = summary.best_train_rmse = std::numeric_limits<double>::infinity();
    summary.initial_check_rmse = summary.best_check_rmse =
        check == nullptr ? std::numeric_limits<double>::quiet_NaN()
                         : FreeRunRmse(*model, *check, 0, options.band_min, options.band_max,
                                       options.start_offsets);
  } else {
    SetJoint(selection.best_theta().data(), layout, model);
  }
  summary.total_time_s = Seconds(start);
  return summary;
}

}  // namespace anfis::trainer
