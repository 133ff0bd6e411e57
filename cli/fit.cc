// anfis fit: generic static ANFIS fitting on a table, as MATLAB users do with
// anfis(trainingData): grid (--mfs) or subtractive-clustering (--radius) initialisation, hybrid
// learning (least squares + Ceres, or Jang's original step), model selection on --check.
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "anfis/core/log/table.h"
#include "anfis/core/model/anfis_model.h"
#include "anfis/core/model/model_json.h"
#include "anfis/core/util/error.h"
#include "anfis/core/util/number_format.h"
#include "anfis/core/util/version.h"
#include "anfis/report/progress.h"
#include "anfis/trainer/dataset.h"
#include "anfis/trainer/hybrid_trainer.h"
#include "anfis/trainer/initialization.h"
#include "fit_command.h"

namespace anfis::cli {

namespace {

// The named columns of a table as a data set; inputs default to every column but the output,
// the output to the last column.
trainer::Dataset TableDataset(const Table& table, const std::string& path,
                              std::vector<std::string> inputs, std::string output) {
  if (output.empty()) output = table.columns.back();
  if (inputs.empty()) {
    for (const std::string& c : table.columns) {
      if (c != output) inputs.push_back(c);
    }
  }
  trainer::Dataset data =
      trainer::Dataset::FromRegressionData(MakeStaticData(table, inputs, output, path));
  data.Validate(path);
  return data;
}

double Rmse(const AnfisModel& model, const trainer::Dataset& data) {
  double sum = 0;
  std::vector<double> x(data.num_inputs());
  for (size_t r = 0; r < data.num_samples(); ++r) {
    for (size_t j = 0; j < x.size(); ++j)
      x[j] = data.x(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(j));
    const double e = model.Evaluate(x) - data.y(static_cast<Eigen::Index>(r));
    sum += e * e;
  }
  return std::sqrt(sum / static_cast<double>(data.num_samples()));
}

}  // namespace

void RegisterFit(CLI::App& app) {
  struct Args {
    std::string train, check, out, mf = "gauss", optimizer = "ceres";
    std::vector<std::string> inputs;
    std::string output;
    size_t mfs = 0;
    double radius = 0;
    trainer::TrainOptions options;
    bool quiet = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("fit", "fit a static ANFIS to a table (CSV or whitespace)");
  cmd->add_option("--train", args->train, "training table")->required();
  cmd->add_option("--check", args->check,
                  "checking table: the model with the lowest checking RMSE is kept");
  cmd->add_option("--inputs", args->inputs, "input columns (default: all but the output)")
      ->delimiter(',');
  cmd->add_option("--output", args->output, "output column (default: the last)");
  auto* mfs = cmd->add_option("--mfs", args->mfs, "grid partition: MFs per input")
                  ->check(CLI::Range(1, 64));
  auto* radius = cmd->add_option("--radius", args->radius,
                                 "subtractive clustering: influence radius in (0, 1]")
                     ->check(CLI::Range(1e-6, 1.0));
  mfs->excludes(radius);
  cmd->add_option("--mf", args->mf, "membership functions")
      ->check(CLI::IsMember({"gauss", "gbell"}))
      ->capture_default_str();
  cmd->add_option("--optimizer", args->optimizer, "premise step: ceres (LM) or jang (MATLAB anfis)")
      ->check(CLI::IsMember({"ceres", "jang"}))
      ->capture_default_str();
  cmd->add_option("--iterations", args->options.max_iterations, "hybrid iterations")
      ->capture_default_str();
  cmd->add_option("--patience", args->options.patience,
                  "stop after this many iterations without improvement")
      ->capture_default_str();
  cmd->add_option("--threads", args->options.num_threads,
                  "worker threads (the result does not depend on it)")
      ->capture_default_str();
  cmd->add_option("-o,--out", args->out, "model JSON to write")->required();
  cmd->add_flag("-q,--quiet", args->quiet, "no progress output");
  cmd->callback([args] {
    if (args->mfs == 0 && args->radius == 0) throw Error("--mfs", "give --mfs N or --radius R");
    const Table train_table = ReadTable(args->train);
    const trainer::Dataset train =
        TableDataset(train_table, args->train, args->inputs, args->output);
    trainer::Dataset check;
    if (!args->check.empty()) {
      check =
          TableDataset(ReadTable(args->check), args->check, train.input_names, train.output_name);
    }
    const runtime::MembershipKind kind = args->mf == "gbell"
                                             ? runtime::MembershipKind::kGeneralizedBell
                                             : runtime::MembershipKind::kGaussian;
    AnfisModel model;
    if (args->mfs > 0) {
      trainer::GridOptions grid;
      grid.mfs_per_input = {args->mfs};
      grid.mf_kind = kind;
      model = trainer::InitGrid(train, grid);
    } else {
      if (kind != runtime::MembershipKind::kGaussian) {
        throw Error("--mf", "subtractive clustering gives Gaussian MFs; use --mfs for gbell");
      }
      trainer::ScatterOptions scatter;
      scatter.subclust.radii = {args->radius};
      model = trainer::InitScatter(train, scatter);
    }
    trainer::TrainOptions options = args->options;
    options.optimizer = args->optimizer == "jang" ? trainer::PremiseOptimizer::kJang
                                                  : trainer::PremiseOptimizer::kCeres;
    ProgressOptions progress_options;
    if (args->quiet) progress_options.mode = ProgressMode::kQuiet;
    ProgressReporter progress("fit", static_cast<size_t>(options.max_iterations), progress_options);
    options.progress = [&progress](const trainer::IterationInfo& it) {
      progress.Update(static_cast<size_t>(it.iteration),
                      TrainingDetail(it.train_rmse, it.check_rmse));
    };
    const trainer::TrainSummary summary =
        trainer::TrainHybrid(train, args->check.empty() ? nullptr : &check, options, &model);
    progress.Finish(TerminationReasonString(summary.termination));

    model.set_name(args->out);
    model.set_output(train.output_name);
    nlohmann::json& prov = model.mutable_provenance();
    prov["tool"] = std::string("anfis ") + Version();
    prov["command"] = "fit";
    prov["train"] = args->train;
    if (!args->check.empty()) prov["check"] = args->check;
    prov["init"] = args->mfs > 0 ? "grid " + std::to_string(args->mfs) + " " + args->mf
                                 : "subclust radius " + FormatFixedPrintf(args->radius, 6);
    prov["optimizer"] = args->optimizer;
    prov["best_iteration"] = summary.best_iteration;
    prov["train_rmse"] = summary.best_train_rmse;
    if (!args->check.empty()) prov["check_rmse"] = summary.best_check_rmse;
    SaveModel(model, args->out);

    std::printf("%s\n", summary.BriefReport().c_str());
    std::printf("train RMSE %s", FormatSignificant(Rmse(model, train), 6).c_str());
    if (!args->check.empty()) {
      std::printf("   check RMSE %s", FormatSignificant(Rmse(model, check), 6).c_str());
    }
    std::printf("\nmodel: %s\n", args->out.c_str());
  });
}

}  // namespace anfis::cli
