// The `anfis` command: one thin file per subcommand, each registering itself on the CLI11 app.
//
// A subcommand's callback does its work and returns normally on success; it throws anfis::Error on
// bad input or failure (main prints "error: <where>: <what>" and exits 1). Usage errors (unknown
// option, missing argument) exit 2.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

namespace anfis::cli {

// Every subcommand file defines one Register function.
void RegisterSteadyState(CLI::App& app);
void RegisterLinearize(CLI::App& app);
void RegisterSimulate(CLI::App& app);
void RegisterExcite(CLI::App& app);

// Options shared by subcommands that read the plant.
struct PlantOption {
  std::string path = "models/plant/ttilp.json";
  void Add(CLI::App& cmd);
};

}  // namespace anfis::cli
