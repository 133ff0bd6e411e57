// anfis validate: the FDI in closed loop with the simulated rig against a spec (cli/validate.cc).
#pragma once

#include <CLI/CLI.hpp>

namespace anfis::cli {

void RegisterValidate(CLI::App& app);

}  // namespace anfis::cli
