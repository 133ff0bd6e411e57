// Rig logs: the CSV tables that the trainer learns from and the simulator writes.
//
// Format (see data/README.md): a header line of column names, then one row per sample, cells
// separated by commas. The first column is time `t_s` (seconds, strictly increasing, regular);
// a rig log has at least `t_s,u1_pct,u2_pct,h1_cm,h2_cm,h3_cm` (inputs in %, measured levels in
// cm) and may carry any extra columns. Lines starting with '#' are comments. Every cell must be a
// finite number. A JSON sidecar (same path with .json instead of .csv) holds units, sample time,
// source, seed, plant parameters and tool version; see log_sidecar.h.
#pragma once

#include <string>
#include <vector>

namespace anfis {

// The columns every rig log must have, in this order of meaning.
const std::vector<std::string>& RigLogColumns();

struct Log {
  std::vector<std::string> columns;         // names, columns[0] == "t_s"
  std::vector<std::vector<double>> values;  // values[column][row]

  size_t rows() const { return values.empty() ? 0 : values[0].size(); }
  // Index of a column, or -1.
  int IndexOf(const std::string& name) const;
  // The column's values; throws Error naming the column when it is absent.
  const std::vector<double>& Column(const std::string& name) const;
  // Appends an empty column and returns its index; throws on a duplicate name.
  int AddColumn(const std::string& name);
  // Sample time from the first two rows (0 for fewer than two rows).
  double SampleTime() const;
};

struct LogReadOptions {
  // Columns that must be present (default: the rig log columns).
  std::vector<std::string> required_columns = RigLogColumns();
  // Time must be regular: every step within this fraction of the first step.
  double time_step_tolerance = 1e-6;
  // Allow irregular (but still strictly increasing) time.
  bool allow_irregular_time = false;
  // Fewest data rows accepted.
  size_t min_rows = 2;
};

// Parses CSV text; `source` names it in errors ("<source>:<line>:<column>: ...").
Log ParseLogCsv(const std::string& text, const std::string& source,
                const LogReadOptions& options = {});
Log ReadLogCsv(const std::string& path, const LogReadOptions& options = {});

struct LogWriteOptions {
  // Fixed decimals per cell; -1 writes the shortest text that reads back to the same double.
  int decimals = -1;
};

std::string FormatLogCsv(const Log& log, const LogWriteOptions& options = {});
// Atomic: the file is complete or untouched.
void WriteLogCsv(const std::string& path, const Log& log, const LogWriteOptions& options = {});

// The sidecar path for a log path: "x.csv" -> "x.json" (else path + ".json").
std::string SidecarPath(const std::string& csv_path);

}  // namespace anfis
