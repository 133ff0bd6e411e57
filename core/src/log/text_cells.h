// Private to core/src: the line and cell handling shared by the rig-log reader (log.cc) and the
// table reader (table.cc), so that both report places ("file:line:column") the same way.
#pragma once

#include <charconv>
#include <cmath>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "anfis/core/util/number_format.h"

namespace anfis::internal {

inline bool IsBlankChar(char c) { return c == ' ' || c == '\t' || c == '\r'; }

// "<source>:<line>:<column>", the `where` of a reader's errors.
inline std::string Where(const std::string& source, size_t line, size_t column) {
  return source + ":" + std::to_string(line) + ":" + std::to_string(column);
}

struct Cell {
  std::string_view text;  // without surrounding blanks
  size_t column;          // 1-based character column of the text (of the cell if blank)
};

// Splits one line (without its line end) at commas.
inline void SplitCsvCells(std::string_view line, std::vector<Cell>* cells) {
  cells->clear();
  size_t start = 0;
  for (;;) {
    const size_t comma = line.find(',', start);
    const size_t end = comma == std::string_view::npos ? line.size() : comma;
    size_t b = start, e = end;
    while (b < e && IsBlankChar(line[b])) ++b;
    while (e > b && IsBlankChar(line[e - 1])) --e;
    cells->push_back({line.substr(b, e - b), (b < e ? b : start) + 1});
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
}

enum class NumberStatus { kOk, kNotANumber, kOutOfRange, kNotFinite };

// Parses a decimal number (optional sign, digits with optional point, optional exponent) with
// std::from_chars, which ignores the C locale; "nan", "inf" and "infinity" parse and are then
// kNotFinite.
inline NumberStatus ParseNumber(std::string_view text, double* value) {
  std::string_view digits = text;
  if (digits.size() > 1 && digits[0] == '+' && digits[1] != '-') digits.remove_prefix(1);
  const char* first = digits.data();
  const char* last = first + digits.size();
  const std::from_chars_result r = std::from_chars(first, last, *value);
  if (text.empty() || r.ec == std::errc::invalid_argument || r.ptr != last) {
    return NumberStatus::kNotANumber;
  }
  if (r.ec == std::errc::result_out_of_range) return NumberStatus::kOutOfRange;
  if (!std::isfinite(*value)) return NumberStatus::kNotFinite;
  return NumberStatus::kOk;
}

// "column 3 \"h2_cm\"" for messages.
inline std::string ColumnLabel(const std::vector<std::string>& columns, size_t c) {
  return "column " + std::to_string(c + 1) + " " + Quoted(columns[c]);
}

// Takes the next content line off *rest: advances *line_no over every line read, drops a trailing
// '\r', skips blank lines and '#' comment lines. Returns false when *rest holds no content line.
inline bool NextContentLine(std::string_view* rest, size_t* line_no, std::string_view* line) {
  while (!rest->empty()) {
    const size_t nl = rest->find('\n');
    std::string_view l = rest->substr(0, nl);
    rest->remove_prefix(nl == std::string_view::npos ? rest->size() : nl + 1);
    ++*line_no;
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
    const size_t first = l.find_first_not_of(" \t\r");
    if (first == std::string_view::npos || l[first] == '#') continue;  // blank or comment
    *line = l;
    return true;
  }
  return false;
}

}  // namespace anfis::internal
