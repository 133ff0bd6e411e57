// Training one dedicated observer (paper section V; issue 3, section 3) from rig logs, end to end:
//  1. series-parallel data (observer_data.h: the measured previous level as the recurrent input);
//  2. initialisation: subtractive clustering (scatter partition, genfis2) or a grid (genfis1);
//  3. hybrid learning (hybrid_trainer.h) with model selection on the checking logs' one-step error;
//  4. output-error refinement (output_error.h) over free-run windows of the training logs, selected
//     on the whole-log free run of the checking logs;
//  5. the result made an observer model (name, output, sample time, regressor inputs).
// The steps' options come from the spec's "training" object (docs/observers.md), parsed by
// ParseObserverTraining, which names the JSON pointer of a bad entry.
// Determinism: no randomness; the same logs and options give a bit-identical model for any
// num_threads. Nothing prints: progress goes through the callbacks.
#pragma once

#include <cstddef>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "anfis/core/model/anfis_model.h"
#include "anfis/core/model/observer_data.h"
#include "anfis/trainer/hybrid_trainer.h"
#include "anfis/trainer/output_error.h"

namespace anfis::trainer {

struct ObserverTrainingOptions {
  std::string init = "subclust";  // "subclust" (scatter partition) or "grid"
  double radius = 0.5;            // subclust influence radius in (0, 1]
  size_t mfs = 2;                 // grid: MFs per input
  double ridge = 1e-6;            // relative ridge of every consequent fit (normal equations)
  TrainOptions hybrid;            // step 3 (progress is set by TrainObserver)
  bool output_error = true;       // run step 4
  OutputErrorOptions refinement;  // step 4 (progress is set by TrainObserver)
  int num_threads = 2;            // every step; results do not depend on it

  ObserverTrainingOptions();  // the observer defaults: 50 hybrid iterations, patience 10, ...
};

// The options of one observer: defaults, then the spec's top-level "training" object, then the
// observer's own (already merged into spec.training by the spec parser). Keys: init, radius, mfs,
// ridge, iterations, patience, premise_max_samples, output_error (bool), oe_iterations,
// oe_patience, oe_window_s, oe_max_samples. `where` prefixes errors ("models/observers.json:
// /observers/3/training/radius: ...").
ObserverTrainingOptions ParseObserverTraining(const nlohmann::json& training,
                                              const std::string& where, double sample_time_s);

// The options as the JSON object ParseObserverTraining reads (every key, for the report).
nlohmann::ordered_json ObserverTrainingJson(const ObserverTrainingOptions& options,
                                            double sample_time_s);

struct ObserverTrainingCallbacks {
  std::function<void(const IterationInfo&)> hybrid;
  std::function<void(const OutputErrorIteration&)> refinement;
};

struct ObserverTrainingResult {
  AnfisModel model;  // the observer (kind observer, inputs = the spec's regressors)
  TrainSummary hybrid;
  bool refined = false;  // step 4 ran
  OutputErrorSummary refinement;
  size_t train_rows = 0;  // series-parallel rows of the training logs
  size_t check_rows = 0;
  double total_time_s = 0.0;
};

// Trains spec's observer. Throws Error (naming the log, column or option) before any training on
// bad input: a missing column, NaN, too few samples, a constant input, invalid options.
ObserverTrainingResult TrainObserver(const ObserverSpec& spec,
                                     const ObserverTrainingOptions& options,
                                     const std::vector<SourcedLog>& train_logs,
                                     const std::vector<SourcedLog>& check_logs,
                                     const ObserverTrainingCallbacks& callbacks = {});

// The output-error problem of series-parallel data: its segments as trajectories, the model's
// "self" inputs as the recurrent columns. `data` must outlive the problem.
OutputErrorProblem MakeOutputErrorProblem(const SeriesParallelData& series_parallel,
                                          const ObserverSpec& spec, const Dataset& data);

}  // namespace anfis::trainer
