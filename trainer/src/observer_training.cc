// One dedicated observer from rig logs: series-parallel data, initialisation, hybrid learning,
// output-error refinement (observer_training.h).
#include "anfis/trainer/observer_training.h"

#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "anfis/core/util/error.h"
#include "anfis/core/util/json_cursor.h"
#include "anfis/trainer/dataset.h"
#include "anfis/trainer/initialization.h"

namespace anfis::trainer {

ObserverTrainingOptions::ObserverTrainingOptions() {
  hybrid.max_iterations = 50;
  hybrid.patience = 10;
  refinement.window_samples = 600;
  refinement.max_iterations = 30;
  refinement.patience = 8;
  refinement.max_residuals = 0;
}

ObserverTrainingOptions ParseObserverTraining(const nlohmann::json& training,
                                              const std::string& where, double sample_time_s) {
  ObserverTrainingOptions t;
  const JsonCursor j = JsonCursor::Parse(training.dump(), where);
  j.RequireObject();
  j.RejectUnknownKeys({"init", "radius", "mfs", "ridge", "iterations", "patience",
                       "premise_max_samples", "output_error", "oe_iterations", "oe_patience",
                       "oe_window_s", "oe_max_samples", "oe_start_offsets_cm"});
  if (j.Has("init")) t.init = j["init"].Choice({"subclust", "grid"});
  if (j.Has("radius")) t.radius = j["radius"].NumberInRange(1e-3, 1.0);
  if (j.Has("mfs")) t.mfs = static_cast<size_t>(j["mfs"].IntegerInRange(1, 16));
  if (j.Has("ridge")) t.ridge = j["ridge"].NumberInRange(0.0, 1.0);
  if (j.Has("iterations"))
    t.hybrid.max_iterations = static_cast<int>(j["iterations"].IntegerInRange(0, 100000));
  if (j.Has("patience"))
    t.hybrid.patience = static_cast<int>(j["patience"].IntegerInRange(1, 100000));
  if (j.Has("premise_max_samples")) {
    t.hybrid.premise_max_samples =
        static_cast<size_t>(j["premise_max_samples"].IntegerInRange(0, 1LL << 40));
  }
  if (j.Has("output_error")) t.output_error = j["output_error"].Bool();
  if (j.Has("oe_iterations"))
    t.refinement.max_iterations = static_cast<int>(j["oe_iterations"].IntegerInRange(0, 100000));
  if (j.Has("oe_patience"))
    t.refinement.patience = static_cast<int>(j["oe_patience"].IntegerInRange(1, 100000));
  const double dt = sample_time_s > 0 ? sample_time_s : 1.0;
  if (j.Has("oe_window_s")) {
    const double w = j["oe_window_s"].NumberInRange(2 * dt, 1e7);
    t.refinement.window_samples = static_cast<size_t>(std::llround(w / dt));
  }
  if (j.Has("oe_max_samples")) {
    t.refinement.max_residuals =
        static_cast<size_t>(j["oe_max_samples"].IntegerInRange(0, 1LL << 40));
  }
  if (j.Has("oe_start_offsets_cm")) {
    t.refinement.start_offsets = j["oe_start_offsets_cm"].NumberArray(0);
    for (double d : t.refinement.start_offsets) {
      if (std::fabs(d) > 100.0) {
        j["oe_start_offsets_cm"].Fail("offsets must be within +-100 cm");
      }
    }
  }
  return t;
}

nlohmann::ordered_json ObserverTrainingJson(const ObserverTrainingOptions& t,
                                            double sample_time_s) {
  nlohmann::ordered_json j;
  j["init"] = t.init;
  if (t.init == "grid") {
    j["mfs"] = t.mfs;
  } else {
    j["radius"] = t.radius;
  }
  j["ridge"] = t.ridge;
  j["iterations"] = t.hybrid.max_iterations;
  j["patience"] = t.hybrid.patience;
  j["premise_max_samples"] = t.hybrid.premise_max_samples;
  j["output_error"] = t.output_error;
  j["oe_iterations"] = t.refinement.max_iterations;
  j["oe_patience"] = t.refinement.patience;
  j["oe_window_s"] =
      static_cast<double>(t.refinement.window_samples) * (sample_time_s > 0 ? sample_time_s : 1.0);
  j["oe_max_samples"] = t.refinement.max_residuals;
  j["oe_start_offsets_cm"] = t.refinement.start_offsets;
  return j;
}

OutputErrorProblem MakeOutputErrorProblem(const SeriesParallelData& series_parallel,
                                          const ObserverSpec& spec, const Dataset& data) {
  OutputErrorProblem p;
  p.data = &data;
  for (size_t i = 0; i < spec.regressors.size(); ++i) {
    if (spec.regressors[i].signal == kSelfSignal)
      p.recurrent.push_back({i, spec.regressors[i].lag});
  }
  for (const DataSegment& s : series_parallel.segments) {
    p.trajectories.push_back({s.first_data_row, s.num_rows});
  }
  return p;
}

ObserverTrainingResult TrainObserver(const ObserverSpec& spec,
                                     const ObserverTrainingOptions& options,
                                     const std::vector<SourcedLog>& train_logs,
                                     const std::vector<SourcedLog>& check_logs,
                                     const ObserverTrainingCallbacks& callbacks) {
  const auto start = std::chrono::steady_clock::now();
  const SeriesParallelData train_sp = MakeSeriesParallelData(spec, train_logs);
  const Dataset train = Dataset::FromRegressionData(train_sp.data);
  SeriesParallelData check_sp;
  Dataset check;
  if (!check_logs.empty()) {
    check_sp = MakeSeriesParallelData(spec, check_logs);
    check = Dataset::FromRegressionData(check_sp.data);
  }
  LeastSquaresOptions least_squares;
  least_squares.num_threads = options.num_threads;
  if (options.ridge > 0.0) {
    least_squares.method = LeastSquaresMethod::kNormalEquations;
    least_squares.relative_ridge = options.ridge;
  }

  std::vector<bool> in_premise;
  for (const ObserverRegressor& r : spec.regressors) in_premise.push_back(r.premise);

  ObserverTrainingResult result;
  result.train_rows = train.num_samples();
  result.check_rows = check.num_samples();
  if (options.init == "grid") {
    GridOptions grid;
    grid.mfs_per_input = {options.mfs};
    grid.least_squares = least_squares;
    grid.in_premise = in_premise;
    result.model = InitGrid(train, grid);
  } else if (options.init == "subclust") {
    ScatterOptions scatter;
    scatter.subclust.radii = {options.radius};
    scatter.subclust.num_threads = options.num_threads;
    scatter.least_squares = least_squares;
    scatter.in_premise = in_premise;
    result.model = InitScatter(train, scatter);
  } else {
    throw Error("training options", "init \"" + options.init + "\" is not subclust or grid");
  }

  TrainOptions hybrid = options.hybrid;
  hybrid.num_threads = options.num_threads;
  hybrid.least_squares = least_squares;
  hybrid.progress = callbacks.hybrid;
  result.hybrid = TrainHybrid(train, check_logs.empty() ? nullptr : &check, hybrid, &result.model);

  if (options.output_error) {
    const OutputErrorProblem train_problem = MakeOutputErrorProblem(train_sp, spec, train);
    OutputErrorProblem check_problem;
    if (!check_logs.empty()) check_problem = MakeOutputErrorProblem(check_sp, spec, check);
    OutputErrorOptions refinement = options.refinement;
    refinement.num_threads = options.num_threads;
    refinement.min_width = hybrid.min_width;
    refinement.min_bell_shape = hybrid.min_bell_shape;
    refinement.progress = callbacks.refinement;
    result.refinement = RefineOutputError(
        train_problem, check_logs.empty() ? nullptr : &check_problem, refinement, &result.model);
    result.refined = true;
  }

  // The engine trained a static map on named regressors; make it the observer it is.
  result.model.set_name(spec.name);
  result.model.set_kind(ModelKind::kObserver);
  result.model.set_output(spec.output);
  result.model.set_sample_time_s(train_sp.sample_time_s);
  const std::vector<ModelInput> inputs = spec.ModelInputs();
  for (size_t k = 0; k < inputs.size(); ++k) result.model.mutable_input(k) = inputs[k];
  result.model.Validate();
  result.total_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace anfis::trainer
