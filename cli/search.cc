// anfis search: the structure search of the dedicated observers (issue 3, section 2; the paper's
// Table III). For every observer of a spec, NLopt's DIRECT-L (trainer/structure_search.h) varies
// the subtractive-clustering radius (hence the number of rules, = MFs per input of the scatter
// partition) and the lag depth d of the observer's sensor (regressors s[k], s[k-1], ..., s[k-d]
// for every signal the spec lists at lag 0), trains each candidate with TrainObserver on the
// training logs and scores it by its free-run RMSE on the checking logs (against the measured
// level, as on a rig) plus the stated parsimony penalty per parameter. A candidate that diverges
// on any checking or training log fails. Writes the chosen structures as a spec for `anfis train`,
// and a report (Markdown and JSON) listing every candidate tried.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "anfis/core/model/observer_data.h"
#include "anfis/core/model/observer_eval.h"
#include "anfis/core/util/atomic_file.h"
#include "anfis/core/util/error.h"
#include "anfis/core/util/json_cursor.h"
#include "anfis/core/util/number_format.h"
#include "anfis/report/progress.h"
#include "anfis/trainer/observer_training.h"
#include "anfis/trainer/structure_search.h"
#include "observer_job.h"
#include "search_command.h"

namespace anfis::cli {
namespace {

struct SearchConfig {
  double radius_min = 0.3, radius_max = 0.9, radius_step = 0.05;
  int lags_min = 1, lags_max = 3;
  int evaluations = 24;        // NLopt calls per observer (repeats included)
  double parsimony_cm = 5e-4;  // cm of free-run RMSE per parameter
  // "pooled": the sample-weighted RMSE over all checking logs; "worst_log": the largest RMSE of
  // any one checking log (the acceptance bound of issue 3 holds per log).
  bool worst_log = false;
  nlohmann::json training = nlohmann::json::object();  // overrides while searching
};

SearchConfig ParseSearch(const nlohmann::json& search, const std::string& source) {
  SearchConfig c;
  const JsonCursor j = JsonCursor::Parse(search.dump(), source + " (search)");
  j.RequireObject();
  j.RejectUnknownKeys(
      {"radius", "sensor_lags", "evaluations", "parsimony_cm_per_parameter", "score", "training"});
  if (j.Has("score")) c.worst_log = j["score"].Choice({"pooled", "worst_log"}) == "worst_log";
  if (j.Has("radius")) {
    const JsonCursor r = j["radius"];
    r.RejectUnknownKeys({"min", "max", "step"});
    c.radius_min = r["min"].NumberInRange(1e-3, 1.0);
    c.radius_max = r["max"].NumberInRange(c.radius_min, 1.0);
    c.radius_step = r["step"].NumberInRange(1e-3, 1.0);
  }
  if (j.Has("sensor_lags")) {
    const JsonCursor l = j["sensor_lags"];
    l.RejectUnknownKeys({"min", "max"});
    c.lags_min = static_cast<int>(l["min"].IntegerInRange(0, 10));
    c.lags_max = static_cast<int>(l["max"].IntegerInRange(c.lags_min, 10));
  }
  if (j.Has("evaluations"))
    c.evaluations = static_cast<int>(j["evaluations"].IntegerInRange(1, 10000));
  if (j.Has("parsimony_cm_per_parameter"))
    c.parsimony_cm = j["parsimony_cm_per_parameter"].NumberInRange(0.0, 1.0);
  if (j.Has("training")) {
    j["training"].RequireObject();
    c.training = j["training"].raw();
  }
  return c;
}

// The spec's observer with the sensor lag depth `lags`: every signal listed at lag 0 (the sensor)
// gets lags 0 ... lags; every other regressor is kept, in order.
ObserverSpec WithSensorLags(const ObserverSpec& base, int lags) {
  std::vector<std::string> sensors;
  for (const ObserverRegressor& r : base.regressors) {
    if (r.signal != kSelfSignal && r.lag == 0) sensors.push_back(r.signal);
  }
  auto is_sensor = [&sensors](const std::string& s) {
    for (const std::string& x : sensors)
      if (x == s) return true;
    return false;
  };
  ObserverSpec spec = base;
  spec.regressors.clear();
  bool placed = false;
  for (const ObserverRegressor& r : base.regressors) {
    if (!is_sensor(r.signal)) {
      spec.regressors.push_back(r);
      continue;
    }
    if (placed) continue;
    placed = true;
    for (const std::string& s : sensors) {
      // The searched lags keep the sensor's place in the premises (off if any of its was off).
      bool premise = true;
      for (const ObserverRegressor& b : base.regressors)
        premise = premise && (b.signal != s || b.premise);
      for (int lag = 0; lag <= lags; ++lag) spec.regressors.push_back({s, lag, premise});
    }
  }
  return spec;
}

// Free-run RMSE over every checking log (sample-weighted, or the worst log's), cm, against the
// measured level; a
// divergence on any checking or training log fails the candidate (a whole-log free run over the
// training logs is not what training fits: hybrid learning is one-step, the output-error step
// sees windows, so a slow drift shows only there).
trainer::StructureEvaluation Score(const AnfisModel& model,
                                   const std::vector<SourcedLog>& train_logs,
                                   const std::vector<SourcedLog>& check_logs, bool worst_log) {
  trainer::StructureEvaluation e;
  for (const SourcedLog& l : train_logs) {
    const ObserverEvalResult r = EvaluateObserver(model, l.log, l.source);
    if (r.diverged) {
      e.ok = false;
      e.note = "diverged on training log " + std::filesystem::path(l.source).filename().string() +
               " at " + FormatFixedPrintf(r.divergence_time_s, 0) + " s";
      return e;
    }
  }
  double sq = 0.0, n = 0.0, worst = 0.0;
  for (const SourcedLog& l : check_logs) {
    const ObserverEvalResult r = EvaluateObserver(model, l.log, l.source);
    if (r.diverged) {
      e.ok = false;
      e.note = "diverged on " + std::filesystem::path(l.source).filename().string() + " at " +
               FormatFixedPrintf(r.divergence_time_s, 0) + " s";
      return e;
    }
    sq += r.free_run_rmse * r.free_run_rmse * static_cast<double>(r.num_evaluated);
    worst = std::max(worst, r.free_run_rmse);
    n += static_cast<double>(r.num_evaluated);
  }
  e.error = worst_log ? worst : (n > 0 ? std::sqrt(sq / n) : 0.0);
  return e;
}

nlohmann::ordered_json RegressorsJson(const ObserverSpec& spec) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (const ObserverRegressor& r : spec.regressors) {
    nlohmann::ordered_json j = {{"signal", r.signal}, {"lag", r.lag}};
    if (!r.premise) j["premise"] = false;
    a.push_back(std::move(j));
  }
  return a;
}

std::string SensorOf(const ObserverSpec& spec) {
  for (const ObserverRegressor& r : spec.regressors)
    if (r.signal != kSelfSignal && r.lag == 0) return r.signal;
  return "-";
}

}  // namespace

void RegisterSearch(CLI::App& app) {
  auto args = std::make_shared<ObserverJobArgs>();
  CLI::App* cmd = app.add_subcommand(
      "search", "structure search (radius, sensor lags) of the observers with NLopt");
  args->Add(cmd, "observer spec (JSON) with a \"search\" object",
            "checking log(s): the free-run score", /*check_required=*/true,
            "output folder: spec.json (the chosen structures) and structure-search.md/json");
  cmd->callback([args] {
    const ObserverJob job = LoadObserverJob(*args);
    const ObserverSpecSet& specs = job.specs;
    const SearchConfig config = ParseSearch(specs.search, args->config);
    const std::vector<SourcedLog>& train_logs = job.train_logs;
    const std::vector<SourcedLog>& check_logs = job.check_logs;
    const double dt = train_logs.front().log.SampleTime();

    const std::vector<trainer::SearchVariable> space = {
        {"radius", config.radius_min, config.radius_max, false, config.radius_step},
        {"sensor_lags", static_cast<double>(config.lags_min), static_cast<double>(config.lags_max),
         true, 0.0}};
    nlohmann::ordered_json spec_out = nlohmann::ordered_json::parse(ReadFile(args->config));
    SummaryTable table({{"observer", SummaryTable::Align::kLeft},
                        {"estimates", SummaryTable::Align::kLeft},
                        {"from sensor", SummaryTable::Align::kLeft},
                        {"MFs per input"},
                        {"rules"},
                        {"sensor lags"},
                        {"parameters"},
                        {"free-run RMSE [cm]"},
                        {"candidates"}});
    std::string details;
    nlohmann::ordered_json report = nlohmann::ordered_json::array();
    for (size_t i = 0; i < specs.observers.size(); ++i) {
      const ObserverSpec& base = specs.observers[i];
      if (!job.Selected(base.name)) continue;
      const std::string where = args->config + " (observer " + base.name + ", training)";
      nlohmann::json search_training = base.training;
      search_training.merge_patch(config.training);
      const trainer::ObserverTrainingOptions probe =
          trainer::ParseObserverTraining(search_training, where + " + search.training", dt);
      if (probe.init != "subclust") {
        throw Error(where,
                    "the structure search varies the clustering radius: init must be "
                    "\"subclust\"");
      }
      ProgressOptions progress_options;
      if (args->quiet) progress_options.mode = ProgressMode::kQuiet;
      progress_options.unit = "candidate";
      progress_options.line_every = 1;  // a candidate takes tens of seconds: a line for each
      ProgressReporter progress(base.name + " search", static_cast<size_t>(config.evaluations),
                                progress_options);
      size_t calls = 0;
      auto evaluate = [&](const trainer::StructurePoint& p) {
        nlohmann::json training = search_training;
        training["radius"] = p[0];
        trainer::ObserverTrainingOptions options =
            trainer::ParseObserverTraining(training, where + " + search", dt);
        options.num_threads = args->threads;
        const ObserverSpec spec = WithSensorLags(base, static_cast<int>(p[1]));
        const trainer::ObserverTrainingResult r =
            trainer::TrainObserver(spec, options, train_logs, check_logs);
        trainer::StructureEvaluation e = Score(r.model, train_logs, check_logs, config.worst_log);
        e.rules = r.model.num_rules();
        e.parameters = r.hybrid.num_premise_parameters + r.hybrid.num_consequent_parameters;
        return e;
      };
      trainer::StructureSearchOptions options;
      options.max_evaluations = config.evaluations;
      options.parsimony_per_parameter = config.parsimony_cm;
      options.progress = [&](const trainer::SearchCandidate& c) {
        ++calls;
        progress.Update(
            calls, "radius " + FormatFixedPrintf(c.point[0], 2) + " lags " +
                       FormatFixedPrintf(c.point[1], 0) + " rules " +
                       std::to_string(c.evaluation.rules) + " RMSE " +
                       (c.evaluation.ok ? FormatFixedPrintf(c.evaluation.error, 4) : "failed"));
      };
      const trainer::StructureSearchSummary summary =
          trainer::SearchStructure(space, evaluate, options);
      const trainer::SearchCandidate* best = summary.Best();
      progress.Finish(best == nullptr ? "no candidate succeeded" : summary.termination);
      if (best == nullptr) {
        throw Error(base.name, "every structure tried diverged on a checking log");
      }

      // The chosen structure, as `anfis train` reads it.
      const ObserverSpec chosen = WithSensorLags(base, static_cast<int>(best->point[1]));
      nlohmann::ordered_json& o = spec_out["observers"][i];
      o["regressors"] = RegressorsJson(chosen);
      if (!o.contains("training")) o["training"] = nlohmann::ordered_json::object();
      o["training"]["radius"] = std::stod(FormatFixedPrintf(best->point[0], 4));

      table.AddRow({base.name, base.output, SensorOf(base), std::to_string(best->evaluation.rules),
                    std::to_string(best->evaluation.rules), FormatFixedPrintf(best->point[1], 0),
                    std::to_string(best->evaluation.parameters),
                    FormatFixedPrintf(best->evaluation.error, 4),
                    std::to_string(summary.candidates.size())});
      SummaryTable cands({{"#"},
                          {"radius"},
                          {"sensor lags"},
                          {"rules"},
                          {"parameters"},
                          {"free-run RMSE [cm]"},
                          {"objective [cm]"},
                          {"time [s]"},
                          {"note", SummaryTable::Align::kLeft}});
      nlohmann::ordered_json cand_json = nlohmann::ordered_json::array();
      for (const trainer::SearchCandidate& c : summary.candidates) {
        cands.AddRow({std::to_string(c.index) + (c.index == best->index ? " *" : ""),
                      FormatFixedPrintf(c.point[0], 2), FormatFixedPrintf(c.point[1], 0),
                      std::to_string(c.evaluation.rules), std::to_string(c.evaluation.parameters),
                      c.evaluation.ok ? FormatFixedPrintf(c.evaluation.error, 4) : "-",
                      c.evaluation.ok ? FormatFixedPrintf(c.objective, 4) : "-",
                      FormatFixedPrintf(c.time_s, 1), c.evaluation.note});
        nlohmann::ordered_json cj = {{"radius", std::stod(FormatFixedPrintf(c.point[0], 4))},
                                     {"sensor_lags", static_cast<int>(c.point[1])},
                                     {"ok", c.evaluation.ok},
                                     {"rules", c.evaluation.rules},
                                     {"parameters", c.evaluation.parameters}};
        if (c.evaluation.ok) {
          cj["free_run_rmse_cm"] = c.evaluation.error;
          cj["objective_cm"] = c.objective;
        } else {
          cj["note"] = c.evaluation.note;
        }
        cj["time_s"] = c.time_s;
        cand_json.push_back(cj);
      }
      details += "\n## " + base.name + " (" + base.output + " from " + SensorOf(base) + ")\n\n" +
                 std::to_string(summary.nlopt_evaluations) + " NLopt evaluations, " +
                 std::to_string(summary.candidates.size()) + " distinct structures trained (" +
                 std::to_string(summary.repeats) + " repeats reused), " +
                 FormatFixedPrintf(summary.total_time_s, 0) + " s; " + summary.termination +
                 ". * = chosen.\n\n" + cands.FormatMarkdown();
      report.push_back({{"observer", base.name},
                        {"output", base.output},
                        {"sensor", SensorOf(base)},
                        {"chosen", cand_json[static_cast<size_t>(best->index)]},
                        {"nlopt_evaluations", summary.nlopt_evaluations},
                        {"repeats", summary.repeats},
                        {"termination", summary.termination},
                        {"time_s", summary.total_time_s},
                        {"candidates", cand_json}});
    }

    const std::string intro =
        "# Structure search of the observers (the paper's Table III)\n\n`anfis search --config " +
        args->config + "`: NLopt DIRECT-L over the clustering radius in [" +
        FormatFixedPrintf(config.radius_min, 2) + ", " + FormatFixedPrintf(config.radius_max, 2) +
        "] (step " + FormatFixedPrintf(config.radius_step, 2) + ") and the sensor lag depth in [" +
        std::to_string(config.lags_min) + ", " + std::to_string(config.lags_max) + "], " +
        std::to_string(config.evaluations) +
        " evaluations per observer. Score: free-run RMSE against the measured level " +
        std::string(config.worst_log ? "of the worst checking log" : "over the checking logs") +
        " + " + FormatFixedPrintf(config.parsimony_cm * 1e4, 1) +
        "e-4 cm per parameter; a divergence in the whole-log free run on any checking or "
        "training log fails the candidate. MFs per "
        "input = rules (scatter partition).\n\n";
    const std::filesystem::path out(args->out);
    WriteFileAtomically((out / "spec.json").string(), DumpJson(spec_out));
    WriteFileAtomically((out / "structure-search.md").string(),
                        intro + table.FormatMarkdown() + details);
    WriteFileAtomically((out / "structure-search.json").string(), DumpJson(report));
    std::printf("%s", table.Format().c_str());
  });
}

}  // namespace anfis::cli
