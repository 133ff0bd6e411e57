// Numeric tables for generic static fitting (`anfis fit --train <table>`, `anfis eval --table`),
// and the regression data set (inputs matrix plus target) that fitting and evaluation work on.
//
// A table is CSV or whitespace-separated decimal numbers, one row per line, as MATLAB users keep
// training data (Jang's Mackey-Glass files are such tables). The reader decides per file:
//  - separator: the first content line containing a comma makes the file CSV (cells split at
//    commas, blanks around a cell ignored, an empty cell is an error); otherwise cells are split
//    at runs of blanks and tabs;
//  - header: a first content line whose cells are all non-numeric is the header (column names,
//    unique, non-empty); a first line of numbers is data and the columns are named c1 ... cn; a
//    first line mixing names and numbers is rejected (it is either a typo in a header or in data).
// Lines: LF or CRLF, an optional UTF-8 byte order mark, blank lines and lines whose first non-blank
// character is '#' (comments) anywhere. Cells are parsed with std::from_chars (C-locale
// independent); NaN, Inf and out-of-range numbers are rejected. Every error is one anfis::Error
// whose where() is "<file>:<line>:<column>" (1-based; the column counts characters and points at
// the offending cell, or just past the end of the line when a cell is missing), naming the column.
//
// RegressionData is row-major (row r's inputs are contiguous, ready to be passed as the x of the
// runtime forward pass, runtime/sugeno.h) and owns its storage.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace anfis {

struct Table {
  std::vector<std::string> columns;         // names: from the header, or c1 ... cn
  std::vector<std::vector<double>> values;  // values[column][row]; the Table owns them
  bool has_header = false;                  // true when the names came from a header line

  size_t rows() const { return values.empty() ? 0 : values[0].size(); }
  // Index of a column, or -1.
  int IndexOf(const std::string& name) const;
};

struct TableReadOptions {
  // Fewest data rows accepted.
  size_t min_rows = 1;

  bool IsValid(std::string* error) const;
};

// Parses table text; `source` names it in errors ("<source>:<line>:<column>").
Table ParseTable(const std::string& text, const std::string& source,
                 const TableReadOptions& options = {});
Table ReadTable(const std::string& path, const TableReadOptions& options = {});

// CSV with a header line and LF-terminated rows, every number in the shortest form that reads
// back to the same double (so ParseTable(FormatTableCsv(t)) == t bit for bit). Throws Error when
// the names are not writable (empty, duplicate, containing ',', blanks or line breaks, starting
// with '#', or numeric: a numeric name would read back as data), the columns have unequal
// lengths or a value is not finite.
std::string FormatTableCsv(const Table& table);
// Atomic: the file is complete or untouched.
void WriteTableCsv(const std::string& path, const Table& table);

// A regression data set: num_rows samples of num_inputs inputs and one target.
struct RegressionData {
  std::vector<std::string> input_names;  // one per input column of x
  std::string target_name;               // what y is (a column name)
  size_t num_rows = 0;
  size_t num_inputs = 0;
  std::vector<double> x;  // row-major: x[row * num_inputs + input]
  std::vector<double> y;  // [num_rows]

  const double* Row(size_t row) const { return x.data() + row * num_inputs; }
  double X(size_t row, size_t input) const { return x[row * num_inputs + input]; }
};

// The data set of a static map: the named input columns and the output column of a table (or of
// any column-major values, e.g. a Log's). Throws Error(source, ...) naming a missing column, and
// when there are no rows, no inputs, a repeated input or the output among the inputs.
RegressionData MakeStaticData(const std::vector<std::string>& columns,
                              const std::vector<std::vector<double>>& values,
                              const std::vector<std::string>& input_columns,
                              const std::string& output_column, const std::string& source);
RegressionData MakeStaticData(const Table& table, const std::vector<std::string>& input_columns,
                              const std::string& output_column, const std::string& source);

}  // namespace anfis
