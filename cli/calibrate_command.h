// anfis calibrate: thresholds and gains of the FDI from simulation runs (cli/calibrate.cc).
#pragma once

#include <CLI/CLI.hpp>

namespace anfis::cli {

void RegisterCalibrate(CLI::App& app);

}  // namespace anfis::cli
