#include "anfis/report/progress.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <utility>

#include "anfis/core/util/error.h"

namespace anfis {
namespace {

double SteadySeconds() {
  using Clock = std::chrono::steady_clock;
  return std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
}

// Display width of UTF-8 text: code points, not bytes, so "x̂23" pads like "x23" plus one.
size_t DisplayWidth(const std::string& text) {
  size_t width = 0;
  for (const char ch : text) {
    if ((static_cast<unsigned char>(ch) & 0xC0u) != 0x80u) ++width;
  }
  return width;
}

void AppendPadded(std::string* out, const std::string& cell, size_t width,
                  SummaryTable::Align align) {
  const size_t pad = width - DisplayWidth(cell);
  if (align == SummaryTable::Align::kRight) out->append(pad, ' ');
  out->append(cell);
  if (align == SummaryTable::Align::kLeft) out->append(pad, ' ');
}

void TrimTrailingBlanks(std::string* line) {
  while (!line->empty() && line->back() == ' ') line->pop_back();
}

}  // namespace

ProgressMode ChooseProgressMode(bool quiet, bool is_terminal, const char* ci_env) {
  if (quiet) return ProgressMode::kQuiet;
  const bool ci =
      ci_env != nullptr && (std::strcmp(ci_env, "true") == 0 || std::strcmp(ci_env, "1") == 0);
  if (ci || !is_terminal) return ProgressMode::kLines;
  return ProgressMode::kTerminal;
}

ProgressMode DetectProgressMode(FILE* stream, bool quiet) {
  if (stream == nullptr) stream = stderr;
  const int fd = ::fileno(stream);
  const bool is_terminal = fd >= 0 && ::isatty(fd) == 1;
  return ChooseProgressMode(quiet, is_terminal, std::getenv("CI"));
}

bool ProgressOptions::IsValid(std::string* error) const {
  auto fail = [error](const char* what) {
    if (error != nullptr) *error = what;
    return false;
  };
  if (!(std::isfinite(min_redraw_interval_s) && min_redraw_interval_s >= 0.0)) {
    return fail("min_redraw_interval_s must be finite and >= 0");
  }
  if (line_every < 1) return fail("line_every must be >= 1");
  if (unit.find_first_of("\r\n") != std::string::npos) return fail("unit must be one line");
  return true;
}

std::optional<double> EstimateRemainingSeconds(double elapsed_s, size_t done, size_t total) {
  if (total == 0 || done == 0 || !std::isfinite(elapsed_s) || elapsed_s < 0.0) return std::nullopt;
  if (done >= total) return 0.0;
  return elapsed_s * static_cast<double>(total - done) / static_cast<double>(done);
}

std::string FormatDuration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0.0) return "--";
  if (seconds < 9.95) return FormatFixed(seconds, 1) + " s";
  if (seconds < 59.5) return FormatFixed(seconds, 0) + " s";
  char buffer[64];
  const long long whole = std::llround(seconds);
  if (whole < 3600) {
    std::snprintf(buffer, sizeof buffer, "%lld min %02lld s", whole / 60, whole % 60);
  } else {
    const long long minutes = (whole + 30) / 60;
    std::snprintf(buffer, sizeof buffer, "%lld h %02lld min", minutes / 60, minutes % 60);
  }
  return buffer;
}

std::string TrainingDetail(double train_rmse, double check_rmse) {
  std::string detail = "train " + FormatFixed(train_rmse, 4);
  if (!(check_rmse < 0.0)) detail += "  check " + FormatFixed(check_rmse, 4);
  return detail;
}

// --- ProgressReporter.

ProgressReporter::ProgressReporter(std::string label, size_t total, ProgressOptions options)
    : label_(std::move(label)), total_(total), options_(std::move(options)) {
  std::string error;
  if (!options_.IsValid(&error)) throw Error("ProgressOptions", error);
  if (label_.find_first_of("\r\n") != std::string::npos) {
    throw Error("ProgressReporter", "label must be one line");
  }
  stream_ = options_.stream != nullptr ? options_.stream : stderr;
  mode_ = options_.mode == ProgressMode::kAuto ? DetectProgressMode(stream_, false) : options_.mode;
  start_s_ = Now();
}

ProgressReporter::~ProgressReporter() {
  // A destructor must not throw; output errors are not worth terminating for.
  try {
    Finish();
  } catch (...) {
  }
}

double ProgressReporter::Now() const {
  return options_.clock_s ? options_.clock_s() : SteadySeconds();
}

double ProgressReporter::ElapsedSeconds() const { return Now() - start_s_; }

std::string ProgressReporter::StatusLine(size_t done, const std::string& detail,
                                         double elapsed_s) const {
  std::string line = label_;
  if (!line.empty()) line += "  ";
  line += options_.unit + " " + std::to_string(done);
  if (total_ > 0) line += "/" + std::to_string(total_);
  if (!detail.empty()) line += "  " + detail;
  line += "  elapsed " + FormatDuration(elapsed_s);
  if (total_ > 0) {
    const std::optional<double> eta = EstimateRemainingSeconds(elapsed_s, done, total_);
    line += "  ETA " + (eta ? FormatDuration(*eta) : std::string("--"));
  }
  return line;
}

void ProgressReporter::WriteTerminalLine(const std::string& text, bool final_line) {
  std::string out = "\r" + text;
  const size_t width = DisplayWidth(text);
  // Blank out what a longer previous line left behind; spaces, not an erase escape, work on
  // every terminal.
  if (width < drawn_width_) out.append(drawn_width_ - width, ' ');
  if (final_line) out += '\n';
  drawn_width_ = final_line ? 0 : width;
  std::fputs(out.c_str(), stream_);
  std::fflush(stream_);
}

bool ProgressReporter::Update(size_t done, const std::string& detail) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (finished_) return false;
  last_done_ = done;
  last_detail_ = detail;
  switch (mode_) {
    case ProgressMode::kQuiet:
    case ProgressMode::kAuto:
      return false;
    case ProgressMode::kTerminal: {
      const double now = Now();
      if (last_draw_s_ && now - *last_draw_s_ < options_.min_redraw_interval_s) return false;
      last_draw_s_ = now;
      WriteTerminalLine(StatusLine(done, detail, now - start_s_), false);
      return true;
    }
    case ProgressMode::kLines: {
      if (done < last_line_done_ + options_.line_every) return false;
      last_line_done_ = done;
      const std::string line = StatusLine(done, detail, Now() - start_s_) + "\n";
      std::fputs(line.c_str(), stream_);
      std::fflush(stream_);
      return true;
    }
  }
  return false;
}

void ProgressReporter::Finish(const std::string& message) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (finished_) return;
  finished_ = true;
  if (mode_ != ProgressMode::kTerminal && mode_ != ProgressMode::kLines) return;
  std::string line = label_;
  if (!line.empty()) line += "  ";
  line += options_.unit + " " + std::to_string(last_done_);
  if (total_ > 0) line += "/" + std::to_string(total_);
  const std::string& detail = message.empty() ? last_detail_ : message;
  if (!detail.empty()) line += "  " + detail;
  line += "  elapsed " + FormatDuration(Now() - start_s_);
  if (mode_ == ProgressMode::kTerminal) {
    WriteTerminalLine(line, true);
  } else {
    line += '\n';
    std::fputs(line.c_str(), stream_);
    std::fflush(stream_);
  }
}

// --- SummaryTable.

SummaryTable::SummaryTable(std::vector<Column> columns) : columns_(std::move(columns)) {
  if (columns_.empty()) throw Error("summary table", "a table needs at least one column");
  for (const Column& c : columns_) {
    if (c.header.find_first_of("\r\n") != std::string::npos) {
      throw Error("summary table", "header '" + c.header + "' contains a line break");
    }
  }
}

void SummaryTable::AddRow(std::vector<std::string> cells) {
  if (cells.size() != columns_.size()) {
    throw Error("summary table", "row " + std::to_string(rows_.size() + 1) + " has " +
                                     std::to_string(cells.size()) + " cells, the table has " +
                                     std::to_string(columns_.size()) + " columns");
  }
  for (const std::string& cell : cells) {
    if (cell.find_first_of("\r\n") != std::string::npos) {
      throw Error("summary table",
                  "row " + std::to_string(rows_.size() + 1) + ": a cell contains a line break");
    }
  }
  rows_.push_back(std::move(cells));
}

std::vector<size_t> SummaryTable::Widths() const {
  std::vector<size_t> widths(columns_.size());
  for (size_t c = 0; c < columns_.size(); ++c) {
    widths[c] = DisplayWidth(columns_[c].header);
    for (const auto& row : rows_) widths[c] = std::max(widths[c], DisplayWidth(row[c]));
  }
  return widths;
}

std::string SummaryTable::Format() const {
  const std::vector<size_t> widths = Widths();
  std::string out;
  auto append_line = [&](const std::vector<std::string>& cells) {
    std::string line;
    for (size_t c = 0; c < cells.size(); ++c) {
      if (c > 0) line += "  ";
      AppendPadded(&line, cells[c], widths[c], columns_[c].align);
    }
    TrimTrailingBlanks(&line);
    out += line + "\n";
  };
  std::vector<std::string> header;
  std::vector<std::string> rule;
  for (size_t c = 0; c < columns_.size(); ++c) {
    header.push_back(columns_[c].header);
    rule.push_back(std::string(widths[c], '-'));
  }
  append_line(header);
  append_line(rule);
  for (const auto& row : rows_) append_line(row);
  return out;
}

std::string SummaryTable::FormatMarkdown(MarkdownLayout layout) const {
  // A Markdown rule cell needs at least three characters ("--:"); compact cells are not padded.
  std::vector<size_t> widths =
      layout == MarkdownLayout::kCompact ? std::vector<size_t>(columns_.size(), 3) : Widths();
  for (size_t& w : widths) w = std::max<size_t>(w, 3);
  const bool pad = layout == MarkdownLayout::kPadded;
  std::string out;
  auto append_line = [&](const std::vector<std::string>& cells) {
    std::string line = "|";
    for (size_t c = 0; c < cells.size(); ++c) {
      line += " ";
      if (pad) {
        AppendPadded(&line, cells[c], widths[c], columns_[c].align);
      } else {
        line += cells[c];
      }
      line += " |";
    }
    out += line + "\n";
  };
  std::vector<std::string> header;
  for (const Column& c : columns_) header.push_back(c.header);
  append_line(header);
  std::string rule = "|";
  for (size_t c = 0; c < columns_.size(); ++c) {
    const bool right = columns_[c].align == Align::kRight;
    rule += " " + std::string(widths[c] - 1, '-') + (right ? ":" : "-") + " |";
  }
  out += rule + "\n";
  for (const auto& row : rows_) append_line(row);
  return out;
}

void SummaryTable::Print(FILE* stream) const {
  if (stream == nullptr) stream = stderr;
  std::fputs(Format().c_str(), stream);
  std::fflush(stream);
}

}  // namespace anfis
