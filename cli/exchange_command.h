// anfis export / anfis import: models to and from MATLAB .fis and fuzzylite FLL (cli/exchange.cc,
// core/imex/). The callbacks throw anfis::Error on bad input (cli/command.h).
#pragma once

#include <CLI/CLI.hpp>

namespace anfis::cli {

void RegisterExport(CLI::App& app);
void RegisterImport(CLI::App& app);

}  // namespace anfis::cli
