// anfis accept: every observer model on every log, in free run (the form the firmware runs),
// as a table of free-run RMSE (model x log) with the acceptance rule: no divergence and
// free-run RMSE <= --max-rmse on every log. Exits 1 when a model fails, so CI can gate on it.
// Writes the table as Markdown and JSON when --report is given.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "accept_command.h"
#include "anfis/core/model/model_json.h"
#include "anfis/core/model/observer_data.h"
#include "anfis/core/model/observer_eval.h"
#include "anfis/core/util/atomic_file.h"
#include "anfis/core/util/error.h"
#include "anfis/core/util/json_cursor.h"
#include "anfis/core/util/number_format.h"
#include "anfis/report/progress.h"
#include "observer_job.h"

namespace anfis::cli {
namespace {

// Model files: the arguments that are files, and the observer models (*.json of kind observer)
// in the arguments that are folders, in name order.
std::vector<std::string> ModelFiles(const std::vector<std::string>& args) {
  std::vector<std::string> files;
  for (const std::string& a : args) {
    if (!std::filesystem::is_directory(a)) {
      files.push_back(a);
      continue;
    }
    std::vector<std::string> found;
    for (const auto& e : std::filesystem::directory_iterator(a)) {
      if (e.path().extension() != ".json") continue;
      const nlohmann::json j = nlohmann::json::parse(ReadFile(e.path().string()), nullptr, false);
      if (j.is_object() && j.value("kind", "") == "observer") found.push_back(e.path().string());
    }
    std::sort(found.begin(), found.end());
    if (found.empty()) throw Error("--models", "no observer models in folder \"" + a + "\"");
    files.insert(files.end(), found.begin(), found.end());
  }
  return files;
}

}  // namespace

void RegisterAccept(CLI::App& app) {
  struct Args {
    std::vector<std::string> models, logs;
    std::string reference = "measured";
    double max_rmse_cm = 0.6;
    std::string report;
    bool quiet = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "accept", "acceptance of observer models: free-run RMSE on logs, pass/fail for CI");
  cmd->add_option("--models", args->models, "observer model files or folders")->required();
  cmd->add_option("--log", args->logs, "rig log(s) (CSV)")->required();
  cmd->add_option("--reference", args->reference,
                  "error against the measured level or the simulator's true level")
      ->check(CLI::IsMember({"measured", "true"}))
      ->capture_default_str();
  cmd->add_option("--max-rmse", args->max_rmse_cm, "largest acceptable free-run RMSE, cm")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--report", args->report,
                  "write <report>.md and <report>.json (path without extension)");
  cmd->add_flag("-q,--quiet", args->quiet, "print only the failures");
  cmd->callback([args] {
    const std::vector<std::string> files = ModelFiles(args->models);
    std::vector<AnfisModel> models;
    for (const std::string& f : files) {
      models.push_back(LoadModel(f));
      if (models.back().kind() != ModelKind::kObserver) {
        throw Error(f, "is a static model; accept runs observers in free run");
      }
    }
    const std::vector<SourcedLog> logs = ReadLogs(args->logs);
    ObserverEvalOptions options;
    options.reference =
        args->reference == "true" ? LevelSource::kTrueLevel : LevelSource::kMeasured;

    std::vector<SummaryTable::Column> columns = {{"log", SummaryTable::Align::kLeft}};
    for (const AnfisModel& m : models) columns.push_back({m.name()});
    SummaryTable table(columns);
    nlohmann::ordered_json results = nlohmann::ordered_json::array();
    std::vector<double> worst(models.size(), 0.0);
    std::vector<std::string> failures;
    for (const SourcedLog& l : logs) {
      std::vector<std::string> row = {std::filesystem::path(l.source).filename().string()};
      for (size_t i = 0; i < models.size(); ++i) {
        const ObserverEvalResult r = EvaluateObserver(models[i], l.log, l.source, options);
        nlohmann::ordered_json j = {{"model", models[i].name()},
                                    {"log", l.source},
                                    {"diverged", r.diverged},
                                    {"one_step_rmse_cm", r.one_step_rmse}};
        if (r.diverged) {
          row.push_back("diverged at " + FormatFixedPrintf(r.divergence_time_s, 0) + " s");
          j["divergence_time_s"] = r.divergence_time_s;
          failures.push_back(models[i].name() + " diverges on " + l.source + " at " +
                             FormatFixedPrintf(r.divergence_time_s, 0) + " s");
          worst[i] = INFINITY;
        } else {
          row.push_back(FormatFixedPrintf(r.free_run_rmse, 3));
          j["free_run_rmse_cm"] = r.free_run_rmse;
          j["free_run_max_abs_error_cm"] = r.free_run_max_abs_error;
          worst[i] = std::max(worst[i], r.free_run_rmse);
          if (r.free_run_rmse > args->max_rmse_cm) {
            failures.push_back(models[i].name() + " on " + l.source + ": free-run RMSE " +
                               FormatFixedPrintf(r.free_run_rmse, 3) + " cm > " +
                               FormatFixedPrintf(args->max_rmse_cm, 3) + " cm");
          }
        }
        results.push_back(j);
      }
      table.AddRow(row);
    }
    std::vector<std::string> last = {"worst"};
    for (double w : worst) last.push_back(std::isfinite(w) ? FormatFixedPrintf(w, 3) : "diverged");
    table.AddRow(last);

    if (!args->report.empty()) {
      const std::string md =
          "# Free-run validation of the observers\n\nFree-run RMSE [cm] against the " +
          std::string(args->reference == "true" ? "true (noise-free) level" : "measured level") +
          "; acceptance: no divergence and RMSE <= " + FormatFixedPrintf(args->max_rmse_cm, 2) +
          " cm on every log.\n\n" + table.FormatMarkdown() + "\n" +
          (failures.empty() ? std::string("Every model passes.\n")
                            : std::to_string(failures.size()) + " failure(s).\n");
      WriteFileAtomically(args->report + ".md", md);
      WriteFileAtomically(args->report + ".json", DumpJson({{"reference", args->reference},
                                                            {"max_rmse_cm", args->max_rmse_cm},
                                                            {"passed", failures.empty()},
                                                            {"results", results}}));
    }
    if (!args->quiet) std::printf("%s", table.Format().c_str());
    if (!failures.empty()) {
      std::string what = std::to_string(failures.size()) + " failure(s)";
      for (const std::string& f : failures) what += "\n  " + f;
      throw Error("accept", what);
    }
  });
}

}  // namespace anfis::cli
