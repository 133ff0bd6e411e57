#include "anfis/trainer/hybrid_trainer.h"

#include <chrono>
#include <cmath>
#include <limits>

#include "anfis/core/util/error.h"
#include "anfis/core/util/number_format.h"
#include "anfis/trainer/premise.h"

namespace anfis::trainer {
namespace {

constexpr char kWhere[] = "hybrid training";
const double kNaN = std::numeric_limits<double>::quiet_NaN();

// MATLAB anfis's step-size rule on the sequence of training errors.
class JangStepRule {
 public:
  explicit JangStepRule(const TrainOptions& options)
      : step_(options.jang_initial_step),
        increase_(options.jang_increase_factor),
        decrease_(options.jang_decrease_factor) {}

  double step() const { return step_; }

  // Adds the error of the latest epoch and adapts the step for the next one.
  void Update(double error) {
    errors_.push_back(error);
    const size_t k = errors_.size();
    if (k < 5) return;
    // d_j < 0: the error fell from epoch j - 1 to epoch j.
    auto down = [&](size_t j) { return errors_[j] < errors_[j - 1]; };
    auto up = [&](size_t j) { return errors_[j] > errors_[j - 1]; };
    if (down(k - 1) && down(k - 2) && down(k - 3) && down(k - 4)) {
      step_ *= increase_;  // four consecutive reductions
    } else if (down(k - 1) && up(k - 2) && down(k - 3) && up(k - 4)) {
      step_ *= decrease_;  // two consecutive (increase, reduction) pairs
    }
  }

 private:
  double step_;
  double increase_;
  double decrease_;
  std::vector<double> errors_;
};

void CheckInputs(const Dataset& train, const Dataset* check, const AnfisModel& model) {
  train.Validate(std::string(kWhere) + ": training data");
  if (check != nullptr) {
    check->Validate(std::string(kWhere) + ": checking data");
    if (check->num_inputs() != train.num_inputs()) {
      throw Error(kWhere, "the checking data have " + std::to_string(check->num_inputs()) +
                              " inputs, the training data " + std::to_string(train.num_inputs()));
    }
  }
  const runtime::SugenoStatus status = runtime::ValidateSugenoView(model.View());
  if (status != runtime::SugenoStatus::kOk) {
    throw Error(kWhere,
                std::string("invalid initial model: ") + runtime::SugenoStatusString(status));
  }
  if (model.num_inputs() != train.num_inputs()) {
    throw Error(kWhere, "the model has " + std::to_string(model.num_inputs()) +
                            " inputs, the data " + std::to_string(train.num_inputs()));
  }
  const DataRange range = ComputeRange(train);
  for (size_t i = 0; i < train.num_inputs(); ++i) {
    const Eigen::Index ii = static_cast<Eigen::Index>(i);
    if (!(range.max(ii) > range.min(ii))) {
      throw Error(kWhere, "input '" + train.input_names[i] +
                              "' is constant in the training data (zero variance)");
    }
  }
  const size_t params = NumPremiseParameters(model) +
                        model.num_rules() * runtime::SugenoConsequentStride(model.num_inputs());
  if (train.num_samples() < params) {
    throw Error(kWhere, "too few training samples: " + std::to_string(train.num_samples()) +
                            " samples for " + std::to_string(params) + " parameters");
  }
}

}  // namespace

const char* TerminationReasonString(TerminationReason reason) {
  switch (reason) {
    case TerminationReason::kMaxIterations:
      return "max iterations";
    case TerminationReason::kNoImprovement:
      return "no improvement";
    case TerminationReason::kConverged:
      return "converged";
    case TerminationReason::kPremiseFailure:
      return "premise failure";
    case TerminationReason::kDiverged:
      return "diverged";
    case TerminationReason::kTargetReached:
      return "target reached";
  }
  return "unknown";
}

bool TrainOptions::IsValid(std::string* error) const {
  std::string e;
  std::string ls;
  if (optimizer != PremiseOptimizer::kCeres && optimizer != PremiseOptimizer::kJang) {
    e = "unknown optimizer";
  } else if (premise_jacobian != PremiseJacobian::kAnalytic &&
             premise_jacobian != PremiseJacobian::kAutodiff) {
    e = "unknown premise_jacobian";
  } else if (max_iterations < 0) {
    e = "max_iterations must be >= 0";
  } else if (patience < 1) {
    e = "patience must be >= 1";
  } else if (num_threads < 1) {
    e = "num_threads must be >= 1";
  } else if (block_rows == 0) {
    e = "block_rows must be >= 1";
  } else if (!least_squares.IsValid(&ls)) {
    e = "least_squares: " + ls;
  } else if (ceres_iterations_per_step < 1) {
    e = "ceres_iterations_per_step must be >= 1";
  } else if (!(ceres_function_tolerance >= 0.0)) {
    e = "ceres_function_tolerance must be >= 0";
  } else if (!(ceres_initial_trust_region > 0.0)) {
    e = "ceres_initial_trust_region must be > 0";
  } else if (!(jang_initial_step > 0.0) || !std::isfinite(jang_initial_step)) {
    e = "jang_initial_step must be > 0";
  } else if (!(jang_increase_factor >= 1.0) || !std::isfinite(jang_increase_factor)) {
    e = "jang_increase_factor must be >= 1";
  } else if (!(jang_decrease_factor > 0.0 && jang_decrease_factor <= 1.0)) {
    e = "jang_decrease_factor must be in (0, 1]";
  } else if (!(min_width > 0.0) || !std::isfinite(min_width)) {
    e = "min_width must be > 0";
  } else if (!(min_bell_shape > 0.0) || !std::isfinite(min_bell_shape)) {
    e = "min_bell_shape must be > 0";
  } else if (!(target_rmse >= 0.0)) {
    e = "target_rmse must be >= 0";
  } else if (!(divergence_factor > 1.0)) {
    e = "divergence_factor must be > 1";
  }
  if (error != nullptr) *error = e;
  return e.empty();
}

std::vector<double> TrainSummary::TrainCurve() const {
  std::vector<double> curve;
  for (const IterationInfo& it : iterations) curve.push_back(it.train_rmse);
  return curve;
}

std::vector<double> TrainSummary::CheckCurve() const {
  std::vector<double> curve;
  for (const IterationInfo& it : iterations) curve.push_back(it.check_rmse);
  return curve;
}

std::string TrainSummary::BriefReport() const {
  std::string out = "ANFIS hybrid training: " + std::to_string(num_rules) + " rules, " +
                    std::to_string(num_premise_parameters) + " premise + " +
                    std::to_string(num_consequent_parameters) + " consequent parameters\n";
  out += "iterations: " + std::to_string(iterations.empty() ? 0 : iterations.back().iteration) +
         ", best at iteration " + std::to_string(best_iteration) + ": train RMSE " +
         FormatSignificant(best_train_rmse, 6);
  if (has_check) out += ", check RMSE " + FormatSignificant(best_check_rmse, 6);
  out += std::string("\ntermination: ") + TerminationReasonString(termination);
  if (!message.empty()) out += " (" + message + ")";
  out += "\ntime: " + FormatSignificant(total_time_s, 6) + " s\n";
  return out;
}

size_t NumPremiseParameters(const AnfisModel& model) { return PremiseSlots(model).size(); }

TrainSummary TrainHybrid(const Dataset& train, const Dataset* check, const TrainOptions& options,
                         AnfisModel* model) {
  ANFIS_CHECK(model != nullptr) << "TrainHybrid needs a model";
  std::string error;
  if (!options.IsValid(&error)) throw Error(kWhere, "invalid options: " + error);
  CheckInputs(train, check, *model);

  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&]() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  LeastSquaresOptions ls = options.least_squares;
  ls.num_threads = options.num_threads;
  ls.block_rows = options.block_rows;

  TrainSummary summary;
  summary.has_check = check != nullptr;
  summary.num_rules = model->num_rules();
  summary.num_premise_parameters = NumPremiseParameters(*model);
  summary.num_consequent_parameters =
      model->num_rules() * runtime::SugenoConsequentStride(model->num_inputs());

  AnfisModel current = *model;
  AnfisModel best = current;
  double best_selection = std::numeric_limits<double>::infinity();
  double best_train = std::numeric_limits<double>::infinity();
  int since_best = 0;
  JangStepRule step_rule(options);
  double trust_region_radius = 0.0;  // carried between Ceres steps
  summary.termination = TerminationReason::kMaxIterations;

  // Least squares, then both errors; false (with the summary updated) when the model broke.
  auto fit_and_measure = [&](int iteration, IterationInfo* info) {
    info->iteration = iteration;
    try {
      FitConsequents(train, ls, &current);
    } catch (const Error& e) {
      summary.message =
          "least squares failed at iteration " + std::to_string(iteration) + ": " + e.what_only();
      return false;
    }
    info->train_rmse = ComputeRmse(current, train, options.num_threads, options.block_rows);
    info->check_rmse = check == nullptr
                           ? kNaN
                           : ComputeRmse(current, *check, options.num_threads, options.block_rows);
    if (!std::isfinite(info->train_rmse) ||
        (check != nullptr && !std::isfinite(info->check_rmse))) {
      summary.message = "the model became non-finite at iteration " + std::to_string(iteration);
      return false;
    }
    return true;
  };

  for (int iteration = 0; iteration <= options.max_iterations; ++iteration) {
    IterationInfo info;
    if (iteration > 0) {
      AnfisModel before = current;
      const PremiseStepSummary step =
          options.optimizer == PremiseOptimizer::kCeres
              ? CeresPremiseStep(train, options, &current, &trust_region_radius)
              : JangPremiseStep(train, step_rule.step(), options, &current);
      info.premise_iterations = step.iterations;
      info.step_size = options.optimizer == PremiseOptimizer::kJang ? step_rule.step() : 0.0;
      if (!step.success) {
        summary.termination = TerminationReason::kPremiseFailure;
        summary.message =
            "premise step failed at iteration " + std::to_string(iteration) + ": " + step.message;
        break;
      }
      if (!step.changed) {
        summary.termination = TerminationReason::kConverged;
        summary.message = "the premise step changed nothing at iteration " +
                          std::to_string(iteration) + (step.message.empty() ? "" : ": ") +
                          step.message;
        break;
      }
    }
    if (!fit_and_measure(iteration, &info)) {
      summary.termination = TerminationReason::kPremiseFailure;
      break;
    }
    if (options.optimizer == PremiseOptimizer::kJang) step_rule.Update(info.train_rmse);
    const double selection = check != nullptr ? info.check_rmse : info.train_rmse;
    if (selection < best_selection) {
      best_selection = selection;
      best = current;
      summary.best_iteration = iteration;
      summary.best_train_rmse = info.train_rmse;
      summary.best_check_rmse = info.check_rmse;
      info.is_best = true;
      since_best = 0;
    } else {
      ++since_best;
    }
    best_train = std::min(best_train, info.train_rmse);
    info.elapsed_s = elapsed();
    summary.iterations.push_back(info);
    if (options.progress) options.progress(info);
    if (info.train_rmse > options.divergence_factor * best_train) {
      summary.termination = TerminationReason::kDiverged;
      summary.message = "training RMSE " + FormatFixedPrintf(info.train_rmse, 6) +
                        " at iteration " + std::to_string(iteration) + " exceeds " +
                        FormatFixedPrintf(options.divergence_factor, 6) + " x the best " +
                        FormatFixedPrintf(best_train, 6);
      break;
    }
    if (selection <= options.target_rmse) {
      summary.termination = TerminationReason::kTargetReached;
      summary.message = "RMSE " + FormatFixedPrintf(selection, 6) + " <= target " +
                        FormatFixedPrintf(options.target_rmse, 6);
      break;
    }
    if (since_best >= options.patience) {
      summary.termination = TerminationReason::kNoImprovement;
      summary.message = std::to_string(options.patience) + " iterations without improvement";
      break;
    }
  }
  if (summary.iterations.empty()) {
    // Even the initial fit failed: the caller's model is left as it was.
    throw Error(kWhere, summary.message);
  }
  *model = best;
  summary.total_time_s = elapsed();
  return summary;
}

}  // namespace anfis::trainer
