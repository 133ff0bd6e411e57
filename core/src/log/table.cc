#include "anfis/core/log/table.h"

#include <cmath>
#include <string_view>

#include "anfis/core/util/atomic_file.h"
#include "anfis/core/util/error.h"
#include "anfis/core/util/number_format.h"
#include "text_cells.h"

namespace anfis {

namespace {

using internal::Cell;
using internal::ColumnLabel;
using internal::IsBlankChar;
using internal::NumberStatus;
using internal::ParseNumber;
using internal::Where;

void SplitBlanks(std::string_view line, std::vector<Cell>* cells) {
  cells->clear();
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && IsBlankChar(line[i])) ++i;
    if (i == line.size()) break;
    const size_t b = i;
    while (i < line.size() && !IsBlankChar(line[i])) ++i;
    cells->push_back({line.substr(b, i - b), b + 1});
  }
}

bool LooksNumeric(std::string_view text) {
  double v = 0.0;
  return ParseNumber(text, &v) != NumberStatus::kNotANumber;
}

// Why a name cannot be written to a header and read back as the same name, or "".
std::string NameProblem(const std::string& name) {
  if (name.empty()) return "empty column name";
  for (char c : name) {
    if (c == ',' || c == '\n' || c == '\r' || c == ' ' || c == '\t') {
      return "column name " + Quoted(name) + " contains a comma, a blank or a line break";
    }
  }
  if (name.front() == '#') return "column name " + Quoted(name) + " starts with '#'";
  if (LooksNumeric(name)) return "column name " + Quoted(name) + " is a number";
  return "";
}

}  // namespace

int Table::IndexOf(const std::string& name) const {
  for (size_t i = 0; i < columns.size(); ++i) {
    if (columns[i] == name) return static_cast<int>(i);
  }
  return -1;
}

bool TableReadOptions::IsValid(std::string* error) const {
  if (min_rows < 1) {
    if (error) *error = "min_rows must be >= 1";
    return false;
  }
  return true;
}

Table ParseTable(const std::string& text, const std::string& source,
                 const TableReadOptions& options) {
  {
    std::string error;
    if (!options.IsValid(&error)) throw Error("TableReadOptions", error);
  }
  std::string_view rest(text);
  if (rest.substr(0, 3) == "\xEF\xBB\xBF") rest.remove_prefix(3);  // UTF-8 byte order mark

  Table table;
  std::vector<Cell> cells;
  bool first_content = true;
  bool csv = false;
  size_t line_no = 0;
  size_t last_content_line = 0;
  std::string_view line;
  while (internal::NextContentLine(&rest, &line_no, &line)) {
    last_content_line = line_no;

    if (first_content) {
      first_content = false;
      csv = line.find(',') != std::string_view::npos;
      csv ? internal::SplitCsvCells(line, &cells) : SplitBlanks(line, &cells);
      size_t numeric = 0;
      for (const Cell& cell : cells) numeric += LooksNumeric(cell.text) ? 1 : 0;
      if (numeric == 0) {
        table.has_header = true;
        for (const Cell& cell : cells) {
          const std::string name(cell.text);
          if (name.empty()) throw Error(Where(source, line_no, cell.column), "empty column name");
          if (table.IndexOf(name) >= 0) {
            throw Error(Where(source, line_no, cell.column), "duplicate column " + Quoted(name));
          }
          table.columns.push_back(name);
        }
        table.values.assign(table.columns.size(), {});
        continue;
      }
      if (numeric != cells.size()) {
        // Point at the first cell of the minority kind: a name among numbers or vice versa.
        const bool want_numeric = 2 * numeric < cells.size();
        for (const Cell& cell : cells) {
          if (LooksNumeric(cell.text) == want_numeric) {
            throw Error(Where(source, line_no, cell.column),
                        "the first line mixes names and numbers (" + Quoted(cell.text) +
                            "): a header line must hold only names, a data line only numbers");
          }
        }
      }
      for (size_t c = 0; c < cells.size(); ++c)
        table.columns.push_back("c" + std::to_string(c + 1));
      table.values.assign(table.columns.size(), {});
    } else {
      csv ? internal::SplitCsvCells(line, &cells) : SplitBlanks(line, &cells);
    }

    const size_t n_columns = table.columns.size();
    if (cells.size() != n_columns) {
      if (cells.size() > n_columns) {
        throw Error(Where(source, line_no, cells[n_columns].column),
                    "expected " + std::to_string(n_columns) + " cells, found " +
                        std::to_string(cells.size()) + " (extra cell after " +
                        ColumnLabel(table.columns, n_columns - 1) + ")");
      }
      throw Error(Where(source, line_no, line.size() + 1),
                  "expected " + std::to_string(n_columns) + " cells, found " +
                      std::to_string(cells.size()) + " (" +
                      ColumnLabel(table.columns, cells.size()) + " is missing)");
    }
    for (size_t c = 0; c < n_columns; ++c) {
      const Cell& cell = cells[c];
      if (cell.text.empty()) {
        throw Error(Where(source, line_no, cell.column),
                    "empty cell in " + ColumnLabel(table.columns, c));
      }
      double v = 0.0;
      const char* why = nullptr;
      switch (ParseNumber(cell.text, &v)) {
        case NumberStatus::kOk:
          break;
        case NumberStatus::kNotANumber:
          why = "is not a number";
          break;
        case NumberStatus::kOutOfRange:
          why = "is outside the range of a double";
          break;
        case NumberStatus::kNotFinite:
          why = "is not finite";
          break;
      }
      if (why != nullptr) {
        throw Error(Where(source, line_no, cell.column),
                    Quoted(cell.text) + " in " + ColumnLabel(table.columns, c) + " " + why);
      }
      table.values[c].push_back(v);
    }
  }
  if (first_content) {
    throw Error(Where(source, 1, 1), "empty table: no line holds data (only blanks or comments)");
  }
  if (table.rows() < options.min_rows) {
    throw Error(Where(source, last_content_line + 1, 1),
                "only " + std::to_string(table.rows()) + " data rows; at least " +
                    std::to_string(options.min_rows) + " needed");
  }
  return table;
}

Table ReadTable(const std::string& path, const TableReadOptions& options) {
  return ParseTable(ReadFile(path), path, options);
}

std::string FormatTableCsv(const Table& table) {
  if (table.columns.empty()) throw Error("table", "no columns");
  if (table.values.size() != table.columns.size()) {
    throw Error("table", std::to_string(table.columns.size()) + " column names but " +
                             std::to_string(table.values.size()) + " value columns");
  }
  const size_t n = table.values[0].size();
  std::string out;
  for (size_t c = 0; c < table.columns.size(); ++c) {
    const std::string problem = NameProblem(table.columns[c]);
    if (!problem.empty()) throw Error("table", problem);
    for (size_t d = 0; d < c; ++d) {
      if (table.columns[d] == table.columns[c]) {
        throw Error("table", "duplicate column " + Quoted(table.columns[c]));
      }
    }
    if (table.values[c].size() != n) {
      throw Error("table", ColumnLabel(table.columns, c) + " has " +
                               std::to_string(table.values[c].size()) + " rows, column 1 has " +
                               std::to_string(n));
    }
    out += (c ? "," : "") + table.columns[c];
  }
  out += '\n';
  for (size_t r = 0; r < n; ++r) {
    for (size_t c = 0; c < table.columns.size(); ++c) {
      const double v = table.values[c][r];
      if (!std::isfinite(v)) {
        throw Error("table", ColumnLabel(table.columns, c) + " row " + std::to_string(r + 1) +
                                 " is not finite");
      }
      if (c) out += ',';
      out += FormatShortest(v);
    }
    out += '\n';
  }
  return out;
}

void WriteTableCsv(const std::string& path, const Table& table) {
  WriteFileAtomically(path, FormatTableCsv(table));
}

RegressionData MakeStaticData(const std::vector<std::string>& columns,
                              const std::vector<std::vector<double>>& values,
                              const std::vector<std::string>& input_columns,
                              const std::string& output_column, const std::string& source) {
  if (input_columns.empty()) throw Error(source, "no input columns given");
  auto find = [&](const std::string& name, const char* role) -> const std::vector<double>& {
    for (size_t c = 0; c < columns.size() && c < values.size(); ++c) {
      if (columns[c] == name) return values[c];
    }
    std::string known;
    for (size_t c = 0; c < columns.size(); ++c) known += (c ? ", " : "") + columns[c];
    throw Error(source,
                "no column " + Quoted(name) + " for the " + role + " (columns: " + known + ")");
  };
  for (size_t i = 0; i < input_columns.size(); ++i) {
    for (size_t j = 0; j < i; ++j) {
      if (input_columns[j] == input_columns[i]) {
        throw Error(source, "input column " + Quoted(input_columns[i]) + " is given twice");
      }
    }
    if (input_columns[i] == output_column) {
      throw Error(source, "column " + Quoted(output_column) + " is both an input and the output");
    }
  }
  const std::vector<double>& y = find(output_column, "output");
  std::vector<const std::vector<double>*> in;
  for (const std::string& name : input_columns) in.push_back(&find(name, "input"));
  RegressionData data;
  data.input_names = input_columns;
  data.target_name = output_column;
  data.num_rows = y.size();
  data.num_inputs = in.size();
  if (data.num_rows == 0) throw Error(source, "no data rows");
  data.x.resize(data.num_rows * data.num_inputs);
  for (size_t i = 0; i < in.size(); ++i) {
    if (in[i]->size() != data.num_rows) {
      throw Error(source, "column " + Quoted(input_columns[i]) + " has " +
                              std::to_string(in[i]->size()) + " rows, column " +
                              Quoted(output_column) + " has " + std::to_string(data.num_rows));
    }
  }
  for (size_t r = 0; r < data.num_rows; ++r) {
    for (size_t i = 0; i < in.size(); ++i) {
      const double v = (*in[i])[r];
      if (!std::isfinite(v)) {
        throw Error(source, "row " + std::to_string(r + 1) + " of column " +
                                Quoted(input_columns[i]) + " is not finite");
      }
      data.x[r * data.num_inputs + i] = v;
    }
    if (!std::isfinite(y[r])) {
      throw Error(source, "row " + std::to_string(r + 1) + " of column " + Quoted(output_column) +
                              " is not finite");
    }
  }
  data.y = y;
  return data;
}

RegressionData MakeStaticData(const Table& table, const std::vector<std::string>& input_columns,
                              const std::string& output_column, const std::string& source) {
  return MakeStaticData(table.columns, table.values, input_columns, output_column, source);
}

}  // namespace anfis
