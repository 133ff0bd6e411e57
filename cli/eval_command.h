// anfis eval: evaluate a trained model on data (cli/eval.cc).
//
// An observer model on a rig log: one-step (series-parallel) and free-run RMSE, max error and
// divergence (core/model/observer_eval.h). A static model on a table or log: RMSE. The callback
// throws anfis::Error on bad input (cli/command.h).
#pragma once

#include <CLI/CLI.hpp>

namespace anfis::cli {

void RegisterEval(CLI::App& app);

}  // namespace anfis::cli
