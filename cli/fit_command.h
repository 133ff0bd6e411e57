// anfis fit: static ANFIS fitting on a table (cli/fit.cc).
#pragma once

#include <CLI/CLI.hpp>

namespace anfis::cli {

void RegisterFit(CLI::App& app);

}  // namespace anfis::cli
