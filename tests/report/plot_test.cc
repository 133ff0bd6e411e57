#include "anfis/report/plot.h"

#include <dirent.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "anfis/core/log/log.h"
#include "anfis/core/model/anfis_model.h"
#include "anfis/core/model/model_json.h"
#include "anfis/core/util/atomic_file.h"
#include "anfis/core/util/error.h"

namespace anfis {
namespace {

// The rows of data block `name` ("$input1"), each split into numbers; the comment line skipped.
std::vector<std::vector<double>> DataBlock(const std::string& script, const std::string& name) {
  const std::string start = name + " << EOD\n";
  const size_t begin = script.find(start);
  EXPECT_NE(begin, std::string::npos) << name;
  std::vector<std::vector<double>> rows;
  if (begin == std::string::npos) return rows;
  std::istringstream in(script.substr(begin + start.size()));
  std::string line;
  while (std::getline(in, line) && line != "EOD") {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream cells(line);
    std::vector<double> row;
    std::string cell;
    while (cells >> cell) row.push_back(std::strtod(cell.c_str(), nullptr));
    rows.push_back(row);
  }
  return rows;
}

size_t CountLinesStartingWith(const std::string& text, const std::string& prefix) {
  size_t n = 0;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) n += line.rfind(prefix, 0) == 0 ? 1 : 0;
  return n;
}

// Two inputs on different scales: input 1 (h2_cm, z = (x - 30) / 15) with a Gaussian and a bell,
// input 2 (u1_pct, identity scaling) with three Gaussians.
AnfisModel TwoInputModel() {
  AnfisModel m = AnfisModel::Grid({{"h2_cm", "", 0}, {"u1_pct", "", 0}}, {2, 3});
  m.set_name("demo");
  m.set_output("q23_cm3_s");
  m.set_scaling(0, 30.0, 15.0);
  m.set_mf(0, 0, MembershipFunction::Gaussian(-1.0, 0.85));
  m.set_mf(0, 1, MembershipFunction::Bell(0.5, 2.0, 1.0));
  m.set_mf(1, 0, MembershipFunction::Gaussian(0.0, 20.0));
  m.set_mf(1, 1, MembershipFunction::Gaussian(50.0, 20.0));
  m.set_mf(1, 2, MembershipFunction::Gaussian(100.0, 20.0));
  m.Validate();
  return m;
}

// The MF formulas written out independently of runtime/membership.h.
double Gauss(double z, double c, double sigma) {
  const double d = (z - c) / sigma;
  return std::exp(-0.5 * d * d);
}
double Bell(double z, double a, double b, double c) {
  return 1.0 / (1.0 + std::pow(std::fabs((z - c) / a), 2.0 * b));
}

TEST(PlotFormatTest, ChosenByExtension) {
  EXPECT_EQ(PlotFormatFromPath("out/mfs.png"), PlotFormat::kPng);
  EXPECT_EQ(PlotFormatFromPath("MFS.PNG"), PlotFormat::kPng);
  EXPECT_EQ(PlotFormatFromPath("trace.svg"), PlotFormat::kSvg);
  try {
    PlotFormatFromPath("trace.pdf");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), "trace.pdf");
  }
}

TEST(SignalUnitTest, FromTheNameSuffix) {
  EXPECT_EQ(SignalUnit("h2_cm"), "cm");
  EXPECT_EQ(SignalUnit("h2_cm[k-1]"), "cm");
  EXPECT_EQ(SignalUnit("u1_pct"), "%");
  EXPECT_EQ(SignalUnit("t_s"), "s");
  EXPECT_EQ(SignalUnit("q23_cm3_s"), "cm^3/s");
  EXPECT_EQ(SignalUnit("x23_hat"), "");
  EXPECT_EQ(SignalUnit("_cm"), "");
}

TEST(MembershipPlotTest, RangeIsThreeWidthsAroundTheMfsInSignalUnits) {
  const AnfisModel m = TwoInputModel();
  // Input 1: z from -1 - 3 * 0.85 to 1 + 3 * 0.5, x = 30 + 15 z.
  const auto [lo0, hi0] = MembershipPlotRange(m, 0);
  EXPECT_DOUBLE_EQ(lo0, 30.0 + 15.0 * (-1.0 - 2.55));
  EXPECT_DOUBLE_EQ(hi0, 30.0 + 15.0 * 2.5);
  const auto [lo1, hi1] = MembershipPlotRange(m, 1);
  EXPECT_DOUBLE_EQ(lo1, -60.0);
  EXPECT_DOUBLE_EQ(hi1, 160.0);
  PlotOptions o;
  o.mf_ranges = {{0.0, 60.0}, {0.0, 100.0}};
  EXPECT_EQ(MembershipPlotRange(m, 1, o), std::make_pair(0.0, 100.0));
  EXPECT_THROW(MembershipPlotRange(m, 2, o), Error);
  o.mf_ranges = {{0.0, 60.0}};
  EXPECT_THROW(MembershipPlotRange(m, 0, o), Error);
}

TEST(MembershipPlotTest, CurveSamplesEqualTheMfFormulasAtTheirSignalValue) {
  const AnfisModel m = TwoInputModel();
  PlotOptions o;
  o.mf_samples = 121;  // every 0.5 cm on input 1
  o.mf_ranges = {{0.0, 60.0}, {0.0, 100.0}};
  const PlotScript script = MembershipPlotScript(m, o);

  const auto in1 = DataBlock(script.body, "$input1");
  ASSERT_EQ(in1.size(), 121u);
  for (size_t k = 0; k < in1.size(); ++k) {
    ASSERT_EQ(in1[k].size(), 3u);
    const double x = in1[k][0];
    EXPECT_NEAR(x, 0.5 * static_cast<double>(k), 1e-12);
    const double z = (x - 30.0) / 15.0;
    EXPECT_NEAR(in1[k][1], Gauss(z, -1.0, 0.85), 1e-14) << "x = " << x;
    EXPECT_NEAR(in1[k][2], Bell(z, 0.5, 2.0, 1.0), 1e-14) << "x = " << x;
  }
  // Known points: the peaks at x = 15 cm (z = -1) and 45 cm (z = 1); the bell is 1/2 at
  // z = c - a = 0.5, x = 37.5 cm; the Gaussian at x = 27 cm (z = -0.2) is exp(-(0.8/0.85)^2/2).
  EXPECT_DOUBLE_EQ(in1[30][1], 1.0);
  EXPECT_DOUBLE_EQ(in1[90][2], 1.0);
  EXPECT_NEAR(in1[75][2], 0.5, 1e-15);
  EXPECT_NEAR(in1[54][1], std::exp(-0.5 * (0.8 / 0.85) * (0.8 / 0.85)), 1e-14);

  const auto in2 = DataBlock(script.body, "$input2");
  ASSERT_EQ(in2.size(), 121u);
  for (const auto& row : in2) {
    ASSERT_EQ(row.size(), 4u);
    EXPECT_NEAR(row[1], Gauss(row[0], 0.0, 20.0), 1e-14);
    EXPECT_NEAR(row[2], Gauss(row[0], 50.0, 20.0), 1e-14);
    EXPECT_NEAR(row[3], Gauss(row[0], 100.0, 20.0), 1e-14);
  }
  EXPECT_DOUBLE_EQ(in2.back()[0], 100.0);
}

TEST(MembershipPlotTest, OnePanelPerInputAndDeterministicText) {
  const AnfisModel m = TwoInputModel();
  const PlotScript a = MembershipPlotScript(m);
  const PlotScript b = MembershipPlotScript(m);
  EXPECT_EQ(a.body, b.body);
  EXPECT_EQ(CountLinesStartingWith(a.body, "plot "), 2u);
  EXPECT_NE(a.body.find("set multiplot layout 2,1"), std::string::npos);
  EXPECT_NE(a.body.find("set xlabel 'h2_cm (cm)'"), std::string::npos);
  EXPECT_NE(a.body.find("set xlabel 'u1_pct (%)'"), std::string::npos);
  EXPECT_NE(a.body.find("z = (x - 30) / 15"), std::string::npos);
  // No terminal, no file name: those belong to CompleteScript.
  EXPECT_EQ(a.body.find("set terminal"), std::string::npos);
  EXPECT_EQ(a.body.find("set output"), std::string::npos);
  const PlotOptions defaults;
  EXPECT_EQ(a.width_px, defaults.width_px);
  EXPECT_GT(a.height_px, 2 * defaults.panel_height_px);
  EXPECT_EQ(DataBlock(a.body, "$input1").size(), defaults.mf_samples);
}

TEST(MembershipPlotTest, ExampleObserverHasAPanelPerRegressor) {
  const AnfisModel m = LoadModel("models/examples/x32_observer.json");
  const PlotScript s = MembershipPlotScript(m);
  EXPECT_EQ(CountLinesStartingWith(s.body, "plot "), m.num_inputs());
  // Scatter partition: every input has one MF per rule.
  const auto block = DataBlock(s.body, "$input1");
  ASSERT_FALSE(block.empty());
  EXPECT_EQ(block[0].size(), m.num_rules() + 1);
}

TEST(MembershipPlotTest, KeyOnlyWhileItStaysReadable) {
  AnfisModel many = AnfisModel::Scatter({{"h1_cm", "", 0}}, 13);
  many.set_name("many");
  many.set_output("y");
  for (size_t r = 0; r < 13; ++r) {
    many.set_mf(0, r, MembershipFunction::Gaussian(static_cast<double>(r), 0.5));
  }
  const std::string body = MembershipPlotScript(many).body;
  EXPECT_NE(body.find("unset key"), std::string::npos);
  EXPECT_EQ(body.find("\nset key"), std::string::npos);
  // 13 curves, the 11th colour is the first again (lt 1).
  EXPECT_NE(body.find("using 1:12 with lines lt 1 title 'mf11'"), std::string::npos);
  const std::string few = MembershipPlotScript(TwoInputModel()).body;
  EXPECT_NE(few.find("set key outside"), std::string::npos);
  EXPECT_NE(few.find("title 'mf2 (bell)'"), std::string::npos);
}

TEST(MembershipPlotTest, RejectsBadOptions) {
  PlotOptions o;
  o.mf_samples = 1;
  EXPECT_THROW(MembershipPlotScript(TwoInputModel(), o), Error);
  o = PlotOptions{};
  o.mf_ranges = {{1.0, 1.0}, {0.0, 1.0}};
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("mf_ranges[0]"), std::string::npos);
}

Log SmallLog() {
  Log log;
  log.columns = {"t_s", "h2_cm", "x23_hat", "u1_pct"};
  log.values = {{0.0, 1.0, 2.0, 3.0},
                {10.0, 10.5, 11.0, 11.25},
                {9.75, 10.25, 11.5, 11.0},
                {50.0, 50.0, 60.0, 60.0}};
  return log;
}

TEST(TracePlotTest, DataBlockHoldsTimeAndEachNamedColumnOnce) {
  const Log log = SmallLog();
  const PlotScript s =
      TracePlotScript(log, {{{"h2_cm", "x23_hat"}, ""}, {{"x23_hat", "u1_pct"}, "inputs"}});
  const auto rows = DataBlock(s.body, "$log");
  ASSERT_EQ(rows.size(), 4u);
  for (size_t r = 0; r < 4; ++r) {
    ASSERT_EQ(rows[r].size(), 4u);  // t_s, h2_cm, x23_hat, u1_pct
    EXPECT_EQ(rows[r][0], log.values[0][r]);
    EXPECT_EQ(rows[r][1], log.values[1][r]);
    EXPECT_EQ(rows[r][2], log.values[2][r]);
    EXPECT_EQ(rows[r][3], log.values[3][r]);
  }
  EXPECT_NE(s.body.find("# t_s h2_cm x23_hat u1_pct\n"), std::string::npos);
  EXPECT_EQ(CountLinesStartingWith(s.body, "plot "), 2u);
  // Panel 2 draws x23_hat (block column 3) and u1_pct (column 4) against t_s.
  EXPECT_NE(s.body.find("$log using 1:3 with lines lc rgb '#000000' lw 1.5 title 'x23_hat'"),
            std::string::npos);
  EXPECT_NE(s.body.find("$log using 1:4 with lines lt 1"), std::string::npos);
  EXPECT_NE(s.body.find("set label 1 'inputs'"), std::string::npos);
  EXPECT_NE(s.body.find("set xrange [0:3]"), std::string::npos);
  EXPECT_EQ(
      s.body,
      TracePlotScript(log, {{{"h2_cm", "x23_hat"}, ""}, {{"x23_hat", "u1_pct"}, "inputs"}}).body);
}

TEST(TracePlotTest, MissingColumnOrEmptyPanelIsAnError) {
  const Log log = SmallLog();
  try {
    TracePlotScript(log, {{{"h2_cm", "h9_cm"}, ""}});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(e.what_only().find("'h9_cm'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(TracePlotScript(log, {}), Error);
  EXPECT_THROW(TracePlotScript(log, {{{}, "empty"}}), Error);
}

TEST(CompleteScriptTest, TerminalAndQuotedOutput) {
  PlotScript s;
  s.body = "plot x\n";
  s.width_px = 800;
  s.height_px = 340;
  const std::string png = CompleteScript(s, PlotFormat::kPng, "out/it's.png");
  EXPECT_EQ(png.rfind("set terminal pngcairo size 800,340", 0), 0u);
  EXPECT_NE(png.find("set output 'out/it''s.png'\nplot x\nunset output\n"), std::string::npos);
  const std::string svg = CompleteScript(s, PlotFormat::kSvg, "a.svg");
  EXPECT_EQ(svg.rfind("set terminal svg size 800,340", 0), 0u);
}

// A fresh folder for rendered pictures, removed with what is left in it.
class RenderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string pattern = ::testing::TempDir() + "anfis_plot_XXXXXX";
    ASSERT_NE(mkdtemp(pattern.data()), nullptr);
    dir_ = pattern;
  }
  void TearDown() override {
    for (const std::string& f : Files()) std::remove((dir_ + "/" + f).c_str());
    rmdir(dir_.c_str());
  }
  std::vector<std::string> Files() const {
    std::vector<std::string> names;
    if (DIR* d = opendir(dir_.c_str())) {
      while (const dirent* e = readdir(d)) {
        const std::string name = e->d_name;
        if (name != "." && name != "..") names.push_back(name);
      }
      closedir(d);
    }
    return names;
  }
  std::string dir_;
};

TEST_F(RenderTest, MissingGnuplotNamesTheOutputAndKeepsTheOldFile) {
  const std::string path = dir_ + "/mfs.png";
  WriteFileAtomically(path, "old");
  PlotOptions o;
  o.gnuplot = dir_ + "/no-such-gnuplot";
  EXPECT_FALSE(GnuplotAvailable(o));
  try {
    PlotMembershipFunctions(TwoInputModel(), path, o);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), path);
    EXPECT_NE(e.what_only().find("gnuplot"), std::string::npos);
  }
  EXPECT_EQ(ReadFile(path), "old");
  EXPECT_EQ(Files(), std::vector<std::string>{"mfs.png"});
}

TEST_F(RenderTest, MembershipFunctionsAsPng) {
  // gnuplot is a dependency (scripts/install-deps.sh): its absence is a failure, not a skip.
  ASSERT_TRUE(GnuplotAvailable()) << "gnuplot is not installed (Debian: gnuplot-nox)";
  const std::string path = dir_ + "/mfs.png";
  PlotMembershipFunctions(TwoInputModel(), path);
  const std::string png = ReadFile(path);
  ASSERT_GE(png.size(), 8u);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(Files(), std::vector<std::string>{"mfs.png"});  // no temporary left
}

TEST_F(RenderTest, ExampleModelsAndTraceAsPngAndSvg) {
  // gnuplot is a dependency (scripts/install-deps.sh): its absence is a failure, not a skip.
  ASSERT_TRUE(GnuplotAvailable()) << "gnuplot is not installed (Debian: gnuplot-nox)";
  PlotMembershipFunctions(LoadModel("models/examples/x32_observer.json"), dir_ + "/x32.png");
  PlotMembershipFunctions(LoadModel("models/examples/static_grid.json"), dir_ + "/grid.svg");
  PlotTraces(SmallLog(), {{{"h2_cm", "x23_hat"}, ""}}, dir_ + "/trace.png");
  EXPECT_EQ(ReadFile(dir_ + "/x32.png").substr(0, 4), "\x89PNG");
  EXPECT_EQ(ReadFile(dir_ + "/trace.png").substr(0, 4), "\x89PNG");
  EXPECT_NE(ReadFile(dir_ + "/grid.svg").find("<svg"), std::string::npos);
  EXPECT_EQ(Files().size(), 3u);
}

TEST_F(RenderTest, GnuplotErrorIsReportedAndTheOldFileKept) {
  // gnuplot is a dependency (scripts/install-deps.sh): its absence is a failure, not a skip.
  ASSERT_TRUE(GnuplotAvailable()) << "gnuplot is not installed (Debian: gnuplot-nox)";
  const std::string path = dir_ + "/bad.png";
  WriteFileAtomically(path, "old");
  PlotScript s;
  s.body = "plot $no_such_block using 1:2 with lines\n";
  s.width_px = 400;
  s.height_px = 300;
  try {
    RenderPlot(s, path);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), path);
    EXPECT_NE(e.what_only().find("gnuplot failed"), std::string::npos) << e.what();
  }
  EXPECT_EQ(ReadFile(path), "old");
  EXPECT_EQ(Files(), std::vector<std::string>{"bad.png"});
}

}  // namespace
}  // namespace anfis
