// Cross-check with GNU Octave's fuzzy-logic-toolkit (Debian's octave and
// octave-fuzzy-logic-toolkit), issue 5 section 2: every case of crosscheck_cases.h is exported to
// .fis by core/imex, read by the toolkit's readfis and evaluated by its evalfis (one Octave run
// for all cases, tests/interop/evalfis_batch.m), and compared with our evaluator to 1e-12
// relative or 1e-15 absolute. The MATLAB-style fixtures of tests/core/data are evaluated the same
// way, so the numbers our importer gives them are also the numbers a MATLAB-compatible tool gives.
//
// The toolkit's pitfalls, handled here: its evalfis takes the old argument order evalfis(x, fis),
// refuses inputs outside the Range lines (the observers are exported with the span of their rig
// rows as ranges, crosscheck_cases.h) and errors where no rule fires (every point has a rule
// firing).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "anfis/core/imex/fis_format.h"
#include "anfis/core/util/atomic_file.h"
#include "crosscheck_cases.h"

namespace anfis::interop_test {
namespace {

std::string ReadText(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The cases written as case<k>.fis / case<k>_x.txt, Octave run once, case<k>_y.txt read back.
class OctaveToolkit : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("anfis_octave_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  // Runs evalfis on `fis_texts[k]` at `points[k]`; returns its outputs per case (empty on failure,
  // after a test failure naming Octave's message).
  std::vector<std::vector<double>> Evalfis(
      const std::vector<std::string>& fis_texts,
      const std::vector<std::vector<std::vector<double>>>& points) {
    for (size_t k = 0; k < fis_texts.size(); ++k) {
      const std::string base = (dir_ / ("case" + std::to_string(k + 1))).string();
      WriteFileAtomically(base + ".fis", fis_texts[k]);
      std::string x;
      char buf[32];
      for (const std::vector<double>& row : points[k]) {
        for (size_t i = 0; i < row.size(); ++i) {
          std::snprintf(buf, sizeof buf, "%s%.17g", i ? " " : "", row[i]);
          x += buf;
        }
        x += "\n";
      }
      WriteFileAtomically(base + "_x.txt", x);
    }
    const std::filesystem::path log = dir_ / "octave.log";
    const std::string command =
        std::string("'") + ANFIS_OCTAVE + "' --norc --no-history --quiet --eval \"addpath('" +
        ANFIS_SOURCE_DIR + "/tests/interop'); evalfis_batch('" + dir_.string() + "', " +
        std::to_string(fis_texts.size()) + ")\" > '" + log.string() + "' 2>&1";
    const int status = std::system(command.c_str());
    if (status != 0) {
      ADD_FAILURE() << "octave exited with " << status << ":\n" << ReadText(log);
      return {};
    }
    std::vector<std::vector<double>> out;
    for (size_t k = 0; k < fis_texts.size(); ++k) {
      std::ifstream in(dir_ / ("case" + std::to_string(k + 1) + "_y.txt"));
      std::vector<double> y;
      std::string line;
      while (std::getline(in, line)) y.push_back(std::strtod(line.c_str(), nullptr));
      out.push_back(std::move(y));
    }
    return out;
  }

  std::filesystem::path dir_;
};

TEST_F(OctaveToolkit, EvaluatesOurFisFilesAsWeDo) {
  const std::vector<CrossCheckCase> cases = AllCases(true);
  std::vector<std::string> texts;
  std::vector<std::vector<std::vector<double>>> points;
  for (const CrossCheckCase& c : cases) {
    texts.push_back(imex::WriteFis(c.model, c.options).text);
    points.push_back(c.points);
  }
  const std::vector<std::vector<double>> y = Evalfis(texts, points);
  ASSERT_EQ(y.size(), cases.size());
  double worst = 0.0;
  for (size_t k = 0; k < cases.size(); ++k) {
    const CrossCheckCase& c = cases[k];
    ASSERT_EQ(y[k].size(), c.points.size()) << c.name;
    for (size_t p = 0; p < c.points.size(); ++p) {
      const double ours = c.model.Evaluate(c.points[p]);
      EXPECT_NEAR(y[k][p], ours, Tolerance(ours)) << c.name << " at point " << p;
      worst = std::fmax(worst, std::fabs(y[k][p] - ours) / std::fmax(std::fabs(ours), 1e-300));
    }
  }
  std::printf("octave evalfis: worst relative difference %.3g over %zu cases\n", worst,
              cases.size());
}

// The hand-checked MATLAB-style fixture: our import, and Octave reading the very same file, agree
// with each other (and with the formulas tests/core/imex_fis_test.cc works out).
TEST_F(OctaveToolkit, EvaluatesTheMatlabFixtureAsOurImportDoes) {
  const std::string data = std::string(ANFIS_SOURCE_DIR) + "/tests/core/data/";
  std::vector<std::string> texts;
  std::vector<std::vector<std::vector<double>>> points;
  std::vector<AnfisModel> models;
  Random rng(17);
  // Not fis_matlab_anfis_2x3.fis: its bell slopes are not integers, as ANFIS training leaves
  // them, and the toolkit's gbellmf refuses that (docs/interop.md).
  for (const char* file : {"fis_hand_2x2.fis"}) {
    texts.push_back(ReadText(data + file));
    models.push_back(imex::ReadFis(texts.back(), file).model);
    std::vector<std::vector<double>> p;
    for (int k = 0; k < 30; ++k) {
      std::vector<double> x;
      for (size_t i = 0; i < models.back().num_inputs(); ++i) {
        // Inside the fixtures' Range lines: the middle 90 % of the hull of the MF centres.
        double lo = models.back().mf(i, 0).centre, hi = lo;
        for (size_t j = 0; j < models.back().mf_count(i); ++j) {
          lo = std::fmin(lo, models.back().mf(i, j).centre);
          hi = std::fmax(hi, models.back().mf(i, j).centre);
        }
        const double mid = 0.5 * (lo + hi), half = 0.45 * (hi - lo);
        x.push_back(rng.Uniform(mid - half, mid + half));
      }
      p.push_back(std::move(x));
    }
    points.push_back(std::move(p));
  }
  const std::vector<std::vector<double>> y = Evalfis(texts, points);
  ASSERT_EQ(y.size(), models.size());
  for (size_t k = 0; k < models.size(); ++k) {
    ASSERT_EQ(y[k].size(), points[k].size());
    for (size_t p = 0; p < points[k].size(); ++p) {
      const double ours = models[k].Evaluate(points[k][p]);
      EXPECT_NEAR(y[k][p], ours, Tolerance(ours)) << "fixture " << k << " point " << p;
    }
  }
}

}  // namespace
}  // namespace anfis::interop_test
