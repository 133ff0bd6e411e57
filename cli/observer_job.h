// What the observer commands (anfis train, anfis search) share: their options (spec, training and
// checking logs, --only, output folder, threads, quiet) and the checks made before any work (every
// --only name is an observer of the spec, every log has every signal the spec names, the output
// folder exists), plus the fixed-point formatting of their tables.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "anfis/core/model/observer_data.h"

namespace anfis::cli {

struct ObserverJobArgs {
  std::string config = "models/observers.json";
  std::vector<std::string> logs, check_logs, only;
  std::string out = "models/observers";
  int threads = 2;
  bool quiet = false;

  // Adds --config, --log (required), --check (required when check_required), --only, --out,
  // --threads and -q to `cmd`, with the command's own help for the spec, --check and --out.
  void Add(CLI::App* cmd, const std::string& config_help, const std::string& check_help,
           bool check_required, const std::string& out_help);
};

struct ObserverJob {
  ObserverSpecSet specs;
  std::vector<SourcedLog> train_logs;
  std::vector<SourcedLog> check_logs;
  std::vector<std::string> only;

  // True when observer `name` is to be processed (no --only, or named by it).
  bool Selected(const std::string& name) const;
};

// Loads the spec and the logs and makes the checks above; throws Error naming the option, file,
// JSON pointer or column.
ObserverJob LoadObserverJob(const ObserverJobArgs& args);

}  // namespace anfis::cli
