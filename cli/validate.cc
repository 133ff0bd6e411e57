// anfis validate: the FDI in closed loop with the simulated rig (validation/fdi_validation.h). Runs
// the spec's scenarios with the runtime FDI interpreting the JSON models (the same templates the
// generated code instantiates), prints the table against the paper, writes JUnit XML, CSV traces
// and Figs. 12-15-style plots, and exits 1 when a pass criterion fails. The campaign's random days
// show their progress on stderr (redrawn on a terminal, sparse lines in CI, nothing with -q).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "anfis/core/fdi/fdi_config.h"
#include "anfis/core/fdi/fdi_observers.h"
#include "anfis/core/log/log.h"
#include "anfis/core/util/atomic_file.h"
#include "anfis/core/util/error.h"
#include "anfis/core/util/number_format.h"
#include "anfis/report/plot.h"
#include "anfis/report/progress.h"
#include "anfis/validation/fdi_validation.h"
#include "anfis/validation/host_fdi.h"
#include "validate_command.h"

namespace anfis::cli {
namespace {

struct ValidateArgs {
  std::string spec;
  std::string models;  // overrides the spec's
  std::string fdi;     // overrides the spec's
  std::string junit;
  std::string report;
  std::string traces;
  std::string plots;
  bool quiet = false;
};

void PrintLine(const std::string& line) { std::fprintf(stderr, "validate: %s\n", line.c_str()); }

// Figs. 12-15 of the paper: levels and estimates, eta_A, the control inputs, the MMO error
// functions and the alarms.
void PlotRun(const Log& trace, const std::string& name, const std::string& path) {
  std::vector<TracePanel> panels = {
      {{"h1_true_cm", "h2_true_cm", "h3_true_cm", "x12_cm", "x13_cm", "x23_cm", "r_h3_cm"},
       "levels and estimates (cm)"},
      {{"detection", "eta_a"}, "detection function against its threshold; eta_A of eq. (19)"},
      {{"u1_cmd_pct", "u1_pct", "u2_pct", "cv1_pos_pct"}, "control inputs and CV1 position (%)"},
      {{"mmo1_f_A", "mmo1_f_B", "mmo1_f_C", "mmo1_f_U"}, "error functions of MMO 1, eq. (20) (cm)"},
      {{"f_act", "candidate", "alarm", "reconfigured"},
       "F_ACT, candidate and alarm (1 min, 2 max, 3 last, 4 controller), reconfigured"},
  };
  PlotOptions options;
  options.title = name;
  options.panel_height_px = 220;
  PlotTraces(trace, panels, path, options);
}

void Run(const ValidateArgs& a) {
  validation::ValidationSpec spec = validation::LoadValidationSpec(a.spec);
  if (!a.models.empty()) spec.models_dir = a.models;
  if (!a.fdi.empty()) spec.fdi_path = a.fdi;
  const FdiConfig config = LoadFdiConfig(spec.fdi_path);
  FdiObserverSet set = FdiObserverSet::Load(spec.models_dir, config.sample_time_s,
                                            config.band_min_cm, config.band_max_cm);
  const validation::HostFdiFactory factory(std::move(set), config);
  std::unique_ptr<ProgressReporter> days_progress;
  if (spec.random_days.count > 0) {
    ProgressOptions o;
    o.mode = DetectProgressMode(stderr, a.quiet);
    o.unit = "day";
    o.line_every = 5;
    days_progress = std::make_unique<ProgressReporter>(
        "random days", static_cast<size_t>(spec.random_days.count), o);
  }
  const validation::ValidationSummary sum =
      validation::RunValidation(spec, static_cast<const validation::LoopFdiFactory&>(factory),
                                a.quiet ? nullptr : &PrintLine, days_progress.get());

  std::printf("FDI closed-loop validation: %s (models %s, FDI %s)\n\n%s\n", a.spec.c_str(),
              spec.models_dir.c_str(), spec.fdi_path.c_str(), sum.Table().c_str());
  for (const std::string& line : sum.FailureLines()) std::printf("%s\n", line.c_str());
  std::printf("%s: %d failure(s), %s s", sum.passed ? "passed" : "FAILED", sum.failures,
              FormatFixedPrintf(sum.time_s, 1).c_str());
  if (sum.random_days_run) {
    std::printf(" (random days %s s)", FormatFixedPrintf(sum.random_days.time_s, 1).c_str());
  }
  std::printf("\n");

  if (!a.junit.empty()) WriteFileAtomically(a.junit, sum.JUnitXml("anfis.validate"));
  if (!a.report.empty()) {
    WriteFileAtomically(a.report, "# FDI closed-loop validation\n\n`anfis validate --spec " +
                                      a.spec + "`\n\n" + sum.Table());
  }
  if (!a.traces.empty()) {
    std::filesystem::create_directories(a.traces);
    for (const auto& r : sum.runs) {
      WriteLogCsv(a.traces + "/" + r.with_reconfiguration.name + ".csv", r.trace);
    }
  }
  if (!a.plots.empty()) {
    if (!GnuplotAvailable()) throw Error("--plots", "gnuplot is not installed");
    std::filesystem::create_directories(a.plots);
    for (const auto& r : sum.runs) {
      PlotRun(r.trace, r.with_reconfiguration.name,
              a.plots + "/" + r.with_reconfiguration.name + ".png");
    }
  }
  if (!sum.passed)
    throw Error(a.spec, std::to_string(sum.failures) + " validation criterion(s) failed");
}

}  // namespace

void RegisterValidate(CLI::App& app) {
  auto args = std::make_shared<ValidateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "validate", "run the FDI in closed loop with the simulated rig against a validation spec");
  cmd->add_option("--spec", args->spec, "validation spec (JSON, anfis.validation/1)")->required();
  cmd->add_option("--models", args->models, "observer models folder (overrides the spec)");
  cmd->add_option("--fdi", args->fdi, "FDI configuration (overrides the spec)");
  cmd->add_option("--junit", args->junit, "write JUnit XML here");
  cmd->add_option("--report", args->report, "write the table as Markdown here");
  cmd->add_option("--traces", args->traces, "write one CSV trace per run into this folder");
  cmd->add_option("--plots", args->plots, "write one PNG per run (gnuplot) into this folder");
  cmd->add_flag("-q,--quiet", args->quiet, "no progress lines");
  cmd->callback([args]() { Run(*args); });
}

}  // namespace anfis::cli
