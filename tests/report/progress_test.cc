#include "anfis/report/progress.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "anfis/core/util/error.h"

namespace anfis {
namespace {

// An in-memory FILE* whose text the test can read back.
class Capture {
 public:
  Capture() : stream_(open_memstream(&buffer_, &size_)) {}
  ~Capture() {
    if (stream_ != nullptr) std::fclose(stream_);
    std::free(buffer_);
  }
  FILE* stream() { return stream_; }
  std::string Text() {
    std::fflush(stream_);
    return std::string(buffer_, size_);
  }

 private:
  char* buffer_ = nullptr;
  size_t size_ = 0;
  FILE* stream_;
};

// A clock the test moves by hand.
struct FakeClock {
  double now_s = 100.0;
  std::function<double()> Function() {
    return [this] { return now_s; };
  }
};

size_t Count(const std::string& text, char ch) {
  size_t n = 0;
  for (const char c : text) n += c == ch ? 1 : 0;
  return n;
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

ProgressOptions Options(Capture* capture, FakeClock* clock, ProgressMode mode) {
  ProgressOptions o;
  o.stream = capture->stream();
  o.mode = mode;
  o.clock_s = clock->Function();
  return o;
}

TEST(ProgressModeTest, QuietWinsThenCiThenTerminal) {
  EXPECT_EQ(ChooseProgressMode(true, true, nullptr), ProgressMode::kQuiet);
  EXPECT_EQ(ChooseProgressMode(true, false, "true"), ProgressMode::kQuiet);
  EXPECT_EQ(ChooseProgressMode(false, true, nullptr), ProgressMode::kTerminal);
  EXPECT_EQ(ChooseProgressMode(false, true, "false"), ProgressMode::kTerminal);
  EXPECT_EQ(ChooseProgressMode(false, true, "true"), ProgressMode::kLines);
  EXPECT_EQ(ChooseProgressMode(false, true, "1"), ProgressMode::kLines);
  EXPECT_EQ(ChooseProgressMode(false, false, nullptr), ProgressMode::kLines);
}

TEST(ProgressModeTest, AMemoryStreamIsNotATerminal) {
  Capture capture;
  EXPECT_EQ(DetectProgressMode(capture.stream(), false), ProgressMode::kLines);
  EXPECT_EQ(DetectProgressMode(capture.stream(), true), ProgressMode::kQuiet);
  ProgressOptions o;
  o.stream = capture.stream();
  ProgressReporter reporter("x23", 10, o);
  EXPECT_EQ(reporter.mode(), ProgressMode::kLines);
}

TEST(EtaTest, RemainingTimeScalesWithTheFractionLeft) {
  // 25 of 100 steps in 10 s: 75 more at 0.4 s each.
  ASSERT_TRUE(EstimateRemainingSeconds(10.0, 25, 100).has_value());
  EXPECT_DOUBLE_EQ(*EstimateRemainingSeconds(10.0, 25, 100), 75 * 0.4);
  EXPECT_DOUBLE_EQ(*EstimateRemainingSeconds(3.0, 12, 100), 3.0 / 12.0 * 88.0);
  EXPECT_DOUBLE_EQ(*EstimateRemainingSeconds(5.0, 100, 100), 0.0);
  EXPECT_DOUBLE_EQ(*EstimateRemainingSeconds(5.0, 120, 100), 0.0);
  EXPECT_FALSE(EstimateRemainingSeconds(5.0, 0, 100).has_value());
  EXPECT_FALSE(EstimateRemainingSeconds(5.0, 10, 0).has_value());
  EXPECT_FALSE(EstimateRemainingSeconds(-1.0, 10, 100).has_value());
}

TEST(FormatTest, DurationsReadLikeAPersonWouldSayThem) {
  EXPECT_EQ(FormatDuration(0.44), "0.4 s");
  EXPECT_EQ(FormatDuration(3.21), "3.2 s");
  EXPECT_EQ(FormatDuration(24.4), "24 s");
  EXPECT_EQ(FormatDuration(4 * 60 + 5), "4 min 05 s");
  EXPECT_EQ(FormatDuration(2 * 3600 + 7 * 60 + 10), "2 h 07 min");
  EXPECT_EQ(FormatDuration(-1.0), "--");
  EXPECT_EQ(FormatDuration(HUGE_VAL), "--");
}

TEST(FormatTest, FixedDecimals) {
  EXPECT_EQ(FormatFixed(0.0123456, 4), "0.0123");
  EXPECT_EQ(FormatFixed(1234.5, 1), "1234.5");
  EXPECT_EQ(FormatFixed(2.5, 0), "2");  // round half to even, as printf does
  EXPECT_EQ(FormatFixed(-1e-9, 4), "0.0000");
  EXPECT_EQ(FormatFixed(-0.25, 2), "-0.25");
  EXPECT_EQ(FormatFixed(std::nan(""), 3), "nan");
  EXPECT_EQ(TrainingDetail(0.0123, 0.0145), "train 0.0123  check 0.0145");
  EXPECT_EQ(TrainingDetail(0.5, -1.0), "train 0.5000");
}

TEST(ProgressReporterTest, StatusLineHasCounterRmseElapsedAndEta) {
  Capture capture;
  FakeClock clock;
  ProgressReporter reporter("x23", 100, Options(&capture, &clock, ProgressMode::kTerminal));
  // 12 of 100 in 3.0 s: 88 * 0.25 s = 22 s to go.
  EXPECT_EQ(reporter.StatusLine(12, TrainingDetail(0.0123, 0.0145), 3.0),
            "x23  iter 12/100  train 0.0123  check 0.0145  elapsed 3.0 s  ETA 22 s");
  EXPECT_EQ(reporter.StatusLine(0, "", 0.0), "x23  iter 0/100  elapsed 0.0 s  ETA --");
}

TEST(ProgressReporterTest, UnknownTotalShowsNoEta) {
  Capture capture;
  FakeClock clock;
  ProgressOptions o = Options(&capture, &clock, ProgressMode::kLines);
  o.unit = "log";
  ProgressReporter reporter("campaign", 0, o);
  EXPECT_EQ(reporter.StatusLine(7, "", 2.0), "campaign  log 7  elapsed 2.0 s");
}

TEST(ProgressReporterTest, TerminalModeRedrawsInPlaceAndThrottles) {
  Capture capture;
  FakeClock clock;
  ProgressReporter reporter("x23", 1000, Options(&capture, &clock, ProgressMode::kTerminal));
  // 1000 updates 1 ms apart: 1 s of work at >= 0.1 s between redraws is at most 11 redraws.
  size_t printed = 0;
  for (size_t k = 1; k <= 1000; ++k) {
    clock.now_s += 0.001;
    printed += reporter.Update(k, TrainingDetail(1.0 / static_cast<double>(k), -1.0)) ? 1 : 0;
  }
  const std::string during = capture.Text();
  EXPECT_GE(printed, 9u);
  EXPECT_LE(printed, 11u);
  EXPECT_EQ(Count(during, '\r'), printed);
  EXPECT_EQ(Count(during, '\n'), 0u);  // one line, redrawn
  reporter.Finish("best check 0.0145");
  const std::string after = capture.Text();
  EXPECT_EQ(Count(after, '\r'), printed + 1);
  ASSERT_FALSE(after.empty());
  EXPECT_EQ(after.back(), '\n');
  const std::string final_line = after.substr(after.rfind('\r') + 1);
  EXPECT_EQ(final_line.rfind("x23  iter 1000/1000  best check 0.0145  elapsed 1.0 s", 0), 0u)
      << final_line;
  // Finish is final: nothing more is written.
  EXPECT_FALSE(reporter.Update(5, ""));
  reporter.Finish("again");
  EXPECT_EQ(capture.Text(), after);
}

TEST(ProgressReporterTest, TerminalModeBlanksTheRestOfALongerPreviousLine) {
  Capture capture;
  FakeClock clock;
  ProgressReporter reporter("x23", 10, Options(&capture, &clock, ProgressMode::kTerminal));
  ASSERT_TRUE(reporter.Update(1, "a long detail that will not be repeated"));
  const size_t first = capture.Text().size() - 1;  // without the '\r'
  clock.now_s += 1.0;
  ASSERT_TRUE(reporter.Update(2, "short"));
  const std::string text = capture.Text();
  const std::string second = text.substr(text.rfind('\r') + 1);
  EXPECT_EQ(second.size(), first);
  EXPECT_EQ(second.find_last_not_of(' ') + 1, reporter.StatusLine(2, "short", 1.0).size());
}

TEST(ProgressReporterTest, DestructorEndsTheTerminalLine) {
  Capture capture;
  FakeClock clock;
  {
    ProgressReporter reporter("x12", 4, Options(&capture, &clock, ProgressMode::kTerminal));
    reporter.Update(1, "");
  }
  const std::string text = capture.Text();
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n');
}

TEST(ProgressReporterTest, LineModeIsSparseAndPlain) {
  Capture capture;
  FakeClock clock;
  ProgressOptions o = Options(&capture, &clock, ProgressMode::kLines);
  o.line_every = 10;
  ProgressReporter reporter("x31", 25, o);
  size_t printed = 0;
  for (size_t k = 1; k <= 25; ++k) {
    clock.now_s += 0.4;
    printed += reporter.Update(k, TrainingDetail(0.1, 0.2)) ? 1 : 0;
  }
  reporter.Finish();
  const std::string text = capture.Text();
  EXPECT_EQ(printed, 2u);  // at 10 and 20
  EXPECT_EQ(text.find('\r'), std::string::npos);
  EXPECT_EQ(text.find('\x1b'), std::string::npos);
  const std::vector<std::string> lines = Lines(text);
  ASSERT_EQ(lines.size(), 3u);
  // 10 steps in 4 s, 15 to go at 0.4 s each.
  EXPECT_EQ(lines[0], "x31  iter 10/25  train 0.1000  check 0.2000  elapsed 4.0 s  ETA 6.0 s");
  EXPECT_EQ(lines[1].rfind("x31  iter 20/25", 0), 0u);
  // The final line repeats the last detail when Finish has no message.
  EXPECT_EQ(lines[2], "x31  iter 25/25  train 0.1000  check 0.2000  elapsed 10 s");
}

TEST(ProgressReporterTest, QuietPrintsNothing) {
  Capture capture;
  FakeClock clock;
  {
    ProgressReporter reporter("x21", 5, Options(&capture, &clock, ProgressMode::kQuiet));
    for (size_t k = 1; k <= 5; ++k) {
      clock.now_s += 1.0;
      EXPECT_FALSE(reporter.Update(k, "train 1"));
    }
    reporter.Finish("done");
  }
  EXPECT_EQ(capture.Text(), "");
}

TEST(ProgressReporterTest, LinesFromSeveralThreadsStayWhole) {
  Capture capture;
  ProgressOptions o;
  o.stream = capture.stream();
  o.mode = ProgressMode::kLines;
  o.line_every = 1;
  ProgressReporter reporter("all", 400, o);
  std::vector<std::thread> threads;
  for (int t = 0; t < 2; ++t) {
    threads.emplace_back([&reporter, t] {
      for (size_t k = 0; k < 200; ++k) reporter.Update(2 * k + static_cast<size_t>(t) + 1, "x");
    });
  }
  for (auto& th : threads) th.join();
  for (const std::string& line : Lines(capture.Text())) {
    EXPECT_EQ(line.rfind("all  iter ", 0), 0u) << line;
  }
}

TEST(ProgressOptionsTest, RejectsNonsense) {
  ProgressOptions o;
  std::string error;
  EXPECT_TRUE(o.IsValid(&error));
  o.line_every = 0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("line_every"), std::string::npos);
  o = ProgressOptions{};
  o.min_redraw_interval_s = -0.1;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_THROW(ProgressReporter("x", 1, o), Error);
}

SummaryTable ObserverTable() {
  SummaryTable table({{"observer", SummaryTable::Align::kLeft},
                      {"rules"},
                      {"params"},
                      {"train RMSE (cm)"},
                      {"free-run RMSE (cm)"},
                      {"time"}});
  table.AddRow({"x12", "20", "200", FormatFixed(0.01234, 4), FormatFixed(0.412, 4), "3.2 s"});
  table.AddRow({"x̂23", "8", "80", FormatFixed(0.5, 4), FormatFixed(12.25, 4), "1 min 02 s"});
  table.AddRow({"x31_long_name", "112", "1456", FormatFixed(0.1, 4), FormatFixed(0.6, 4), "24 s"});
  return table;
}

// Characters (code points) before byte offset `pos`.
size_t Column(const std::string& line, size_t pos) {
  size_t n = 0;
  for (size_t i = 0; i < pos; ++i) n += (static_cast<unsigned char>(line[i]) & 0xC0u) != 0x80u;
  return n;
}

TEST(TableTest, ColumnsAlignTextLeftAndNumbersOnTheRight) {
  const std::vector<std::string> lines = Lines(ObserverTable().Format());
  ASSERT_EQ(lines.size(), 5u);  // header, rule, 3 rows
  EXPECT_EQ(lines[0].rfind("observer", 0), 0u);
  EXPECT_EQ(lines[1].find_first_not_of("- "), std::string::npos);
  // Right-aligned last column: every line ends in the same character column.
  for (const std::string& line : lines) {
    EXPECT_EQ(Column(line, line.size()), Column(lines[0], lines[0].size())) << line;
    EXPECT_NE(line.back(), ' ');
  }
  // Numbers with four decimals line up on the point: "0.0123", "0.5000", "0.1000" end in the
  // header's column, so their points are in one column too.
  const size_t header_end = Column(lines[0], lines[0].find("train RMSE (cm)") + 15);
  for (size_t r = 2; r < lines.size(); ++r) {
    const std::string& line = lines[r];
    const size_t point = line.find('.');
    ASSERT_NE(point, std::string::npos);
    EXPECT_EQ(Column(line, point) + 5, header_end) << line;
  }
  // The widest name sets the first column: "x31_long_name" plus the two-blank separator.
  EXPECT_EQ(lines[4].substr(0, 15), "x31_long_name  ");
  EXPECT_EQ(lines[2].substr(0, 15), "x12            ");
}

TEST(TableTest, MarkdownMarksRightAlignedColumns) {
  const std::vector<std::string> lines = Lines(ObserverTable().FormatMarkdown());
  ASSERT_EQ(lines.size(), 5u);
  EXPECT_EQ(lines[1].rfind("| ------------- | ----: |", 0), 0u) << lines[1];
  for (const std::string& line : lines) {
    EXPECT_EQ(Column(line, line.size()), Column(lines[0], lines[0].size())) << line;
  }
}

TEST(TableTest, PrintWritesTheFormattedTable) {
  Capture capture;
  const SummaryTable table = ObserverTable();
  table.Print(capture.stream());
  EXPECT_EQ(capture.Text(), table.Format());
}

TEST(TableTest, RejectsRaggedRows) {
  SummaryTable table({{"a"}, {"b"}});
  EXPECT_THROW(table.AddRow({"1"}), Error);
  EXPECT_THROW(table.AddRow({"1", "2\n3"}), Error);
  EXPECT_THROW(SummaryTable({}), Error);
  table.AddRow({"1", "2"});
  EXPECT_EQ(table.rows(), 1u);
}

}  // namespace
}  // namespace anfis
