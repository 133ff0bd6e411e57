// Rig logs: the CSV tables that the trainer learns from and the simulator writes.
//
// Format (data/README.md): optional comment lines starting with '#', one header line of column
// names, then one row per sample, cells separated by commas, LF or CRLF line ends. The first
// column is time `t_s` (seconds, strictly increasing and, by default, regular); a rig log has
// at least `t_s,u1_pct,u2_pct,h1_cm,h2_cm,h3_cm` (valve commands in %, measured levels in cm)
// and may carry any extra columns. Every cell must be a finite decimal number (no NaN, no Inf,
// no empty cell); numbers are parsed independently of the C locale. The row at t_k holds the
// levels measured at t_k and the commands sent at t_k, which act during [t_k, t_k + dt).
//
// The reader is strict: any defect throws anfis::Error whose where() is "<file>:<line>:<column>"
// (1-based, the column counts characters and points at the offending cell, or just past the
// end of the line when a cell is missing) and whose message names the log column concerned.
// It never crashes and never returns a partial log. The writer is deterministic and atomic.
// A JSON sidecar (same path with .json instead of .csv) holds units, sample time, source, seed,
// plant parameters and tool version; see log_sidecar.h.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace anfis {

// The columns every rig log must have, in this order of meaning.
const std::vector<std::string>& RigLogColumns();

struct Log {
  std::vector<std::string> columns;         // names, columns[0] == "t_s"
  std::vector<std::vector<double>> values;  // values[column][row]; the Log owns them

  size_t rows() const { return values.empty() ? 0 : values[0].size(); }
  // Index of a column, or -1.
  int IndexOf(const std::string& name) const;
  // The column's values; throws Error naming the column when it is absent.
  const std::vector<double>& Column(const std::string& name) const;
  std::vector<double>& MutableColumn(const std::string& name);
  // Appends a column of rows() zeros and returns its index; throws on a duplicate or invalid
  // name (empty, containing ',' or a line break, surrounding blanks, starting with '#').
  int AddColumn(const std::string& name);
  // Sample time in s from the first two rows (0 for fewer than two rows).
  double SampleTime() const;
  // True when the log can be written and read back: one value vector per column, all of equal
  // length, valid and unique names, every value finite. Time regularity is the reader's concern.
  bool IsValid(std::string* error) const;
};

struct LogReadOptions {
  // Columns that must be present (default: the rig log columns).
  std::vector<std::string> required_columns = RigLogColumns();
  // Regular time: every t_k within this fraction of one step of t_0 + k * (t_1 - t_0).
  double time_step_tolerance = 1e-6;
  // Accept irregular (but still strictly increasing) time.
  bool allow_irregular_time = false;
  // Fewest data rows accepted.
  size_t min_rows = 2;

  bool IsValid(std::string* error) const;
};

// Parses CSV text; `source` names it in errors ("<source>:<line>:<column>").
Log ParseLogCsv(const std::string& text, const std::string& source,
                const LogReadOptions& options = {});
Log ReadLogCsv(const std::string& path, const LogReadOptions& options = {});

struct LogWriteOptions {
  // Digits after the decimal point, 0..17; -1 writes the shortest text that reads back to the
  // same double (bit-identical round trip).
  int decimals = -1;

  bool IsValid(std::string* error) const;
};

// Header line plus one LF-terminated line per row. Throws Error when !log.IsValid().
std::string FormatLogCsv(const Log& log, const LogWriteOptions& options = {});
// Atomic: the file is complete or untouched.
void WriteLogCsv(const std::string& path, const Log& log, const LogWriteOptions& options = {});

// The sidecar path for a log path: "x.csv" -> "x.json" (else path + ".json").
std::string SidecarPath(const std::string& csv_path);

}  // namespace anfis
