// anfis simulate: run a scenario JSON (plant, control, faults, disturbances) to a trace CSV.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "anfis/core/log/log.h"
#include "anfis/core/log/log_sidecar.h"
#include "anfis/core/util/error.h"
#include "anfis/core/util/number_format.h"
#include "anfis/plant/plant_parameters.h"
#include "anfis/plant/scenario.h"
#include "command.h"

namespace anfis::cli {

namespace {

// A few rows of the trace, every `every_s` seconds and at every change of fault or control mode.
void PrintTable(const Log& trace, double every_s) {
  const char* names[] = {"t_s",        "r_h3_cm",    "h1_true_cm",  "h2_true_cm",
                         "h3_true_cm", "u1_cmd_pct", "u2_cmd_pct",  "cv1_pos_pct",
                         "pump1_on",   "cv1_fault",  "control_mode"};
  std::vector<const std::vector<double>*> col;
  for (const char* n : names) col.push_back(&trace.Column(n));
  std::printf("%8s %6s %8s %8s %8s %8s %8s %8s %5s %6s %5s\n", "t [s]", "r [cm]", "h1 [cm]",
              "h2 [cm]", "h3 [cm]", "u1 [%]", "u2 [%]", "CV1 [%]", "P1", "fault", "loop");
  const size_t n = trace.rows();
  double next = 0;
  for (size_t r = 0; r < n; ++r) {
    const double t = (*col[0])[r];
    const bool change =
        r > 0 && ((*col[9])[r] != (*col[9])[r - 1] || (*col[10])[r] != (*col[10])[r - 1] ||
                  (*col[8])[r] != (*col[8])[r - 1]);
    if (!(t + 1e-9 >= next || change || r + 1 == n)) continue;
    if (t + 1e-9 >= next) next += every_s;
    const int mode = static_cast<int>((*col[10])[r]);
    const auto f = [](double v, int width, int decimals) {
      return PadLeft(FormatFixedPrintf(v, decimals), static_cast<std::size_t>(width));
    };
    std::printf("%s %s %s %s %s %s %s %s %5s %s %5s\n", f(t, 8, 0).c_str(),
                f((*col[1])[r], 6, 2).c_str(), f((*col[2])[r], 8, 3).c_str(),
                f((*col[3])[r], 8, 3).c_str(), f((*col[4])[r], 8, 3).c_str(),
                f((*col[5])[r], 8, 2).c_str(), f((*col[6])[r], 8, 2).c_str(),
                f((*col[7])[r], 8, 2).c_str(), (*col[8])[r] > 0.5 ? "on" : "off",
                f((*col[9])[r], 6, 0).c_str(), mode == 0 ? "u1" : (mode == 1 ? "u2" : "open"));
  }
}

// The rig log columns, then the requested ones in trace order; an unknown name is an error.
Log SelectColumns(const Log& trace, const std::vector<std::string>& wanted) {
  for (const std::string& name : wanted) {
    if (trace.IndexOf(name) < 0) throw Error("--columns", "no trace column \"" + name + "\"");
  }
  Log out;
  for (size_t c = 0; c < trace.columns.size(); ++c) {
    const std::string& name = trace.columns[c];
    bool keep = false;
    for (const std::string& r : RigLogColumns()) keep = keep || r == name;
    for (const std::string& w : wanted) keep = keep || w == name;
    if (!keep) continue;
    out.columns.push_back(name);
    out.values.push_back(trace.values[c]);
  }
  return out;
}

}  // namespace

void RegisterSimulate(CLI::App& app) {
  struct Args {
    std::string scenario;
    std::string out;
    double table_every_s = 0;
    int decimals = 6;
    std::vector<std::string> columns;
    bool quiet = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("simulate", "run a scenario (JSON) to a trace CSV");
  cmd->add_option("scenario", args->scenario, "scenario file (docs/scenario-format.md)")
      ->required();
  cmd->add_option("-o,--out", args->out, "trace CSV to write (and its .json sidecar)");
  cmd->add_option("--table-every", args->table_every_s,
                  "print a trace row every this many seconds (0: a twentieth of the run)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--decimals", args->decimals, "decimals per CSV cell (-1: exact round trip)")
      ->check(CLI::Range(-1, 17))
      ->capture_default_str();
  cmd->add_option(
         "--columns", args->columns,
         "write only these trace columns (comma-separated; t_s and the rig log columns are "
         "always kept)")
      ->delimiter(',');
  cmd->add_flag("-q,--quiet", args->quiet, "print only the summary");
  cmd->callback([args] {
    const plant::Scenario scenario = plant::LoadScenario(args->scenario);
    plant::ScenarioSummary summary;
    const Log trace = plant::RunScenario(scenario, &summary);
    if (!args->out.empty()) {
      const Log written = args->columns.empty() ? trace : SelectColumns(trace, args->columns);
      LogSidecar sidecar = MakeLogSidecar(
          written, "simulator",
          "scenario " + scenario.name + " (" + args->scenario + "): " + scenario.description);
      sidecar.seed = scenario.sim.seed;
      sidecar.plant_parameters = plant::PlantParametersToJson(scenario.plant);
      WriteLogWithSidecar(args->out, written, sidecar, LogWriteOptions{args->decimals});
    }
    std::printf("%s\n", summary.BriefReport().c_str());
    if (!args->quiet) {
      const double every = args->table_every_s > 0
                               ? args->table_every_s
                               : std::max(1.0, std::round(scenario.duration_s / 20.0));
      std::printf("\n");
      PrintTable(trace, every);
    }
    if (!args->out.empty()) std::printf("\ntrace: %s\n", args->out.c_str());
  });
}

}  // namespace anfis::cli
