#include "anfis/report/summary_plots.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "anfis/core/util/atomic_file.h"
#include "anfis/core/util/error.h"
#include "anfis/core/util/number_format.h"
#include "anfis/report/plot.h"
#include "support/expect_error.h"
#include "support/scratch_dir.h"

namespace anfis {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

// The lines of data block `name` ("$cdf1") without its comment line; empty when it is missing.
std::vector<std::string> BlockLines(const std::string& script, const std::string& name) {
  const std::string start = name + " << EOD\n";
  const size_t begin = script.find(start);
  std::vector<std::string> lines;
  if (begin == std::string::npos) return lines;
  std::istringstream in(script.substr(begin + start.size()));
  std::string line;
  while (std::getline(in, line) && line != "EOD") {
    if (!line.empty() && line[0] != '#') lines.push_back(line);
  }
  return lines;
}

bool Has(const std::string& text, const std::string& what) {
  return text.find(what) != std::string::npos;
}

using Lines = std::vector<std::string>;

// Alarm delays in s of three fault classes, one never detected.
std::vector<CdfSeries> Delays() {
  return {{"h1 offset", {3.0, 1.0, 2.0, 2.0}}, {"q23 clog", {}}, {"u1 stuck", {0.5}}};
}

TEST(CdfPlotTest, StepCornersOfEachSampleInlineAndDeterministic) {
  const PlotScript s = CdfPlotScript(Delays(), "alarm delay (s)");
  // Hull [0.5, 3] widened by 5 % of 2.5 each side.
  EXPECT_EQ(BlockLines(s.body, "$cdf1"),
            (Lines{"0.375 0", "1 0.25", "2 0.75", "3 1", "3.125 1"}));  // the tie at 2 is one step
  EXPECT_EQ(BlockLines(s.body, "$cdf3"), (Lines{"0.375 0", "0.5 1", "3.125 1"}));
  EXPECT_EQ(s.body.find("$cdf2"), std::string::npos);  // the empty sample has no data
  EXPECT_TRUE(Has(s.body, "set xrange [0.375:3.125]\n"));
  EXPECT_TRUE(Has(s.body, "set xlabel 'alarm delay (s)'\n"));
  EXPECT_TRUE(Has(s.body, "$cdf1 using 1:2 with steps lt 1 title 'h1 offset (n = 4)'"));
  EXPECT_TRUE(Has(s.body, "keyentry with steps lt 2 title 'q23 clog (n = 0)'"));
  EXPECT_TRUE(Has(s.body, "$cdf3 using 1:2 with steps lt 3 title 'u1 stuck (n = 1)'"));
  EXPECT_FALSE(Has(s.body, "NaN"));
  EXPECT_FALSE(Has(s.body, "set terminal"));
  EXPECT_FALSE(Has(s.body, "set output"));
  EXPECT_FALSE(Has(s.body, "set title"));
  EXPECT_EQ(s.body, CdfPlotScript(Delays(), "alarm delay (s)").body);
  const PlotOptions defaults;
  EXPECT_EQ(s.width_px, defaults.width_px);
  EXPECT_EQ(s.height_px, defaults.panel_height_px);
}

TEST(CdfPlotTest, RangeStaysAtZeroForNonNegativeSamples) {
  EXPECT_TRUE(Has(CdfPlotScript({{"a", {0.0, 10.0}}}, "t (s)").body, "set xrange [0:10.5]\n"));
  EXPECT_TRUE(Has(CdfPlotScript({{"a", {-1.0, 1.0}}}, "x").body, "set xrange [-1.1:1.1]\n"));
  // One value: +- half of it; a zero: +- 0.5, cut at 0.
  EXPECT_TRUE(Has(CdfPlotScript({{"a", {4.0, 4.0}}}, "x").body, "set xrange [2:6]\n"));
  EXPECT_EQ(BlockLines(CdfPlotScript({{"a", {0.0}}}, "x").body, "$cdf1"),
            (Lines{"0 0", "0 1", "0.5 1"}));
  // Fractions are k / n in shortest form.
  EXPECT_EQ(BlockLines(CdfPlotScript({{"a", {1.0, 2.0, 3.0}}}, "x").body, "$cdf1")[1],
            "1 0.3333333333333333");
}

TEST(CdfPlotTest, OnlyEmptySeriesStillMakeAPlotCommand) {
  PlotOptions o;
  o.title = "delays";
  const PlotScript s = CdfPlotScript({{"a", {}}, {"b", {}}}, "delay (s)", o);
  EXPECT_TRUE(Has(s.body, "set xrange [0:1]\n"));
  EXPECT_TRUE(Has(s.body,
                  "plot NaN notitle, \\\n     keyentry with steps lt 1 title 'a (n = 0)', \\\n"
                  "     keyentry with steps lt 2 title 'b (n = 0)'\n"));
  EXPECT_TRUE(Has(s.body, "set title 'delays' font ',13'\n"));
  EXPECT_EQ(s.height_px, o.panel_height_px + 40);
}

TEST(CdfPlotTest, RejectsNoSeriesBadValuesAndBadOptions) {
  test::ExpectError([] { CdfPlotScript({}, "x"); }, "CdfPlotScript", "no series");
  test::ExpectError(
      [] {
        CdfPlotScript({{"h1", {1.0, kNan}}}, "x");
      },
      "CdfPlotScript", "series 'h1' value[1] is nan");
  PlotOptions o;
  o.width_px = 10;
  test::ExpectError([&] { CdfPlotScript(Delays(), "x", o); }, "PlotOptions", "width_px");
}

TEST(MatrixPlotTest, OneCellPerValueWithItsNumber) {
  const PlotScript s =
      MatrixPlotScript({"none", "h1 offset"}, {"none", "h1 offset", "q23"},
                       {{5.0, 0.0, 1.0}, {2.5, 1.0 / 3.0, 7.0}}, "alarmed class", "true class");
  // column row value "text" text colour; white text on cells above 55 % of [0, 7].
  EXPECT_EQ(BlockLines(s.body, "$matrix"),
            (Lines{"0 0 5 \"5\" 0xffffff", "1 0 0 \"0\" 0x000000", "2 0 1 \"1\" 0x000000",
                   "0 1 2.5 \"2.5\" 0x000000", "1 1 0.3333333333333333 \"0.333\" 0x000000",
                   "2 1 7 \"7\" 0xffffff"}));
  EXPECT_TRUE(Has(s.body, "set xtics ('none' 0, 'h1 offset' 1, 'q23' 2)\n"));
  EXPECT_TRUE(Has(s.body, "set ytics ('none' 0, 'h1 offset' 1)\n"));
  EXPECT_TRUE(Has(s.body, "set xrange [-0.5:2.5]\n"));
  EXPECT_TRUE(Has(s.body, "set yrange [1.5:-0.5]\n"));  // row 0 on top
  EXPECT_TRUE(Has(s.body, "set cbrange [0:7]\n"));
  EXPECT_TRUE(Has(s.body, "set xlabel 'alarmed class'\nset ylabel 'true class'\n"));
  EXPECT_TRUE(Has(s.body, "with boxxyerror fillcolor palette"));
  EXPECT_EQ(s.body, MatrixPlotScript({"none", "h1 offset"}, {"none", "h1 offset", "q23"},
                                     {{5.0, 0.0, 1.0}, {2.5, 1.0 / 3.0, 7.0}}, "alarmed class",
                                     "true class")
                        .body);
}

TEST(MatrixPlotTest, CellTextAndColourScale) {
  auto cells = [](double v) {
    return BlockLines(MatrixPlotScript({"r"}, {"c"}, {{v}}, "x", "y").body, "$matrix").at(0);
  };
  EXPECT_EQ(cells(1234567.0), "0 0 1234567 \"1234567\" 0xffffff");
  EXPECT_EQ(cells(0.0001234), "0 0 0.0001234 \"0.000123\" 0xffffff");
  EXPECT_EQ(cells(-0.0), "0 0 -0 \"0\" 0x000000");
  EXPECT_EQ(cells(0.98765), "0 0 0.98765 \"0.988\" 0xffffff");
  // All zero: the scale is [0, 1]; negative values extend it below 0.
  EXPECT_TRUE(Has(MatrixPlotScript({"a"}, {"b"}, {{0.0}}, "x", "y").body, "set cbrange [0:1]\n"));
  EXPECT_TRUE(Has(MatrixPlotScript({"a", "b"}, {"c"}, {{-2.0}, {3.0}}, "x", "y").body,
                  "set cbrange [-2:3]\n"));
  // Many columns: slanted labels.
  const std::vector<std::string> seven = {"a", "b", "c", "d", "e", "f", "g"};
  EXPECT_TRUE(Has(MatrixPlotScript({"r"}, seven, {std::vector<double>(7, 1.0)}, "x", "y").body,
                  "'g' 6) rotate by 30 right\n"));
}

TEST(MatrixPlotTest, RejectsGridsThatDoNotMatchTheLabels) {
  test::ExpectError([] { MatrixPlotScript({}, {"c"}, {}, "x", "y"); }, "MatrixPlotScript",
                    "at least one row");
  test::ExpectError(
      [] {
        MatrixPlotScript({"a", "b"}, {"c"}, {{1.0}}, "x", "y");
      },
      "MatrixPlotScript", "1 rows for 2 row labels");
  test::ExpectError(
      [] {
        MatrixPlotScript({"a"}, {"c", "d"}, {{1.0}}, "x", "y");
      },
      "MatrixPlotScript", "row 1 has 1 values for 2 column labels");
  test::ExpectError([] { MatrixPlotScript({"a"}, {"c"}, {{kNan}}, "x", "y"); }, "MatrixPlotScript",
                    "row 1 value[0] is nan");
}

// False alarms of two observers over 120 fault-free hours; a third never alarmed.
std::vector<EventSeries> FalseAlarms() {
  return {{"x12", {3.5, 40.0, 97.25}, {1.0, 2.0, 3.0}}, {"x23", {}, {}}, {"x32", {60.0}, {1.0}}};
}

TEST(EventPlotTest, PointsOfEachSeriesAndTheGivenRange) {
  const PlotScript s =
      EventPlotScript(FalseAlarms(), "fault-free time (h)", "false alarm count", {{0.0, 120.0}});
  EXPECT_EQ(BlockLines(s.body, "$events1"), (Lines{"3.5 1", "40 2", "97.25 3"}));
  EXPECT_EQ(BlockLines(s.body, "$events3"), (Lines{"60 1"}));
  EXPECT_EQ(s.body.find("$events2"), std::string::npos);
  EXPECT_TRUE(Has(s.body, "set xrange [0:120]\n"));
  EXPECT_TRUE(Has(s.body, "set yrange [0.9:3.1]\n"));
  EXPECT_TRUE(Has(s.body, "set xlabel 'fault-free time (h)'\nset ylabel 'false alarm count'\n"));
  EXPECT_TRUE(Has(s.body, "$events1 using 1:2 with points lt 1 pt 7 ps 0.8 title 'x12 (n = 3)'"));
  EXPECT_TRUE(Has(s.body, "keyentry with points lt 2 pt 7 ps 0.8 title 'x23 (n = 0)'"));
  EXPECT_EQ(s.body, EventPlotScript(FalseAlarms(), "fault-free time (h)", "false alarm count",
                                    {{0.0, 120.0}})
                        .body);
  // Without a range: the hull of x, widened by 5 % of 93.75 each side.
  EXPECT_TRUE(Has(EventPlotScript(FalseAlarms(), "t (h)", "n").body,
                  "set xrange [" + FormatShortest(3.5 - 0.05 * 93.75) + ":" +
                      FormatShortest(97.25 + 0.05 * 93.75) + "]\n"));
  const PlotScript none = EventPlotScript({{"x12", {}, {}}}, "t (h)", "n", {{0.0, 24.0}});
  EXPECT_TRUE(Has(none.body, "plot NaN notitle, \\\n     keyentry with points"));
  EXPECT_TRUE(Has(none.body, "set yrange [0:1]\n"));
}

TEST(EventPlotTest, RejectsMismatchedSeriesAndBadRanges) {
  test::ExpectError([] { EventPlotScript({}, "x", "y"); }, "EventPlotScript", "no series");
  test::ExpectError(
      [] {
        EventPlotScript({{"a", {1.0, 2.0}, {1.0}}}, "x", "y");
      },
      "EventPlotScript", "2 x and 1 y");
  test::ExpectError(
      [] {
        EventPlotScript({{"a", {1.0}, {kNan}}}, "x", "y");
      },
      "EventPlotScript", "series 'a' y[0] is nan");
  test::ExpectError(
      [] {
        EventPlotScript({{"a", {1.0}, {1.0}}}, "x", "y", {{5.0, 5.0}});
      },
      "EventPlotScript", "lo < hi");
  test::ExpectError(
      [] {
        EventPlotScript({{"a", {1.0}, {1.0}}}, "x", "y", {{0.0, kNan}});
      },
      "EventPlotScript", "lo < hi");
}

class SummaryPlotRenderTest : public test::ScratchDirTest {
 protected:
  SummaryPlotRenderTest() : test::ScratchDirTest("anfis_summary_plots_test_") {}

  // Renders `script` as SVG and PNG; returns the SVG text.
  std::string RenderBoth(const PlotScript& script, const std::string& stem) {
    const std::string svg = (dir_ / (stem + ".svg")).string();
    const std::string png = (dir_ / (stem + ".png")).string();
    RenderPlot(script, svg);
    RenderPlot(script, png);
    const std::string png_bytes = ReadFile(png);
    EXPECT_GT(png_bytes.size(), 100u) << stem;
    EXPECT_EQ(png_bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << stem;
    const std::string svg_text = ReadFile(svg);
    EXPECT_TRUE(Has(svg_text, "<svg")) << stem;
    EXPECT_TRUE(Has(svg_text, "</svg>")) << stem;
    return svg_text;
  }
};

TEST_F(SummaryPlotRenderTest, EveryPlotAsSvgAndPng) {
  // gnuplot is a dependency (scripts/install-deps.sh): its absence is a failure, not a skip.
  ASSERT_TRUE(GnuplotAvailable()) << "gnuplot is not installed (Debian: gnuplot-nox)";
  PlotOptions o;
  o.title = "FDI campaign";
  const std::string cdf = RenderBoth(CdfPlotScript(Delays(), "alarm delay (s)", o), "cdf");
  // The empty series is named in the key.
  EXPECT_TRUE(Has(cdf, "q23 clog (n = 0)"));
  EXPECT_TRUE(Has(cdf, "h1 offset (n = 4)"));
  RenderBoth(CdfPlotScript({{"a", {}}, {"b", {}}}, "alarm delay (s)"), "cdf_empty");
  const std::string matrix = RenderBoth(
      MatrixPlotScript({"none", "h1 offset"}, {"none", "h1 offset", "q23"},
                       {{5.0, 0.0, 1.0}, {2.5, 1.0 / 3.0, 7.0}}, "alarmed class", "true class", o),
      "matrix");
  EXPECT_TRUE(Has(matrix, "0.333"));
  RenderBoth(MatrixPlotScript({"r"}, {"c"}, {{3.0}}, "x", "y"), "matrix_1x1");
  const std::vector<std::string> eight = {"none", "h1+", "h1-", "h2+", "h2-", "h3+", "h3-", "u1"};
  std::vector<std::vector<double>> counts(eight.size(), std::vector<double>(eight.size(), 0.0));
  for (size_t k = 0; k < eight.size(); ++k) counts[k][k] = 10.0 + static_cast<double>(k);
  RenderBoth(MatrixPlotScript(eight, eight, counts, "alarmed class", "true class"), "matrix_8x8");
  const std::string events = RenderBoth(
      EventPlotScript(FalseAlarms(), "fault-free time (h)", "false alarm count", {{0.0, 120.0}}, o),
      "events");
  EXPECT_TRUE(Has(events, "x23 (n = 0)"));
  RenderBoth(EventPlotScript({{"x12", {}, {}}}, "t (h)", "n"), "events_empty");
}

}  // namespace
}  // namespace anfis
