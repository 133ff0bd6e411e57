// anfis validate: free-run RMSE of observer models on logs with a pass/fail rule (cli/validate.cc).
#pragma once

#include <CLI/CLI.hpp>

namespace anfis::cli {

void RegisterValidate(CLI::App& app);

}  // namespace anfis::cli
