#include "anfis/core/log.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "anfis/core/atomic_file.h"
#include "anfis/core/error.h"

namespace anfis {

const std::vector<std::string>& RigLogColumns() {
  static const std::vector<std::string> columns = {"t_s",   "u1_pct", "u2_pct",
                                                   "h1_cm", "h2_cm",  "h3_cm"};
  return columns;
}

int Log::IndexOf(const std::string& name) const {
  for (size_t i = 0; i < columns.size(); ++i) {
    if (columns[i] == name) return static_cast<int>(i);
  }
  return -1;
}

const std::vector<double>& Log::Column(const std::string& name) const {
  const int i = IndexOf(name);
  if (i < 0) throw Error("log", "no column \"" + name + "\"");
  return values[static_cast<size_t>(i)];
}

int Log::AddColumn(const std::string& name) {
  if (IndexOf(name) >= 0) throw Error("log", "duplicate column \"" + name + "\"");
  columns.push_back(name);
  values.emplace_back(rows(), 0.0);
  return static_cast<int>(columns.size() - 1);
}

double Log::SampleTime() const {
  if (rows() < 2) return 0.0;
  return values[0][1] - values[0][0];
}

namespace {

struct Cell {
  std::string text;
  size_t column;  // 1-based character column of the cell's start
};

std::string Trim(const std::string& s) {
  size_t b = 0, e = s.size();
  while (b < e && (s[b] == ' ' || s[b] == '\t')) ++b;
  while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t' || s[e - 1] == '\r')) --e;
  return s.substr(b, e - b);
}

std::vector<Cell> SplitCells(const std::string& line) {
  std::vector<Cell> cells;
  size_t start = 0;
  for (;;) {
    const size_t comma = line.find(',', start);
    const size_t end = comma == std::string::npos ? line.size() : comma;
    cells.push_back({Trim(line.substr(start, end - start)), start + 1});
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return cells;
}

bool IsBlank(const std::string& line) { return Trim(line).empty(); }

std::string Where(const std::string& source, size_t line, size_t column = 0) {
  std::string w = source + ":" + std::to_string(line);
  if (column > 0) w += ":" + std::to_string(column);
  return w;
}

std::string FormatDouble(double v, int decimals) {
  char buf[64];
  if (decimals >= 0) {
    // Values that round to zero are written as 0, never as -0.000.
    if (std::fabs(v) < 0.5 * std::pow(10.0, -decimals)) v = 0.0;
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
    return buf;
  }
  const auto result = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, result.ptr);
}

}  // namespace

Log ParseLogCsv(const std::string& text, const std::string& source,
                const LogReadOptions& options) {
  Log log;
  size_t line_no = 0;
  size_t pos = 0;
  bool have_header = false;
  size_t header_line = 0;
  while (pos <= text.size()) {
    size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) nl = text.size();
    std::string line = text.substr(pos, nl - pos);
    pos = nl + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (IsBlank(line) || Trim(line)[0] == '#') {
      if (nl == text.size()) break;
      continue;
    }
    const std::vector<Cell> cells = SplitCells(line);
    if (!have_header) {
      header_line = line_no;
      for (const Cell& c : cells) {
        if (c.text.empty()) throw Error(Where(source, line_no, c.column), "empty column name");
        if (log.IndexOf(c.text) >= 0) {
          throw Error(Where(source, line_no, c.column), "duplicate column \"" + c.text + "\"");
        }
        log.columns.push_back(c.text);
      }
      log.values.assign(log.columns.size(), {});
      have_header = true;
      if (nl == text.size()) break;
      continue;
    }
    if (cells.size() != log.columns.size()) {
      throw Error(Where(source, line_no), "expected " + std::to_string(log.columns.size()) +
                                              " cells, found " + std::to_string(cells.size()));
    }
    for (size_t c = 0; c < cells.size(); ++c) {
      const Cell& cell = cells[c];
      const std::string& name = log.columns[c];
      if (cell.text.empty()) {
        throw Error(Where(source, line_no, cell.column), "empty cell in column \"" + name + "\"");
      }
      char* end = nullptr;
      const double v = std::strtod(cell.text.c_str(), &end);
      if (end == cell.text.c_str() || *end != '\0') {
        throw Error(Where(source, line_no, cell.column),
                    "\"" + cell.text + "\" in column \"" + name + "\" is not a number");
      }
      if (!std::isfinite(v)) {
        throw Error(Where(source, line_no, cell.column),
                    "\"" + cell.text + "\" in column \"" + name + "\" is not finite");
      }
      log.values[c].push_back(v);
    }
    // Time: strictly increasing and regular.
    const std::vector<double>& t = log.values[0];
    const size_t n = t.size();
    if (n >= 2) {
      const double dt = t[n - 1] - t[n - 2];
      if (!(dt > 0)) {
        throw Error(Where(source, line_no, cells[0].column),
                    "time " + cells[0].text + " does not increase");
      }
      const double dt0 = t[1] - t[0];
      if (!options.allow_irregular_time && std::fabs(dt - dt0) > options.time_step_tolerance * dt0) {
        throw Error(Where(source, line_no, cells[0].column),
                    "irregular time step " + FormatDouble(dt, -1) + " s (the log's step is " +
                        FormatDouble(dt0, -1) + " s)");
      }
    }
    if (nl == text.size()) break;
  }
  if (!have_header) throw Error(Where(source, 1), "empty file: no header line");
  if (log.columns[0] != "t_s") {
    throw Error(Where(source, header_line, 1),
                "the first column must be \"t_s\", found \"" + log.columns[0] + "\"");
  }
  for (const std::string& required : options.required_columns) {
    if (log.IndexOf(required) < 0) {
      throw Error(Where(source, header_line), "missing column \"" + required + "\"");
    }
  }
  if (log.rows() < options.min_rows) {
    throw Error(Where(source, line_no), "only " + std::to_string(log.rows()) +
                                            " data rows; at least " +
                                            std::to_string(options.min_rows) + " needed");
  }
  return log;
}

Log ReadLogCsv(const std::string& path, const LogReadOptions& options) {
  return ParseLogCsv(ReadFile(path), path, options);
}

std::string FormatLogCsv(const Log& log, const LogWriteOptions& options) {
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
      out += FormatDouble(log.values[c][r], options.decimals);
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
