// anfis search: the structure search of the observers with NLopt (cli/search.cc).
#pragma once

#include <CLI/CLI.hpp>

namespace anfis::cli {

void RegisterSearch(CLI::App& app);

}  // namespace anfis::cli
