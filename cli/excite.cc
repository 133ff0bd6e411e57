// anfis excite: an open-loop excitation log (multi-level random steps of u1 and u2) from the
// simulator, with its JSON sidecar: the training data of the observers.
#include <cstdio>
#include <string>

#include "anfis/core/log/log.h"
#include "anfis/core/log/log_sidecar.h"
#include "anfis/plant/excitation.h"
#include "anfis/plant/plant_parameters.h"
#include "command.h"

namespace anfis::cli {

void RegisterExcite(CLI::App& app) {
  struct Args {
    PlantOption plant;
    plant::ExcitationOptions options;
    std::string out;
    int decimals = 4;
    bool quiet = false;
  };
  auto args = std::make_shared<Args>();
  auto& o = args->options;
  CLI::App* cmd = app.add_subcommand("excite", "generate an open-loop excitation log (CSV + JSON)");
  args->plant.Add(*cmd);
  cmd->add_option("-o,--out", args->out, "log CSV to write (its sidecar goes beside it)")
      ->required();
  cmd->add_option("--seed", o.seed, "seed of the signal and the sensor noise")
      ->capture_default_str();
  cmd->add_option("--duration", o.duration_s, "length of the log (s)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--sample-time", o.sample_time_s, "sample time (s)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--hold-min", o.hold_min_s, "shortest hold of a step (s)")->capture_default_str();
  cmd->add_option("--hold-max", o.hold_max_s, "longest hold of a step (s)")->capture_default_str();
  cmd->add_option("--noise", o.noise_std_cm, "level sensor noise, standard deviation (cm)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--decimals", args->decimals, "decimals per CSV cell (-1: exact round trip)")
      ->check(CLI::Range(-1, 17))
      ->capture_default_str();
  cmd->add_flag("-q,--quiet", args->quiet, "print nothing on success");
  cmd->callback([args] {
    const plant::PlantParameters p = plant::LoadPlantParameters(args->plant.path);
    plant::ExcitationSummary summary;
    const Log log = plant::GenerateExcitationLog(p, args->options, &summary);
    const LogSidecar sidecar = plant::MakeExcitationSidecar(p, args->options, log);
    WriteLogWithSidecar(args->out, log, sidecar, LogWriteOptions{args->decimals});
    if (!args->quiet)
      std::printf("%s\nlog: %s\n", summary.BriefReport().c_str(), args->out.c_str());
  });
}

}  // namespace anfis::cli
