// anfis accept: free-run RMSE of observer models on logs with a pass/fail rule (cli/accept.cc).
#pragma once

#include <CLI/CLI.hpp>

namespace anfis::cli {

void RegisterAccept(CLI::App& app);

}  // namespace anfis::cli
