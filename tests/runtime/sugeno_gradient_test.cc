// The analytic Sugeno gradient (runtime/sugeno_gradient.h) against automatic differentiation of
// the forward pass (runtime/sugeno.h instantiated with ceres::Jet): random Gaussian, bell and
// mixed models, grid and scatter partitions, ordinary, far-out, clamped and floored inputs; the
// float instantiation; and no heap use.
#include "anfis/runtime/sugeno_gradient.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <new>
#include <string>
#include <vector>

#include "anfis/core/util/random.h"
#include "support/heap_counter.h"

namespace anfis::runtime {

// The float instantiation must compile (firmware may compute on-line gradients in float).
template SugenoStatus SugenoEvaluateWithGradient<float>(const SugenoView<float>&, const float*,
                                                        float*, float*, float*, float*);

namespace {

constexpr int kJetWidth = 8;
using Jet = ceres::Jet<double, kJetWidth>;

enum class Kinds { kGaussian, kBell, kMixed };

struct Model {
  Partition partition = Partition::kGrid;
  std::vector<std::size_t> counts;  // grid: MFs per input; scatter: num_rules each
  std::size_t num_rules = 0;
  std::vector<MembershipKind> kinds;
  std::vector<double> params, offsets, scales, consequents;

  std::size_t n() const { return counts.size(); }
  std::size_t num_mfs() const { return kinds.size(); }
  template <typename T>
  SugenoView<T> View(const std::vector<T>& p, const std::vector<T>& o, const std::vector<T>& s,
                     const std::vector<T>& q) const {
    return {partition, n(),      num_rules, counts.data(), kinds.data(),
            p.data(),  o.data(), s.data(),  q.data()};
  }
};

Model RandomModel(Partition partition, const std::vector<std::size_t>& shape, Kinds kinds,
                  Random* rng) {
  Model m;
  m.partition = partition;
  if (partition == Partition::kGrid) {
    m.counts = shape;
    m.num_rules = 1;
    for (std::size_t c : shape) m.num_rules *= c;
  } else {
    m.num_rules = shape[1];
    m.counts.assign(shape[0], shape[1]);
  }
  std::size_t num_mfs = 0;
  for (std::size_t c : m.counts) num_mfs += c;
  for (std::size_t k = 0; k < num_mfs; ++k) {
    const bool bell = kinds == Kinds::kBell || (kinds == Kinds::kMixed && rng->Uniform() < 0.5);
    m.kinds.push_back(bell ? MembershipKind::kGeneralizedBell : MembershipKind::kGaussian);
    m.params.push_back(rng->Uniform(-0.2, 1.2));              // c
    m.params.push_back(rng->Uniform(0.15, 0.6));              // sigma or a
    m.params.push_back(bell ? rng->Uniform(0.6, 3.0) : 0.0);  // b
  }
  for (std::size_t i = 0; i < m.n(); ++i) {
    m.offsets.push_back(rng->Uniform(-5.0, 5.0));
    m.scales.push_back(rng->Uniform(0.5, 20.0));
  }
  for (std::size_t k = 0; k < m.num_rules * (m.n() + 1); ++k) {
    m.consequents.push_back(rng->Uniform(-3.0, 3.0));
  }
  return m;
}

std::vector<Jet> Jets(const std::vector<double>& v) { return {v.begin(), v.end()}; }

// dy / d mf_params (every slot, Gaussian shape slots included) and dy / d consequents by
// ceres::Jet through SugenoEvaluate, kJetWidth parameters per pass. False when the pass fails.
bool JetGradient(const Model& m, const std::vector<double>& x, double* y,
                 std::vector<double>* premise, std::vector<double>* consequent) {
  std::vector<Jet> p = Jets(m.params), o = Jets(m.offsets), s = Jets(m.scales),
                   q = Jets(m.consequents), xj = Jets(x);
  std::vector<Jet> ws(SugenoWorkspaceSize(m.n(), m.num_mfs(), m.num_rules));
  const std::size_t total = p.size() + q.size();
  premise->assign(p.size(), 0.0);
  consequent->assign(q.size(), 0.0);
  for (std::size_t first = 0; first < total; first += kJetWidth) {
    for (Jet& j : p) j.v.setZero();
    for (Jet& j : q) j.v.setZero();
    for (std::size_t d = 0; d < kJetWidth && first + d < total; ++d) {
      Jet& target = first + d < p.size() ? p[first + d] : q[first + d - p.size()];
      target.v[static_cast<int>(d)] = 1.0;
    }
    Jet out;
    if (SugenoEvaluate(m.View(p, o, s, q), xj.data(), ws.data(), &out) != SugenoStatus::kOk) {
      return false;
    }
    *y = out.a;
    for (std::size_t d = 0; d < kJetWidth && first + d < total; ++d) {
      const double v = out.v[static_cast<int>(d)];
      if (first + d < p.size()) {
        (*premise)[first + d] = v;
      } else {
        (*consequent)[first + d - p.size()] = v;
      }
    }
  }
  return true;
}

struct Analytic {
  SugenoStatus status;
  double y;
  std::vector<double> premise, consequent;
};

Analytic AnalyticGradient(const Model& m, const std::vector<double>& x) {
  std::vector<double> ws(SugenoGradientWorkspaceSize(m.n(), m.num_mfs(), m.num_rules));
  Analytic a{SugenoStatus::kOk, 0.0, std::vector<double>(m.params.size(), -7.0),
             std::vector<double>(m.consequents.size(), -7.0)};
  a.status =
      SugenoEvaluateWithGradient(m.View(m.params, m.offsets, m.scales, m.consequents), x.data(),
                                 ws.data(), &a.y, a.premise.data(), a.consequent.data());
  return a;
}

// Relative agreement to 1e-10 (consequents 1e-12), measured against 1e-3 of the largest
// derivative of the row where a derivative is (near) zero by cancellation or is a subnormal-range
// product (wbar ~ 1e-300 far out, where the jet's multiply-by-inverse division rounds apart).
void ExpectSameGradient(const Model& m, const std::vector<double>& x, const std::string& what,
                        std::size_t* floored = nullptr) {
  double y_jet = 0.0;
  std::vector<double> g_jet, c_jet;
  ASSERT_TRUE(JetGradient(m, x, &y_jet, &g_jet, &c_jet)) << what;
  const Analytic a = AnalyticGradient(m, x);
  ASSERT_EQ(a.status, SugenoStatus::kOk) << what;
  // The same forward pass; jet division rounds differently in the last bits.
  EXPECT_NEAR(a.y, y_jet, 1e-14 * std::max(1.0, std::abs(y_jet))) << what;
  double scale = 0.0;
  for (double v : g_jet) scale = std::max(scale, std::abs(v));
  for (double v : c_jet) scale = std::max(scale, std::abs(v));
  for (std::size_t k = 0; k < g_jet.size(); ++k) {
    ASSERT_TRUE(std::isfinite(a.premise[k])) << what << " slot " << k;
    EXPECT_LE(std::abs(a.premise[k] - g_jet[k]), 1e-10 * std::max(std::abs(g_jet[k]), scale * 1e-3))
        << what << " mf slot " << k << ": analytic " << a.premise[k] << " jet " << g_jet[k];
    if (floored != nullptr && k % kMembershipParamStride == kMfCentre && g_jet[k] == 0.0 &&
        a.premise[k] == 0.0) {
      ++*floored;
    }
  }
  for (std::size_t k = 0; k < c_jet.size(); ++k) {
    EXPECT_LE(std::abs(a.consequent[k] - c_jet[k]),
              1e-12 * std::max(std::abs(c_jet[k]), scale * 1e-3))
        << what << " consequent " << k;
  }
}

std::vector<double> RandomInput(const Model& m, Random* rng, double spread) {
  std::vector<double> x;
  for (std::size_t i = 0; i < m.n(); ++i) {
    x.push_back(m.offsets[i] + m.scales[i] * rng->Uniform(-spread, 1.0 + spread));
  }
  return x;
}

struct Case {
  Partition partition;
  std::vector<std::size_t> shape;  // grid: counts; scatter: {inputs, rules}
  Kinds kinds;
  const char* name;
};

const Case kCases[] = {
    {Partition::kGrid, {2, 3, 2}, Kinds::kGaussian, "grid gaussian"},
    {Partition::kGrid, {2, 2, 2, 2}, Kinds::kBell, "grid bell"},
    {Partition::kGrid, {3, 1, 4}, Kinds::kMixed, "grid mixed"},
    {Partition::kScatter, {5, 20}, Kinds::kGaussian, "scatter gaussian"},
    {Partition::kScatter, {3, 6}, Kinds::kBell, "scatter bell"},
    {Partition::kScatter, {4, 7}, Kinds::kMixed, "scatter mixed"},
};

TEST(SugenoGradient, MatchesJetsOnRandomModelsAndInputs) {
  Random rng(1301);
  for (const Case& c : kCases) {
    for (int model = 0; model < 4; ++model) {
      const Model m = RandomModel(c.partition, c.shape, c.kinds, &rng);
      for (int sample = 0; sample < 25; ++sample) {
        ExpectSameGradient(m, RandomInput(m, &rng, 0.3), c.name);
      }
    }
  }
}

TEST(SugenoGradient, MatchesJetsFarOutWhereFewRulesFire) {
  Random rng(1302);
  for (const Case& c : kCases) {
    const Model m = RandomModel(c.partition, c.shape, c.kinds, &rng);
    for (double spread : {3.0, 30.0, 1e3}) {
      for (int sample = 0; sample < 10; ++sample) {
        ExpectSameGradient(m, RandomInput(m, &rng, spread), c.name);
      }
    }
  }
}

TEST(SugenoGradient, MatchesJetsWhereMembershipsHitTheFloorOrInputsClamp) {
  Random rng(1303);
  for (const Case& c : kCases) {
    const Model m = RandomModel(c.partition, c.shape, c.kinds, &rng);
    std::size_t floored = 0;
    // Input 0 at +-1e160 or +-1e300 scaled units: clamped to 2^511 ~ 6.7e153 in z, where every
    // Gaussian's -d^2/2 is below -kLogFloor (or d^2 overflows to inf for the narrower ones):
    // floored, derivative 0. Bells stay above the floor there (log mu ~ -2 b 354) and keep their
    // derivatives. At 1e151 nothing clamps or floors, but d log mu / d sigma ~ d^2 / sigma ~ 1e303
    // while one rule dominates: where f_ref - y would cancel (see sugeno_gradient.h).
    for (double far : {1e160, -1e160, 1e300, -1e300, 1e151}) {
      std::vector<double> x = RandomInput(m, &rng, 0.2);
      x[0] = m.offsets[0] + m.scales[0] * far;
      ExpectSameGradient(m, x, std::string(c.name) + " far " + std::to_string(far), &floored);
      // Every input far out: all Gaussian rules at the floor together.
      for (std::size_t i = 0; i < m.n(); ++i) x[i] = m.offsets[i] + m.scales[i] * far;
      ExpectSameGradient(m, x, std::string(c.name) + " all far", &floored);
    }
    if (c.kinds == Kinds::kGaussian) {
      EXPECT_GT(floored, 0u) << c.name;
    }
  }
}

TEST(SugenoGradient, GaussianDerivativesAreZeroExactlyWhereTheForwardPassFloors) {
  const double z = 0x1p511;  // the input clamp
  double g[kMembershipParamStride] = {1.0, 1.0, 1.0};
  GaussianLogMembershipGradient(z, 0.0, 1.0, g);
  EXPECT_EQ(g[kMfCentre], 0.0);
  EXPECT_EQ(g[kMfWidth], 0.0);
  // Just above the floor: d^2 / 2 = kLogFloor / 4, the ordinary formula.
  const double d = std::sqrt(InferenceLimits<double>::kLogFloor / 2.0);
  GaussianLogMembershipGradient(d, 0.0, 1.0, g);
  EXPECT_DOUBLE_EQ(g[kMfCentre], d);
  EXPECT_DOUBLE_EQ(g[kMfWidth], d * d);
  EXPECT_EQ(g[kMfShape], 0.0);
}

TEST(SugenoGradient, BellAtItsPeakHasZeroDerivativeLikeTheJet) {
  Random rng(1304);
  Model m = RandomModel(Partition::kScatter, {2, 3}, Kinds::kBell, &rng);
  // Put input 0 exactly on the centre of rule 1's MF (d == 0, the forward pass's constant branch).
  std::vector<double> x = RandomInput(m, &rng, 0.0);
  m.params[(0 * 3 + 1) * kMembershipParamStride + kMfCentre] = 0.375;
  x[0] = m.offsets[0] + m.scales[0] * 0.375;
  ExpectSameGradient(m, x, "bell peak");
  const Analytic a = AnalyticGradient(m, x);
  for (std::size_t s = 0; s < kMembershipParamStride; ++s) {
    EXPECT_EQ(a.premise[1 * kMembershipParamStride + s], 0.0);
  }
}

TEST(SugenoGradient, MatchesACentralDifferenceOfTheDoubleForwardPass) {
  // Independent of the jets: a few parameters against (y(theta + h) - y(theta - h)) / 2h.
  Random rng(1305);
  for (const Case& c : kCases) {
    Model m = RandomModel(c.partition, c.shape, c.kinds, &rng);
    const std::vector<double> x = RandomInput(m, &rng, 0.1);
    const Analytic a = AnalyticGradient(m, x);
    for (std::size_t slot = 0; slot < m.params.size(); slot += 5) {
      if (m.kinds[slot / kMembershipParamStride] == MembershipKind::kGaussian &&
          slot % kMembershipParamStride == kMfShape) {
        continue;
      }
      const double h = 1e-6;
      Model plus = m, minus = m;
      plus.params[slot] += h;
      minus.params[slot] -= h;
      const double fd = (AnalyticGradient(plus, x).y - AnalyticGradient(minus, x).y) / (2 * h);
      EXPECT_NEAR(a.premise[slot], fd, 1e-7 * std::max(1.0, std::abs(fd))) << c.name << " " << slot;
    }
  }
}

TEST(SugenoGradient, ConsequentGradientIsTheRegressorRowAndMayBeSkipped) {
  Random rng(1306);
  const Model m = RandomModel(Partition::kGrid, {2, 3}, Kinds::kMixed, &rng);
  const std::vector<double> x = RandomInput(m, &rng, 0.2);
  const Analytic a = AnalyticGradient(m, x);
  const SugenoView<double> view = m.View(m.params, m.offsets, m.scales, m.consequents);
  std::vector<double> ws(SugenoGradientWorkspaceSize(m.n(), m.num_mfs(), m.num_rules));
  std::vector<double> premise(m.params.size());
  double y = 0.0;
  ASSERT_EQ(SugenoEvaluateWithGradient(view, x.data(), ws.data(), &y, premise.data(),
                                       static_cast<double*>(nullptr)),
            SugenoStatus::kOk);
  EXPECT_EQ(premise, a.premise);
  std::vector<double> row(m.consequents.size());
  SugenoConsequentRegressor(view, ws.data(), row.data());
  EXPECT_EQ(row, a.consequent);
  // y = sum_k row_k q_k (linearity in the consequents).
  double dot = 0.0;
  for (std::size_t k = 0; k < row.size(); ++k) dot += row[k] * m.consequents[k];
  EXPECT_NEAR(dot, y, 1e-12 * std::max(1.0, std::abs(y)));
}

TEST(SugenoGradient, FailuresLeaveOutputsUntouched) {
  Random rng(1307);
  const Model m = RandomModel(Partition::kGrid, {2, 2}, Kinds::kGaussian, &rng);
  std::vector<double> x = RandomInput(m, &rng, 0.0);
  x[1] = std::numeric_limits<double>::quiet_NaN();
  const Analytic a = AnalyticGradient(m, x);
  EXPECT_EQ(a.status, SugenoStatus::kNonFiniteInput);
  for (double v : a.premise) EXPECT_EQ(v, -7.0);
  for (double v : a.consequent) EXPECT_EQ(v, -7.0);
}

TEST(SugenoGradient, FloatAgreesWithDouble) {
  Random rng(1308);
  const Model m = RandomModel(Partition::kScatter, {4, 5}, Kinds::kMixed, &rng);
  auto to_float = [](const std::vector<double>& v) {
    return std::vector<float>(v.begin(), v.end());
  };
  const std::vector<float> p = to_float(m.params), o = to_float(m.offsets), s = to_float(m.scales),
                           q = to_float(m.consequents);
  for (int sample = 0; sample < 20; ++sample) {
    const std::vector<double> x = RandomInput(m, &rng, 0.2);
    // The double reference from the float-rounded model, so only arithmetic differs.
    Model rounded = m;
    for (std::size_t k = 0; k < p.size(); ++k) rounded.params[k] = p[k];
    for (std::size_t k = 0; k < o.size(); ++k) rounded.offsets[k] = o[k];
    for (std::size_t k = 0; k < s.size(); ++k) rounded.scales[k] = s[k];
    for (std::size_t k = 0; k < q.size(); ++k) rounded.consequents[k] = q[k];
    const std::vector<float> xf = to_float(x);
    std::vector<double> xr(xf.begin(), xf.end());
    const Analytic ref = AnalyticGradient(rounded, xr);
    ASSERT_EQ(ref.status, SugenoStatus::kOk);
    std::vector<float> ws(SugenoGradientWorkspaceSize(m.n(), m.num_mfs(), m.num_rules));
    std::vector<float> g(p.size()), cg(q.size());
    float y = 0.0f;
    ASSERT_EQ(SugenoEvaluateWithGradient(m.View(p, o, s, q), xf.data(), ws.data(), &y, g.data(),
                                         cg.data()),
              SugenoStatus::kOk);
    double scale = 0.0;
    for (double v : ref.premise) scale = std::max(scale, std::abs(v));
    EXPECT_NEAR(y, ref.y, 1e-4 * std::max(1.0, std::abs(ref.y)));
    for (std::size_t k = 0; k < g.size(); ++k) {
      EXPECT_NEAR(g[k], ref.premise[k], 1e-3 * scale) << k;
    }
  }
}

TEST(SugenoGradient, DoesNotAllocate) {
  Random rng(1309);
  const Model m = RandomModel(Partition::kScatter, {5, 20}, Kinds::kMixed, &rng);
  const Model g = RandomModel(Partition::kGrid, {2, 2, 2, 2}, Kinds::kBell, &rng);
  const SugenoView<double> sv = m.View(m.params, m.offsets, m.scales, m.consequents);
  const SugenoView<double> gv = g.View(g.params, g.offsets, g.scales, g.consequents);
  std::vector<double> ws(SugenoGradientWorkspaceSize(m.n(), m.num_mfs(), m.num_rules) +
                         SugenoGradientWorkspaceSize(g.n(), g.num_mfs(), g.num_rules));
  std::vector<double> premise(m.params.size() + g.params.size());
  std::vector<double> consequent(m.consequents.size() + g.consequents.size());
  const std::vector<double> xs = RandomInput(m, &rng, 0.2);
  const std::vector<double> xg = RandomInput(g, &rng, 0.2);
  double y = 0.0;
  int ok = 0;
  test::ResetHeapCount();
  test::SetHeapCounting(true);
  for (int k = 0; k < 10; ++k) {
    ok += SugenoEvaluateWithGradient(sv, xs.data(), ws.data(), &y, premise.data(),
                                     consequent.data()) == SugenoStatus::kOk;
    ok += SugenoEvaluateWithGradient(gv, xg.data(), ws.data(), &y, premise.data(),
                                     consequent.data()) == SugenoStatus::kOk;
  }
  test::SetHeapCounting(false);
  EXPECT_EQ(ok, 20);
  EXPECT_EQ(test::HeapCount(), 0);
}

}  // namespace
}  // namespace anfis::runtime
