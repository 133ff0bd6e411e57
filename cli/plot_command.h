// anfis plot: pictures with gnuplot (report/plot.h).
//   anfis plot mfs   --model m.json -o mfs.png [--log x.csv]
//   anfis plot trace --log x.csv --columns h2_cm,x23_hat [--panel u1_pct,u2_pct]... -o trace.png
#pragma once

#include <CLI/CLI.hpp>

namespace anfis::cli {

// Adds the `plot` subcommand with its `mfs` and `trace` subcommands to `app`.
void RegisterPlot(CLI::App& app);

}  // namespace anfis::cli
