// Command-line choice of an operating point, shared by `steady-state` and `linearize`:
//   --u1 U1 [--u2 U2]   steady state for fixed valve commands
//   --h3 H3 [--u2 U2]   the u1 that holds h3 (default u2 = 10 %, the paper's)
//   --h3 H3 --u1 U1     the u2 that holds h3 (the reconfigured loop)
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>

#include "anfis/plant/plant_parameters.h"
#include "anfis/plant/three_tank_model.h"

namespace anfis::cli {

struct OperatingPointOptions {
  std::optional<double> u1_pct;
  std::optional<double> u2_pct;
  std::optional<double> h3_cm;

  void Add(CLI::App& cmd);
  plant::OperatingPoint Solve(const plant::PlantParameters& p) const;
};

// "h1 = ... cm" block shared by the printers.
std::string FormatOperatingPoint(const plant::PlantParameters& p, const plant::OperatingPoint& op);

}  // namespace anfis::cli
