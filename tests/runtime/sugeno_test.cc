// The runtime forward pass (runtime/sugeno.h) against a direct transcription of eqs. (11)-(15),
// on random models, far-out and extreme inputs, in float, double and ceres::Jet, without heap.
#include "anfis/runtime/sugeno.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cfloat>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <new>
#include <vector>

#include "anfis/core/util/random.h"
#include "support/heap_counter.h"

namespace anfis::runtime {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A model in plain vectors, in the layout sugeno.h documents.
struct Model {
  Partition partition = Partition::kGrid;
  std::vector<std::size_t> counts;  // MFs per input (scatter: num_rules each)
  std::size_t num_rules = 0;
  std::vector<MembershipKind> kinds;
  std::vector<double> params;  // kMembershipParamStride per MF
  std::vector<double> offsets, scales, consequents;

  std::size_t n() const { return counts.size(); }
  std::size_t num_mfs() const { return kinds.size(); }
  SugenoView<double> View() const {
    return {partition,      n(),           num_rules,
            counts.data(),  kinds.data(),  params.data(),
            offsets.data(), scales.data(), consequents.data()};
  }
};

// The same model with every parameter converted to T (float, or jets for the trainer).
template <typename T>
struct TypedModel {
  explicit TypedModel(const Model& m)
      : model(m),
        params(Convert(m.params)),
        offsets(Convert(m.offsets)),
        scales(Convert(m.scales)),
        consequents(Convert(m.consequents)) {}
  static std::vector<T> Convert(const std::vector<double>& v) {
    std::vector<T> out;
    for (double d : v) out.push_back(T(d));
    return out;
  }
  SugenoView<T> View() const {
    return {model.partition,     model.n(),          model.num_rules,
            model.counts.data(), model.kinds.data(), params.data(),
            offsets.data(),      scales.data(),      consequents.data()};
  }
  const Model& model;
  std::vector<T> params, offsets, scales, consequents;
};

// Grid rules by an odometer, independent of GridRuleMf: the last input turns fastest.
std::vector<std::vector<std::size_t>> GridRuleTable(const std::vector<std::size_t>& counts) {
  std::vector<std::vector<std::size_t>> rules;
  std::vector<std::size_t> digits(counts.size(), 0);
  while (true) {
    rules.push_back(digits);
    std::size_t i = counts.size();
    while (i > 0) {
      --i;
      if (++digits[i] < counts[i]) break;
      digits[i] = 0;
      if (i == 0) return rules;
    }
  }
}

// Global MF index of rule r on input i, from the documented storage layout.
std::size_t NaiveMfIndex(const Model& m, const std::vector<std::vector<std::size_t>>& table,
                         std::size_t r, std::size_t i) {
  if (m.partition == Partition::kScatter) return i * m.num_rules + r;
  std::size_t base = 0;
  for (std::size_t k = 0; k < i; ++k) base += m.counts[k];
  return base + table[r][i];
}

double NaiveMu(const Model& m, std::size_t k, double z) {
  const double* p = &m.params[k * kMembershipParamStride];
  if (m.kinds[k] == MembershipKind::kGaussian) {
    return std::exp(-0.5 * (z - p[0]) * (z - p[0]) / (p[1] * p[1]));  // eq. (11)
  }
  return 1.0 / (1.0 + std::pow(std::fabs((z - p[0]) / p[1]), 2.0 * p[2]));
}

// Eqs. (11)-(15) as the paper writes them: plain exp, products and the ratio of sums.
struct NaiveResult {
  double y;
  std::vector<double> wbar;
};
NaiveResult NaiveEvaluate(const Model& m, const std::vector<double>& x) {
  const auto table = m.partition == Partition::kGrid ? GridRuleTable(m.counts)
                                                     : std::vector<std::vector<std::size_t>>{};
  std::vector<double> z(m.n());
  for (std::size_t i = 0; i < m.n(); ++i) z[i] = (x[i] - m.offsets[i]) / m.scales[i];
  std::vector<double> w(m.num_rules);
  double num = 0.0, den = 0.0;
  for (std::size_t r = 0; r < m.num_rules; ++r) {
    w[r] = 1.0;
    for (std::size_t i = 0; i < m.n(); ++i) w[r] *= NaiveMu(m, NaiveMfIndex(m, table, r, i), z[i]);
    const double* p = &m.consequents[r * (m.n() + 1)];
    double f = p[m.n()];
    for (std::size_t i = 0; i < m.n(); ++i) f += p[i] * z[i];  // eq. (14)
    num += w[r] * f;
    den += w[r];
  }
  for (double& v : w) v /= den;  // eq. (13)
  return {num / den, w};         // eq. (15)
}

struct Ranges {
  double centre = 2.0;                    // c in [-centre, centre]
  double width_lo = 0.3, width_hi = 2.0;  // sigma or a
  double consequent = 3.0;                // p, q in [-consequent, consequent]
  double bell_fraction = 0.0;             // share of bell MFs
};

Model RandomModel(Random& rng, Partition partition, std::vector<std::size_t> counts,
                  std::size_t scatter_rules, const Ranges& ranges) {
  Model m;
  m.partition = partition;
  if (partition == Partition::kScatter) {
    m.num_rules = scatter_rules;
    for (auto& c : counts) c = scatter_rules;
  } else {
    m.num_rules = GridRuleTable(counts).size();
  }
  m.counts = counts;
  std::size_t num_mfs = 0;
  for (auto c : counts) num_mfs += c;
  for (std::size_t k = 0; k < num_mfs; ++k) {
    const bool bell = rng.Uniform() < ranges.bell_fraction;
    m.kinds.push_back(bell ? MembershipKind::kGeneralizedBell : MembershipKind::kGaussian);
    m.params.push_back(rng.Uniform(-ranges.centre, ranges.centre));
    m.params.push_back(rng.Uniform(ranges.width_lo, ranges.width_hi));
    m.params.push_back(bell ? rng.Uniform(0.5, 3.0) : 0.0);
  }
  for (std::size_t i = 0; i < counts.size(); ++i) {
    m.offsets.push_back(rng.Uniform(-10.0, 10.0));
    m.scales.push_back(rng.Uniform(0.5, 5.0));
  }
  for (std::size_t k = 0; k < m.num_rules * (counts.size() + 1); ++k) {
    m.consequents.push_back(rng.Uniform(-ranges.consequent, ranges.consequent));
  }
  return m;
}

// An input where every MF is within a few widths (the naive formula is then safe).
std::vector<double> NearbyInput(Random& rng, const Model& m) {
  std::vector<double> x;
  for (std::size_t i = 0; i < m.n(); ++i)
    x.push_back(m.offsets[i] + m.scales[i] * rng.Uniform(-2.5, 2.5));
  return x;
}

struct Result {
  SugenoStatus status;
  double y;
  std::vector<double> z, wbar;
};
Result Forward(const Model& m, const std::vector<double>& x) {
  const SugenoView<double> view = m.View();
  std::vector<double> ws(SugenoWorkspaceSize(m.n(), m.num_mfs(), m.num_rules), kNaN);
  Result r{SugenoStatus::kOk, kNaN, {}, {}};
  r.status = SugenoEvaluate(view, x.data(), ws.data(), &r.y);
  const double* z = SugenoScaledInputs(view, ws.data());
  const double* wbar = SugenoNormalizedFiringStrengths(view, ws.data());
  r.z.assign(z, z + m.n());
  r.wbar.assign(wbar, wbar + m.num_rules);
  return r;
}

void ExpectMatchesNaive(const Model& m, Random& rng, int points) {
  ASSERT_EQ(ValidateSugenoView(m.View()), SugenoStatus::kOk);
  for (int k = 0; k < points; ++k) {
    const std::vector<double> x = NearbyInput(rng, m);
    const NaiveResult naive = NaiveEvaluate(m, x);
    ASSERT_TRUE(std::isfinite(naive.y));
    const Result r = Forward(m, x);
    ASSERT_EQ(r.status, SugenoStatus::kOk);
    EXPECT_NEAR(r.y, naive.y, 1e-12 * (1.0 + std::fabs(naive.y)));
    for (std::size_t j = 0; j < m.num_rules; ++j) EXPECT_NEAR(r.wbar[j], naive.wbar[j], 1e-13);
  }
}

TEST(Sugeno, GaussianGridMatchesEquations11To15) {
  Random rng(11);
  const std::vector<std::vector<std::size_t>> shapes = {{3}, {2, 2}, {2, 3, 4}, {3, 1, 2, 2}};
  for (const auto& counts : shapes) {
    for (int trial = 0; trial < 10; ++trial) {
      ExpectMatchesNaive(RandomModel(rng, Partition::kGrid, counts, 0, {}), rng, 20);
    }
  }
}

TEST(Sugeno, GaussianScatterMatchesEquations11To15) {
  Random rng(12);
  for (std::size_t n = 1; n <= 4; ++n) {
    for (std::size_t rules : {1, 2, 9, 20}) {
      ExpectMatchesNaive(
          RandomModel(rng, Partition::kScatter, std::vector<std::size_t>(n), rules, {}), rng, 20);
    }
  }
}

TEST(Sugeno, BellAndMixedMfsMatchTheirFormula) {
  Random rng(13);
  Ranges all_bell;
  all_bell.bell_fraction = 1.0;
  Ranges mixed;
  mixed.bell_fraction = 0.5;
  for (int trial = 0; trial < 10; ++trial) {
    ExpectMatchesNaive(RandomModel(rng, Partition::kGrid, {2, 3}, 0, all_bell), rng, 20);
    ExpectMatchesNaive(RandomModel(rng, Partition::kGrid, {2, 2, 2}, 0, mixed), rng, 20);
    ExpectMatchesNaive(RandomModel(rng, Partition::kScatter, {0, 0, 0}, 7, mixed), rng, 20);
  }
}

TEST(Sugeno, BellValuesAtHalfWidthAndPeak) {
  // mu(c) = 1, mu(c +- a) = 1/2 for every slope b: log mu = 0 and -log 2.
  for (double b : {0.3, 1.0, 2.0, 7.5}) {
    EXPECT_EQ(BellLogMembership(1.5, 2.0, b, 1.5), 0.0);
    EXPECT_NEAR(BellLogMembership(3.5, 2.0, b, 1.5), -std::log(2.0), 1e-15);
    EXPECT_NEAR(BellLogMembership(-0.5, 2.0, b, 1.5), -std::log(2.0), 1e-15);
  }
  // Far out the bell decays like |d|^(-2b): log mu ~ -2 b log|d|, finite even for d = 1e300.
  EXPECT_NEAR(BellLogMembership(1e300, 1.0, 2.0, 0.0), -4.0 * std::log(1e300), 1e-9);
}

TEST(Sugeno, GridRulesEnumerateTheLastInputFastest) {
  const std::vector<std::size_t> counts = {2, 3, 2};
  const auto table = GridRuleTable(counts);
  ASSERT_EQ(table.size(), 12u);
  ASSERT_EQ(GridNumRules(counts.data(), counts.size()), 12u);
  for (std::size_t r = 0; r < table.size(); ++r) {
    for (std::size_t i = 0; i < counts.size(); ++i) {
      EXPECT_EQ(GridRuleMf(counts.data(), counts.size(), r, i), table[r][i]) << r << "," << i;
    }
  }
  // Rule 7 = (1 * 3 + 0) * 2 + 1 uses MF 1, 0, 1.
  EXPECT_EQ(table[7], (std::vector<std::size_t>{1, 0, 1}));

  // The forward pass uses that order: MFs with distinct centres and narrow widths; an input at
  // MF (j0, j1, j2)'s centres fires rule (j0 m1 + j1) m2 + j2 alone.
  Model m;
  m.partition = Partition::kGrid;
  m.counts = counts;
  m.num_rules = 12;
  for (std::size_t i = 0; i < counts.size(); ++i) {
    for (std::size_t j = 0; j < counts[i]; ++j) {
      m.kinds.push_back(MembershipKind::kGaussian);
      m.params.insert(m.params.end(), {10.0 * static_cast<double>(j), 0.5, 0.0});
    }
    m.offsets.push_back(0.0);
    m.scales.push_back(1.0);
  }
  for (std::size_t r = 0; r < 12; ++r) {
    m.consequents.insert(m.consequents.end(), {0.0, 0.0, 0.0, 100.0 + static_cast<double>(r)});
  }
  for (std::size_t j0 = 0; j0 < 2; ++j0) {
    for (std::size_t j1 = 0; j1 < 3; ++j1) {
      for (std::size_t j2 = 0; j2 < 2; ++j2) {
        const std::size_t rule = (j0 * 3 + j1) * 2 + j2;
        const Result r = Forward(m, {10.0 * static_cast<double>(j0), 10.0 * static_cast<double>(j1),
                                     10.0 * static_cast<double>(j2)});
        ASSERT_EQ(r.status, SugenoStatus::kOk);
        EXPECT_NEAR(r.wbar[rule], 1.0, 1e-80);
        EXPECT_DOUBLE_EQ(r.y, 100.0 + static_cast<double>(rule));
        for (std::size_t i = 0; i < 3; ++i) {
          const std::size_t k = SugenoRuleMfIndex(m.View(), rule, i);
          EXPECT_EQ(m.params[k * kMembershipParamStride],
                    10.0 * static_cast<double>(table[rule][i]));
        }
      }
    }
  }
}

TEST(Sugeno, ScatterRuleUsesItsOwnMfOnEveryInput) {
  // Rule r's MFs sit at (r, -r) with narrow widths; MF r of input i is at i * R + r.
  Model m;
  m.partition = Partition::kScatter;
  m.num_rules = 5;
  m.counts = {5, 5};
  for (std::size_t i = 0; i < 2; ++i) {
    for (std::size_t r = 0; r < 5; ++r) {
      m.kinds.push_back(MembershipKind::kGaussian);
      const double c = (i == 0 ? 1.0 : -1.0) * 4.0 * static_cast<double>(r);
      m.params.insert(m.params.end(), {c, 0.5, 0.0});
    }
    m.offsets.push_back(0.0);
    m.scales.push_back(1.0);
  }
  for (std::size_t r = 0; r < 5; ++r) {
    m.consequents.insert(m.consequents.end(), {1.0, 2.0, 10.0 * static_cast<double>(r)});
  }
  for (std::size_t r = 0; r < 5; ++r) {
    const double x0 = 4.0 * static_cast<double>(r), x1 = -x0;
    const Result res = Forward(m, {x0, x1});
    ASSERT_EQ(res.status, SugenoStatus::kOk);
    EXPECT_NEAR(res.wbar[r], 1.0, 1e-30);
    EXPECT_NEAR(res.y, x0 + 2.0 * x1 + 10.0 * static_cast<double>(r), 1e-12);
  }
}

TEST(Sugeno, InputScalingAppliesToMfsAndConsequents) {
  // One rule, so wbar = 1 and y = p z + q with z = (x - offset) / scale.
  Model m;
  m.partition = Partition::kScatter;
  m.num_rules = 1;
  m.counts = {1};
  m.kinds = {MembershipKind::kGaussian};
  m.params = {0.0, 1.0, 0.0};
  m.offsets = {20.0};
  m.scales = {4.0};
  m.consequents = {3.0, -1.0};
  const Result r = Forward(m, {30.0});
  ASSERT_EQ(r.status, SugenoStatus::kOk);
  EXPECT_DOUBLE_EQ(r.z[0], 2.5);
  EXPECT_DOUBLE_EQ(r.y, 3.0 * 2.5 - 1.0);
}

TEST(Sugeno, FarOutInputsGiveTheDominantRulesConsequent) {
  Random rng(14);
  int checked = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const Model m = trial % 2 == 0 ? RandomModel(rng, Partition::kGrid, {2, 3, 2}, 0, {})
                                   : RandomModel(rng, Partition::kScatter, {0, 0, 0}, 9, {});
    std::vector<double> x(m.n());
    for (std::size_t i = 0; i < m.n(); ++i) x[i] = rng.Uniform() < 0.5 ? -1e6 : 1e6;
    // Every product of eq. (12) underflows to 0: the paper's formula is 0/0.
    EXPECT_TRUE(std::isnan(NaiveEvaluate(m, x).y));
    const Result r = Forward(m, x);
    ASSERT_EQ(r.status, SugenoStatus::kOk);
    ASSERT_TRUE(std::isfinite(r.y));
    // The log firing strengths written out directly; the largest one wins outright when the
    // runner-up is far behind (its weight exp(-gap) is 0 in double).
    const auto table = m.partition == Partition::kGrid ? GridRuleTable(m.counts)
                                                       : std::vector<std::vector<std::size_t>>{};
    std::vector<double> l(m.num_rules, 0.0);
    for (std::size_t j = 0; j < m.num_rules; ++j) {
      for (std::size_t i = 0; i < m.n(); ++i) {
        const double* p = &m.params[NaiveMfIndex(m, table, j, i) * kMembershipParamStride];
        const double z = (x[i] - m.offsets[i]) / m.scales[i];
        l[j] += -0.5 * (z - p[0]) * (z - p[0]) / (p[1] * p[1]);
      }
    }
    std::size_t best = 0;
    for (std::size_t j = 1; j < l.size(); ++j) best = l[j] > l[best] ? j : best;
    double gap = kInf;
    for (std::size_t j = 0; j < l.size(); ++j) {
      if (j != best) gap = std::min(gap, l[best] - l[j]);
    }
    if (gap < 800.0) continue;
    ++checked;
    const double* p = &m.consequents[best * (m.n() + 1)];
    double f = p[m.n()];
    for (std::size_t i = 0; i < m.n(); ++i) f += p[i] * (x[i] - m.offsets[i]) / m.scales[i];
    EXPECT_NEAR(r.y, f, 1e-12 * std::fabs(f));
    EXPECT_EQ(r.wbar[best], 1.0);
  }
  EXPECT_GT(checked, 30);
}

TEST(Sugeno, HugeInputsStayFinite) {
  Random rng(15);
  Ranges mixed;
  mixed.bell_fraction = 0.5;
  const double huge[] = {1e300, -1e300, DBL_MAX, -DBL_MAX, 1e154, -1e200};
  for (int trial = 0; trial < 20; ++trial) {
    const Model m = trial % 2 == 0 ? RandomModel(rng, Partition::kGrid, {3, 2}, 0, mixed)
                                   : RandomModel(rng, Partition::kScatter, {0, 0}, 6, mixed);
    for (double a : huge) {
      for (double b : huge) {
        const Result r = Forward(m, {a, b});
        ASSERT_EQ(r.status, SugenoStatus::kOk) << a << " " << b;
        EXPECT_TRUE(std::isfinite(r.y)) << a << " " << b;
        double sum = 0.0;
        for (double w : r.wbar) {
          EXPECT_TRUE(w >= 0.0 && w <= 1.0);
          sum += w;
        }
        EXPECT_NEAR(sum, 1.0, 1e-12);
      }
    }
  }
}

TEST(Sugeno, EveryFiniteInputGivesAFiniteOutput) {
  // Parameters and inputs across the whole double range, including widths of 1e-300 (every MF
  // but one at 0) and scales that push z to infinity before the clamp.
  Random rng(16);
  auto magnitude = [&](double lo_exp, double hi_exp) {
    return std::pow(10.0, rng.Uniform(lo_exp, hi_exp));
  };
  auto any_double = [&]() {
    switch (rng.UniformInt(0, 7)) {
      case 0:
        return 0.0;
      case 1:
        return -0.0;
      case 2:
        return std::numeric_limits<double>::denorm_min();
      case 3:
        return DBL_MAX;
      case 4:
        return -DBL_MAX;
      default:
        return (rng.Uniform() < 0.5 ? -1.0 : 1.0) * magnitude(-320.0, 308.0);
    }
  };
  for (int trial = 0; trial < 200; ++trial) {
    Ranges mixed;
    mixed.bell_fraction = 0.5;
    Model m = trial % 2 == 0 ? RandomModel(rng, Partition::kGrid, {2, 2, 3}, 0, mixed)
                             : RandomModel(rng, Partition::kScatter, {0, 0, 0}, 5, mixed);
    for (std::size_t k = 0; k < m.num_mfs(); ++k) {
      double* p = &m.params[k * kMembershipParamStride];
      p[kMfCentre] = (rng.Uniform() < 0.5 ? -1.0 : 1.0) * magnitude(-300.0, 300.0);
      p[kMfWidth] = magnitude(-300.0, 300.0);
      if (m.kinds[k] == MembershipKind::kGeneralizedBell) p[kMfShape] = magnitude(-3.0, 3.0);
    }
    for (std::size_t i = 0; i < m.n(); ++i) {
      m.offsets[i] = (rng.Uniform() < 0.5 ? -1.0 : 1.0) * magnitude(-300.0, 300.0);
      m.scales[i] = magnitude(-300.0, 300.0);
    }
    ASSERT_EQ(ValidateSugenoView(m.View()), SugenoStatus::kOk);
    for (int k = 0; k < 50; ++k) {
      const std::vector<double> x = {any_double(), any_double(), any_double()};
      const Result r = Forward(m, x);
      ASSERT_EQ(r.status, SugenoStatus::kOk) << x[0] << " " << x[1] << " " << x[2];
      ASSERT_TRUE(std::isfinite(r.y)) << x[0] << " " << x[1] << " " << x[2];
    }
  }
}

TEST(Sugeno, NonFiniteInputIsRejectedAndTheOutputKept) {
  Random rng(17);
  const Model m = RandomModel(rng, Partition::kGrid, {2, 2}, 0, {});
  std::vector<double> ws(SugenoWorkspaceSize(m.n(), m.num_mfs(), m.num_rules));
  for (double bad : {kNaN, kInf, -kInf}) {
    const double x[2] = {1.0, bad};
    double y = 42.0;
    EXPECT_EQ(SugenoEvaluate(m.View(), x, ws.data(), &y), SugenoStatus::kNonFiniteInput);
    EXPECT_EQ(y, 42.0);
  }
}

TEST(Sugeno, InconsistentViewsAreReportedNotRead) {
  Random rng(18);
  const Model m = RandomModel(rng, Partition::kGrid, {2, 3}, 0, {});
  std::vector<double> ws(64);
  const double x[2] = {0.0, 0.0};
  double y = 0.0;
  auto status = [&](const SugenoView<double>& v) { return SugenoEvaluate(v, x, ws.data(), &y); };
  SugenoView<double> v = m.View();
  EXPECT_EQ(status(v), SugenoStatus::kOk);
  v.num_rules = 5;  // not 2 * 3
  EXPECT_EQ(status(v), SugenoStatus::kInvalidModel);
  v = m.View();
  v.num_inputs = 0;
  EXPECT_EQ(status(v), SugenoStatus::kInvalidModel);
  v = m.View();
  v.consequents = nullptr;
  EXPECT_EQ(status(v), SugenoStatus::kInvalidModel);
  v = m.View();
  v.mf_counts = nullptr;
  EXPECT_EQ(status(v), SugenoStatus::kInvalidModel);
  v = m.View();
  v.partition = static_cast<Partition>(7);
  EXPECT_EQ(status(v), SugenoStatus::kInvalidModel);
  std::vector<MembershipKind> kinds = m.kinds;
  kinds[3] = static_cast<MembershipKind>(9);
  v = m.View();
  v.mf_kinds = kinds.data();
  EXPECT_EQ(status(v), SugenoStatus::kInvalidModel);
  EXPECT_EQ(ValidateSugenoView(v), SugenoStatus::kInvalidModel);

  // Parameter checks of the start-up validation.
  auto validate_with = [&](std::size_t index, double value, std::vector<double> Model::*array) {
    Model bad = m;
    (bad.*array)[index] = value;
    return ValidateSugenoView(bad.View());
  };
  EXPECT_EQ(ValidateSugenoView(m.View()), SugenoStatus::kOk);
  EXPECT_EQ(validate_with(1 * kMembershipParamStride + kMfWidth, 0.0, &Model::params),
            SugenoStatus::kInvalidModel);
  EXPECT_EQ(validate_with(1 * kMembershipParamStride + kMfWidth, -1.0, &Model::params),
            SugenoStatus::kInvalidModel);
  EXPECT_EQ(validate_with(0, kNaN, &Model::params), SugenoStatus::kInvalidModel);
  EXPECT_EQ(validate_with(1, 0.0, &Model::scales), SugenoStatus::kInvalidModel);
  EXPECT_EQ(validate_with(0, kInf, &Model::offsets), SugenoStatus::kInvalidModel);
  EXPECT_EQ(validate_with(4, kInf, &Model::consequents), SugenoStatus::kInvalidModel);
  Model bell = m;
  bell.kinds[2] = MembershipKind::kGeneralizedBell;
  bell.params[2 * kMembershipParamStride + kMfShape] = 2.0;
  EXPECT_EQ(ValidateSugenoView(bell.View()), SugenoStatus::kOk);
  bell.params[2 * kMembershipParamStride + kMfShape] = 0.0;
  EXPECT_EQ(ValidateSugenoView(bell.View()), SugenoStatus::kInvalidModel);
}

TEST(Sugeno, ConsequentOverflowIsReportedAsNonFinite) {
  Model m;
  m.partition = Partition::kScatter;
  m.num_rules = 2;
  m.counts = {2};
  m.kinds = {MembershipKind::kGaussian, MembershipKind::kGaussian};
  m.params = {0.0, 1.0, 0.0, 1.0, 1.0, 0.0};
  m.offsets = {0.0};
  m.scales = {1.0};
  m.consequents = {1e300, 0.0, -1e300, 0.0};
  std::vector<double> ws(SugenoWorkspaceSize(1, 2, 2));
  const double x[1] = {1e200};
  double y = 7.0;
  EXPECT_EQ(SugenoEvaluate(m.View(), x, ws.data(), &y), SugenoStatus::kNonFinite);
  EXPECT_EQ(y, 7.0);
}

TEST(Sugeno, RegressorRowTimesConsequentsIsTheOutput) {
  Random rng(19);
  for (int trial = 0; trial < 20; ++trial) {
    const Model m = trial % 2 == 0 ? RandomModel(rng, Partition::kGrid, {2, 3}, 0, {})
                                   : RandomModel(rng, Partition::kScatter, {0, 0, 0}, 4, {});
    const std::vector<double> x = NearbyInput(rng, m);
    std::vector<double> ws(SugenoWorkspaceSize(m.n(), m.num_mfs(), m.num_rules));
    ASSERT_EQ(SugenoFiringStrengths(m.View(), x.data(), ws.data()), SugenoStatus::kOk);
    std::vector<double> row(m.num_rules * SugenoConsequentStride(m.n()));
    SugenoConsequentRegressor(m.View(), ws.data(), row.data());
    double dot = 0.0;
    for (std::size_t k = 0; k < row.size(); ++k) dot += row[k] * m.consequents[k];
    EXPECT_NEAR(dot, NaiveEvaluate(m, x).y, 1e-12 * (1.0 + std::fabs(dot)));
  }
}

TEST(Sugeno, FloatTracksDoubleAndStaysFinite) {
  Random rng(20);
  Ranges mixed;
  mixed.bell_fraction = 0.3;
  for (int trial = 0; trial < 20; ++trial) {
    const Model m = trial % 2 == 0 ? RandomModel(rng, Partition::kGrid, {3, 3}, 0, mixed)
                                   : RandomModel(rng, Partition::kScatter, {0, 0, 0}, 8, mixed);
    const TypedModel<float> f(m);
    ASSERT_EQ(ValidateSugenoView(f.View()), SugenoStatus::kOk);
    std::vector<float> ws(SugenoWorkspaceSize(m.n(), m.num_mfs(), m.num_rules));
    for (int k = 0; k < 20; ++k) {
      const std::vector<double> x = NearbyInput(rng, m);
      std::vector<float> xf;
      for (double v : x) xf.push_back(static_cast<float>(v));
      float y = 0.0f;
      ASSERT_EQ(SugenoEvaluate(f.View(), xf.data(), ws.data(), &y), SugenoStatus::kOk);
      // Same evaluation in double from the float-rounded inputs: only arithmetic rounding differs.
      std::vector<double> xd(xf.begin(), xf.end());
      EXPECT_NEAR(y, Forward(m, xd).y, 2e-4 * (1.0 + std::fabs(Forward(m, xd).y)));
    }
    for (float big : {1e30f, -1e30f, FLT_MAX, -FLT_MAX, 1e20f}) {
      std::vector<float> xf(m.n(), big);
      float y = 0.0f;
      ASSERT_EQ(SugenoEvaluate(f.View(), xf.data(), ws.data(), &y), SugenoStatus::kOk) << big;
      EXPECT_TRUE(std::isfinite(y)) << big;
    }
  }
}

// Derivatives through the forward pass with jets, against central differences in double.
template <int N>
void ExpectJetDerivativesMatch(const Model& m, const std::vector<std::size_t>& param_indices,
                               Random& rng) {
  using Jet = ceres::Jet<double, N>;
  ASSERT_EQ(param_indices.size(), static_cast<std::size_t>(N));
  TypedModel<Jet> jm(m);
  for (int k = 0; k < N; ++k) jm.params[param_indices[k]].v[k] = 1.0;
  std::vector<Jet> ws(SugenoWorkspaceSize(m.n(), m.num_mfs(), m.num_rules));
  for (int point = 0; point < 10; ++point) {
    const std::vector<double> x = NearbyInput(rng, m);
    std::vector<Jet> xj;
    for (double v : x) xj.push_back(Jet(v));
    Jet y;
    ASSERT_EQ(SugenoEvaluate(jm.View(), xj.data(), ws.data(), &y), SugenoStatus::kOk);
    EXPECT_NEAR(y.a, Forward(m, x).y, 1e-13 * (1.0 + std::fabs(y.a)));
    for (int k = 0; k < N; ++k) {
      Model plus = m, minus = m;
      const double h = 1e-6 * std::max(1.0, std::fabs(m.params[param_indices[k]]));
      plus.params[param_indices[k]] += h;
      minus.params[param_indices[k]] -= h;
      const double fd = (Forward(plus, x).y - Forward(minus, x).y) / (2.0 * h);
      EXPECT_NEAR(y.v[k], fd, 1e-6 * (1.0 + std::fabs(fd))) << "parameter " << param_indices[k];
    }
  }
}

TEST(Sugeno, JetDerivativesWithRespectToCentresAndWidthsMatchFiniteDifferences) {
  Random rng(21);
  // Grid 2 x 3: 5 Gaussian MFs, derivatives w.r.t. every c and sigma.
  const Model grid = RandomModel(rng, Partition::kGrid, {2, 3}, 0, {});
  std::vector<std::size_t> indices;
  for (std::size_t k = 0; k < grid.num_mfs(); ++k) {
    indices.push_back(k * kMembershipParamStride + kMfCentre);
    indices.push_back(k * kMembershipParamStride + kMfWidth);
  }
  ExpectJetDerivativesMatch<10>(grid, indices, rng);

  // Scatter, 2 inputs x 2 rules of bells: a, b and c of every MF.
  Ranges bells;
  bells.bell_fraction = 1.0;
  const Model scatter = RandomModel(rng, Partition::kScatter, {0, 0}, 2, bells);
  indices.clear();
  for (std::size_t k = 0; k < scatter.params.size(); ++k) indices.push_back(k);
  ExpectJetDerivativesMatch<12>(scatter, indices, rng);
}

TEST(Sugeno, EvaluationDoesNotAllocate) {
  Random rng(22);
  const Model m = RandomModel(rng, Partition::kGrid, {3, 3, 2}, 0, {});
  const TypedModel<float> f(m);
  using Jet = ceres::Jet<double, 4>;
  TypedModel<Jet> jm(m);
  double ws[SugenoWorkspaceSize(3, 8, 18)];
  float wsf[SugenoWorkspaceSize(3, 8, 18)];
  Jet wsj[SugenoWorkspaceSize(3, 8, 18)];
  double row[18 * 4];
  const std::vector<double> x = NearbyInput(rng, m);
  const float xf[3] = {static_cast<float>(x[0]), static_cast<float>(x[1]),
                       static_cast<float>(x[2])};
  const Jet xj[3] = {Jet(x[0]), Jet(x[1]), Jet(x[2])};
  const SugenoView<double> view = m.View();
  const SugenoView<float> view_f = f.View();
  const SugenoView<Jet> view_j = jm.View();
  double y = 0.0;
  float yf = 0.0f;
  Jet yj;
  const double far[3] = {1e300, -1e300, 0.0};

  test::ResetHeapCount();
  test::SetHeapCounting(true);
  for (int k = 0; k < 100; ++k) {
    SugenoEvaluate(view, x.data(), ws, &y);
    SugenoEvaluate(view, far, ws, &y);
    SugenoFiringStrengths(view, x.data(), ws);
    SugenoConsequentRegressor(view, ws, row);
    SugenoEvaluate(view_f, xf, wsf, &yf);
    SugenoEvaluate(view_j, xj, wsj, &yj);
    ValidateSugenoView(view);
  }
  test::SetHeapCounting(false);
  EXPECT_EQ(test::HeapCount(), 0);
  EXPECT_TRUE(std::isfinite(y) && std::isfinite(yf) && std::isfinite(yj.a));

  // The counter itself works.
  test::SetHeapCounting(true);
  std::vector<double>* probe = new std::vector<double>(10);
  test::SetHeapCounting(false);
  delete probe;
  EXPECT_GE(test::HeapCount(), 2);
}

// What generated firmware code looks like: constexpr tables, a constexpr view, a fixed workspace.
constexpr std::size_t kCounts[] = {2, 2};
constexpr MembershipKind kKinds[] = {MembershipKind::kGaussian, MembershipKind::kGaussian,
                                     MembershipKind::kGeneralizedBell,
                                     MembershipKind::kGeneralizedBell};
constexpr double kParams[] = {0.0, 1.0, 0.0, 2.0, 1.5, 0.0, -1.0, 1.0, 2.0, 1.0, 2.0, 1.0};
constexpr double kOffsets[] = {10.0, 0.0};
constexpr double kScales[] = {5.0, 1.0};
constexpr double kConsequents[] = {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 2.0, 1.0, 1.0, -1.0, 0.5, 3.0};
constexpr SugenoView<double> kView{Partition::kGrid, 2,        4,       kCounts,     kKinds,
                                   kParams,          kOffsets, kScales, kConsequents};
static_assert(CheckSugenoStructure(kView) == SugenoStatus::kOk);
static_assert(SugenoNumMfs(kView) == 4);
static_assert(GridRuleMf(kCounts, 2, 2, 0) == 1 && GridRuleMf(kCounts, 2, 2, 1) == 0);
static_assert(SugenoWorkspaceSize(2, 4, 4) == 10);

TEST(Sugeno, ConstexprTablesEvaluateLikeVectors) {
  Model m;
  m.partition = Partition::kGrid;
  m.counts.assign(std::begin(kCounts), std::end(kCounts));
  m.num_rules = 4;
  m.kinds.assign(std::begin(kKinds), std::end(kKinds));
  m.params.assign(std::begin(kParams), std::end(kParams));
  m.offsets.assign(std::begin(kOffsets), std::end(kOffsets));
  m.scales.assign(std::begin(kScales), std::end(kScales));
  m.consequents.assign(std::begin(kConsequents), std::end(kConsequents));
  ASSERT_EQ(ValidateSugenoView(kView), SugenoStatus::kOk);
  double ws[SugenoWorkspaceSize(2, 4, 4)];
  for (double x0 : {0.0, 12.0, 20.0}) {
    for (double x1 : {-1.0, 0.5, 2.0}) {
      const double x[2] = {x0, x1};
      double y = 0.0;
      ASSERT_EQ(SugenoEvaluate(kView, x, ws, &y), SugenoStatus::kOk);
      EXPECT_NEAR(y, NaiveEvaluate(m, {x0, x1}).y, 1e-12);
    }
  }
}

}  // namespace
}  // namespace anfis::runtime
