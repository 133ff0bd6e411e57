// Issue 5 section 2.3: a .fis written the way MATLAB's writefis writes an ANFIS-trained model
// (tests/core/data/fis_matlab_anfis_2x3.fis: genfis1-style grid of 3 x 3 gbellmf, MATLAB's names
// in1mf1 ... and out1mf1 ..., parameters [a b c], linear outputs [p1 p2 q], rules with the first
// input slowest) imports into the model MATLAB's formulas define, and evaluates to their outputs.
//
// The formulas, computed here independently of runtime/sugeno.h (linear space, MATLAB's way):
//   gbellmf(x; a, b, c) = 1 / (1 + |(x - c) / a|^(2 b))
//   w_r = prod_i mu_{i, j_i(r)}(x_i)                       ('prod', eq. (12))
//   y = sum_r w_r (p_r . x + q_r) / sum_r w_r               ('wtaver', eqs. (13)-(15))
// with the parameters taken from the file's text by this test's own reading of the MF lines.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "anfis/core/imex/fis_format.h"
#include "anfis/core/util/random.h"

namespace anfis::interop_test {
namespace {

const std::string kFixture =
    std::string(ANFIS_SOURCE_DIR) + "/tests/core/data/fis_matlab_anfis_2x3.fis";

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The numbers between '[' and ']' of the line starting with `key` inside [section].
std::vector<double> Params(const std::string& text, const std::string& section,
                           const std::string& key) {
  const size_t start = text.find("[" + section + "]");
  const size_t line = text.find("\n" + key, start);
  const size_t open = text.find('[', line + 1);
  const size_t close = text.find(']', open);
  std::vector<double> out;
  std::istringstream in(text.substr(open + 1, close - open - 1));
  for (double v; in >> v;) out.push_back(v);
  return out;
}

double Gbellmf(double x, const std::vector<double>& abc) {
  return 1.0 / (1.0 + std::pow(std::fabs((x - abc[2]) / abc[0]), 2.0 * abc[1]));
}

// MATLAB's output for the fixture at (x1, x2).
double MatlabFormula(const std::string& text, double x1, double x2) {
  double num = 0.0, den = 0.0;
  for (int a = 1; a <= 3; ++a) {
    for (int b = 1; b <= 3; ++b) {
      const int r = 3 * (a - 1) + b;  // "a b, r (1) : 1"
      const double w = Gbellmf(x1, Params(text, "Input1", "MF" + std::to_string(a) + "=")) *
                       Gbellmf(x2, Params(text, "Input2", "MF" + std::to_string(b) + "="));
      const std::vector<double> p = Params(text, "Output1", "MF" + std::to_string(r) + "=");
      num += w * (p[0] * x1 + p[1] * x2 + p[2]);
      den += w;
    }
  }
  return num / den;
}

TEST(MatlabFixture, ImportsTheGridOfBellMfsWithMatlabsParameterOrder) {
  const imex::FisImport in = imex::ReadFisFile(kFixture);
  const AnfisModel& m = in.model;
  EXPECT_EQ(m.name(), "anfis_2x3");
  EXPECT_EQ(m.output(), "output");
  ASSERT_EQ(m.partition(), runtime::Partition::kGrid);
  ASSERT_EQ(m.num_inputs(), 2u);
  EXPECT_EQ(m.inputs()[0].name, "input1");
  EXPECT_EQ(m.mf_count(0), 3u);
  EXPECT_EQ(m.mf_count(1), 3u);
  EXPECT_EQ(m.num_rules(), 9u);
  // in2mf2 = gbellmf [a b c] = [2.4876 2.0087 5.0132]: width a, shape b, centre c.
  const MembershipFunction mf = m.mf(1, 1);
  EXPECT_EQ(mf.kind, runtime::MembershipKind::kGeneralizedBell);
  EXPECT_EQ(mf.width, 2.4876);
  EXPECT_EQ(mf.shape, 2.0087);
  EXPECT_EQ(mf.centre, 5.0132);
  // out1mf6 = [p1 p2 q] = [-1.1209 0.2204 0.0172], rule "2 3, 6": MF 2 of input1, MF 3 of input2.
  EXPECT_EQ(m.RuleMf(5, 0), 1u);
  EXPECT_EQ(m.RuleMf(5, 1), 2u);
  EXPECT_EQ(m.coefficient(5, 0), -1.1209);
  EXPECT_EQ(m.coefficient(5, 1), 0.2204);
  EXPECT_EQ(m.constant(5), 0.0172);
}

TEST(MatlabFixture, EvaluatesToMatlabsFormula) {
  const std::string text = ReadText(kFixture);
  const AnfisModel m = imex::ReadFis(text, kFixture).model;
  Random rng(5);
  double worst = 0.0;
  for (int k = 0; k < 500; ++k) {
    const double x1 = rng.Uniform(-1.0, 1.0), x2 = rng.Uniform(0.0, 10.0);
    const double matlab = MatlabFormula(text, x1, x2);
    EXPECT_NEAR(m.Evaluate({x1, x2}), matlab, 1e-12 * std::fabs(matlab) + 1e-15)
        << "at (" << x1 << ", " << x2 << ")";
    worst = std::fmax(worst, std::fabs(m.Evaluate({x1, x2}) - matlab));
  }
  std::printf("matlab fixture: worst absolute difference %.3g over 500 points\n", worst);
}

}  // namespace
}  // namespace anfis::interop_test
