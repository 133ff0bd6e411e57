#include "anfis/core/log/log.h"

#include <cmath>
#include <string_view>

#include "anfis/core/util/atomic_file.h"
#include "anfis/core/util/error.h"
#include "anfis/core/util/number_format.h"
#include "text_cells.h"

namespace anfis {

const std::vector<std::string>& RigLogColumns() {
  static const std::vector<std::string> columns = {"t_s",   "u1_pct", "u2_pct",
                                                   "h1_cm", "h2_cm",  "h3_cm"};
  return columns;
}

namespace {

using internal::Cell;
using internal::ColumnLabel;
using internal::IsBlankChar;
using internal::Where;

// Why a column name cannot be written to (and read back from) a header, or "".
std::string ColumnNameProblem(const std::string& name) {
  if (name.empty()) return "empty column name";
  for (char c : name) {
    if (c == ',' || c == '\n' || c == '\r') {
      return "column name \"" + name + "\" contains a comma or a line break";
    }
  }
  if (IsBlankChar(name.front()) || IsBlankChar(name.back())) {
    return "column name \"" + name + "\" has surrounding blanks";
  }
  if (name.front() == '#') return "column name \"" + name + "\" starts with '#'";
  return "";
}

// A finite double, or false with *why set (internal::ParseNumber).
bool ParseNumber(std::string_view text, double* value, std::string* why) {
  switch (internal::ParseNumber(text, value)) {
    case internal::NumberStatus::kOk:
      return true;
    case internal::NumberStatus::kNotANumber:
      *why = "is not a number";
      return false;
    case internal::NumberStatus::kOutOfRange:
      *why = "is outside the range of a double";
      return false;
    case internal::NumberStatus::kNotFinite:
      *why = "is not finite";
      return false;
  }
  return false;
}

}  // namespace

int Log::IndexOf(const std::string& name) const {
  for (size_t i = 0; i < columns.size(); ++i) {
    if (columns[i] == name) return static_cast<int>(i);
  }
  return -1;
}

const std::vector<double>& Log::Column(const std::string& name) const {
  const int i = IndexOf(name);
  if (i < 0) throw Error("log", "no column " + Quoted(name));
  return values[static_cast<size_t>(i)];
}

std::vector<double>& Log::MutableColumn(const std::string& name) {
  const int i = IndexOf(name);
  if (i < 0) throw Error("log", "no column " + Quoted(name));
  return values[static_cast<size_t>(i)];
}

int Log::AddColumn(const std::string& name) {
  const std::string problem = ColumnNameProblem(name);
  if (!problem.empty()) throw Error("log", problem);
  if (IndexOf(name) >= 0) throw Error("log", "duplicate column " + Quoted(name));
  const size_t n = rows();
  columns.push_back(name);
  values.emplace_back(n, 0.0);
  return static_cast<int>(columns.size() - 1);
}

double Log::SampleTime() const {
  if (rows() < 2) return 0.0;
  return values[0][1] - values[0][0];
}

bool Log::IsValid(std::string* error) const {
  auto fail = [&](const std::string& what) {
    if (error) *error = what;
    return false;
  };
  if (columns.empty()) return fail("the log has no columns");
  if (values.size() != columns.size()) {
    return fail(std::to_string(columns.size()) + " column names but " +
                std::to_string(values.size()) + " value columns");
  }
  const size_t n = values[0].size();
  for (size_t c = 0; c < columns.size(); ++c) {
    const std::string problem = ColumnNameProblem(columns[c]);
    if (!problem.empty()) return fail(problem);
    for (size_t d = 0; d < c; ++d) {
      if (columns[d] == columns[c]) return fail("duplicate column " + Quoted(columns[c]));
    }
    if (values[c].size() != n) {
      return fail(ColumnLabel(columns, c) + " has " + std::to_string(values[c].size()) +
                  " rows, column 1 has " + std::to_string(n));
    }
    for (size_t r = 0; r < n; ++r) {
      if (!std::isfinite(values[c][r])) {
        return fail(ColumnLabel(columns, c) + " row " + std::to_string(r + 1) + " is not finite");
      }
    }
  }
  return true;
}

bool LogReadOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& what) {
    if (error) *error = what;
    return false;
  };
  if (!(std::isfinite(time_step_tolerance) && time_step_tolerance >= 0 &&
        time_step_tolerance < 0.5)) {
    return fail("time_step_tolerance must be in [0, 0.5)");
  }
  if (min_rows < 1) return fail("min_rows must be >= 1");
  for (const std::string& name : required_columns) {
    const std::string problem = ColumnNameProblem(name);
    if (!problem.empty()) return fail("required_columns: " + problem);
  }
  return true;
}

bool LogWriteOptions::IsValid(std::string* error) const {
  if (decimals < -1 || decimals > 17) {
    if (error) *error = "decimals must be -1 (shortest round trip) or 0..17";
    return false;
  }
  return true;
}

Log ParseLogCsv(const std::string& text, const std::string& source, const LogReadOptions& options) {
  {
    std::string error;
    if (!options.IsValid(&error)) throw Error("LogReadOptions", error);
  }
  std::string_view rest(text);
  if (rest.substr(0, 3) == "\xEF\xBB\xBF") rest.remove_prefix(3);  // UTF-8 byte order mark

  Log log;
  std::vector<Cell> cells;
  size_t line_no = 0;
  size_t header_line = 0;
  size_t last_content_line = 0;
  double t0 = 0.0, dt0 = 0.0;
  std::string_view line;
  while (internal::NextContentLine(&rest, &line_no, &line)) {
    last_content_line = line_no;
    internal::SplitCsvCells(line, &cells);

    if (header_line == 0) {
      header_line = line_no;
      for (const Cell& cell : cells) {
        const std::string name(cell.text);
        if (name.empty()) throw Error(Where(source, line_no, cell.column), "empty column name");
        if (log.IndexOf(name) >= 0) {
          throw Error(Where(source, line_no, cell.column), "duplicate column " + Quoted(name));
        }
        log.columns.push_back(name);
      }
      if (log.columns[0] != "t_s") {
        throw Error(Where(source, line_no, cells[0].column),
                    "the first column must be \"t_s\", found " + Quoted(log.columns[0]));
      }
      for (const std::string& required : options.required_columns) {
        if (log.IndexOf(required) < 0) {
          throw Error(Where(source, line_no, line.size() + 1),
                      "missing column " + Quoted(required));
        }
      }
      log.values.assign(log.columns.size(), {});
      continue;
    }

    const size_t n_columns = log.columns.size();
    if (cells.size() != n_columns) {
      if (cells.size() > n_columns) {
        throw Error(Where(source, line_no, cells[n_columns].column),
                    "expected " + std::to_string(n_columns) + " cells, found " +
                        std::to_string(cells.size()) + " (extra cell after " +
                        ColumnLabel(log.columns, n_columns - 1) + ")");
      }
      throw Error(Where(source, line_no, line.size() + 1),
                  "expected " + std::to_string(n_columns) + " cells, found " +
                      std::to_string(cells.size()) + " (" + ColumnLabel(log.columns, cells.size()) +
                      " is missing)");
    }
    for (size_t c = 0; c < n_columns; ++c) {
      const Cell& cell = cells[c];
      if (cell.text.empty()) {
        throw Error(Where(source, line_no, cell.column),
                    "empty cell in " + ColumnLabel(log.columns, c));
      }
      double v = 0.0;
      std::string why;
      if (!ParseNumber(cell.text, &v, &why)) {
        throw Error(Where(source, line_no, cell.column),
                    Quoted(cell.text) + " in " + ColumnLabel(log.columns, c) + " " + why);
      }
      log.values[c].push_back(v);
    }

    // Time: strictly increasing and, unless allowed otherwise, on the grid t0 + k * dt0.
    const std::vector<double>& t = log.values[0];
    const size_t k = t.size() - 1;
    const std::string where_t = Where(source, line_no, cells[0].column);
    if (k == 0) {
      t0 = t[0];
    } else {
      if (!(t[k] > t[k - 1])) {
        throw Error(where_t, "time " + std::string(cells[0].text) + " s in column 1 \"t_s\" " +
                                 "does not increase (previous row: " + FormatShortest(t[k - 1]) +
                                 " s)");
      }
      if (k == 1) dt0 = t[1] - t[0];
      const double expected = t0 + static_cast<double>(k) * dt0;
      if (!options.allow_irregular_time &&
          std::fabs(t[k] - expected) > options.time_step_tolerance * dt0) {
        throw Error(where_t, "irregular time in column 1 \"t_s\": " + std::string(cells[0].text) +
                                 " s, expected " + FormatShortest(expected) +
                                 " s (the first two rows set the " + "sample time " +
                                 FormatShortest(dt0) + " s)");
      }
    }
  }
  if (header_line == 0) {
    throw Error(Where(source, line_no == 0 ? 1 : line_no, 1),
                "empty file: no header line (only blank or comment lines)");
  }
  if (log.rows() < options.min_rows) {
    throw Error(Where(source, last_content_line, 1),
                "only " + std::to_string(log.rows()) + " data rows; at least " +
                    std::to_string(options.min_rows) + " needed");
  }
  return log;
}

Log ReadLogCsv(const std::string& path, const LogReadOptions& options) {
  return ParseLogCsv(ReadFile(path), path, options);
}

std::string FormatLogCsv(const Log& log, const LogWriteOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw Error("LogWriteOptions", error);
  if (!log.IsValid(&error)) throw Error("log", error);
  std::string out;
  for (size_t c = 0; c < log.columns.size(); ++c) {
    if (c) out += ',';
    out += log.columns[c];
  }
  out += '\n';
  const size_t rows = log.rows();
  for (size_t r = 0; r < rows; ++r) {
    for (size_t c = 0; c < log.columns.size(); ++c) {
      if (c) out += ',';
      out += (options.decimals < 0 ? FormatShortest(log.values[c][r])
                                   : FormatFixed(log.values[c][r], options.decimals));
    }
    out += '\n';
  }
  return out;
}

void WriteLogCsv(const std::string& path, const Log& log, const LogWriteOptions& options) {
  WriteFileAtomically(path, FormatLogCsv(log, options));
}

std::string SidecarPath(const std::string& csv_path) {
  const std::string ext = ".csv";
  if (csv_path.size() > ext.size() &&
      csv_path.compare(csv_path.size() - ext.size(), ext.size(), ext) == 0) {
    return csv_path.substr(0, csv_path.size() - ext.size()) + ".json";
  }
  return csv_path + ".json";
}

}  // namespace anfis
