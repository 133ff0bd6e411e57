// anfis train: the dedicated observers of an observer spec, trained from rig logs (cli/train.cc).
#pragma once

#include <CLI/CLI.hpp>

namespace anfis::cli {

void RegisterTrain(CLI::App& app);

}  // namespace anfis::cli
