// The one-step multiple-model identification (runtime/one_step_mmo.h): paths, errors and the
// tests between the hypotheses by hand, the free-step (disturbance) test and its bound, C's
// tolerance on its departure, the horizon, and non-finite and huge residuals, for float and double.
#include "anfis/runtime/one_step_mmo.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace anfis::runtime {
namespace {

template <typename T>
class OneStepMmoTest : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(OneStepMmoTest, Scalars);

template <typename T>
MmoThresholds<T> Gamma(T g) {
  return {g, g, g, g};
}

// Paths over `samples` samples in which A's residual is 0, B's 3, C's 2 and U's a constant
// `u_residual` cm per sample (a free step of that size fits U exactly).
template <typename T>
OneStepMmo<T> ConstantStepPaths(T u_residual, int samples) {
  OneStepMmo<T> m;
  m.Start(T(0), T(0), T(0.0025));
  for (int k = 0; k < samples; ++k) {
    const T r[kMmoNumModels] = {T(0), T(3), T(2), u_residual};
    m.Add(r, 100);
  }
  return m;
}

// Whether A is identified under tests c (Gamma 1 cm for every model).
template <typename T>
bool NamesA(const OneStepMmo<T>& m, const OneStepMmoConfig<T>& c) {
  return m.Decide(Gamma<T>(T(1)), c).identified[kMmoModelA];
}

TYPED_TEST(OneStepMmoTest, PathsAndErrorsByHand) {
  using T = TypeParam;
  OneStepMmo<T> m;
  m.Start(T(0.5), T(0.1), T(0.0025));
  // Residuals of A, B, C, U; minus the bias 0.1 they add 0, 1, 2, 3 cm per sample.
  const T r[kMmoNumModels] = {T(0.1), T(1.1), T(2.1), T(3.1)};
  m.Add(r, 10);
  m.Add(r, 10);
  EXPECT_EQ(m.samples(), 2u);
  // Paths: A 0, 0; B 1, 2; C 2, 4; U 3, 6; errors about the anchor 0.5.
  EXPECT_NEAR(m.deviation(kMmoModelA), -0.5, 1e-6);
  EXPECT_NEAR(m.deviation(kMmoModelU), 5.5, 1e-5);
  const OneStepMmoConfig<T> c{T(16), T(0), T(0), 10, T(0), 0, 0, 0, 0};
  const MmoDecision<T> d = m.Decide(Gamma<T>(T(1)), c);
  ASSERT_TRUE(d.valid);
  EXPECT_NEAR(d.f[kMmoModelA], 0.5, 1e-6);                             // sqrt((0.25 + 0.25) / 2)
  EXPECT_NEAR(d.f[kMmoModelB], std::sqrt((0.25 + 2.25) / 2.0), 1e-5);  // 0.5, 1.5
  EXPECT_FALSE(d.b[kMmoModelA]);
  EXPECT_TRUE(d.b[kMmoModelB]);
  // A explains and every other path is far worse: A alone is identified.
  EXPECT_TRUE(d.identified[kMmoModelA]);
  EXPECT_FALSE(d.identified[kMmoModelB]);
  EXPECT_FALSE(d.identified[kMmoModelC]);
  EXPECT_FALSE(d.identified[kMmoModelU]);
}

TYPED_TEST(OneStepMmoTest, CloseHypothesesStayUndecided) {
  using T = TypeParam;
  OneStepMmo<T> m;
  m.Start(T(0), T(0), T(0.0025));
  // A matches; C is 0.02 cm per sample off: after three samples (0.02, 0.04, 0.06) the
  // log-likelihood ratio is 0.0056 / 0.005 = 1.12, far below 16.
  for (int k = 0; k < 3; ++k) {
    const T r[kMmoNumModels] = {T(0), T(5), T(0.02), T(5)};
    m.Add(r, 100);
  }
  const MmoDecision<T> d = m.Decide(Gamma<T>(T(1)), {T(16), T(0), T(0), 100, T(0), 0, 0, 0, 0});
  EXPECT_FALSE(d.identified[kMmoModelA]);
  EXPECT_FALSE(d.identified[kMmoModelC]);
  // With a separation of 1 the evidence suffices.
  EXPECT_TRUE(NamesA<T>(m, {T(1), T(0), T(0), 100, T(0), 0, 0, 0, 0}));
}

// A closed and a fully open valve both within Gamma: the one that explains the level worse by
// the separation is out (b), which is all the confirmation reads after a loss of the loop. A's
// residual is 0, B's 0.02 cm per sample: after 10 samples L(B : A) = 0.0004 x 385 / 0.005 =
// 30.8: B is out although A is not yet identified (C, 0.01 cm per sample, is within
// L(C : A) = 7.7 of it); C is not tested against A by this rule.
TYPED_TEST(OneStepMmoTest, TheWorseOfAAndBIsOutByTheSeparation) {
  using T = TypeParam;
  OneStepMmo<T> m;
  m.Start(T(0), T(0), T(0.0025));
  for (int k = 0; k < 10; ++k) {
    const T r[kMmoNumModels] = {T(0), T(0.02), T(0.01), T(0.5)};
    m.Add(r, 100);
  }
  const MmoDecision<T> d = m.Decide(Gamma<T>(T(1)), {T(16), T(0), T(0), 100, T(0), 0, 0, 0, 0});
  EXPECT_NEAR(d.f[kMmoModelB], 0.02 * std::sqrt(385.0 / 10.0), 1e-5);  // within Gamma
  EXPECT_FALSE(d.b[kMmoModelA]);
  EXPECT_TRUE(d.b[kMmoModelB]);
  EXPECT_FALSE(d.b[kMmoModelC]);           // C is not tested against A by this rule
  EXPECT_FALSE(d.identified[kMmoModelA]);  // C is within the separation of A
  // Below the separation both stay in.
  const MmoDecision<T> e = m.Decide(Gamma<T>(T(1)), {T(40), T(0), T(0), 100, T(0), 0, 0, 0, 0});
  EXPECT_FALSE(e.b[kMmoModelA]);
  EXPECT_FALSE(e.b[kMmoModelB]);
  // B beyond its Gamma is out by eq. (22) alone; A stays in.
  const MmoDecision<T> g =
      m.Decide({T(1), T(0.01), T(1), T(1)}, {T(40), T(0), T(0), 100, T(0), 0, 0, 0, 0});
  EXPECT_FALSE(g.b[kMmoModelA]);
  EXPECT_TRUE(g.b[kMmoModelB]);
}

TYPED_TEST(OneStepMmoTest, AConstantStepIsNotAValveFaultWithTheDisturbanceTest) {
  using T = TypeParam;
  // U's residual is a constant 0.1 cm per sample (a free step fits it exactly); A's is 0: A
  // explains the path, but no better than the free step.
  const OneStepMmo<T> m = ConstantStepPaths(T(0.1), 10);
  EXPECT_TRUE(NamesA<T>(m, {T(4), T(0), T(0), 100, T(0), 0, 0, 0, 0}));
  EXPECT_FALSE(NamesA<T>(m, {T(4), T(4), T(0), 100, T(0), 0, 0, 0, 0}));
}

// With the free step bounded by d_max, a step larger than any disturbance is a valve fault by
// its size: U's residual is a constant 0.1 cm per sample and A matches it. Unbounded (or bounded
// above 0.1) G fits it as well as A does; bounded at 0.04 G leaves 0.06 m per sample, which
// after 10 samples is a log-likelihood ratio of 0.0036 x 385 / 0.005 = 277.
TYPED_TEST(OneStepMmoTest, ABoundedFreeStepTellsAValveByTheSizeOfItsStep) {
  using T = TypeParam;
  const OneStepMmo<T> m = ConstantStepPaths(T(0.1), 10);
  EXPECT_FALSE(NamesA<T>(m, {T(4), T(4), T(0), 100, T(0), 0, 0, 0, 0}));
  EXPECT_FALSE(NamesA<T>(m, {T(4), T(4), T(0.2), 100, T(0), 0, 0, 0, 0}));
  EXPECT_TRUE(NamesA<T>(m, {T(4), T(4), T(0.04), 100, T(0), 0, 0, 0, 0}));
  EXPECT_FALSE(NamesA<T>(m, {T(4), T(300), T(0.04), 100, T(0), 0, 0, 0, 0}));
  // A step within the bound stays a disturbance: U's residual 0.03 cm per sample, A's 0.
  const OneStepMmo<T> small = ConstantStepPaths(T(0.03), 40);
  EXPECT_TRUE(NamesA<T>(small, {T(4), T(0), T(0.04), 100, T(0), 0, 0, 0, 0}));
  EXPECT_FALSE(NamesA<T>(small, {T(4), T(4), T(0.04), 100, T(0), 0, 0, 0, 0}));
}

// C's departure known to +-rho: the level departs from U's path by 0.1 cm per sample, C predicts
// 0.11 (a frozen valve whose flow change the model overstates by 10 %). Plain, C's path drifts by
// 0.01 m: f_C = 0.01 x sqrt(sum m^2 / 30) = 0.178 after 30 samples, over Gamma = 0.05. Within
// rho = 0.05 it keeps 0.0045 m (f_C = 0.080, still over); within rho = 0.2 it fits (s = -1 / 11).
// A's plain test does not move with rho.
TYPED_TEST(OneStepMmoTest, CsDepartureKnownWithinAToleranceFitsAnOverstatedGain) {
  using T = TypeParam;
  OneStepMmo<T> m;
  m.Start(T(0), T(0), T(0.0025));
  for (int k = 0; k < 30; ++k) {
    const T r[kMmoNumModels] = {T(1), T(-1), T(-0.01), T(0.1)};
    m.Add(r, 100);
  }
  const T sum_mm_over_m = T(30 * 31 * 61 / 6) / T(30);
  const MmoDecision<T> plain =
      m.Decide(Gamma<T>(T(0.05)), {T(16), T(0), T(0), 100, T(0), 0, 0, 0, 0});
  EXPECT_NEAR(plain.f[kMmoModelC], 0.01 * std::sqrt(sum_mm_over_m), 1e-4);
  EXPECT_FALSE(plain.identified[kMmoModelC]);
  const MmoDecision<T> tight =
      m.Decide(Gamma<T>(T(0.05)), {T(16), T(0), T(0), 100, T(0.05), 0, 0, 0, 0});
  EXPECT_NEAR(tight.f[kMmoModelC], 0.0045 * std::sqrt(sum_mm_over_m), 1e-4);
  EXPECT_FALSE(tight.identified[kMmoModelC]);
  const MmoDecision<T> wide =
      m.Decide(Gamma<T>(T(0.05)), {T(16), T(0), T(0), 100, T(0.2), 0, 0, 0, 0});
  EXPECT_NEAR(wide.f[kMmoModelC], 0.0, 1e-3);
  EXPECT_TRUE(wide.identified[kMmoModelC]);
  EXPECT_EQ(wide.f[kMmoModelA], plain.f[kMmoModelA]);
  EXPECT_EQ(wide.f[kMmoModelB], plain.f[kMmoModelB]);
  // A tolerance that is not finite makes the decision invalid.
  EXPECT_FALSE(m.Decide(Gamma<T>(T(0.05)),
                        {T(16), T(0), T(0), 100, std::numeric_limits<T>::quiet_NaN(), 0, 0, 0, 0})
                   .valid);
}

// The free step with the loop's moves known to +-rho: U's path is a drain of 0.03 cm per sample
// plus 20 % of the effect of the loop's moves since the change (D_C grows as the loop reacts), the
// predictors' overstated sensitivity to u1; A's residual is 0. Bounded at 0.04 cm and with rho = 0
// G is left with 0.2 D_C and A passes for the cause; with rho = 0.25 G explains the path as well
// as A does, and A is not named.
TYPED_TEST(OneStepMmoTest, TheFreeStepAllowsForTheModelsErrorOnTheLoopsMoves) {
  using T = TypeParam;
  OneStepMmo<T> m;
  m.Start(T(0), T(0), T(0.0025));
  for (int k = 1; k <= 40; ++k) {
    const T move = T(0.004) * static_cast<T>(k);  // e_U - e_C: the loop's moves, growing
    const T e_u = T(0.03) + T(0.2) * move;
    const T r[kMmoNumModels] = {T(0), T(3), e_u - move, e_u};
    m.Add(r, 100);
  }
  EXPECT_TRUE(NamesA<T>(m, {T(4), T(4), T(0.04), 100, T(0), 0, 0, 0, 0}));
  EXPECT_FALSE(NamesA<T>(m, {T(4), T(4), T(0.04), 100, T(0.25), 0, 0, 0, 0}));
  // Without the disturbance test A is named either way.
  EXPECT_TRUE(NamesA<T>(m, {T(4), T(0), T(0.04), 100, T(0.25), 0, 0, 0, 0}));
}

TYPED_TEST(OneStepMmoTest, TheHorizonEndsThePath) {
  using T = TypeParam;
  OneStepMmo<T> m;
  m.Start(T(0), T(0), T(0.0025));
  const T r[kMmoNumModels] = {T(0), T(1), T(1), T(1)};
  for (int k = 0; k < 10; ++k) m.Add(r, 4);
  EXPECT_EQ(m.samples(), 4u);
  EXPECT_NEAR(m.deviation(kMmoModelB), 4.0, 1e-6);
}

// A stuck-open valve one sample after the knee (the detector placed the change one sample early,
// as in the paper's stuck-at-maximum scenario): over the first two samples of a path started
// one sample before the knee, B's prediction rises 0.1 cm a sample that the level does not (its
// residual -0.1) while U's matches; from the third on U's falls 0.1 cm a sample short and B's
// matches. Without slack B's path keeps the offset (-0.2 cm, above Gamma_B = 0.1 cm); with a
// slack of 1 the latest candidate change fits B exactly and B is named, and the free step,
// bounded at 0.02 cm a sample, cannot take U's 0.1 cm from any candidate. With the residuals
// shifted so that the change is at the path's start, slack 0 and slack 1 decide alike.
TYPED_TEST(OneStepMmoTest, TheChangeTimesSlackFitsAChangeTheKneePlacedEarly) {
  using T = TypeParam;
  const OneStepMmoConfig<T> c{T(16), T(16), T(0.02), 100, T(0), 0, 0, 0, 1};
  const MmoThresholds<T> gamma{T(1), T(0.1), T(1), T(1)};
  const auto paths = [](std::uint32_t slack, int late) {
    OneStepMmo<T> m;
    m.Start(T(0), T(0), T(0.0025), slack);
    for (int k = 0; k < 12; ++k) {
      const bool before = k < late;
      const T r[kMmoNumModels] = {before ? T(0.1) : T(0.2), before ? T(-0.1) : T(0),
                                  before ? T(0) : T(0.1), before ? T(0) : T(0.1)};
      m.Add(r, 100);
    }
    return m;
  };
  const MmoDecision<T> without = paths(0, 2).Decide(gamma, c);
  EXPECT_TRUE(without.b[kMmoModelB]);
  EXPECT_FALSE(without.identified[kMmoModelB]);
  const MmoDecision<T> with = paths(1, 2).Decide(gamma, c);
  EXPECT_NEAR(with.f[kMmoModelB], 0.0, 1e-6);
  EXPECT_FALSE(with.b[kMmoModelB]);
  EXPECT_TRUE(with.identified[kMmoModelB]);
  EXPECT_FALSE(with.identified[kMmoModelA]);
  // A change at the start: B fits from the first candidate with or without slack.
  const MmoDecision<T> at_start = paths(0, 0).Decide(gamma, c);
  const MmoDecision<T> at_start_slack = paths(1, 0).Decide(gamma, c);
  EXPECT_TRUE(at_start.identified[kMmoModelB]);
  EXPECT_TRUE(at_start_slack.identified[kMmoModelB]);
  EXPECT_NEAR(at_start.f[kMmoModelB], at_start_slack.f[kMmoModelB], 1e-6);
  // C keeps the knee: its residual counts only from the second sample of a slack-1 path.
  OneStepMmo<T> m;
  m.Start(T(0), T(0), T(0.0025), 1);
  const T r[kMmoNumModels] = {T(0), T(0), T(0.3), T(0)};
  m.Add(r, 100);
  EXPECT_NEAR(m.deviation(kMmoModelC), 0.0, 1e-6);
  m.Add(r, 100);
  EXPECT_NEAR(m.deviation(kMmoModelC), 0.3, 1e-6);
}

TYPED_TEST(OneStepMmoTest, NonFiniteAndHugeResidualsKeepEverythingFinite) {
  using T = TypeParam;
  const T nan = std::numeric_limits<T>::quiet_NaN();
  const T huge = std::numeric_limits<T>::max();
  OneStepMmo<T> m;
  m.Start(nan, huge, T(0.0025));
  const T skipped[kMmoNumModels] = {nan, T(0), T(0), T(0)};
  m.Add(skipped, 100);
  EXPECT_EQ(m.samples(), 0u);
  EXPECT_FALSE(
      m.Decide(Gamma<T>(T(1)), {T(16), T(0), T(0), 100, T(0), 0, 0, 0, 0}).valid);  // no sample yet
  for (int k = 0; k < 600; ++k) {
    const T r[kMmoNumModels] = {huge, -huge, huge / T(3), T(1e30)};
    m.Add(r, kOneStepMmoMaxHorizon);
  }
  const MmoDecision<T> d = m.Decide(Gamma<T>(T(1)), {T(16), T(16), T(0), 600, T(0), 0, 0, 0, 0});
  ASSERT_TRUE(d.valid);
  for (int x = 0; x < kMmoNumModels; ++x) {
    EXPECT_TRUE(std::isfinite(static_cast<double>(d.f[x]))) << x;
  }
  EXPECT_TRUE(d.b[kMmoModelB]);  // clamped at the path limit
  // A huge anchor (the mean path before a change of huge readings) is clamped like the path.
  OneStepMmo<T> far;
  far.Start(huge, T(0), T(0.0025));
  for (int k = 0; k < 600; ++k) {
    const T r[kMmoNumModels] = {T(0), T(1), T(1), T(1)};
    far.Add(r, kOneStepMmoMaxHorizon);
  }
  const MmoDecision<T> e = far.Decide(Gamma<T>(T(1)), {T(16), T(16), T(0), 600, T(0), 0, 0, 0, 0});
  for (int x = 0; x < kMmoNumModels; ++x) {
    EXPECT_TRUE(std::isfinite(static_cast<double>(e.f[x]))) << x;
  }
  OneStepMmo<T> bad_variance;
  bad_variance.Start(T(0), T(0), T(0));
  bad_variance.Add(skipped, 10);
  const T ok[kMmoNumModels] = {T(0), T(1), T(1), T(1)};
  bad_variance.Add(ok, 10);
  EXPECT_FALSE(
      bad_variance.Decide(Gamma<T>(T(1)), {T(16), T(0), T(0), 10, T(0), 0, 0, 0, 0}).valid);
}

}  // namespace
}  // namespace anfis::runtime
