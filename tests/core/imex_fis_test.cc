// MATLAB .fis files (core/imex/fis_format.h): the exact text written, round trips of random grid
// and scatter models (bit for bit with the identity scaling, 1e-12 with scaling and for the
// committed observers), a hand-checked MATLAB-style fixture, the rule-line variants MATLAB and
// Octave write, structure detection on import, and every refused feature naming its line.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "anfis/core/imex/fis_format.h"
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

using namespace test;  // NOLINT: the shared helpers of this suite

using runtime::MembershipKind;
using runtime::Partition;

std::string TempPath(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::path(::testing::TempDir()) / "anfis_imex_fis_test";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

// Same structure, names, MF kinds and parameters, consequents (== on every double).
void ExpectSameModel(const AnfisModel& a, const AnfisModel& b) {
  ASSERT_EQ(a.partition(), b.partition());
  ASSERT_EQ(a.num_inputs(), b.num_inputs());
  ASSERT_EQ(a.num_rules(), b.num_rules());
  EXPECT_EQ(a.name(), b.name());
  EXPECT_EQ(a.output(), b.output());
  for (size_t i = 0; i < a.num_inputs(); ++i) {
    EXPECT_EQ(a.inputs()[i].name, b.inputs()[i].name);
    EXPECT_EQ(a.offset(i), b.offset(i));
    EXPECT_EQ(a.scale(i), b.scale(i));
    ASSERT_EQ(a.mf_count(i), b.mf_count(i));
  }
  EXPECT_EQ(a.mf_kinds(), b.mf_kinds());
  EXPECT_EQ(a.mf_params(), b.mf_params());
  EXPECT_EQ(a.consequents(), b.consequents());
}

// |a - b| <= 1e-12 |a| (relative) or <= 1e-15 (absolute, for outputs near zero).
void ExpectAgree(double a, double b, const std::string& what) {
  const double d = std::fabs(a - b);
  EXPECT_TRUE(d <= 1e-12 * std::fabs(a) || d <= 1e-15) << what << ": " << a << " vs " << b;
}

// Exports and imports: the file holds the folded static copy bit for bit, and that copy agrees
// with the original (FoldingTolerance) on 10^4 inputs inside the original's input ranges.
void ExpectRoundTripAgrees(const AnfisModel& original, std::uint64_t seed) {
  const AnfisModel folded = ToStaticModel(original).model;
  const FisImport imported = ReadFis(WriteFis(original).text, original.name() + ".fis");
  const AnfisModel& back = imported.model;
  EXPECT_EQ(back.kind(), ModelKind::kStatic);
  ASSERT_EQ(back.partition(), original.partition());
  EXPECT_EQ(back.mf_kinds(), folded.mf_kinds());
  ASSERT_EQ(back.mf_params().size(), folded.mf_params().size());
  ASSERT_EQ(back.consequents().size(), folded.consequents().size());
  EXPECT_EQ(std::memcmp(back.mf_params().data(), folded.mf_params().data(),
                        folded.mf_params().size() * sizeof(double)),
            0);
  EXPECT_EQ(std::memcmp(back.consequents().data(), folded.consequents().data(),
                        folded.consequents().size() * sizeof(double)),
            0);
  const auto box = InputRanges(original);
  Random rng(seed);
  double worst = 0.0;  // in units of the tolerance
  for (int k = 0; k < 10000; ++k) {
    const std::vector<double> x = RandomInput(rng, box);
    const double y = original.Evaluate(x), y_back = back.Evaluate(x);
    ASSERT_EQ(y_back, folded.Evaluate(x));
    worst = std::max(worst, std::fabs(y - y_back) / FoldingTolerance(original, x, 1e-12));
  }
  EXPECT_LE(worst, 1.0) << original.name();
}

// The [System] section of a one-output Sugeno FIS with the methods of ANFIS (product T-norm,
// eq. (12); weighted average, eq. (15)), as WriteFis writes it: 12 lines, each ending in "\n".
std::string SugenoSystemSection(const std::string& name, int num_inputs, int num_rules) {
  return "[System]\nName='" + name +
         "'\nType='sugeno'\nVersion=2.0\nNumInputs=" + std::to_string(num_inputs) +
         "\nNumOutputs=1\nNumRules=" + std::to_string(num_rules) +
         "\nAndMethod='prod'\nOrMethod='probor'\nImpMethod='prod'\nAggMethod='sum'\n"
         "DefuzzMethod='wtaver'\n";
}

// --- Writing.

TEST(FisWrite, SmallGridIsWrittenExactlyInMatlabsLayout) {
  AnfisModel m = AnfisModel::Grid({{"level_cm", "", 0}, {"valve_pct", "", 0}}, {2, 1});
  m.set_name("g");
  m.set_output("flow");
  m.set_mf(0, 0, MembershipFunction::Gaussian(0.0, 0.5));   // range 0 +- 1.5
  m.set_mf(0, 1, MembershipFunction::Bell(1.0, 0.1, 1.0));  // range 1 +- 3
  m.set_mf(1, 0, MembershipFunction::Gaussian(0.5, 1.0));   // range 0.5 +- 3
  m.set_consequent(0, {1.0, 2.0}, 3.0);
  m.set_consequent(1, {-1.0, 0.5}, 0.25);
  // Output range: rule 1 over [-2, 4] x [-2.5, 3.5] spans 3 - 2 - 5 = -4 ... 3 + 4 + 7 = 14,
  // rule 2 spans 0.25 - 4 - 1.25 = -5 ... 0.25 + 2 + 1.75 = 4: the hull is [-5, 14].
  const std::string expected = std::string("% Fuzzy inference system written by anfis ") +
                               Version() + " from model \"g\".\n\n" +
                               SugenoSystemSection("g", 2, 2) + R"(
[Input1]
Name='level_cm'
Range=[-2 4]
NumMFs=2
MF1='in1mf1':'gaussmf',[0.5 0]
MF2='in1mf2':'gbellmf',[1 0.10000000000000001 1]

[Input2]
Name='valve_pct'
Range=[-2.5 3.5]
NumMFs=1
MF1='in2mf1':'gaussmf',[1 0.5]

[Output1]
Name='flow'
Range=[-5 14]
NumMFs=2
MF1='out1mf1':'linear',[1 2 3]
MF2='out1mf2':'linear',[-1 0.5 0.25]

[Rules]
1 1, 1 (1) : 1
2 1, 2 (1) : 1
)";
  const FisExport out = WriteFis(m);
  EXPECT_EQ(out.text, expected);
  EXPECT_TRUE(out.dropped.empty());
}

TEST(FisWrite, ScatterRulesUseTheirOwnMfOnEveryInput) {
  AnfisModel m = AnfisModel::Scatter({{"a", "", 0}, {"b", "", 0}}, 3);
  m.set_name("s");
  m.set_output("y");
  const std::string text = WriteFis(m).text;
  EXPECT_NE(text.find("[Rules]\n1 1, 1 (1) : 1\n2 2, 2 (1) : 1\n3 3, 3 (1) : 1\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("NumMFs=3\nMF1='in2mf1':'gaussmf',[1 0]\n"), std::string::npos);
}

TEST(FisWrite, DroppedItemsAreReportedAndWrittenAsComments) {
  Random rng(11);
  AnfisModel m = RandomModel(rng, true, true, 0);
  m.mutable_provenance()["seed"] = 3;
  const FisExport out = WriteFis(m);
  ASSERT_EQ(out.dropped.size(), 2u);
  EXPECT_NE(out.dropped[0].find("input scaling"), std::string::npos);
  EXPECT_EQ(out.dropped[1], "training provenance");
  for (const std::string& d : out.dropped) {
    EXPECT_NE(out.text.find("\n%   - " + d + "\n"), std::string::npos) << d;
  }
  // The comments come before [System], where both MATLAB's and Octave's readers skip them.
  EXPECT_LT(out.text.find("%   - training provenance"), out.text.find("[System]"));
}

TEST(FisWrite, NamesTheFormatCannotHoldAreReplacedAndReported) {
  AnfisModel m = AnfisModel::Grid({{"tank level", "", 0}, {"it's", "", 0}}, {1, 1});
  m.set_name("my model");
  m.set_output("flow out");
  const FisExport out = WriteFis(m);
  EXPECT_NE(out.text.find("Name='my_model'\n"), std::string::npos);
  EXPECT_NE(out.text.find("Name='tank_level'\n"), std::string::npos);
  EXPECT_NE(out.text.find("Name='it_s'\n"), std::string::npos);
  EXPECT_NE(out.text.find("Name='flow_out'\n"), std::string::npos);
  EXPECT_EQ(out.dropped.size(), 4u);
  EXPECT_TRUE(Contains(out.dropped, "input name \"it's\" written as \"it_s\""));
  EXPECT_EQ(ReadFis(out.text, "n.fis").model.inputs()[0].name, "tank_level");
  // Two names that the file would not tell apart are refused.
  AnfisModel clash = AnfisModel::Grid({{"a b", "", 0}, {"a_b", "", 0}}, {1, 1});
  clash.set_name("c");
  clash.set_output("y");
  ExpectError([&] { WriteFis(clash); }, "/inputs/1/name", "both written as \"a_b\"");
}

TEST(FisWrite, InvalidModelIsRefused) {
  AnfisModel m = AnfisModel::Grid({{"a", "", 0}}, {1});
  m.set_output("y");  // no name
  EXPECT_THROW(WriteFis(m), Error);
}

TEST(FisWrite, OutputRangeBoundsTheOutputInsideTheInputRanges) {
  Random rng(12);
  for (int k = 0; k < 20; ++k) {
    const AnfisModel m = RandomModel(rng, k % 2 == 0, true, k);
    const std::string text = WriteFis(m).text;
    const size_t at = text.find("Range=[", text.find("[Output1]"));
    ASSERT_NE(at, std::string::npos);
    char* end = nullptr;
    const double lo = std::strtod(text.c_str() + at + 7, &end);
    const double hi = std::strtod(end, &end);
    ASSERT_EQ(*end, ']');
    ASSERT_LT(lo, hi);
    const auto box = InputRanges(m);
    for (int s = 0; s < 1000; ++s) {
      const double y = m.Evaluate(RandomInput(rng, box));
      EXPECT_GE(y, lo - 1e-9 * std::fabs(lo));
      EXPECT_LE(y, hi + 1e-9 * std::fabs(hi));
    }
  }
}

TEST(FisWrite, FileIsWrittenAtomicallyAndReadBack) {
  Random rng(13);
  const AnfisModel m = RandomModel(rng, false, false, 0);
  const std::string path = TempPath("m.fis");
  const FisExport out = WriteFisFile(m, path);
  EXPECT_EQ(ReadFile(path), out.text);
  ExpectSameModel(ReadFisFile(path).model, m);
  AnfisModel bad = m;
  bad.set_name("");
  EXPECT_THROW(WriteFisFile(bad, path), Error);
  EXPECT_EQ(ReadFile(path), out.text);
  ExpectError([] { ReadFisFile(TempPath("missing.fis")); }, TempPath("missing.fis"), "cannot open");
}

// --- Round trips.

TEST(FisRoundTrip, IdentityScaledModelsComeBackBitForBit) {
  Random rng(21);
  for (int k = 0; k < 40; ++k) {
    const bool grid = k % 2 == 0;
    AnfisModel m = RandomModel(rng, grid, false, k);
    if (k == 0) {
      // Values whose shortest forms are long or odd: 17 digits must carry them exactly.
      m.set_mf(0, 0, MembershipFunction::Gaussian(5e-324, 0.1));
      m.set_consequent(0, std::vector<double>(m.num_inputs(), 1.0 / 3.0), -0.0);
    }
    const FisExport out = WriteFis(m);
    EXPECT_TRUE(out.dropped.empty());
    const FisImport in = ReadFis(out.text, "r.fis");
    ExpectSameModel(in.model, m);
    ASSERT_EQ(in.notes.size(), 1u);
    EXPECT_NE(in.notes[0].find(grid ? "grid partition" : "scatter partition"), std::string::npos);
    // Bit for bit, the sign of zero included.
    ASSERT_EQ(std::memcmp(in.model.consequents().data(), m.consequents().data(),
                          m.consequents().size() * sizeof(double)),
              0);
    ASSERT_EQ(std::memcmp(in.model.mf_params().data(), m.mf_params().data(),
                          m.mf_params().size() * sizeof(double)),
              0);
    // Writing the imported model gives the same file.
    EXPECT_EQ(WriteFis(in.model).text, out.text);
    const auto box = InputRanges(m);
    for (int s = 0; s < 10000; ++s) {
      const std::vector<double> x = RandomInput(rng, box);
      ASSERT_EQ(in.model.Evaluate(x), m.Evaluate(x)) << m.name();
    }
  }
}

TEST(FisRoundTrip, ScaledModelsAgreeWithinTolerance) {
  Random rng(22);
  for (int k = 0; k < 20; ++k) {
    const AnfisModel m = RandomModel(rng, k % 2 == 0, true, k);
    ExpectRoundTripAgrees(m, 100 + static_cast<std::uint64_t>(k));
  }
}

TEST(FisRoundTrip, CommittedObserversAgreeAndReportWhatIsDropped) {
  for (const char* name : {"x12", "x13", "x21", "x23", "x31", "x32"}) {
    const AnfisModel observer =
        LoadModel(std::string(ANFIS_SOURCE_DIR) + "/models/observers/" + name + ".json");
    const FisExport out = WriteFis(observer);
    EXPECT_TRUE(Contains(out.dropped, "observer structure")) << name;
    EXPECT_TRUE(Contains(out.dropped, "sample time")) << name;
    EXPECT_TRUE(Contains(out.dropped, "input scaling")) << name;
    const FisImport in = ReadFis(out.text, std::string(name) + ".fis");
    EXPECT_EQ(in.model.name(), name);
    EXPECT_EQ(in.model.output(), observer.output());
    EXPECT_EQ(in.model.kind(), ModelKind::kStatic);
    EXPECT_EQ(in.model.partition(), Partition::kScatter);
    for (size_t i = 0; i < observer.num_inputs(); ++i) {
      EXPECT_EQ(in.model.inputs()[i].name, observer.inputs()[i].name);  // e.g. "self[k-1]"
      EXPECT_EQ(in.model.scale(i), 1.0);
    }
    ExpectRoundTripAgrees(observer, 7);
  }
}

// --- The hand-checked fixture, written the way MATLAB's writefis writes.
//
// tests/core/data/fis_hand_2x2.fis: x1 MFs gaussmf [sigma c] = [1 0], [1 2]; x2 MFs [2 0], [2 4];
// rules (MF of x1, MF of x2) -> f: (1,1) -> f1 = x1, (1,2) -> f2 = x2, (2,1) -> f3 = 5 (a constant
// MF), (2,2) -> f4 = x1 + x2 - 1. With mu = exp(-(x - c)^2 / (2 sigma^2)), w = mu_1 mu_2 and
// y = sum w_r f_r / sum w_r (MATLAB's 'prod' and 'wtaver'), writing E = exp(-2):
//  (1, 2): every mu is exp(-1/2), so every w is equal and y = (1 + 2 + 5 + 2) / 4 = 2.5.
//  (0, 0): mu = 1, E on x1 and 1, E on x2; w = 1, E, E, E^2; f = 0, 0, 5, -1:
//          y = (5 E - E^2) / (1 + E)^2.
//  (2, 4): mu = E, 1 on x1 and E, 1 on x2; w = E^2, E, E, 1; f = 2, 4, 5, 5:
//          y = (2 E^2 + 9 E + 5) / (1 + E)^2.
TEST(FisRead, HandCheckedMatlabFixture) {
  const FisImport in =
      ReadFisFile(std::string(ANFIS_SOURCE_DIR) + "/tests/core/data/fis_hand_2x2.fis");
  const AnfisModel& m = in.model;
  EXPECT_EQ(m.name(), "hand2x2");
  EXPECT_EQ(m.output(), "y");
  ASSERT_EQ(m.partition(), Partition::kGrid);
  EXPECT_EQ(m.mf_count(0), 2u);
  EXPECT_EQ(m.mf_count(1), 2u);
  EXPECT_EQ(m.inputs()[0].name, "x1");
  EXPECT_EQ(m.inputs()[1].name, "x2");
  EXPECT_EQ(m.mf(1, 1).centre, 4.0);
  EXPECT_EQ(m.mf(1, 1).width, 2.0);
  EXPECT_EQ(in.notes, std::vector<std::string>{"grid partition: 2 x 2 MFs, 4 rules"});
  const double e = std::exp(-2.0);
  const double y00 = (5.0 * e - e * e) / ((1.0 + e) * (1.0 + e));
  const double y24 = (2.0 * e * e + 9.0 * e + 5.0) / ((1.0 + e) * (1.0 + e));
  EXPECT_NEAR(m.Evaluate({1.0, 2.0}), 2.5, 1e-15);
  EXPECT_NEAR(m.Evaluate({0.0, 0.0}), y00, 1e-15);
  EXPECT_NEAR(m.Evaluate({2.0, 4.0}), y24, 4e-15);
  EXPECT_NEAR(y00, 0.5108, 1e-4);  // the formulas themselves, worked on paper
  EXPECT_NEAR(y24, 4.8524, 1e-4);
}

// --- Reading the variants tools write.

// A 2-input model (2 x 1 grid) in canonical form; line numbers matter for the error tests.
const std::vector<std::string> kCanonical = {
    "[System]",                    // 1
    "Name='t'",                    // 2
    "Type='sugeno'",               // 3
    "Version=2.0",                 // 4
    "NumInputs=2",                 // 5
    "NumOutputs=1",                // 6
    "NumRules=2",                  // 7
    "AndMethod='prod'",            // 8
    "OrMethod='probor'",           // 9
    "ImpMethod='prod'",            // 10
    "AggMethod='sum'",             // 11
    "DefuzzMethod='wtaver'",       // 12
    "",                            // 13
    "[Input1]",                    // 14
    "Name='a'",                    // 15
    "Range=[0 1]",                 // 16
    "NumMFs=2",                    // 17
    "MF1='a1':'gaussmf',[0.5 0]",  // 18
    "MF2='a2':'gbellmf',[1 2 1]",  // 19
    "",                            // 20
    "[Input2]",                    // 21
    "Name='b'",                    // 22
    "Range=[0 1]",                 // 23
    "NumMFs=1",                    // 24
    "MF1='b1':'gaussmf',[1 0.5]",  // 25
    "",                            // 26
    "[Output1]",                   // 27
    "Name='y'",                    // 28
    "Range=[0 10]",                // 29
    "NumMFs=2",                    // 30
    "MF1='o1':'linear',[1 2 3]",   // 31
    "MF2='o2':'constant',[4]",     // 32
    "",                            // 33
    "[Rules]",                     // 34
    "1 1, 1 (1) : 1",              // 35
    "2 1, 2 (1) : 1",              // 36
};

// kCanonical with some lines replaced (1-based line numbers; "" blanks a line).
std::string Text(const std::map<size_t, std::string>& replace = {}) {
  std::string text;
  for (size_t i = 0; i < kCanonical.size(); ++i) {
    const auto it = replace.find(i + 1);
    text += (it == replace.end() ? kCanonical[i] : it->second) + "\n";
  }
  return text;
}

TEST(FisRead, CanonicalTextGivesTheExpectedModel) {
  const AnfisModel m = ReadFis(Text(), "t.fis").model;
  ASSERT_EQ(m.partition(), Partition::kGrid);
  EXPECT_EQ(m.mf(0, 0).kind, MembershipKind::kGaussian);
  EXPECT_EQ(m.mf(0, 0).width, 0.5);
  EXPECT_EQ(m.mf(0, 0).centre, 0.0);
  EXPECT_EQ(m.mf(0, 1).kind, MembershipKind::kGeneralizedBell);
  EXPECT_EQ(m.mf(0, 1).width, 1.0);
  EXPECT_EQ(m.mf(0, 1).shape, 2.0);
  EXPECT_EQ(m.mf(0, 1).centre, 1.0);
  EXPECT_EQ(m.coefficient(0, 0), 1.0);
  EXPECT_EQ(m.coefficient(0, 1), 2.0);
  EXPECT_EQ(m.constant(0), 3.0);
  EXPECT_EQ(m.coefficient(1, 0), 0.0);  // 'constant' is a linear MF with zero coefficients
  EXPECT_EQ(m.coefficient(1, 1), 0.0);
  EXPECT_EQ(m.constant(1), 4.0);
  for (size_t i = 0; i < 2; ++i) EXPECT_EQ(m.scale(i), 1.0);
}

TEST(FisRead, SpellingVariantsGiveTheSameModel) {
  const AnfisModel canonical = ReadFis(Text(), "t.fis").model;
  const std::vector<std::map<size_t, std::string>> variants = {
      {{35, "1 1 1 (1) : 1"}, {36, "2 1 2 (1) : 1"}},  // no comma
      {{35, "1 1,1(1):1"}, {36, "  2\t1 ,  2   ( 1 )  :  1  "}},
      {{35, "1 1, 1 (1.0) : 1"}},
      {{14, "[Input 1]"}, {21, "[Input 2]"}},
      {{2, "Name = 't'"}, {17, "NumMFs = 2"}, {18, "  MF1 = 'a1' : 'gaussmf' , [ 0.5  0 ]"}},
      {{19, "MF2='a2':'gbellmf',[1, 2, 1]"}, {31, "MF1='o1':'linear',[1,2 , 3]"}},
      {{32, "MF2='o2':'linear',[0 0 4]"}},
      {{16, ""}, {23, ""}, {29, ""}},  // Range is not needed to evaluate
      {{10, ""}, {11, ""}},            // MATLAB's defaults for a sugeno system
      {{13, "# a comment"}, {20, "% another"}, {26, "   % indented"}},
      {{9, "OrMethod='max'"}},
      {{18, "MF1='a1':'gaussmf',[5e-1 +0]"}},
      {{4, "Version=3.0"}},
  };
  for (size_t v = 0; v < variants.size(); ++v) {
    const AnfisModel m = ReadFis(Text(variants[v]), "t.fis").model;
    ExpectSameModel(m, canonical);
  }
  // MF and rule lines may come in any order of their keys, Windows line ends, a byte order mark.
  std::string crlf = "\xEF\xBB\xBF";
  for (const std::string& line : kCanonical) crlf += line + "\r\n";
  ExpectSameModel(ReadFis(crlf, "t.fis").model, canonical);
  ExpectSameModel(ReadFis(Text({{18, kCanonical[18]}, {19, kCanonical[17]}}), "t.fis").model,
                  canonical);
}

TEST(FisRead, ExactScatterIsRecognised) {
  Random rng(31);
  const AnfisModel m = RandomModel(rng, false, false, 0);
  const FisImport in = ReadFis(WriteFis(m).text, "s.fis");
  EXPECT_EQ(in.model.partition(), Partition::kScatter);
  EXPECT_NE(in.notes.at(0).find("rule r uses MF r"), std::string::npos);
}

TEST(FisRead, OtherRulePatternsBecomeScatterCopiesAndSaySo) {
  // An incomplete grid: a has 3 MFs, b has 2; the rules use (1,1), (2,2), (2,1) and a's MF 3
  // not at all; two rules share output MF 1 and output MF 3 is unused.
  const std::string text = SugenoSystemSection("partial", 2, 3) + R"(
[Input1]
Name='a'
Range=[-5 5]
NumMFs=3
MF1='a1':'gaussmf',[1 -1]
MF2='a2':'gbellmf',[2 3 1]
MF3='a3':'trapmf',[0 1 2 3]

[Input2]
Name='b'
Range=[-5 5]
NumMFs=2
MF1='b1':'gaussmf',[0.5 0]
MF2='b2':'gaussmf',[1.5 2]

[Output1]
Name='y'
Range=[-5 5]
NumMFs=3
MF1='o1':'linear',[1 -1 0.5]
MF2='o2':'constant',[2]
MF3='o3':'constant',[9]

[Rules]
1 1, 1 (1) : 1
2 2, 1 (1) : 1
2 1, 2 (1) : 1
)";
  // An MF no rule uses must still be one we can compute: trapmf is refused.
  ExpectError([&] { ReadFis(text, "p.fis"); }, "p.fis:20: MF3", "'trapmf' is not supported");
  std::string ok = text;
  ok.replace(ok.find("'trapmf',[0 1 2 3]"), 18, "'gaussmf',[1 4]");
  const FisImport in = ReadFis(ok, "p.fis");
  const AnfisModel& m = in.model;
  ASSERT_EQ(m.partition(), Partition::kScatter);
  ASSERT_EQ(m.num_rules(), 3u);
  EXPECT_TRUE(Contains(in.notes, "copy of the MFs each rule uses"));
  EXPECT_TRUE(Contains(in.notes, "input \"a\": 1 of 3 MFs are used by no rule"));
  EXPECT_TRUE(Contains(in.notes, "1 of 3 output MFs are used by no rule"));
  // Rule 2 takes a's MF 2 (the bell) and b's MF 2, and output MF 1.
  EXPECT_EQ(m.mf(0, 1).kind, MembershipKind::kGeneralizedBell);
  EXPECT_EQ(m.mf(0, 1).shape, 3.0);
  EXPECT_EQ(m.mf(1, 1).centre, 2.0);
  EXPECT_EQ(m.mf(0, 2).centre, 1.0);  // rule 3: a's MF 2 again
  EXPECT_EQ(m.mf(1, 2).centre, 0.0);  // and b's MF 1
  EXPECT_EQ(m.coefficient(1, 1), -1.0);
  EXPECT_EQ(m.constant(2), 2.0);
  // The function is MATLAB's: y = sum w_r f_r / sum w_r over the three rules.
  const double x0 = 0.3, x1 = 1.1;
  const auto gauss = [](double x, double s, double c) {
    return std::exp(-(x - c) * (x - c) / (2 * s * s));
  };
  const double bell_a = 1.0 / (1.0 + std::pow(std::fabs((x0 - 1.0) / 2.0), 6.0));
  const double w1 = gauss(x0, 1, -1) * gauss(x1, 0.5, 0);
  const double w2 = bell_a * gauss(x1, 1.5, 2);
  const double w3 = bell_a * gauss(x1, 0.5, 0);
  const double f1 = x0 - x1 + 0.5;
  const double expected = (w1 * f1 + w2 * f1 + w3 * 2.0) / (w1 + w2 + w3);
  EXPECT_NEAR(m.Evaluate({x0, x1}), expected, 1e-14);
}

TEST(FisRead, GridRulesInAnotherOrderBecomeScatterCopies) {
  // Every combination of a 2 x 2 grid, in our order and in another: the same function.
  const std::map<size_t, std::string> two_by_two = {
      {24, "NumMFs=2"},
      {25, "MF1='b1':'gaussmf',[1 0.5]\nMF2='b2':'gaussmf',[2 3]"},
      {7, "NumRules=4"}};
  std::map<size_t, std::string> ours = two_by_two, other = two_by_two;
  ours[35] = "1 1, 1 (1) : 1\n1 2, 1 (1) : 1";
  ours[36] = "2 1, 2 (1) : 1\n2 2, 2 (1) : 1";
  other[35] = "1 2, 1 (1) : 1\n2 2, 2 (1) : 1";
  other[36] = "1 1, 1 (1) : 1\n2 1, 2 (1) : 1";
  const FisImport grid = ReadFis(Text(ours), "g.fis");
  const FisImport in = ReadFis(Text(other), "o.fis");
  EXPECT_EQ(grid.model.partition(), Partition::kGrid);
  EXPECT_EQ(in.model.partition(), Partition::kScatter);
  EXPECT_TRUE(Contains(in.notes, "copy of the MFs"));
  EXPECT_EQ(in.model.num_rules(), 4u);
  Random rng(32);
  for (int k = 0; k < 1000; ++k) {
    const std::vector<double> x = RandomInput(rng, {{-2.0, 3.0}, {-3.0, 6.0}});
    ExpectAgree(in.model.Evaluate(x), grid.model.Evaluate(x), "reordered grid");
  }
}

TEST(FisRead, OneInputOrOneRuleReadsAsAGrid) {
  // The file cannot tell these scatter models from grids; both compute the same numbers.
  for (const size_t n : {1u, 3u}) {
    std::vector<ModelInput> inputs;
    for (size_t i = 0; i < n; ++i) inputs.push_back({"x" + std::to_string(i), "", 0});
    AnfisModel m = AnfisModel::Scatter(inputs, n == 1 ? 4 : 1);
    m.set_name("ambiguous");
    m.set_output("y");
    Random rng(33);
    for (size_t r = 0; r < m.num_rules(); ++r) {
      for (size_t i = 0; i < n; ++i) {
        m.set_mf(i, r, MembershipFunction::Gaussian(rng.Uniform(-1, 1), rng.Uniform(0.5, 1)));
      }
      m.set_consequent(r, std::vector<double>(n, rng.Normal()), rng.Normal());
    }
    const AnfisModel back = ReadFis(WriteFis(m).text, "a.fis").model;
    EXPECT_EQ(back.partition(), Partition::kGrid);
    EXPECT_EQ(back.mf_params(), m.mf_params());
    EXPECT_EQ(back.consequents(), m.consequents());
    for (int k = 0; k < 1000; ++k) {
      const std::vector<double> x = RandomInput(rng, InputRanges(m));
      EXPECT_EQ(back.Evaluate(x), m.Evaluate(x));
    }
  }
}

// --- Bad input: every refused feature names its line and field.

struct BadCase {
  std::map<size_t, std::string> replace;
  std::string where;  // after "t.fis:"
  std::string word;
};

TEST(FisRead, RefusedFeaturesNameLineAndField) {
  const std::vector<BadCase> cases = {
      // Methods and types we compute differently.
      {{{3, "Type='mamdani'"}}, "3: Type", "'mamdani' is not supported"},
      {{{8, "AndMethod='min'"}}, "8: AndMethod", "'min' is not supported"},
      {{{10, "ImpMethod='min'"}}, "10: ImpMethod", "not supported"},
      {{{11, "AggMethod='max'"}}, "11: AggMethod", "not supported"},
      {{{12, "DefuzzMethod='wtsum'"}}, "12: DefuzzMethod", "'wtsum' is not supported"},
      {{{6, "NumOutputs=2"}}, "6: NumOutputs", "only one output"},
      {{{18, "MF1='a1':'trimf',[0 1 2]"}}, "18: MF1", "'trimf' is not supported"},
      {{{32, "MF2='o2':'trimf',[4 5 6]"}}, "32: MF2", "'trimf' is not supported"},
      // Rules.
      {{{35, "1 1, 1 (1) : 2"}}, "35: rule 1", "OR rules"},
      {{{35, "1 1, 1 (1) : 3"}}, "35: rule 1", "is not 1 (AND)"},
      {{{36, "-2 1, 2 (1) : 1"}}, "36: rule 2", "NOT"},
      {{{36, "2 0, 2 (1) : 1"}}, "36: rule 2", "don't care"},
      {{{36, "2 1, 0 (1) : 1"}}, "36: rule 2", "don't care"},
      {{{35, "1.2 1, 1 (1) : 1"}}, "35: rule 1", "hedge"},
      {{{35, "1 1, 1 (0.5) : 1"}}, "35: rule 1", "weight 0.5 is not supported"},
      {{{35, "3 1, 1 (1) : 1"}}, "35: rule 1", "out of range"},
      {{{35, "1 2, 1 (1) : 1"}}, "35: rule 1", "out of range"},
      {{{35, "1 1, 3 (1) : 1"}}, "35: rule 1", "out of range"},
      {{{35, "1 1, 1 1 (1) : 1"}}, "35: rule 1", "1 output"},
      {{{35, "1, 1 (1) : 1"}}, "35: rule 1", "2 input"},
      {{{35, "1 1 1 : 1"}}, "35: rule 1", "expected"},
      {{{35, "1 x, 1 (1) : 1"}}, "35: rule 1", "not a number"},
      {{{36, ""}}, "7: NumRules", "NumRules=2 but [Rules] holds 1"},
      {{{36, "2 1, 2 (1) : 1\n1 1, 2 (1) : 1"}}, "37: rule 3", "more rules than NumRules=2"},
      // Parameters.
      {{{18, "MF1='a1':'gaussmf',[0.5 0 1]"}}, "18: MF1", "takes 2 parameters [sigma c]"},
      {{{19, "MF2='a2':'gbellmf',[1 2]"}}, "19: MF2", "takes 3 parameters [a b c]"},
      {{{31, "MF1='o1':'linear',[1 2]"}}, "31: MF1", "takes 3 parameters"},
      {{{32, "MF2='o2':'constant',[4 5]"}}, "32: MF2", "takes 1 parameters"},
      {{{18, "MF1='a1':'gaussmf',[0 0]"}}, "18: MF1", "sigma must be > 0"},
      {{{19, "MF2='a2':'gbellmf',[1 -2 1]"}}, "19: MF2", "b must be > 0"},
      {{{18, "MF1='a1':'gaussmf',[0.5 0x]"}}, "18: MF1", "not a number: 0x"},
      {{{18, "MF1='a1':'gaussmf',[0.5 1e999]"}}, "18: MF1", "out of range"},
      {{{18, "MF1='a1':'gaussmf',[0.5 inf]"}}, "18: MF1", "not finite"},
      {{{18, "MF1='a1':'gaussmf',0.5 0"}}, "18: MF1", "expected [numbers]"},
      {{{18, "MF1='a1':'gaussmf',[0.5,,0]"}}, "18: MF1", "misplaced comma"},
      {{{18, "MF1='a1''gaussmf',[0.5 0]"}}, "18: MF1", "missing ':'"},
      {{{16, "Range=[1 0]"}}, "16: Range", "lo <= hi"},
      {{{16, "Range=[0 1 2]"}}, "16: Range", "[lo hi]"},
      // Structure.
      {{{17, "NumMFs=3"}}, "17: NumMFs", "no MF3"},
      {{{19, "MF3='a2':'gbellmf',[1 2 1]"}}, "19: MF3", "has no MF3"},
      {{{5, "NumInputs=3"}}, "5: NumInputs", "no [Input3]"},
      {{{5, "NumInputs=1"}}, "21: [Input2]", "has no input 2"},
      {{{5, "NumInputs=x"}}, "5: NumInputs", "whole number"},
      {{{7, "NumRules=0"}}, "7: NumRules", "outside [1,"},
      {{{15, ""}}, "14: Name", "missing in [Input1]"},
      {{{17, ""}}, "14: NumMFs", "missing in [Input1]"},
      {{{12, ""}}, "1: DefuzzMethod", "missing"},
      {{{22, "Name='a'"}}, "22: Name", "also the name of input 1"},
      {{{15, "Name=''"}}, "15: Name", "must not be empty"},
      {{{15, "Name=a"}}, "15: Name", "quoted string"},
      {{{15, "Name='it's'"}}, "15: Name", "quote inside"},
      {{{16, "Name='b'"}}, "16: Name", "given twice"},
      {{{9, "Fuzziness='high'"}}, "9: Fuzziness", "unknown field"},
      {{{24, "NumMF=1"}}, "24: NumMF", "unknown field"},
      {{{9, "no equals sign"}}, "9", "Key=value"},
      {{{21, "[Inputs2]"}}, "21: [Inputs2]", "unknown section"},
      {{{21, "[Input1]"}}, "21: [Input1]", "given twice (also line 14)"},
      {{{27, "[Output2]"}}, "27: [Output2]", "only one output"},
      {{{34, ""}, {35, ""}, {36, ""}}, "37: [Rules]", "missing section"},
      {{{27, ""}, {28, ""}, {29, ""}, {30, ""}, {31, ""}, {32, ""}},
       "37: [Output1]",
       "missing section"},
      {{{1, ""}}, "2", "content before the first [section]"},
  };
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.where + " " + c.word);
    ExpectError([&] { ReadFis(Text(c.replace), "t.fis"); }, "t.fis:" + c.where, c.word);
  }
  ExpectError([] { ReadFis("", "e.fis"); }, "e.fis:1: [System]", "missing section");
}

}  // namespace
}  // namespace anfis::imex
