// Progress output of long runs (training iterations, validation campaigns) and the summary table
// printed at their end (issue 3 section 4).
//
// A ProgressReporter tracks `done` of `total` steps of one job ("x23", 100 iterations) and writes
// to a caller-owned FILE* (stderr by default; the reporter never closes it). Three modes:
//  - terminal: one status line redrawn in place with '\r', e.g.
//      x23  iter 12/100  train 0.0123  check 0.0145  elapsed 3.2 s  ETA 24 s
//    at most one redraw per min_redraw_interval_s (the work must not wait on the terminal), and a
//    final line ended by '\n' at Finish();
//  - lines (stderr is not a terminal, CI=true, or a log file): one plain line per line_every
//    steps and one at Finish(), never '\r' or an escape code, so CI logs stay readable;
//  - quiet (--quiet): nothing at all.
// The ETA is elapsed * (total - done) / done: it assumes the remaining steps cost what the done
// ones did on average (an upper bound when training stops early on the checking error).
// The clock and the terminal test are injectable so that tests need neither a tty nor sleeping.
// Update() and Finish() may be called from several threads; each call writes whole lines. Jobs
// running in parallel share one reporter (total = the sum of their steps, the detail naming the
// job): two reporters redrawing the same terminal line would overwrite each other.
//
// SummaryTable formats fixed-width columns with a header and a rule, left-aligned text and
// right-aligned numbers, so that numbers printed with the same decimals line up on the point.
#pragma once

#include <cstddef>
#include <cstdio>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "anfis/core/util/number_format.h"  // FormatFixed of the summary tables

namespace anfis {

enum class ProgressMode {
  kAuto,      // terminal if the stream is a tty and CI is not "true", else lines
  kTerminal,  // redraw one line with '\r'
  kLines,     // sparse plain lines
  kQuiet,     // print nothing
};

// The mode kAuto resolves to: kQuiet when quiet, else kLines when `ci_env` (the value of the
// environment variable CI, nullptr when unset) is "true" or "1", or when !is_terminal, else
// kTerminal.
ProgressMode ChooseProgressMode(bool quiet, bool is_terminal, const char* ci_env);

// ChooseProgressMode with isatty(fileno(stream)) and getenv("CI").
ProgressMode DetectProgressMode(FILE* stream, bool quiet);

struct ProgressOptions {
  // Where output goes; not owned. Null means stderr.
  FILE* stream = nullptr;
  // kAuto: DetectProgressMode(stream, quiet = false) at construction.
  ProgressMode mode = ProgressMode::kAuto;
  // Word before the counter ("iter", "log", "observer").
  std::string unit = "iter";
  // Terminal mode: shortest time between two redraws (s); 0.1 gives at most ~10 per second.
  double min_redraw_interval_s = 0.1;
  // Lines mode: one line per this many steps (>= 1).
  size_t line_every = 10;
  // Monotonic clock in s; empty means std::chrono::steady_clock.
  std::function<double()> clock_s;

  bool IsValid(std::string* error) const;
};

// Remaining time in s estimated from the elapsed time and the fraction done; nullopt when
// nothing is done yet or the total is unknown (0). 0 when done >= total.
std::optional<double> EstimateRemainingSeconds(double elapsed_s, size_t done, size_t total);

// A short duration: "0.4 s", "3.2 s" below 10 s, "24 s" below 60 s, "4 min 05 s" below an hour,
// "2 h 07 min" beyond. Negative or non-finite input prints as "--".
std::string FormatDuration(double seconds);

class ProgressReporter {
 public:
  // `label` names the job ("x23"); `total` is the number of steps, 0 when unknown. The clock
  // starts now. Throws Error when !options.IsValid().
  ProgressReporter(std::string label, size_t total, ProgressOptions options = {});
  // Finishes with an empty message if Finish() was not called, so a terminal line is never left
  // without its '\n'.
  ~ProgressReporter();
  ProgressReporter(const ProgressReporter&) = delete;
  ProgressReporter& operator=(const ProgressReporter&) = delete;

  // `done` steps are complete; `detail` is appended after the counter ("train 0.0123  check
  // 0.0145"). Prints according to the mode; returns whether it printed.
  bool Update(size_t done, const std::string& detail = "");
  // The final line: "<label>  <unit> <done>/<total>  <message>  elapsed <t>", ended by '\n'
  // (nothing in quiet mode). Later calls do nothing.
  void Finish(const std::string& message = "");

  ProgressMode mode() const { return mode_; }
  // Seconds since construction on the reporter's clock.
  double ElapsedSeconds() const;
  // The status text for `done` steps at `elapsed_s` (no '\r', no '\n'), as Update prints it.
  std::string StatusLine(size_t done, const std::string& detail, double elapsed_s) const;

 private:
  double Now() const;
  void WriteTerminalLine(const std::string& text, bool final_line);

  std::string label_;
  size_t total_;
  ProgressOptions options_;
  FILE* stream_;
  ProgressMode mode_;
  double start_s_;
  mutable std::mutex mutex_;
  std::optional<double> last_draw_s_;  // terminal: time of the last redraw
  size_t last_line_done_ = 0;          // lines: `done` at the last printed line
  size_t last_done_ = 0;
  std::string last_detail_;
  size_t drawn_width_ = 0;  // terminal: characters on the current line
  bool finished_ = false;
};

// "train 0.0123  check 0.0145": the detail of a training iteration (RMSE in the output's unit,
// four significant decimals; a negative check RMSE means "no checking data" and is left out).
std::string TrainingDetail(double train_rmse, double check_rmse);

class SummaryTable {
 public:
  enum class Align { kLeft, kRight };
  struct Column {
    std::string header;
    Align align = Align::kRight;
  };

  // Throws Error when there are no columns.
  explicit SummaryTable(std::vector<Column> columns);

  // Throws Error when cells.size() != number of columns or a cell contains a line break.
  void AddRow(std::vector<std::string> cells);
  size_t rows() const { return rows_.size(); }

  // Header, a rule of '-', then the rows; columns separated by two spaces, each as wide as its
  // widest cell, no trailing blanks; every line ends with '\n'.
  std::string Format() const;
  // The same table as Markdown (for reports): '|' separated, alignment in the rule row ("---",
  // "--:"), cells padded to the column width (kPadded, for reading as text) or not (kCompact,
  // "| a | b |", for tables too wide to read unrendered).
  enum class MarkdownLayout { kPadded, kCompact };
  std::string FormatMarkdown(MarkdownLayout layout = MarkdownLayout::kPadded) const;
  // Writes Format() to `stream` (stderr when null).
  void Print(FILE* stream) const;

 private:
  std::vector<size_t> Widths() const;

  std::vector<Column> columns_;
  std::vector<std::vector<std::string>> rows_;
};

}  // namespace anfis
