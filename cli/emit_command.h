// anfis emit: the observers and the FDI configuration as firmware C++ (cli/emit.cc).
#pragma once

#include <CLI/CLI.hpp>

namespace anfis::cli {

void RegisterEmit(CLI::App& app);

}  // namespace anfis::cli
