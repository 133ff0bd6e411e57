// Private to core/src: the line and cell handling shared by the rig-log reader (log.cc) and the
// table reader (table.cc), so that both report places ("file:line:column") the same way.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace anfis::internal {

inline bool IsBlankChar(char c) { return c == ' ' || c == '\t' || c == '\r'; }

// "<source>:<line>:<column>", the `where` of a reader's errors.
inline std::string Where(const std::string& source, size_t line, size_t column) {
  return source + ":" + std::to_string(line) + ":" + std::to_string(column);
}

inline std::string Quoted(std::string_view s) { return "\"" + std::string(s) + "\""; }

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

}  // namespace anfis::internal
