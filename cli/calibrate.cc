// anfis calibrate --fdi models/fdi.json --models models/observers [--out models/fdi.json]:
// derives the FDI thresholds and gains for the simulated plant from the calibration settings in
// the configuration's own "calibration" object (validation/fdi_calibration.h, docs/fdi.md) and
// writes the calibrated configuration atomically (the input is replaced only by a complete new
// file).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>
#include <string>

#include "anfis/core/fdi/fdi_config.h"
#include "anfis/core/fdi/fdi_observers.h"
#include "anfis/core/util/error.h"
#include "anfis/validation/fdi_calibration.h"
#include "anfis/validation/host_fdi.h"
#include "calibrate_command.h"

namespace anfis::cli {
namespace {

struct CalibrateArgs {
  std::string fdi = "models/fdi.json";
  std::string models = "models/observers";
  std::string out;
  bool quiet = false;
};

void Run(const CalibrateArgs& a) {
  const FdiConfig start = LoadFdiConfig(a.fdi);
  const validation::FdiCalibrationSettings settings =
      validation::FdiCalibrationSettings::FromConfig(start);
  FdiObserverSet set =
      FdiObserverSet::Load(a.models, start.sample_time_s, start.band_min_cm, start.band_max_cm);
  const validation::HostFdiFactory factory(std::move(set), start);
  const validation::FdiCalibrationSummary sum = validation::CalibrateFdi(
      start, settings, static_cast<const validation::CalibrationFdiFactory&>(factory));
  const std::string out = a.out.empty() ? a.fdi : a.out;
  SaveFdiConfig(sum.config, out);
  if (!a.quiet) std::printf("calibrated %s: %s\n", out.c_str(), sum.BriefReport().c_str());
}

}  // namespace

void RegisterCalibrate(CLI::App& app) {
  auto args = std::make_shared<CalibrateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "calibrate",
      "derive the FDI thresholds and gains from fault-free and faulty simulation runs");
  cmd->add_option("--fdi", args->fdi, "FDI configuration with a calibration/settings object")
      ->capture_default_str();
  cmd->add_option("--models", args->models, "folder with x12.json ... x32.json")
      ->capture_default_str();
  cmd->add_option("--out", args->out,
                  "where to write the calibrated configuration (default: --fdi)");
  cmd->add_flag("-q,--quiet", args->quiet, "print nothing on success");
  cmd->callback([args]() { Run(*args); });
}

}  // namespace anfis::cli
