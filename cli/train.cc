// anfis train: trains the dedicated observers of an observer spec (models/observers.json) from
// open-loop rig logs: series-parallel data (the true previous level as the recurrent input),
// initialisation (subtractive clustering or grid), hybrid learning with model selection on the
// checking logs, then a free-run evaluation of every observer on the checking logs. Writes one
// model JSON per observer and a training report (Markdown and JSON) into --out.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "anfis/core/anfis_model.h"
#include "anfis/core/atomic_file.h"
#include "anfis/core/error.h"
#include "anfis/core/json_cursor.h"
#include "anfis/core/model_json.h"
#include "anfis/core/observer_data.h"
#include "anfis/core/observer_eval.h"
#include "anfis/core/progress.h"
#include "anfis/core/version.h"
#include "anfis/trainer/dataset.h"
#include "anfis/trainer/hybrid_trainer.h"
#include "anfis/trainer/initialization.h"
#include "train_command.h"

namespace anfis::cli {

namespace {

// The "training" object of the spec (global, then per observer, the latter winning).
struct ObserverTraining {
  std::string init = "subclust";  // "subclust" (scatter partition) or "grid"
  double radius = 0.5;            // subclust influence radius in (0, 1]
  size_t mfs = 2;                 // grid: MFs per input
  trainer::TrainOptions options;
};

void ApplyTraining(const JsonCursor& j, ObserverTraining* t) {
  j.RejectUnknownKeys({"init", "radius", "mfs", "iterations", "patience", "premise_max_samples"});
  if (j.Has("init")) t->init = j["init"].Choice({"subclust", "grid"});
  if (j.Has("radius")) t->radius = j["radius"].NumberInRange(1e-3, 1.0);
  if (j.Has("mfs")) t->mfs = static_cast<size_t>(j["mfs"].IntegerInRange(1, 16));
  if (j.Has("iterations"))
    t->options.max_iterations = static_cast<int>(j["iterations"].IntegerInRange(0, 100000));
  if (j.Has("patience"))
    t->options.patience = static_cast<int>(j["patience"].IntegerInRange(1, 100000));
  if (j.Has("premise_max_samples")) {
    t->options.premise_max_samples =
        static_cast<size_t>(j["premise_max_samples"].IntegerInRange(0, 1LL << 40));
  }
}

ObserverTraining TrainingFor(const ObserverSpecSet& specs, const nlohmann::json& global,
                             size_t index) {
  ObserverTraining t;
  t.options.max_iterations = 50;
  t.options.patience = 10;
  ApplyTraining(JsonCursor::Parse(global.dump(), specs.source + " (training)"), &t);
  ApplyTraining(
      JsonCursor::Parse(specs.observers[index].training.dump(),
                        specs.source + " (observer " + specs.observers[index].name + ", training)"),
      &t);
  return t;
}

std::vector<SourcedLog> ReadAll(const std::vector<std::string>& paths) { return ReadLogs(paths); }

std::string Fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

}  // namespace

void RegisterTrain(CLI::App& app) {
  struct Args {
    std::string config = "models/observers.json";
    std::vector<std::string> logs, check_logs, only;
    std::string out = "models/observers";
    int threads = 2;
    bool quiet = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd =
      app.add_subcommand("train", "train the dedicated observers of a spec from rig logs");
  cmd->add_option("--config", args->config, "observer spec (JSON)")->capture_default_str();
  cmd->add_option("--log", args->logs, "training log(s) (CSV)")->required();
  cmd->add_option("--check", args->check_logs,
                  "checking log(s): model selection and free-run report");
  cmd->add_option("--only", args->only, "train only these observers")->delimiter(',');
  cmd->add_option("--out", args->out, "output folder")->capture_default_str();
  cmd->add_option("--threads", args->threads, "worker threads (the result does not depend on it)")
      ->check(CLI::Range(1, 64));
  cmd->add_flag("-q,--quiet", args->quiet, "no progress output");
  cmd->callback([args] {
    const ObserverSpecSet specs = LoadObserverSpec(args->config);
    const nlohmann::json global =
        JsonCursor::ParseFile(args->config).raw().value("training", nlohmann::json::object());
    for (const std::string& name : args->only) {
      if (specs.IndexOf(name) < 0)
        throw Error("--only", "no observer \"" + name + "\" in " + args->config);
    }
    const std::vector<SourcedLog> train_logs = ReadAll(args->logs);
    const std::vector<SourcedLog> check_logs = ReadAll(args->check_logs);
    for (const SourcedLog& l : train_logs) CheckSpecAgainstLog(specs, l.log, l.source);
    for (const SourcedLog& l : check_logs) CheckSpecAgainstLog(specs, l.log, l.source);
    if (!std::filesystem::is_directory(args->out)) {
      throw Error("--out", "\"" + args->out + "\" is not a folder");
    }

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
      if (!args->only.empty() &&
          std::find(args->only.begin(), args->only.end(), spec.name) == args->only.end()) {
        continue;
      }
      ObserverTraining t = TrainingFor(specs, global, i);
      t.options.num_threads = args->threads;
      const SeriesParallelData train_sp = MakeSeriesParallelData(spec, train_logs);
      const trainer::Dataset train = trainer::Dataset::FromRegressionData(train_sp.data);
      trainer::Dataset check;
      if (!check_logs.empty()) {
        check = trainer::Dataset::FromRegressionData(MakeSeriesParallelData(spec, check_logs).data);
      }
      AnfisModel model;
      if (t.init == "grid") {
        trainer::GridOptions grid;
        grid.mfs_per_input = {t.mfs};
        model = trainer::InitGrid(train, grid);
      } else {
        trainer::ScatterOptions scatter;
        scatter.subclust.radii = {t.radius};
        scatter.subclust.num_threads = args->threads;
        model = trainer::InitScatter(train, scatter);
      }
      ProgressOptions progress_options;
      if (args->quiet) progress_options.mode = ProgressMode::kQuiet;
      ProgressReporter progress(spec.name, static_cast<size_t>(t.options.max_iterations),
                                progress_options);
      t.options.progress = [&progress](const trainer::IterationInfo& it) {
        progress.Update(static_cast<size_t>(it.iteration),
                        TrainingDetail(it.train_rmse, it.check_rmse));
      };
      const trainer::TrainSummary summary =
          trainer::TrainHybrid(train, check_logs.empty() ? nullptr : &check, t.options, &model);
      progress.Finish(TerminationReasonString(summary.termination));

      // The engine trained a static map on named regressors; make it the observer it is.
      model.set_name(spec.name);
      model.set_kind(ModelKind::kObserver);
      model.set_output(spec.output);
      model.set_sample_time_s(train_sp.sample_time_s);
      const std::vector<ModelInput> inputs = spec.ModelInputs();
      for (size_t k = 0; k < inputs.size(); ++k) model.mutable_input(k) = inputs[k];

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
      prov["init"] = t.init == "grid" ? "grid " + std::to_string(t.mfs)
                                      : "subclust radius " + Fixed(t.radius, 3);
      prov["iterations"] = static_cast<int>(summary.iterations.size()) - 1;
      prov["best_iteration"] = summary.best_iteration;
      prov["train_rmse_cm"] = summary.best_train_rmse;
      if (summary.has_check) prov["check_rmse_cm"] = summary.best_check_rmse;
      if (!diverged && std::isfinite(free_rmse)) prov["free_run_rmse_cm"] = free_rmse;
      prov["free_run_diverged"] = diverged;
      const std::string path = (std::filesystem::path(args->out) / (spec.name + ".json")).string();
      SaveModel(model, path);

      const size_t params = summary.num_premise_parameters + summary.num_consequent_parameters;
      table.AddRow({spec.name, spec.output, std::to_string(model.num_inputs()),
                    std::to_string(model.num_rules()), std::to_string(params),
                    std::to_string(summary.iterations.size() - 1),
                    Fixed(summary.best_train_rmse, 4),
                    summary.has_check ? Fixed(summary.best_check_rmse, 4) : "-",
                    diverged ? std::string("diverged")
                             : (std::isfinite(free_rmse) ? Fixed(free_rmse, 4) : std::string("-")),
                    Fixed(summary.total_time_s, 1)});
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
