// fuzzylite FLL export and import (core/imex/fll_format.h): bit-exact round trips of random grid
// and scatter models, scaled models and the committed observers within 1e-12, a hand-checked
// fixture, the file layout, structure detection on import, every refused input naming its line
// and field, and corrupted files giving a valid model or an anfis::Error, nothing else.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "anfis/core/imex/fll_format.h"
#include "anfis/core/imex/static_model.h"
#include "anfis/core/model/anfis_model.h"
#include "anfis/core/model/model_json.h"
#include "anfis/core/util/atomic_file.h"
#include "anfis/core/util/error.h"
#include "anfis/core/util/random.h"
#include "anfis/core/util/version.h"
#include "support/random_models.h"

namespace anfis::imex {
namespace {

using test::ExpectError;

using runtime::MembershipKind;
using runtime::Partition;

// A random static model over inputs in0, in1, ...: Gaussians and bells mixed, optionally with
// input scaling (offset in [-3, 3], scale in [0.2, 5]).
AnfisModel RandomModel(Random* rng, Partition partition, bool scaled) {
  const size_t n = static_cast<size_t>(rng->UniformInt(1, 4));
  std::vector<ModelInput> inputs;
  for (size_t i = 0; i < n; ++i) inputs.push_back({"in" + std::to_string(i), "", 0});
  AnfisModel m;
  if (partition == Partition::kGrid) {
    std::vector<size_t> counts;
    for (size_t i = 0; i < n; ++i) counts.push_back(static_cast<size_t>(rng->UniformInt(1, 3)));
    m = AnfisModel::Grid(inputs, counts);
  } else {
    m = AnfisModel::Scatter(inputs, static_cast<size_t>(rng->UniformInt(1, 7)));
  }
  m.set_name("random_model");
  m.set_output("y");
  for (size_t i = 0; i < n; ++i) {
    if (scaled) m.set_scaling(i, rng->Uniform(-3.0, 3.0), rng->Uniform(0.2, 5.0));
    for (size_t j = 0; j < m.mf_count(i); ++j) {
      const double c = rng->Normal();
      const double width = rng->Uniform(0.3, 2.0);
      m.set_mf(i, j,
               rng->Uniform() < 0.5 ? MembershipFunction::Gaussian(c, width)
                                    : MembershipFunction::Bell(width, rng->Uniform(0.5, 3.0), c));
    }
  }
  for (size_t r = 0; r < m.num_rules(); ++r) {
    std::vector<double> p(n);
    for (double& v : p) v = rng->Normal();
    m.set_consequent(r, p, rng->Normal());
  }
  return m;
}

// `count` random input vectors inside InputRanges of the model's static copy.
std::vector<std::vector<double>> RandomInputs(const AnfisModel& model, size_t count, Random* rng) {
  const auto ranges = InputRanges(ToStaticModel(model).model);
  std::vector<std::vector<double>> xs(count);
  for (auto& x : xs) {
    for (const auto& range : ranges) x.push_back(rng->Uniform(range.first, range.second));
  }
  return xs;
}

// 1e-12 relative, or 1e-15 absolute near zero outputs (the agreement criterion).
bool Agree(double a, double b) {
  const double d = std::fabs(a - b);
  return d <= 1e-12 * std::max(std::fabs(a), std::fabs(b)) || d <= 1e-15;
}

// A model with one input or one rule is a grid and a scatter model at once (the same arrays);
// import calls it a grid.
void ExpectSameStructureAndParameters(const AnfisModel& a, const AnfisModel& b) {
  const bool both = a.num_inputs() == 1 || a.num_rules() == 1;
  ASSERT_EQ(both ? Partition::kGrid : a.partition(), b.partition());
  ASSERT_EQ(a.num_inputs(), b.num_inputs());
  ASSERT_EQ(a.num_rules(), b.num_rules());
  for (size_t i = 0; i < a.num_inputs(); ++i) {
    EXPECT_EQ(a.mf_count(i), b.mf_count(i));
    EXPECT_EQ(a.inputs()[i].name, b.inputs()[i].name);
    EXPECT_EQ(b.offset(i), 0.0);
    EXPECT_EQ(b.scale(i), 1.0);
  }
  EXPECT_EQ(a.mf_kinds(), b.mf_kinds());
  EXPECT_EQ(a.mf_params(), b.mf_params());
  EXPECT_EQ(a.consequents(), b.consequents());
  EXPECT_EQ(a.name(), b.name());
  EXPECT_EQ(a.output(), b.output());
  EXPECT_EQ(b.kind(), ModelKind::kStatic);
}

TEST(FllFormat, IdentityScaledModelsRoundTripBitForBit) {
  Random rng(2024);
  for (Partition partition : {Partition::kGrid, Partition::kScatter}) {
    for (int trial = 0; trial < 25; ++trial) {
      const AnfisModel model = RandomModel(&rng, partition, /*scaled=*/false);
      const FllExport out = WriteFll(model);
      EXPECT_TRUE(out.dropped.empty()) << out.dropped.front();
      const FllImport in = ReadFll(out.text, "random.fll");
      EXPECT_TRUE(in.notes.empty()) << in.notes.front();
      ExpectSameStructureAndParameters(model, in.model);
      for (const auto& x : RandomInputs(model, 400, &rng)) {
        ASSERT_EQ(model.Evaluate(x), in.model.Evaluate(x)) << out.text;
      }
      // Writing the import again gives the same file, byte for byte.
      EXPECT_EQ(WriteFll(in.model).text, out.text);
    }
  }
}

// How far rounding alone can move y when the scaling is folded into the parameters
// (static_model.h), to first order, at x. Folding computes d = (x - c') / sigma' instead of
// ((x - o) / s - c) / sigma: d moves by about eps (|x| + |o| + s |c|) / (s sigma) + eps |d|, a
// log-membership by |d| that (Gaussian) or 2 b / |d| that (bell), a rule's consequent by eps times
// its terms' sizes, and y by sum_r wbar_r (|f_r - y| dl_r + df_r). Far from every MF (|d| of
// hundreds, where the observers' InputRanges reach) dl_r is 1e-11 and more, and two outputs of the
// same function cannot agree to 1e-12: that is conditioning, not a wrong parameter.
double FoldingRoundingBound(const AnfisModel& m, const std::vector<double>& x) {
  constexpr double kEps = std::numeric_limits<double>::epsilon();
  const std::vector<double> wbar = m.NormalizedFiringStrengths(x);
  const double y = m.Evaluate(x);
  double bound = kEps * std::fabs(y);
  for (size_t r = 0; r < m.num_rules(); ++r) {
    double f = m.constant(r), df = std::fabs(m.constant(r)), dl = 0.0;
    for (size_t i = 0; i < m.num_inputs(); ++i) {
      const double o = m.offset(i), s = m.scale(i), z = (x[i] - o) / s;
      f += m.coefficient(r, i) * z;
      df += std::fabs(m.coefficient(r, i)) * (std::fabs(x[i]) + std::fabs(o)) / s;
      const MembershipFunction mf = m.mf(i, m.RuleMf(r, i));
      const double d = std::fabs((z - mf.centre) / mf.width);
      const double dd =
          kEps * ((std::fabs(x[i]) + std::fabs(o) + s * std::fabs(mf.centre)) / (s * mf.width) + d);
      dl += mf.kind == MembershipKind::kGaussian ? d * dd : 2.0 * mf.shape * dd / std::max(d, dd);
    }
    bound += wbar[r] * (std::fabs(f - y) * dl + kEps * df);
  }
  return bound;
}

// Compares `original` with `imported` at `count` random inputs inside InputRanges: every output
// agrees to the 1e-12 relative (1e-15 absolute), or, where the function is that badly
// conditioned, within 8 times the rounding bound above; and at least 99.9% meet 1e-12.
void ExpectAgreementOnInputRanges(const AnfisModel& original, const AnfisModel& imported,
                                  size_t count, Random* rng) {
  size_t strict = 0, within_bound = 0;
  double worst_ratio = 0.0;
  for (const auto& x : RandomInputs(original, count, rng)) {
    const double a = original.Evaluate(x);
    const double b = imported.Evaluate(x);
    if (Agree(a, b)) {
      ++strict;
      continue;
    }
    const double ratio = std::fabs(a - b) / FoldingRoundingBound(original, x);
    worst_ratio = std::max(worst_ratio, ratio);
    if (ratio <= 8.0) ++within_bound;
  }
  EXPECT_EQ(strict + within_bound, count) << "worst difference / rounding bound " << worst_ratio;
  EXPECT_GE(static_cast<double>(strict), 0.999 * static_cast<double>(count));
  std::printf("  %zu of %zu outputs agree to 1e-12 (or 1e-15 near 0)", strict, count);
  if (strict < count) {
    std::printf("; the other %zu are within %.2g times their rounding bound", count - strict,
                worst_ratio);
  }
  std::printf("\n");
}

TEST(FllFormat, ScaledModelsAgreeWithin1e12OnInputRanges) {
  Random rng(77);
  for (Partition partition : {Partition::kGrid, Partition::kScatter}) {
    for (int trial = 0; trial < 4; ++trial) {
      const AnfisModel model = RandomModel(&rng, partition, /*scaled=*/true);
      const FllExport out = WriteFll(model);
      ASSERT_EQ(out.dropped.size(), 1u);
      EXPECT_NE(out.dropped[0].find("input scaling"), std::string::npos);
      EXPECT_NE(out.text.find("# left out: input scaling"), std::string::npos);
      const FllImport in = ReadFll(out.text, "scaled.fll");
      EXPECT_EQ(in.model.num_rules(), model.num_rules());
      ExpectAgreementOnInputRanges(model, in.model, 10000, &rng);
    }
  }
}

TEST(FllFormat, CommittedObserversAgreeWithin1e12) {
  Random rng(5);
  for (const char* name : {"x12", "x13", "x21", "x23", "x31", "x32"}) {
    SCOPED_TRACE(name);
    const AnfisModel model =
        LoadModel(std::string(ANFIS_SOURCE_DIR) + "/models/observers/" + name + ".json");
    const FllExport out = WriteFll(model);
    // Every dropped item is also a comment line of the file.
    for (const std::string& d : out.dropped) {
      EXPECT_NE(out.text.find("# left out: " + d + "\n"), std::string::npos) << d;
    }
    const FllImport in = ReadFll(out.text, std::string(name) + ".fll");
    EXPECT_EQ(in.model.partition(), model.partition());
    EXPECT_EQ(in.model.num_rules(), model.num_rules());
    EXPECT_EQ(in.model.name(), name);
    std::printf("%s:", name);
    ExpectAgreementOnInputRanges(model, in.model, 10000, &rng);
  }
}

TEST(FllFormat, ExportReportsWhatTheStaticCopyDrops) {
  const AnfisModel observer =
      LoadModel(std::string(ANFIS_SOURCE_DIR) + "/models/observers/x12.json");
  const StaticModel s = ToStaticModel(observer);
  auto has = [&](const std::vector<std::string>& lines, const std::string& word) {
    return std::any_of(lines.begin(), lines.end(),
                       [&](const std::string& l) { return l.find(word) != std::string::npos; });
  };
  EXPECT_TRUE(has(s.dropped, "input scaling"));
  EXPECT_TRUE(has(s.dropped, "observer structure"));
  EXPECT_TRUE(has(s.dropped, "sample time"));
  EXPECT_EQ(has(s.dropped, "provenance"), !observer.provenance().empty());
  // The observer's regressor names ("h2_cm[k-1]") are not fuzzylite names: renamed and reported.
  const FllExport out = WriteFll(observer);
  EXPECT_TRUE(has(out.dropped, "input name \"h2_cm[k-1]\": written as \"h2_cm_k_1_\""));
  EXPECT_NE(out.text.find("InputVariable: h2_cm_k_1_\n"), std::string::npos);

  Random rng(3);
  const AnfisModel plain = RandomModel(&rng, Partition::kGrid, /*scaled=*/false);
  EXPECT_TRUE(ToStaticModel(plain).dropped.empty());
  const FllExport plain_out = WriteFll(plain);
  EXPECT_TRUE(plain_out.dropped.empty());
  EXPECT_EQ(plain_out.text.find("# left out"), std::string::npos);
}

TEST(FllFormat, NamesBecomeUniqueFuzzyliteNames) {
  AnfisModel m = AnfisModel::Grid({{"a b", "", 0}, {"a_b", "", 0}, {"if", "", 0}}, {1, 1, 1});
  m.set_name("model #1");
  m.set_output("flow[k]");
  const FllExport out = WriteFll(m);
  const FllImport in = ReadFll(out.text, "names.fll");
  ASSERT_EQ(in.model.num_inputs(), 3u);
  EXPECT_EQ(in.model.inputs()[0].name, "a_b");
  EXPECT_EQ(in.model.inputs()[1].name, "a_b_2");
  EXPECT_EQ(in.model.inputs()[2].name, "if_");
  EXPECT_EQ(in.model.output(), "flow_k_");
  EXPECT_EQ(in.model.name(), "model _1");
  EXPECT_EQ(out.dropped.size(), 5u);
}

// A 1-input model whose whole file is known: the layout of fuzzylite 6.0's FllExporter with 17
// significant digits.
TEST(FllFormat, WritesTheFuzzylite6Layout) {
  AnfisModel m = AnfisModel::Grid({{"level_cm", "", 0}}, {2});
  m.set_name("tiny");
  m.set_output("flow");
  m.set_mf(0, 0, MembershipFunction::Gaussian(0.5, 0.25));
  m.set_mf(0, 1, MembershipFunction::Bell(2.0, 3.0, -1.0));
  m.set_consequent(0, {1.5}, -0.25);
  m.set_consequent(1, {0.1}, 2.0);
  // Input range: hull of c +- 3 sigma and c +- 3 a = [-7, 5]. Output range: the rules' lines over
  // it, 1.5 x - 0.25 in [-10.75, 7.25] and 0.1 x + 2 in [1.3, 2.5].
  const std::string expected = "# fuzzylite 6.0 FLL written by anfis " + std::string(Version()) +
                               "\n"
                               "Engine: tiny\n"
                               "description: first-order Takagi-Sugeno (ANFIS) model, 1 "
                               "input, 2 rules\n"
                               "InputVariable: level_cm\n"
                               "  enabled: true\n"
                               "  range: -7 5\n"
                               "  lock-range: false\n"
                               "  term: mf1 Gaussian 0.5 0.25\n"
                               "  term: mf2 Bell -1 2 3\n"
                               "OutputVariable: flow\n"
                               "  enabled: true\n"
                               "  range: -10.75 7.25\n"
                               "  lock-range: false\n"
                               "  aggregation: none\n"
                               "  defuzzifier: WeightedAverage TakagiSugeno\n"
                               "  default: nan\n"
                               "  lock-previous: false\n"
                               "  term: r1 Linear 1.5 -0.25\n"
                               "  term: r2 Linear 0.10000000000000001 2\n"
                               "RuleBlock: rules\n"
                               "  enabled: true\n"
                               "  conjunction: AlgebraicProduct\n"
                               "  disjunction: none\n"
                               "  implication: none\n"
                               "  activation: General\n"
                               "  rule: if level_cm is mf1 then flow is r1\n"
                               "  rule: if level_cm is mf2 then flow is r2\n";
  EXPECT_EQ(WriteFll(m).text, expected);
}

// tests/core/data/fll_hand_2x2.fll, evaluated by hand:
//   x1: low = exp(-x1^2 / 2), high = exp(-(x1 - 2)^2 / 2)            (Gaussian, sigma 1)
//   x2: low = exp(-x2^2 / 8), high = exp(-(x2 - 4)^2 / 8)            (Gaussian, sigma 2)
//   w1 = low1 low2, w2 = low1 high2, w3 = high1 low2, w4 = high1 high2 (AlgebraicProduct)
//   f1 = x1, f2 = x2 + 1, f3 = 2 x1 - 1, f4 = 3;  y = sum w_r f_r / sum w_r
// At (1, 2) every membership is e^-1/2, so y = (1 + 3 + 1 + 3) / 4 = 2.
// At (0, 0): w = 1, e^-2, e^-2, e^-4 and f = 0, 1, -1, 3, so y = 3 e^-4 / (1 + e^-2)^2.
// At (2, 4): w = e^-4, e^-2, e^-2, 1 and f = 2, 5, 3, 3, so
//            y = (2 e^-4 + 8 e^-2 + 3) / (1 + e^-2)^2.
TEST(FllFormat, HandCheckedFixture) {
  const FllImport in =
      ReadFllFile(std::string(ANFIS_SOURCE_DIR) + "/tests/core/data/fll_hand_2x2.fll");
  const AnfisModel& m = in.model;
  EXPECT_TRUE(in.notes.empty());
  EXPECT_EQ(m.name(), "hand_2x2");
  EXPECT_EQ(m.output(), "y");
  ASSERT_EQ(m.partition(), Partition::kGrid);
  ASSERT_EQ(m.num_rules(), 4u);
  EXPECT_EQ(m.inputs()[0].name, "x1");
  EXPECT_EQ(m.inputs()[1].name, "x2");
  const double e2 = std::exp(-2.0), e4 = std::exp(-4.0);
  const double norm = (1.0 + e2) * (1.0 + e2);
  struct Point {
    double x1, x2, y;
  };
  for (const Point& p : {Point{1.0, 2.0, 2.0}, Point{0.0, 0.0, 3.0 * e4 / norm},
                         Point{2.0, 4.0, (2.0 * e4 + 8.0 * e2 + 3.0) / norm}}) {
    EXPECT_NEAR(m.Evaluate({p.x1, p.x2}), p.y, 1e-14 * std::fabs(p.y))
        << "at (" << p.x1 << ", " << p.x2 << ")";
  }
}

// A valid 2-input file whose lines the bad-input cases below replace; line numbers matter.
std::vector<std::string> BaseLines() {
  return {
      "Engine: t",                                    // 1
      "InputVariable: a",                             // 2
      "  enabled: true",                              // 3
      "  range: -1 1",                                // 4
      "  lock-range: false",                          // 5
      "  term: a1 Gaussian 0 1",                      // 6
      "  term: a2 Bell 1 2 3",                        // 7
      "InputVariable: b",                             // 8
      "  enabled: true",                              // 9
      "  range: -1 1",                                // 10
      "  lock-range: false",                          // 11
      "  term: b1 Gaussian 0 1",                      // 12
      "OutputVariable: y",                            // 13
      "  enabled: true",                              // 14
      "  range: -1 1",                                // 15
      "  lock-range: false",                          // 16
      "  aggregation: none",                          // 17
      "  defuzzifier: WeightedAverage TakagiSugeno",  // 18
      "  default: nan",                               // 19
      "  lock-previous: false",                       // 20
      "  term: r1 Linear 1 2 3",                      // 21
      "  term: r2 Constant 4",                        // 22
      "RuleBlock:",                                   // 23
      "  enabled: true",                              // 24
      "  conjunction: AlgebraicProduct",              // 25
      "  disjunction: none",                          // 26
      "  implication: none",                          // 27
      "  activation: General",                        // 28
      "  rule: if a is a1 and b is b1 then y is r1",  // 29
      "  rule: if a is a2 and b is b1 then y is r2",  // 30
  };
}

std::string Join(const std::vector<std::string>& lines) {
  std::string text;
  for (const std::string& l : lines) text += l + "\n";
  return text;
}

// The base file with line `no` (1-based) replaced; no == size + 1 appends.
std::string WithLine(size_t no, const std::string& line) {
  std::vector<std::string> lines = BaseLines();
  if (no == lines.size() + 1) {
    lines.push_back(line);
  } else {
    lines.at(no - 1) = line;
  }
  return Join(lines);
}

// Expects reading the base file with line `no` replaced by `line` (as "bad.fll") to throw an
// anfis::Error at `where` whose message contains `word`.
void ExpectLineRefused(size_t no, const std::string& line, const std::string& where,
                       const std::string& word) {
  ExpectError([&] { ReadFll(WithLine(no, line), "bad.fll"); }, where, word);
}

TEST(FllFormat, BaseFileOfTheBadCasesIsValid) {
  const FllImport in = ReadFll(Join(BaseLines()), "bad.fll");
  ASSERT_EQ(in.model.partition(), Partition::kGrid);
  EXPECT_EQ(in.model.mf_count(0), 2u);
  EXPECT_EQ(in.model.mf_count(1), 1u);
  EXPECT_EQ(in.model.mf(0, 1).kind, MembershipKind::kGeneralizedBell);
  EXPECT_EQ(in.model.mf(0, 1).centre, 1.0);  // Bell center width slope = c a b
  EXPECT_EQ(in.model.mf(0, 1).width, 2.0);
  EXPECT_EQ(in.model.mf(0, 1).shape, 3.0);
  EXPECT_EQ(in.model.coefficient(0, 0), 1.0);
  EXPECT_EQ(in.model.coefficient(0, 1), 2.0);
  EXPECT_EQ(in.model.constant(0), 3.0);
  EXPECT_EQ(in.model.coefficient(1, 0), 0.0);  // Constant 4: a linear with zero coefficients
  EXPECT_EQ(in.model.constant(1), 4.0);
  // "with 1" is the one weight accepted.
  EXPECT_NO_THROW(ReadFll(WithLine(29, "  rule: if a is a1 and b is b1 then y is r1 with 1"), "w"));
}

TEST(FllFormat, RefusesUnsupportedTermsWithTheirLine) {
  ExpectLineRefused(6, "  term: a1 Triangle 0 1 2", "bad.fll:6: term", "Triangle");
  ExpectLineRefused(21, "  term: r1 Triangle 0 1 2", "bad.fll:21: term", "Triangle");
  ExpectLineRefused(21, "  term: r1 Gaussian 0 1", "bad.fll:21: term", "unsupported");
  ExpectLineRefused(6, "  term: a1 Linear 0 1 2", "bad.fll:6: term", "unsupported");
  ExpectLineRefused(6, "  term: a1 Gaussian 0", "bad.fll:6: term", "2 parameters");
  ExpectLineRefused(7, "  term: a2 Bell 1 2 3 4 5", "bad.fll:7: term", "3 parameters");
  ExpectLineRefused(21, "  term: r1 Linear 1 2", "bad.fll:21: term", "expected 3");
  ExpectLineRefused(22, "  term: r2 Constant 4 5", "bad.fll:22: term", "1 parameter");
  ExpectLineRefused(6, "  term: a1 Gaussian 0 1x", "bad.fll:6: term", "'1x'");
  ExpectLineRefused(6, "  term: a1 Gaussian 0 nan", "bad.fll:6: term", "finite");
  ExpectLineRefused(6, "  term: a1 Gaussian 0 -1", "bad.fll:6: term", "> 0");
  ExpectLineRefused(7, "  term: a2 Bell 1 2 0", "bad.fll:7: term", "slope");
  ExpectLineRefused(6, "  term: a1 Gaussian 0 1 0.5", "bad.fll:6: term", "height");
  ExpectLineRefused(7, "  term: a1 Bell 1 2 3", "bad.fll:7: term", "duplicate");
  ExpectLineRefused(7, "  term: very Bell 1 2 3", "bad.fll:7: term", "keyword");
  ExpectLineRefused(7, "  term: a2", "bad.fll:7: term", "name Type");
}

TEST(FllFormat, RefusesUnsupportedRulesWithTheirLine) {
  auto rule = [](const std::string& text) {
    return [text] { ReadFll(WithLine(29, "  rule: " + text), "bad.fll"); };
  };
  const std::string at = "bad.fll:29: rule";
  ExpectError(rule("if a is a1 or b is b1 then y is r1"), at, "OR");
  ExpectError(rule("if a is not a1 and b is b1 then y is r1"), at, "hedge 'not'");
  ExpectError(rule("if a is very a1 and b is b1 then y is r1"), at, "hedge 'very'");
  ExpectError(rule("if a is a1 and b is b1 then y is somewhat r1"), at, "hedge");
  ExpectError(rule("if a is a1 and b is any then y is r1"), at, "hedge 'any'");
  ExpectError(rule("if a is a1 and b is b1 then y is r1 with 0.5"), at, "weight 0.5");
  ExpectError(rule("if a is a1 and b is b1 then y is r1 with 1.0 extra"), at, "'extra'");
  ExpectError(rule("if a is a1 then y is r1"), at, "'b' is missing");
  ExpectError(rule("if a is a1 and c is b1 then y is r1"), at, "unknown input variable 'c'");
  ExpectError(rule("if a is a9 and b is b1 then y is r1"), at, "unknown term 'a9'");
  ExpectError(rule("if a is a1 and b is b1 then y is r9"), at, "unknown term 'r9'");
  ExpectError(rule("if a is a1 and b is b1 then z is r1"), at, "unknown output variable 'z'");
  ExpectError(rule("if a is a1 and y is r1 then y is r1"), at, "output variable 'y'");
  ExpectError(rule("if (a is a1 and b is b1) then y is r1"), at, "parentheses");
  ExpectError(rule("if a is a1 and a is a2 and b is b1 then y is r1"), at, "twice");
  ExpectError(rule("if a is a1 and b is b1 then y is r1 and y is r2"), at, "consequent");
  ExpectError(rule("if a is a1 and b is b1"), at, "'then'");
  ExpectError(rule("if a a1 and b is b1 then y is r1"), at, "'is'");
  ExpectError(rule("a is a1 and b is b1 then y is r1"), at, "'if");
}

TEST(FllFormat, RefusesOtherMethodsAndSettingsWithTheirLine) {
  ExpectLineRefused(25, "  conjunction: Minimum", "bad.fll:25: conjunction", "Minimum");
  ExpectLineRefused(25, "  conjunction: none", "bad.fll:25: conjunction", "AlgebraicProduct");
  ExpectLineRefused(18, "  defuzzifier: Centroid 100", "bad.fll:18: defuzzifier", "Centroid");
  ExpectLineRefused(18, "  defuzzifier: WeightedAverage Tsukamoto", "bad.fll:18: defuzzifier",
                    "Tsukamoto");
  ExpectLineRefused(18, "  defuzzifier: WeightedSum TakagiSugeno", "bad.fll:18: defuzzifier",
                    "WeightedSum");
  ExpectLineRefused(18, "  description: no defuzzifier", "bad.fll:13: defuzzifier", "missing");
  ExpectLineRefused(17, "  aggregation: Maximum", "bad.fll:17: aggregation", "Maximum");
  ExpectLineRefused(28, "  activation: Highest 2", "bad.fll:28: activation", "Highest");
  ExpectLineRefused(5, "  lock-range: true", "bad.fll:5: lock-range", "clamps");
  ExpectLineRefused(16, "  lock-range: true", "bad.fll:16: lock-range", "clamps");
  ExpectLineRefused(3, "  enabled: false", "bad.fll:3: enabled", "disabled");
  ExpectLineRefused(14, "  enabled: false", "bad.fll:14: enabled", "disabled");
  ExpectLineRefused(24, "  enabled: false", "bad.fll:24: enabled", "disabled");
  ExpectLineRefused(3, "  enabled: maybe", "bad.fll:3: enabled", "true or false");
  ExpectLineRefused(4, "  range: -1", "bad.fll:4: range", "minimum maximum");
  ExpectLineRefused(4, "  range: -1 one", "bad.fll:4: range", "'one'");
  ExpectLineRefused(19, "  default: none", "bad.fll:19: default", "number");
  ExpectLineRefused(3, "  colour: red", "bad.fll:3: colour", "unknown key");
  ExpectLineRefused(3, "  enabled true", "bad.fll:3", "key: value");
  ExpectLineRefused(1, "  enabled: true", "bad.fll:1: enabled", "outside");
}

TEST(FllFormat, RefusesStructureProblemsWithTheirLine) {
  ExpectLineRefused(23, "OutputVariable: z", "bad.fll:23: OutputVariable", "only one output");
  ExpectLineRefused(31, "RuleBlock: more", "bad.fll:31: RuleBlock", "second RuleBlock");
  ExpectLineRefused(31, "InputVariable: c", "bad.fll:31: InputVariable", "after the RuleBlock");
  ExpectLineRefused(31, "Engine: again", "bad.fll:31: Engine", "second Engine");
  ExpectLineRefused(2, "InputVariable: a-b", "bad.fll:2: InputVariable", "characters");
  ExpectLineRefused(2, "InputVariable: then", "bad.fll:2: InputVariable", "keyword");
  ExpectLineRefused(8, "InputVariable: a", "bad.fll:8: InputVariable", "duplicate");
  ExpectLineRefused(13, "OutputVariable: b", "bad.fll:13: OutputVariable", "duplicate");

  std::vector<std::string> lines = BaseLines();
  lines.resize(28);  // no rules
  ExpectError([&] { ReadFll(Join(lines), "bad.fll"); }, "bad.fll:23: rule", "no rules");
  lines.resize(22);  // no RuleBlock
  ExpectError([&] { ReadFll(Join(lines), "bad.fll"); }, "bad.fll", "no RuleBlock");
  lines.resize(12);  // no OutputVariable
  ExpectError([&] { ReadFll(Join(lines), "bad.fll"); }, "bad.fll", "no OutputVariable");
  ExpectError([] { ReadFll("# nothing\n\nEngine: e\n", "bad.fll"); }, "bad.fll",
              "no InputVariable");
  lines = BaseLines();
  lines[11] = "  description: no terms";  // b has no terms; no rule names it either
  lines.resize(28);
  ExpectError([&] { ReadFll(Join(lines), "bad.fll"); }, "bad.fll:8: InputVariable", "no terms");
  ExpectError([] { ReadFllFile("/nonexistent/m.fll"); }, "/nonexistent/m.fll", "cannot open");
}

// Takes the rules of `text` (lines after "RuleBlock:" header lines) from `rules`.
std::string GridFile(const std::vector<std::string>& rules) {
  std::string text =
      "Engine: g\n"
      "InputVariable: a\n  term: a1 Gaussian -1 1\n  term: a2 Bell 1 2 3\n"
      "InputVariable: b\n  term: b1 Gaussian 0 2\n  term: b2 Gaussian 2 0.5\n"
      "OutputVariable: y\n  defuzzifier: WeightedAverage TakagiSugeno\n"
      "  term: r1 Linear 1 2 3\n  term: r2 Linear -1 0.5 2\n  term: r3 Constant 4\n"
      "  term: r4 Linear 0.25 -3 1\n  term: unused Constant 0\n"
      "RuleBlock:\n  conjunction: AlgebraicProduct\n";
  for (const std::string& r : rules) text += "  rule: " + r + "\n";
  return text;
}

TEST(FllFormat, ImportDetectsGridScatterAndOtherRulePatterns) {
  const FllImport grid = ReadFll(
      GridFile({"if a is a1 and b is b1 then y is r1", "if a is a1 and b is b2 then y is r2",
                "if a is a2 and b is b1 then y is r3", "if a is a2 and b is b2 then y is r4"}),
      "g.fll");
  ASSERT_EQ(grid.model.partition(), Partition::kGrid);
  ASSERT_EQ(grid.notes.size(), 1u);  // only the unused output term
  EXPECT_NE(grid.notes[0].find("'unused'"), std::string::npos);

  // The same rules in another order: a scatter model with copies, the same function.
  const FllImport shuffled = ReadFll(
      GridFile({"if b is b2 and a is a2 then y is r4", "if a is a1 and b is b1 then y is r1",
                "if a is a2 and b is b1 then y is r3", "if a is a1 and b is b2 then y is r2"}),
      "s.fll");
  ASSERT_EQ(shuffled.model.partition(), Partition::kScatter);
  ASSERT_EQ(shuffled.model.num_rules(), 4u);
  ASSERT_EQ(shuffled.notes.size(), 2u);
  EXPECT_NE(shuffled.notes[0].find("copy of the terms"), std::string::npos);
  EXPECT_EQ(shuffled.model.mf(0, 0).kind, MembershipKind::kGeneralizedBell);  // a2 first
  EXPECT_EQ(shuffled.model.constant(2), 4.0);                                 // r3: Constant 4
  Random rng(11);
  for (int k = 0; k < 1000; ++k) {
    const std::vector<double> x = {rng.Uniform(-4.0, 4.0), rng.Uniform(-4.0, 6.0)};
    EXPECT_TRUE(Agree(grid.model.Evaluate(x), shuffled.model.Evaluate(x)));
  }

  // An incomplete grid (3 of 4 rules) and a shared output term.
  const FllImport partial = ReadFll(
      GridFile({"if a is a1 and b is b1 then y is r1", "if a is a2 and b is b1 then y is r1",
                "if a is a2 and b is b2 then y is r4"}),
      "p.fll");
  ASSERT_EQ(partial.model.partition(), Partition::kScatter);
  ASSERT_EQ(partial.model.num_rules(), 3u);
  EXPECT_EQ(partial.model.mf(1, 2).centre, 2.0);  // rule 3 takes b2 = Gaussian(2, 0.5)
  EXPECT_EQ(partial.model.mf(1, 2).width, 0.5);
  EXPECT_EQ(partial.model.coefficient(1, 1), 2.0);  // rule 2 shares r1
  // By hand at (1, 0): a1 = exp(-(1 + 1)^2 / 2) = e^-2, a2 = 1 (the bell's centre), b1 = 1,
  // b2 = exp(-(0 - 2)^2 / (2 0.25)) = e^-8; f(r1) = 1 + 3 = 4, f(r4) = 0.25 + 1 = 1.25, so
  // y = (4 e^-2 + 4 + 1.25 e^-8) / (e^-2 + 1 + e^-8).
  const double e2 = std::exp(-2.0), e8 = std::exp(-8.0);
  const double y = (4.0 * e2 + 4.0 + 1.25 * e8) / (e2 + 1.0 + e8);
  EXPECT_NEAR(partial.model.Evaluate({1.0, 0.0}), y, 1e-14 * y);

  // Rule r taking term r of every input, with as many terms as rules: a scatter model.
  const FllImport scatter = ReadFll(
      GridFile({"if a is a1 and b is b1 then y is r1", "if a is a2 and b is b2 then y is r2"}),
      "sc.fll");
  EXPECT_EQ(scatter.model.partition(), Partition::kScatter);
  EXPECT_EQ(scatter.notes.size(), 3u);  // r3, r4 and unused are used by no rule
}

TEST(FllFormat, ReadsFuzzylite5SpellingsAndComments) {
  // fuzzylite 5 wrote "accumulation" and no activation; WeightedAverage alone is Automatic,
  // which is TakagiSugeno for Linear terms. Comments run from '#' to the end of a line.
  const std::string text =
      "Engine: old   # a comment after a value\n"
      "InputVariable: in\n"
      "  enabled: true\n"
      "  range: 0.000 1.000\n"
      "  term: lo Gaussian 0.000 0.500 1.0\n"
      "OutputVariable: out\n"
      "  enabled: true\n"
      "  range: 0.000 1.000\n"
      "  accumulation: none\n"
      "  defuzzifier: WeightedAverage\n"
      "  default: 0.5\n"
      "  lock-valid: true\n"
      "  term: line Linear 2.000 -1.000\n"
      "RuleBlock: \n"
      "  enabled: true\n"
      "  conjunction: none\n"
      "  rule: if in is lo then out is line\n";
  const FllImport in = ReadFll(text, "old.fll");
  EXPECT_EQ(in.model.name(), "old");
  EXPECT_EQ(in.model.num_rules(), 1u);
  EXPECT_EQ(in.model.Evaluate({0.3}), 2.0 * 0.3 - 1.0);
  EXPECT_EQ(in.notes.size(), 2u);  // default and lock-valid, which only matter when nothing fires
}

// Bad input never crashes and never gives an invalid model: every prefix of a valid file and
// random corruptions of it either read as a valid model or throw anfis::Error.
TEST(FllFormat, CorruptedFilesGiveAValidModelOrAnError) {
  Random rng(123);
  const std::string text = WriteFll(RandomModel(&rng, Partition::kGrid, false)).text;
  const std::string alphabet = " \t\n:#-.0123456789eaisr()";
  size_t errors = 0, models = 0;
  auto attempt = [&](const std::string& t) {
    try {
      const FllImport in = ReadFll(t, "c.fll");
      EXPECT_FALSE(in.model.FindProblem().has_value());
      ++models;
    } catch (const Error&) {
      ++errors;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not an anfis::Error: " << e.what() << "\n" << t;
    }
  };
  for (size_t cut = 0; cut <= text.size(); cut += 7) attempt(text.substr(0, cut));
  for (int k = 0; k < 2000; ++k) {
    std::string t = text;
    const auto at = static_cast<size_t>(rng.UniformInt(0, static_cast<std::int64_t>(t.size()) - 1));
    t[at] = alphabet[static_cast<size_t>(
        rng.UniformInt(0, static_cast<std::int64_t>(alphabet.size()) - 1))];
    attempt(t);
  }
  EXPECT_GT(errors, 0u);
  EXPECT_GT(models, 0u);
}

TEST(FllFormat, FilesAreWrittenAtomicallyAndReadBack) {
  const std::filesystem::path dir =
      std::filesystem::path(::testing::TempDir()) / "anfis_imex_fll_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "model.fll").string();
  Random rng(9);
  const AnfisModel model = RandomModel(&rng, Partition::kScatter, /*scaled=*/false);
  const FllExport out = WriteFllFile(model, path);
  EXPECT_EQ(ReadFile(path), out.text);
  const FllImport in = ReadFllFile(path);
  ExpectSameStructureAndParameters(model, in.model);
  ExpectError([&] { ReadFll(WithLine(6, "  term: a1 Gaussian 0 -1"), path); }, path + ":6: term",
              "> 0");
  ExpectError([&] { WriteFllFile(model, (dir / "missing" / "m.fll").string()); },
              (dir / "missing" / "m.fll").string(), "cannot create");
}

}  // namespace
}  // namespace anfis::imex
