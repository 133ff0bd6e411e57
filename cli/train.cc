// anfis train: trains the dedicated observers of an observer spec (models/observers.json) from
// open-loop rig logs: series-parallel data (the true previous level as the recurrent input),
// initialisation (subtractive clustering or grid), hybrid learning with model selection on the
// checking logs, then a free-run evaluation of every observer on the checking logs. Writes one
// model JSON per observer and a training report (Markdown and JSON) into --out.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "anfis/core/model/anfis_model.h"
#include "anfis/core/model/model_json.h"
#include "anfis/core/model/observer_data.h"
#include "anfis/core/model/observer_eval.h"
#include "anfis/core/util/atomic_file.h"
#include "anfis/core/util/error.h"
#include "anfis/core/util/json_cursor.h"
#include "anfis/core/util/number_format.h"
#include "anfis/core/util/version.h"
#include "anfis/report/progress.h"
#include "anfis/trainer/dataset.h"
#include "anfis/trainer/hybrid_trainer.h"
#include "anfis/trainer/observer_training.h"
#include "observer_job.h"
#include "train_command.h"

namespace anfis::cli {

namespace {

// What the output-error refinement did, for the JSON report (finite numbers only).
nlohmann::ordered_json OutputErrorJson(const trainer::ObserverTrainingResult& r) {
  nlohmann::ordered_json j;
  j["ran"] = r.refined;
  if (!r.refined) return j;
  const trainer::OutputErrorSummary& s = r.refinement;
  auto finite_or_null = [](double v) {
    return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json();
  };
  j["iterations"] = static_cast<int>(s.iterations.size()) - 1;
  j["best_iteration"] = s.best_iteration;
  j["termination"] = s.termination;
  j["residuals"] = s.num_residuals;
  j["initial_train_rmse_cm"] = finite_or_null(s.initial_train_rmse);
  j["best_train_rmse_cm"] = finite_or_null(s.best_train_rmse);
  j["initial_check_free_run_rmse_cm"] = finite_or_null(s.initial_check_rmse);
  j["best_check_free_run_rmse_cm"] = finite_or_null(s.best_check_rmse);
  j["time_s"] = s.total_time_s;
  return j;
}

}  // namespace

void RegisterTrain(CLI::App& app) {
  auto args = std::make_shared<ObserverJobArgs>();
  CLI::App* cmd =
      app.add_subcommand("train", "train the dedicated observers of a spec from rig logs");
  args->Add(cmd, "observer spec (JSON)", "checking log(s): model selection and free-run report",
            /*check_required=*/false, "output folder");
  cmd->callback([args] {
    const ObserverJob job = LoadObserverJob(*args);
    const ObserverSpecSet& specs = job.specs;
    const std::vector<SourcedLog>& train_logs = job.train_logs;
    const std::vector<SourcedLog>& check_logs = job.check_logs;

    SummaryTable table({{"observer", SummaryTable::Align::kLeft},
                        {"output", SummaryTable::Align::kLeft},
                        {"inputs"},
                        {"rules"},
                        {"params"},
                        {"iter"},
                        {"train RMSE [cm]"},
                        {"check RMSE [cm]"},
                        {"free-run RMSE [cm]"},
                        {"time [s]"}});
    nlohmann::ordered_json report = nlohmann::ordered_json::array();
    for (size_t i = 0; i < specs.observers.size(); ++i) {
      const ObserverSpec& spec = specs.observers[i];
      if (!job.Selected(spec.name)) continue;
      trainer::ObserverTrainingOptions t = trainer::ParseObserverTraining(
          spec.training, args->config + " (observer " + spec.name + ", training)",
          train_logs.front().log.SampleTime());
      t.num_threads = args->threads;
      ProgressOptions progress_options;
      if (args->quiet) progress_options.mode = ProgressMode::kQuiet;
      std::unique_ptr<ProgressReporter> hybrid_progress = std::make_unique<ProgressReporter>(
          spec.name, static_cast<size_t>(t.hybrid.max_iterations), progress_options);
      std::unique_ptr<ProgressReporter> oe_progress;
      trainer::ObserverTrainingCallbacks callbacks;
      callbacks.hybrid = [&](const trainer::IterationInfo& it) {
        hybrid_progress->Update(static_cast<size_t>(it.iteration),
                                TrainingDetail(it.train_rmse, it.check_rmse));
      };
      callbacks.refinement = [&](const trainer::OutputErrorIteration& it) {
        if (!oe_progress) {
          hybrid_progress->Finish("hybrid done");
          oe_progress = std::make_unique<ProgressReporter>(
              spec.name + " free-run", static_cast<size_t>(t.refinement.max_iterations),
              progress_options);
        }
        oe_progress->Update(static_cast<size_t>(it.iteration),
                            TrainingDetail(it.train_rmse, it.check_rmse));
      };
      trainer::ObserverTrainingResult trained =
          trainer::TrainObserver(spec, t, train_logs, check_logs, callbacks);
      if (oe_progress) {
        oe_progress->Finish(trained.refinement.termination);
      } else {
        hybrid_progress->Finish(TerminationReasonString(trained.hybrid.termination));
      }
      const trainer::TrainSummary& summary = trained.hybrid;
      AnfisModel& model = trained.model;

      // Free run on the checking logs (the observer's own estimate fed back).
      double free_sq = 0, free_n = 0;
      bool diverged = false;
      nlohmann::ordered_json free_runs = nlohmann::ordered_json::array();
      for (const SourcedLog& l : check_logs) {
        const ObserverEvalResult r = EvaluateObserver(model, l.log, l.source);
        nlohmann::ordered_json run = {
            {"log", l.source}, {"one_step_rmse_cm", r.one_step_rmse}, {"diverged", r.diverged}};
        if (r.diverged) {
          diverged = true;
          run["divergence_time_s"] = r.divergence_time_s;
          run["divergence_reason"] = r.divergence_reason;
          run["free_run_rmse_before_divergence_cm"] = r.free_run_rmse_before_divergence;
        } else {
          run["free_run_rmse_cm"] = r.free_run_rmse;
          free_sq += r.free_run_rmse * r.free_run_rmse * static_cast<double>(r.num_evaluated);
          free_n += static_cast<double>(r.num_evaluated);
        }
        free_runs.push_back(run);
      }
      const double free_rmse = free_n > 0 ? std::sqrt(free_sq / free_n) : NAN;

      nlohmann::json& prov = model.mutable_provenance();
      prov["tool"] = std::string("anfis ") + Version();
      prov["command"] = "train";
      prov["spec"] = args->config;
      prov["train_logs"] = args->logs;
      prov["check_logs"] = args->check_logs;
      prov["training"] = trainer::ObserverTrainingJson(t, model.sample_time_s());
      prov["iterations"] = static_cast<int>(summary.iterations.size()) - 1;
      prov["best_iteration"] = summary.best_iteration;
      prov["train_rmse_cm"] = summary.best_train_rmse;
      if (summary.has_check) prov["check_rmse_cm"] = summary.best_check_rmse;
      if (trained.refined) {
        prov["output_error_iterations"] =
            static_cast<int>(trained.refinement.iterations.size()) - 1;
        prov["output_error_best_iteration"] = trained.refinement.best_iteration;
      }
      if (!diverged && std::isfinite(free_rmse)) prov["free_run_rmse_cm"] = free_rmse;
      prov["free_run_diverged"] = diverged;
      const std::string path = (std::filesystem::path(args->out) / (spec.name + ".json")).string();
      SaveModel(model, path);

      const size_t params = summary.num_premise_parameters + summary.num_consequent_parameters;
      table.AddRow({spec.name, spec.output, std::to_string(model.num_inputs()),
                    std::to_string(model.num_rules()), std::to_string(params),
                    std::to_string(summary.iterations.size() - 1),
                    FormatFixedPrintf(summary.best_train_rmse, 4),
                    summary.has_check ? FormatFixedPrintf(summary.best_check_rmse, 4) : "-",
                    diverged ? std::string("diverged")
                             : (std::isfinite(free_rmse) ? FormatFixedPrintf(free_rmse, 4)
                                                         : std::string("-")),
                    FormatFixedPrintf(summary.total_time_s, 1)});
      report.push_back(
          {{"observer", spec.name},
           {"output", spec.output},
           {"model", path},
           {"inputs", model.num_inputs()},
           {"rules", model.num_rules()},
           {"premise_parameters", summary.num_premise_parameters},
           {"consequent_parameters", summary.num_consequent_parameters},
           {"iterations", summary.iterations.size() - 1},
           {"best_iteration", summary.best_iteration},
           {"termination", TerminationReasonString(summary.termination)},
           {"train_rmse_cm", summary.best_train_rmse},
           {"check_rmse_cm", summary.has_check ? summary.best_check_rmse : -1.0},
           {"output_error", OutputErrorJson(trained)},
           {"free_run", free_runs},
           {"train_curve", summary.TrainCurve()},
           {"check_curve", summary.has_check ? summary.CheckCurve() : std::vector<double>{}}});
    }
    const std::string md =
        "# Observer training report\n\n`anfis train --config " + args->config +
        "`\n\nOne-step (series-parallel) RMSE on the training and checking logs; free-run "
        "RMSE on the checking logs.\n\n" +
        table.FormatMarkdown();
    WriteFileAtomically((std::filesystem::path(args->out) / "training-report.md").string(), md);
    WriteFileAtomically((std::filesystem::path(args->out) / "training-report.json").string(),
                        DumpJson(report));
    std::printf("%s", table.Format().c_str());
  });
}

}  // namespace anfis::cli
