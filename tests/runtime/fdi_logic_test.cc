// The FDI decision logic (runtime/fdi_logic.h): Eq. (17)-(18) by hand, Eq. (19) detection,
// sensor alarms, Eq. (20)-(22) per fault pattern, the live-zero check, and Eq. (23) confirmation,
// for float and double.
//
// The closed-loop scenarios (controller failure, stuck at minimum, stuck at maximum) use three
// independent first-order tanks x[k+1] = a x[k] + (1 - a) G u[k] (a = exp(-1 s / 50 s), G = 0.5,
// 0.4, 0.3 cm/%) as both the plant and the four MMO models, so a model fed the valve's true
// opening reproduces the level exactly; the controller is u1 = clamp(40 - 10 (x3 - 12), 0, 100) %.
#include "anfis/runtime/fdi_logic.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <random>
#include <type_traits>

namespace anfis::runtime {
namespace {

template <typename T>
class FdiLogicTest : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(FdiLogicTest, Scalars);

template <typename T>
constexpr T kNaN = std::numeric_limits<T>::quiet_NaN();

// ---------------------------------------------------------------------------------------------
// Eq. (17)-(18)

// A compile-time evaluation: state 1 of the paper with x1 = 30, x^12 = 31.5, x^13 = 28 cm.
constexpr SensorDecision<double> kConstexprDecision = ComputeSensorDecision(30.0, 31.5, 28.0);
static_assert(kConstexprDecision.eta[1] == 3.5 * 1.5, "eta21 = f11 f31");
static_assert(SuspectedSensor(1, 1) == 0 && DecisionFunctionFor(2, 1) == 2, "mapping");

TYPED_TEST(FdiLogicTest, SensorDecisionMatchesHandComputedValues) {
  using T = TypeParam;
  // {x_i, x^_ij, x^_ik} and the hand-computed f and eta; all values are exact in float.
  struct Case {
    T x, lo, hi, f[3], eta[3];
  };
  const Case cases[3] = {
      // state 0: f11 = |28 - 31.5|, f21 = |28 - 30|, f31 = |31.5 - 30|
      {T(30), T(31.5), T(28), {T(3.5), T(2), T(1.5)}, {T(3), T(5.25), T(7)}},
      // state 1: f12 = |25 - 20|, f22 = |25 - 22|, f32 = |20 - 22|
      {T(22), T(20), T(25), {T(5), T(3), T(2)}, {T(6), T(10), T(15)}},
      // state 2: f13 = |14 - 15.5|, f23 = |14 - 15|, f33 = |15.5 - 15|
      {T(15), T(15.5), T(14), {T(1.5), T(1), T(0.5)}, {T(0.5), T(0.75), T(1.5)}},
  };
  for (const Case& c : cases) {
    const SensorDecision<T> d = ComputeSensorDecision(c.x, c.lo, c.hi);
    for (int m = 0; m < 3; ++m) {
      EXPECT_EQ(d.f[m], c.f[m]) << "m = " << m;
      EXPECT_EQ(d.eta[m], c.eta[m]) << "m = " << m;
    }
  }
}

TEST(FdiSuspectedSensor, MapsEachDecisionFunctionToTheSensorInBothFactors) {
  // state 0: eta11 -> h1, eta21 -> h2 (x^12 in both factors), eta31 -> h3; and so on.
  const int expected[3][3] = {{0, 1, 2}, {1, 0, 2}, {2, 0, 1}};
  for (int i = 0; i < 3; ++i) {
    for (int m = 0; m < 3; ++m) {
      EXPECT_EQ(SuspectedSensor(i, m), expected[i][m]);
      EXPECT_EQ(DecisionFunctionFor(i, expected[i][m]), m);
    }
  }
  EXPECT_EQ(SuspectedSensor(3, 0), -1);
  EXPECT_EQ(SuspectedSensor(0, 3), -1);
  EXPECT_EQ(SuspectedSensor(-1, 0), -1);
  EXPECT_EQ(DecisionFunctionFor(0, 3), -1);
}

// The other two sensors of state i, lower first (written out, not derived from SuspectedSensor).
constexpr int kOther[3][2] = {{1, 2}, {0, 2}, {0, 1}};

// Sensor decisions of the three states for true levels h (cm): each measurement x_i = h_i +
// meas_err[i], each estimate x^_ij = h_i + est_err[j] (an observer fed a wrong sensor j is off),
// plus a small deterministic noise.
template <typename T>
void BuildSensorDecisions(const double (&meas_err)[3], const double (&est_err)[3], double noise,
                          SensorDecision<T> (&out)[3]) {
  const double h[3] = {30, 22, 15};
  for (int i = 0; i < 3; ++i) {
    const int j = kOther[i][0];
    const int k = kOther[i][1];
    const double x = h[i] + meas_err[i] + noise * std::sin(1.0 + i);
    const double lo = h[i] + est_err[j] + noise * std::sin(2.0 + i);
    const double hi = h[i] + est_err[k] + noise * std::sin(3.0 + i);
    out[i] = ComputeSensorDecision(T(x), T(lo), T(hi));
  }
}

TYPED_TEST(FdiLogicTest, FailedSensorRaisesOnlyTheDecisionFunctionsPointingAtIt) {
  using T = TypeParam;
  for (int s = 0; s < 3; ++s) {
    double meas_err[3] = {0, 0, 0};
    double est_err[3] = {0, 0, 0};
    meas_err[s] = 5.0;  // the sensor reads 5 cm high
    est_err[s] = 4.0;   // and the observers fed by it estimate 4 cm high
    SensorDecision<T> d[3];
    BuildSensorDecisions<T>(meas_err, est_err, 0.05, d);
    for (int i = 0; i < 3; ++i) {
      for (int m = 0; m < 3; ++m) {
        if (SuspectedSensor(i, m) == s) {
          // 5 x 5 cm^2 in the failed sensor's own state, 4 x 4 cm^2 in the others.
          EXPECT_GT(d[i].eta[m], T(14)) << "sensor " << s << " state " << i << " m " << m;
        } else {
          EXPECT_LT(d[i].eta[m], T(1)) << "sensor " << s << " state " << i << " m " << m;
        }
      }
    }
  }
}

TYPED_TEST(FdiLogicTest, SensorDecisionIsFiniteForHugeFiniteInputs) {
  using T = TypeParam;
  const double big = sizeof(T) == sizeof(double) ? 1e300 : 3e38;
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> dist(-big, big);
  for (int n = 0; n < 100000; ++n) {
    const SensorDecision<T> d = ComputeSensorDecision(T(dist(rng)), T(dist(rng)), T(dist(rng)));
    for (int m = 0; m < 3; ++m) {
      ASSERT_TRUE(std::isfinite(d.f[m]) && d.f[m] >= T(0));
      ASSERT_TRUE(std::isfinite(d.eta[m]) && d.eta[m] >= T(0));
    }
  }
  const T max = std::numeric_limits<T>::max();
  const SensorDecision<T> d = ComputeSensorDecision(max, -max, max);
  EXPECT_EQ(d.f[0], max);  // |max - (-max)| saturates
  EXPECT_EQ(d.f[1], T(0));
  EXPECT_EQ(d.eta[1], max);  // max * max saturates
}

TYPED_TEST(FdiLogicTest, SensorDecisionPropagatesNaN) {
  using T = TypeParam;
  const SensorDecision<T> d = ComputeSensorDecision(kNaN<T>, T(20), T(21));
  EXPECT_EQ(d.f[0], T(1));
  EXPECT_TRUE(std::isnan(d.f[1]) && std::isnan(d.f[2]));
  EXPECT_TRUE(std::isnan(d.eta[0]) && std::isnan(d.eta[1]) && std::isnan(d.eta[2]));
}

// ---------------------------------------------------------------------------------------------
// Eq. (19)

// Three sensor decisions with eta[1] = v in each state (the actuator-fault signature).
template <typename T>
void ActuatorPattern(T v, SensorDecision<T> (&out)[3]) {
  for (auto& d : out) d = SensorDecision<T>{{T(0), T(0), T(0)}, {T(0), v, T(0)}};
}

TYPED_TEST(FdiLogicTest, ActuatorDetectorFiresOnTheProductOfTheEta2s) {
  using T = TypeParam;
  const ActuatorDetectorConfig<T> cfg;  // the paper: 6000 cm^6, no persistence, no hold-off
  EXPECT_TRUE(cfg.IsValid());
  ActuatorDetector<T> det(cfg);
  SensorDecision<T> d[3];
  T eta_a = T(-1);
  ActuatorPattern(T(18), d);  // 18^3 = 5832 cm^6
  d[0].eta[0] = T(1e6);       // the other decision functions do not enter Eq. (19)
  d[2].eta[2] = T(1e6);
  for (int k = 0; k < 10; ++k) EXPECT_FALSE(det.Step(d, &eta_a));
  EXPECT_EQ(eta_a, T(5832));
  d[1].eta[1] = T(20);  // 18 * 20 * 18 = 6480
  EXPECT_TRUE(det.Step(d, &eta_a));
  EXPECT_EQ(eta_a, T(6480));
  EXPECT_TRUE(det.f_act());
}

TYPED_TEST(FdiLogicTest, ActuatorDetectorNeedsPersistenceAndHoldOff) {
  using T = TypeParam;
  SensorDecision<T> high[3];
  SensorDecision<T> low[3];
  ActuatorPattern(T(20), high);  // 8000 cm^6
  ActuatorPattern(T(10), low);   // 1000 cm^6
  {
    ActuatorDetector<T> det({T(6000), 3, 0});
    // Single spikes and pairs never fire.
    using Decisions = SensorDecision<T>[3];
    const Decisions* spikes[] = {&high, &low, &high, &high, &low, &high, &high, &low};
    for (const Decisions* d : spikes) EXPECT_FALSE(det.Step(*d, nullptr));
    EXPECT_FALSE(det.Step(high, nullptr));
    EXPECT_FALSE(det.Step(high, nullptr));
    EXPECT_TRUE(det.Step(high, nullptr));  // third in a row
  }
  {
    ActuatorDetector<T> det({T(6000), 2, 5});
    for (int k = 1; k <= 6; ++k) EXPECT_FALSE(det.Step(high, nullptr)) << "sample " << k;
    EXPECT_TRUE(det.Step(high, nullptr));  // samples 6 and 7 are the first two that count
  }
}

TYPED_TEST(FdiLogicTest, ActuatorDetectorLatchesUntilReset) {
  using T = TypeParam;
  SensorDecision<T> high[3];
  SensorDecision<T> low[3];
  SensorDecision<T> nan[3];
  ActuatorPattern(T(20), high);
  ActuatorPattern(T(0), low);
  ActuatorPattern(kNaN<T>, nan);
  ActuatorDetector<T> det({T(6000), 1, 2});
  EXPECT_FALSE(det.Step(high, nullptr));
  EXPECT_FALSE(det.Step(high, nullptr));
  EXPECT_TRUE(det.Step(high, nullptr));
  for (int k = 0; k < 100; ++k) ASSERT_TRUE(det.Step(low, nullptr));
  T eta_a = T(0);
  EXPECT_TRUE(det.Step(nan, &eta_a));  // a NaN never clears the latch
  EXPECT_TRUE(std::isnan(eta_a));
  det.Reset();
  EXPECT_FALSE(det.f_act());
  EXPECT_FALSE(det.Step(high, nullptr));  // the hold-off applies again after Reset()
  EXPECT_FALSE(det.Step(high, nullptr));
  EXPECT_TRUE(det.Step(high, nullptr));
}

TYPED_TEST(FdiLogicTest, ActuatorDetectorTreatsNaNAsBelowThreshold) {
  using T = TypeParam;
  SensorDecision<T> high[3];
  SensorDecision<T> nan[3];
  ActuatorPattern(T(20), high);
  ActuatorPattern(T(20), nan);
  nan[1].eta[1] = kNaN<T>;
  ActuatorDetector<T> det({T(6000), 2, 0});
  EXPECT_FALSE(det.Step(high, nullptr));
  EXPECT_FALSE(det.Step(nan, nullptr));  // restarts the run
  EXPECT_FALSE(det.Step(high, nullptr));
  for (int k = 0; k < 10; ++k) EXPECT_FALSE(det.Step(nan, nullptr));
  EXPECT_FALSE(det.Step(high, nullptr));
  EXPECT_TRUE(det.Step(high, nullptr));
}

TYPED_TEST(FdiLogicTest, ActuatorDetectorSaturatesEtaA) {
  using T = TypeParam;
  SensorDecision<T> huge[3];
  ActuatorPattern(std::numeric_limits<T>::max() / T(2), huge);
  ActuatorDetector<T> det({T(6000), 1, 0});
  T eta_a = T(0);
  EXPECT_TRUE(det.Step(huge, &eta_a));
  EXPECT_EQ(eta_a, std::numeric_limits<T>::max());
}

TEST(FdiCounters, SaturatingIncrementStopsAtTheMaximum) {
  using fdi_internal::SaturatingIncrement;
  EXPECT_EQ(SaturatingIncrement<std::uint8_t>(254), 255);
  EXPECT_EQ(SaturatingIncrement<std::uint8_t>(255), 255);
  EXPECT_EQ(SaturatingIncrement<std::uint32_t>(0xfffffffeu), 0xffffffffu);
  EXPECT_EQ(SaturatingIncrement<std::uint32_t>(0xffffffffu), 0xffffffffu);
}

// An 8-bit counter makes saturation reachable in a test: the sample counter of a detector that
// ran past 255 samples must still be past its hold-off, not wrapped back into it.
TEST(FdiCounters, ActuatorDetectorCountersSaturateInsteadOfWrapping) {
  SensorDecision<double> high[3];
  SensorDecision<double> low[3];
  ActuatorPattern(20.0, high);
  ActuatorPattern(0.0, low);
  ActuatorDetector<double, std::uint8_t> det({6000.0, 1, 250});
  for (int k = 0; k < 300; ++k) ASSERT_FALSE(det.Step(low, nullptr));
  EXPECT_TRUE(det.Step(high, nullptr));  // wrapped: 301 mod 256 = 45 <= 250 would block it

  // A persistence above the counter's range is clamped to 255 so it can still be reached.
  ActuatorDetector<double, std::uint8_t> slow({6000.0, 1000, 0});
  for (int k = 1; k < 255; ++k) ASSERT_FALSE(slow.Step(high, nullptr)) << k;
  EXPECT_TRUE(slow.Step(high, nullptr));
}

// ---------------------------------------------------------------------------------------------
// Sensor-fault alarms

TYPED_TEST(FdiLogicTest, SensorAlarmsRaiseTheFailedSensor) {
  using T = TypeParam;
  SensorAlarmConfig<T> cfg;  // the paper's 40, 35, 25 cm^2
  cfg.persistence = 2;
  EXPECT_TRUE(cfg.IsValid());
  for (int s = 0; s < 3; ++s) {
    double meas_err[3] = {0, 0, 0};
    double est_err[3] = {0, 0, 0};
    meas_err[s] = 8.0;  // 64 cm^2 in every decision function pointing at s
    est_err[s] = 8.0;
    SensorDecision<T> d[3];
    BuildSensorDecisions<T>(meas_err, est_err, 0.05, d);
    SensorAlarms<T> alarms(cfg);
    EXPECT_FALSE(alarms.Step(d));
    EXPECT_EQ(alarms.failed_sensor(), -1);
    EXPECT_TRUE(alarms.Step(d));
    EXPECT_EQ(alarms.failed_sensor(), s);
  }
}

TYPED_TEST(FdiLogicTest, SensorAlarmsStayQuietBelowThePapersThresholds) {
  using T = TypeParam;
  for (int s = 0; s < 3; ++s) {
    double meas_err[3] = {0, 0, 0};
    double est_err[3] = {0, 0, 0};
    meas_err[s] = 5.0;  // 25 cm^2 < 40 in the own state
    est_err[s] = 4.0;   // 16 cm^2 < 35 and < 25 elsewhere
    SensorDecision<T> d[3];
    BuildSensorDecisions<T>(meas_err, est_err, 0.05, d);
    SensorAlarms<T> alarms(SensorAlarmConfig<T>{});
    for (int k = 0; k < 20; ++k) EXPECT_FALSE(alarms.Step(d));
  }
}

TYPED_TEST(FdiLogicTest, SensorAlarmsIgnoreTheActuatorPattern) {
  using T = TypeParam;
  // Under an actuator fault the estimate from the lower other sensor runs away in every state:
  // eta[1] is high everywhere, which points at sensors 1, 0, 0, not at one sensor.
  const double h[3] = {30, 22, 15};
  SensorDecision<T> d[3];
  for (int i = 0; i < 3; ++i) d[i] = ComputeSensorDecision(T(h[i]), T(h[i] + 8), T(h[i] + 0.1));
  ActuatorDetector<T> det(ActuatorDetectorConfig<T>{});
  SensorAlarms<T> alarms(SensorAlarmConfig<T>{});
  T eta_a = T(0);
  for (int k = 0; k < 100; ++k) {
    EXPECT_TRUE(det.Step(d, &eta_a));
    EXPECT_FALSE(alarms.Step(d));
  }
  EXPECT_GT(eta_a, T(6000));
  EXPECT_EQ(alarms.failed_sensor(), -1);
}

// The frozen-reading test (SensorAlarmConfig::frozen_samples): a reading that stays within the
// tolerance of the first of its run for N samples fails that sensor; leaving the tolerance, a
// reading at or below 0 cm or a NaN restarts the run; off (0) it never fires.
TYPED_TEST(FdiLogicTest, AHeldReadingFailsItsSensor) {
  using T = TypeParam;
  SensorAlarmConfig<T> c;
  c.frozen_samples = 5;
  c.frozen_tolerance_cm = T(0.01);
  SensorAlarms<T> alarms(c);
  int k_feed = 0;  // L2 and L3 move every sample
  const auto feed = [&](T h1) {
    ++k_feed;
    const T h[3] = {h1, T(20) + T(0.1) * T(k_feed % 7), T(10) + T(0.1) * T(k_feed % 5)};
    alarms.ObserveReadings(h);
    return alarms.failed_sensor();
  };
  // 4 held samples, then one 0.02 cm off (a new run from there), then a NaN, then 0 cm.
  for (T h : {T(30), T(30.005), T(29.995), T(30.01), T(30.03), T(30.03), T(30.035), T(30.03)}) {
    EXPECT_EQ(feed(h), -1);
  }
  EXPECT_EQ(feed(std::numeric_limits<T>::quiet_NaN()), -1);
  for (int k = 0; k < 10; ++k) EXPECT_EQ(feed(T(0)), -1);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(feed(T(12)), -1) << k;
  EXPECT_EQ(feed(T(12)), 0);  // the fifth held sample
  EXPECT_EQ(feed(T(40)), 0);  // latched
  SensorAlarms<T> off{SensorAlarmConfig<T>{}};
  const T held[3] = {T(12), T(12), T(12)};
  for (int k = 0; k < 100; ++k) off.ObserveReadings(held);
  EXPECT_EQ(off.failed_sensor(), -1);
}

TYPED_TEST(FdiLogicTest, SensorAlarmsRejectAmbiguityAndNaNAndLatch) {
  using T = TypeParam;
  SensorDecision<T> all_high[3];
  for (auto& d : all_high) d = SensorDecision<T>{{T(10), T(10), T(10)}, {T(100), T(100), T(100)}};
  double meas_err[3] = {0, 8, 0};
  double est_err[3] = {0, 8, 0};
  SensorDecision<T> h2_failed[3];
  BuildSensorDecisions<T>(meas_err, est_err, 0.05, h2_failed);
  SensorDecision<T> h2_nan[3] = {h2_failed[0], h2_failed[1], h2_failed[2]};
  h2_nan[2].eta[DecisionFunctionFor(2, 1)] = kNaN<T>;
  meas_err[1] = est_err[1] = 0;
  meas_err[2] = est_err[2] = 8;
  SensorDecision<T> h3_failed[3];
  BuildSensorDecisions<T>(meas_err, est_err, 0.05, h3_failed);

  SensorAlarmConfig<T> cfg;
  cfg.hold_off = 3;
  SensorAlarms<T> alarms(cfg);
  for (int k = 0; k < 20; ++k) EXPECT_FALSE(alarms.Step(all_high));  // every sensor: none
  for (int k = 0; k < 20; ++k) EXPECT_FALSE(alarms.Step(h2_nan));
  EXPECT_TRUE(alarms.Step(h2_failed));
  EXPECT_EQ(alarms.failed_sensor(), 1);
  for (int k = 0; k < 20; ++k) alarms.Step(h3_failed);
  alarms.Step(h2_nan);
  EXPECT_EQ(alarms.failed_sensor(), 1);  // the first alarm stays
  alarms.Reset();
  EXPECT_EQ(alarms.failed_sensor(), -1);
  for (int k = 0; k < 3; ++k) EXPECT_FALSE(alarms.Step(h3_failed));  // hold-off again
  EXPECT_TRUE(alarms.Step(h3_failed));
  EXPECT_EQ(alarms.failed_sensor(), 2);
}

// ---------------------------------------------------------------------------------------------
// Eq. (20)-(22)

template <typename T>
MmoThresholds<T> Gammas() {
  return {T(1), T(1), T(1), T(1)};
}

struct MmoCase {
  const char* name;
  double x, x_a, x_b, x_c, x_u;  // cm
  int model;                     // the model that explains x
};

// Levels a few samples into each fault: the faulty valve's model tracks x, the others diverge.
constexpr MmoCase kMinCase = {"stuck at minimum", 10.2, 10.0, 25.0, 18.0, 22.0, kMmoModelA};
constexpr MmoCase kMaxCase = {"stuck at maximum", 40.3, 12.0, 40.0, 25.0, 20.0, kMmoModelB};
constexpr MmoCase kLastCase = {"stuck at last", 25.4, 12.0, 40.0, 25.0, 33.0, kMmoModelC};

template <typename T>
MmoDecision<T> Decide(const MmoCase& c, FuMode mode = FuMode::kResidual, bool exclusive = true) {
  return ComputeMmoDecision(T(c.x), T(c.x_a), T(c.x_b), T(c.x_c), T(c.x_u), Gammas<T>(), mode,
                            exclusive);
}

TYPED_TEST(FdiLogicTest, MmoDecisionIdentifiesEachStuckValveInBothModes) {
  using T = TypeParam;
  for (const MmoCase& c : {kMinCase, kMaxCase, kLastCase}) {
    for (FuMode mode : {FuMode::kPaper, FuMode::kResidual}) {
      for (bool exclusive : {true, false}) {
        SCOPED_TRACE(::testing::Message()
                     << c.name << " mode " << int(mode) << " exclusive " << exclusive);
        const MmoDecision<T> d = Decide<T>(c, mode, exclusive);
        EXPECT_TRUE(d.valid);
        EXPECT_NEAR(double(d.f[kMmoModelA]), std::fabs(c.x - c.x_a), 1e-5);
        EXPECT_NEAR(double(d.f[kMmoModelB]), std::fabs(c.x - c.x_b), 1e-5);
        EXPECT_NEAR(double(d.f[kMmoModelC]), std::fabs(c.x - c.x_c), 1e-5);
        const double f_u =
            mode == FuMode::kPaper ? std::fabs(c.x_a - c.x_u) : std::fabs(c.x - c.x_u);
        EXPECT_NEAR(double(d.f[kMmoModelU]), f_u, 1e-5);
        for (int m = 0; m < kMmoNumModels; ++m) {
          EXPECT_EQ(d.b[m], m != c.model) << m;
          EXPECT_EQ(d.eta[m], m == c.model) << m;
          EXPECT_EQ(d.identified[m], m == c.model) << m;
        }
      }
    }
  }
}

TYPED_TEST(FdiLogicTest, MmoDecisionWithoutFaultIdentifiesNothing) {
  using T = TypeParam;
  const MmoCase healthy = {"healthy", 20.3, 20.0, 20.5, 19.8, 20.1, -1};
  for (FuMode mode : {FuMode::kPaper, FuMode::kResidual}) {
    const MmoDecision<T> d = Decide<T>(healthy, mode, false);
    for (int m = 0; m < kMmoNumModels; ++m) {
      EXPECT_FALSE(d.b[m]);
      EXPECT_FALSE(d.eta[m]);
      EXPECT_FALSE(d.identified[m]);
    }
  }
}

TYPED_TEST(FdiLogicTest, MmoDecisionExclusiveRule) {
  using T = TypeParam;
  // Nothing explains the measurement: every b is 1 and so every eta of Eq. (21) is 1.
  const MmoCase none = {"unexplained", 55.0, 12.0, 40.0, 25.0, 20.0, -1};
  for (FuMode mode : {FuMode::kPaper, FuMode::kResidual}) {
    const MmoDecision<T> ex = Decide<T>(none, mode, true);
    const MmoDecision<T> paper = Decide<T>(none, mode, false);
    for (int m = 0; m < kMmoNumModels; ++m) {
      EXPECT_TRUE(ex.b[m] && ex.eta[m]);
      EXPECT_FALSE(ex.identified[m]);    // exclusive: no model explains it, no fault
      EXPECT_TRUE(paper.identified[m]);  // the paper's rule: all four faults at once
    }
  }
  // The paper's controller-failure reading: x_u = x_a, the measurement departs from A, B, C.
  const MmoCase fu = {"paper F_U", 30.0, 12.0, 40.0, 25.0, 12.0, kMmoModelU};
  const MmoDecision<T> p = Decide<T>(fu, FuMode::kPaper, true);
  EXPECT_EQ(p.f[kMmoModelU], T(0));
  EXPECT_TRUE(p.identified[kMmoModelU]);
  EXPECT_FALSE(p.identified[kMmoModelA] || p.identified[kMmoModelB] || p.identified[kMmoModelC]);
  // As a residual, f_U = |30 - 12| says the actual-input model does not explain x either.
  const MmoDecision<T> r = Decide<T>(fu, FuMode::kResidual, true);
  EXPECT_EQ(r.f[kMmoModelU], T(18));
  for (int m = 0; m < kMmoNumModels; ++m) EXPECT_FALSE(r.identified[m]);
}

TYPED_TEST(FdiLogicTest, MmoDecisionThresholdIsStrict) {
  using T = TypeParam;
  const MmoThresholds<T> g = {T(0.5), T(2), T(4), T(8)};
  EXPECT_TRUE(g.IsValid());
  // f = (0.5, 2, 4, 8) exactly at the thresholds: not above.
  const MmoDecision<T> at = ComputeMmoDecision(T(20), T(20.5), T(18), T(24), T(28), g);
  for (int m = 0; m < kMmoNumModels; ++m) EXPECT_FALSE(at.b[m]) << m;
  const MmoDecision<T> above =
      ComputeMmoDecision(T(20), T(20.625), T(17.75), T(24.25), T(28.25), g);
  for (int m = 0; m < kMmoNumModels; ++m) EXPECT_TRUE(above.b[m]) << m;
}

TYPED_TEST(FdiLogicTest, MmoDecisionWithNonFiniteInputsIdentifiesNothing) {
  using T = TypeParam;
  const T base[5] = {T(10.2), T(10), T(25), T(18), T(22)};  // stuck at minimum
  for (T bad : {kNaN<T>, std::numeric_limits<T>::infinity(), -std::numeric_limits<T>::infinity()}) {
    for (int pos = 0; pos < 5; ++pos) {
      T v[5] = {base[0], base[1], base[2], base[3], base[4]};
      v[pos] = bad;
      for (FuMode mode : {FuMode::kPaper, FuMode::kResidual}) {
        for (bool exclusive : {true, false}) {
          const MmoDecision<T> d =
              ComputeMmoDecision(v[0], v[1], v[2], v[3], v[4], Gammas<T>(), mode, exclusive);
          EXPECT_FALSE(d.valid) << pos;
          for (int m = 0; m < kMmoNumModels; ++m) {
            EXPECT_FALSE(d.eta[m] || d.identified[m]) << pos << " " << m;
            if (std::isnan(d.f[m])) {
              EXPECT_TRUE(d.b[m]);  // unknown error: "not explained"
            }
          }
        }
      }
    }
  }
  MmoThresholds<T> g = Gammas<T>();
  g.gamma_c = kNaN<T>;
  EXPECT_FALSE(g.IsValid());
  EXPECT_FALSE(ComputeMmoDecision(base[0], base[1], base[2], base[3], base[4], g).valid);
  g.gamma_c = T(-1);
  EXPECT_FALSE(ComputeMmoDecision(base[0], base[1], base[2], base[3], base[4], g).valid);
}

TYPED_TEST(FdiLogicTest, MmoDecisionIsFiniteForHugeFiniteInputs) {
  using T = TypeParam;
  const double big = sizeof(T) == sizeof(double) ? 1e300 : 3e38;
  std::mt19937 rng(29);
  std::uniform_real_distribution<double> dist(-big, big);
  for (int n = 0; n < 100000; ++n) {
    const T v[5] = {T(dist(rng)), T(dist(rng)), T(dist(rng)), T(dist(rng)), T(dist(rng))};
    const MmoDecision<T> d = ComputeMmoDecision(v[0], v[1], v[2], v[3], v[4], Gammas<T>(),
                                                n % 2 ? FuMode::kPaper : FuMode::kResidual);
    ASSERT_TRUE(d.valid);
    for (T f : d.f) ASSERT_TRUE(std::isfinite(f) && f >= T(0));
  }
}

// ---------------------------------------------------------------------------------------------
// Live zero

TYPED_TEST(FdiLogicTest, LiveZeroMonitorDebouncesBothWays) {
  using T = TypeParam;
  LiveZeroConfig<T> cfg;  // 3.6 mA
  cfg.persistence = 3;
  EXPECT_TRUE(cfg.IsValid());
  LiveZeroMonitor<T> loop(cfg);
  for (T ma : {T(12), T(4), T(3.6), T(20)}) EXPECT_FALSE(loop.Step(ma)) << ma;
  EXPECT_FALSE(loop.Step(T(3.59)));
  EXPECT_FALSE(loop.Step(T(3.59)));
  EXPECT_FALSE(loop.Step(T(12)));  // a two-sample dip is not a lost loop
  EXPECT_FALSE(loop.Step(T(0)));
  EXPECT_FALSE(loop.Step(T(2)));
  EXPECT_TRUE(loop.Step(T(1)));
  EXPECT_TRUE(loop.lost());
  EXPECT_TRUE(loop.Step(kNaN<T>));
  EXPECT_TRUE(loop.Step(T(8)));
  EXPECT_TRUE(loop.Step(T(8)));
  EXPECT_TRUE(loop.Step(std::numeric_limits<T>::infinity()));  // a non-finite reading is not alive
  EXPECT_TRUE(loop.Step(T(8)));
  EXPECT_TRUE(loop.Step(T(8)));
  EXPECT_FALSE(loop.Step(T(8)));  // reconnected
  loop.Step(T(0));
  loop.Step(T(0));
  loop.Step(T(0));
  EXPECT_TRUE(loop.lost());
  loop.Reset();
  EXPECT_FALSE(loop.lost());

  LiveZeroMonitor<T> fast(LiveZeroConfig<T>{T(3.6), 1});
  EXPECT_TRUE(fast.Step(kNaN<T>));
  EXPECT_FALSE(fast.Step(T(4)));
  EXPECT_TRUE(fast.Step(-std::numeric_limits<T>::infinity()));
}

// ---------------------------------------------------------------------------------------------
// Closed-loop scenarios for Eq. (23)

constexpr double kTankGain[3] = {0.5, 0.4, 0.3};  // cm/%
constexpr int kFactSample = 10;                   // F_ACT set 10 s after the fault

enum class Scenario { kStuckAtMinimum, kStuckAtMaximum, kControllerFailure };

struct Tanks {
  double x[3];  // cm
  void Step(double u_pct) {
    const double a = std::exp(-1.0 / 50.0);
    for (int i = 0; i < 3; ++i) x[i] = a * x[i] + (1 - a) * kTankGain[i] * u_pct;
  }
};

struct ScenarioSample {
  int k;             // s since the fault
  double x[3];       // measured levels (cm)
  Tanks a, b, c, u;  // the four models of the MMOs
  double u_cmd;      // controller output (%)
  double loop_ma;    // u1 loop current (mA)
};

// 400 s from the steady state at u1 = 40 % (levels 20, 16, 12 cm), the fault at k = 0; visit(s)
// sees each sample before plant and models advance. Model C follows u1 as read until F_ACT, then
// holds it; a dead loop reads as u1 = 0 % and CV1 closes.
template <typename Visit>
void RunScenario(Scenario scenario, Visit&& visit) {
  Tanks plant{{20, 16, 12}};
  Tanks a = plant, b = plant, c = plant, u = plant;
  double frozen_u = 0;
  for (int k = 0; k < 400; ++k) {
    ScenarioSample s{};
    s.k = k;
    for (int i = 0; i < 3; ++i) s.x[i] = plant.x[i] + 0.2 * std::sin(0.7 * k + i);
    s.u_cmd = std::min(100.0, std::max(0.0, 40 - 10 * (s.x[2] - 12)));
    const bool dead = scenario == Scenario::kControllerFailure;
    s.loop_ma = dead ? 0.0 : 4 + 0.16 * s.u_cmd;
    const double u_read = dead ? 0.0 : s.u_cmd;
    if (k == kFactSample) frozen_u = u_read;
    s.a = a;
    s.b = b;
    s.c = c;
    s.u = u;
    visit(s);
    plant.Step(scenario == Scenario::kStuckAtMaximum ? 100.0 : 0.0);
    a.Step(0);
    b.Step(100);
    c.Step(k >= kFactSample ? frozen_u : u_read);
    u.Step(u_read);
  }
}

template <typename T>
void DecideAll(const ScenarioSample& s, FuMode mode, MmoDecision<T> (&d)[3]) {
  for (int i = 0; i < 3; ++i) {
    d[i] = ComputeMmoDecision(T(s.x[i]), T(s.a.x[i]), T(s.b.x[i]), T(s.c.x[i]), T(s.u.x[i]),
                              Gammas<T>(), mode);
  }
}

// Controller failure: u1 reads 0 %, so models A, C and U are one model and Eq. (21) identifies
// nothing in either mode; only the live-zero check turns the b_A = 0, b_B = 1 signature into F_U.
TYPED_TEST(FdiLogicTest, ControllerFailureNeedsTheLoopCheck) {
  using T = TypeParam;
  const ConfirmationConfig cc{5, 20};
  for (FuMode mode : {FuMode::kPaper, FuMode::kResidual}) {
    SCOPED_TRACE(int(mode));
    FaultConfirmation<T> without_check(cc);
    FaultConfirmation<T> with_check(cc);
    LiveZeroMonitor<T> loop(LiveZeroConfig<T>{T(3.6), 3});
    int first_alarm = -1;
    RunScenario(Scenario::kControllerFailure, [&](const ScenarioSample& s) {
      MmoDecision<T> d[3];
      DecideAll(s, mode, d);
      for (int i = 0; i < 3; ++i) {
        ASSERT_EQ(s.a.x[i], s.c.x[i]);
        ASSERT_EQ(s.a.x[i], s.u.x[i]);
        if (mode == FuMode::kPaper) {
          ASSERT_EQ(d[i].f[kMmoModelU], T(0));
        }
        ASSERT_FALSE(d[i].b[kMmoModelA]);  // the levels follow the closed-valve model
        for (int m = 0; m < kMmoNumModels; ++m) ASSERT_FALSE(d[i].eta[m] || d[i].identified[m]);
      }
      const bool f_act = s.k >= kFactSample;
      ASSERT_EQ(without_check.Step(d, f_act, false), ActuatorFault::kNone) << s.k;
      const bool lost = loop.Step(T(s.loop_ma));
      if (with_check.Step(d, f_act, lost) != ActuatorFault::kNone && first_alarm < 0) {
        first_alarm = s.k;
      }
    });
    EXPECT_EQ(without_check.alarm(), ActuatorFault::kNone);
    EXPECT_EQ(with_check.alarm(), ActuatorFault::kControllerFailure);
    // F_ACT at 10 s, 20 s of hold-off, then 5 samples of the same candidate.
    EXPECT_EQ(first_alarm, kFactSample + 20 + 5 - 1);
  }
}

// With x_a == x_c == x_u, f_U of the printed Eq. (20) is 0 for any measurement, so b_U = 0 and
// eta_A, eta_B, eta_C (all with the factor b_U) are 0 for any measurement. eta_U = b_A b_B b_C is 1
// only when the u1 = 0 % model fails to explain x, i.e. when the valve is not behaving as closed.
TYPED_TEST(FdiLogicTest, PaperFuIsBlindWhenU1ReadsZero) {
  using T = TypeParam;
  for (double x = -10; x <= 70; x += 0.25) {
    const MmoDecision<T> d =
        ComputeMmoDecision(T(x), T(12), T(40), T(12), T(12), Gammas<T>(), FuMode::kPaper, false);
    ASSERT_EQ(d.f[kMmoModelU], T(0));
    ASSERT_FALSE(d.eta[kMmoModelA] || d.eta[kMmoModelB] || d.eta[kMmoModelC]) << x;
    ASSERT_EQ(d.eta[kMmoModelU], std::fabs(x - 12) > 1 && std::fabs(x - 40) > 1) << x;
  }
  // Where the paper's eta_U is 1 (x = 30: no model explains it) the confirmation still never
  // raises F_U: not with the loop alive (U is never a candidate) and not with it lost (b_A = 1).
  MmoDecision<T> d[3];
  for (auto& di : d) {
    di = ComputeMmoDecision(T(30), T(12), T(40), T(12), T(12), Gammas<T>(), FuMode::kPaper, true);
  }
  ASSERT_TRUE(d[0].identified[kMmoModelU]);
  FaultConfirmation<T> alive(ConfirmationConfig{1, 0});
  FaultConfirmation<T> lost(ConfirmationConfig{1, 0});
  for (int k = 0; k < 100; ++k) {
    EXPECT_EQ(alive.Step(d, true, false), ActuatorFault::kNone);
    EXPECT_EQ(lost.Step(d, true, true), ActuatorFault::kNone);
  }
}

// MMOs left out after a sensor alarm (FaultConfirmation::SetUsable): they neither identify nor
// contradict nor invalidate, and the number required falls to the number that count.
TYPED_TEST(FdiLogicTest, MmosLeftOutNeitherIdentifyNorContradict) {
  using T = TypeParam;
  MmoDecision<T> d[3] = {};
  for (auto& di : d) di.valid = true;
  d[1].identified[kMmoModelB] = true;  // the one that counts names B
  d[0].identified[kMmoModelA] = true;  // a left-out one contradicts it
  d[2].valid = false;                  // another left-out one is invalid
  FaultConfirmation<T> all(ConfirmationConfig{1, 0, 2});
  FaultConfirmation<T> one(ConfirmationConfig{1, 0, 2});
  const bool only_second[3] = {false, true, false};
  one.SetUsable(only_second);
  EXPECT_EQ(all.Step(d, true, false), ActuatorFault::kNone);
  EXPECT_EQ(one.Step(d, true, false), ActuatorFault::kStuckAtMaximum);
  // A lost loop: the valve behaves as closed in the one that counts.
  d[1].b[kMmoModelB] = true;
  FaultConfirmation<T> lost(ConfirmationConfig{1, 0, 3});
  lost.SetUsable(only_second);
  EXPECT_EQ(lost.Step(d, true, true), ActuatorFault::kControllerFailure);
  // None counting: no candidate at all.
  const bool none[3] = {false, false, false};
  FaultConfirmation<T> blind(ConfirmationConfig{1, 0, 1});
  blind.SetUsable(none);
  EXPECT_EQ(blind.Step(d, true, false), ActuatorFault::kNone);
  EXPECT_EQ(blind.candidate(), ActuatorFault::kNone);
}

// Stuck at minimum with the loop alive: the same b_A = 0, b_B = 1 signature as a controller
// failure, but u1 is read correctly, U and C diverge from A, and Eq. (21) gives F_A.
TYPED_TEST(FdiLogicTest, StuckAtMinimumWithTheLoopAliveIsNotAControllerFailure) {
  using T = TypeParam;
  const ConfirmationConfig cc{5, 20};
  for (FuMode mode : {FuMode::kPaper, FuMode::kResidual}) {
    SCOPED_TRACE(int(mode));
    FaultConfirmation<T> conf(cc);
    FaultConfirmation<T> as_if_lost(cc);  // the same decisions with a dead loop reported
    LiveZeroMonitor<T> loop(LiveZeroConfig<T>{T(3.6), 3});
    int first_alarm = -1;
    RunScenario(Scenario::kStuckAtMinimum, [&](const ScenarioSample& s) {
      MmoDecision<T> d[3];
      DecideAll(s, mode, d);
      for (int i = 0; i < 3; ++i) ASSERT_FALSE(d[i].b[kMmoModelA]);
      const bool f_act = s.k >= kFactSample;
      const bool lost = loop.Step(T(s.loop_ma));
      ASSERT_FALSE(lost);
      if (conf.Step(d, f_act, lost) != ActuatorFault::kNone && first_alarm < 0) first_alarm = s.k;
      as_if_lost.Step(d, f_act, true);
    });
    EXPECT_EQ(conf.alarm(), ActuatorFault::kStuckAtMinimum);
    EXPECT_EQ(first_alarm, kFactSample + 20 + 5 - 1);
    EXPECT_EQ(as_if_lost.alarm(), ActuatorFault::kControllerFailure);
  }
}

// Stuck at maximum: the levels rise, the controller saturates u1 at 0 %, so the actual-input
// model U converges on model A. The printed f_U = |x_a - x_u| then vanishes and eta_B collapses;
// the residual f_U = |x - x_u| keeps growing and eta_B stays 1.
TYPED_TEST(FdiLogicTest, PaperFuCollapsesUnderStuckAtMaximum) {
  using T = TypeParam;
  const ConfirmationConfig cc{5, 30};
  FaultConfirmation<T> paper(cc);
  FaultConfirmation<T> residual(cc);
  int paper_eta_b_first = -1;
  int paper_eta_b_last = -1;
  int residual_eta_b_first = -1;
  int residual_eta_b_samples = 0;
  int residual_alarm = -1;
  RunScenario(Scenario::kStuckAtMaximum, [&](const ScenarioSample& s) {
    MmoDecision<T> dp[3];
    MmoDecision<T> dr[3];
    DecideAll(s, FuMode::kPaper, dp);
    DecideAll(s, FuMode::kResidual, dr);
    const bool eta_b_paper = dp[0].eta[1] && dp[1].eta[1] && dp[2].eta[1];
    const bool eta_b_residual = dr[0].eta[1] && dr[1].eta[1] && dr[2].eta[1];
    if (eta_b_paper) {
      if (paper_eta_b_first < 0) paper_eta_b_first = s.k;
      paper_eta_b_last = s.k;
    }
    if (eta_b_residual) {
      if (residual_eta_b_first < 0) residual_eta_b_first = s.k;
      ++residual_eta_b_samples;
    }
    if (s.k >= 100) {
      ASSERT_EQ(s.u_cmd, 0.0);  // saturated
      for (int i = 0; i < 3; ++i) {
        ASSERT_LT(std::fabs(s.a.x[i] - s.u.x[i]), 0.5);
        ASSERT_LT(dp[i].f[kMmoModelU], T(1));
        ASSERT_GT(dr[i].f[kMmoModelU], T(10));
      }
    }
    const bool f_act = s.k >= kFactSample;
    EXPECT_EQ(paper.Step(dp, f_act, false), ActuatorFault::kNone) << s.k;
    if (residual.Step(dr, f_act, false) != ActuatorFault::kNone && residual_alarm < 0) {
      residual_alarm = s.k;
    }
  });
  // The paper's eta_B is 1 only while the controller still drives u1 (6 s to 26 s here), a window
  // that closes before the 30 s hold-off after F_ACT ends; the residual one holds from 4 s on.
  EXPECT_GE(paper_eta_b_first, 0);
  EXPECT_GT(paper_eta_b_last, kFactSample);  // it was 1 after F_ACT, then collapsed (at 27 s)
  EXPECT_LT(paper_eta_b_last, kFactSample + 30);
  EXPECT_LE(residual_eta_b_first, paper_eta_b_first);
  EXPECT_EQ(residual_eta_b_samples, 400 - residual_eta_b_first);
  EXPECT_EQ(paper.alarm(), ActuatorFault::kNone);
  EXPECT_EQ(residual.alarm(), ActuatorFault::kStuckAtMaximum);
  EXPECT_EQ(residual_alarm, kFactSample + 30 + 5 - 1);
}

// ---------------------------------------------------------------------------------------------
// FaultConfirmation on hand-built patterns

template <typename T>
struct Patterns {
  MmoDecision<T> min[3], max[3], last[3], none[3], nan[3], split[3];
  Patterns() {
    for (int i = 0; i < 3; ++i) {
      min[i] = Decide<T>(kMinCase);
      max[i] = Decide<T>(kMaxCase);
      last[i] = Decide<T>(kLastCase);
      none[i] = Decide<T>({"healthy", 20.3, 20.0, 20.5, 19.8, 20.1, -1});
      nan[i] = Decide<T>({"nan", std::nan(""), 10.0, 25.0, 18.0, 22.0, -1});
      split[i] = i < 2 ? min[i] : last[i];  // one MMO disagrees
    }
  }
};

TYPED_TEST(FdiLogicTest, ConfirmationNeedsPersistence) {
  using T = TypeParam;
  const Patterns<T> p;
  FaultConfirmation<T> conf(ConfirmationConfig{3, 0});
  using Decisions = MmoDecision<T>[3];
  const Decisions* seq[] = {&p.min,  &p.min,  &p.none, &p.min, &p.min,
                            &p.last, &p.last, &p.min,  &p.min};
  for (const Decisions* d : seq) EXPECT_EQ(conf.Step(*d, true, false), ActuatorFault::kNone);
  EXPECT_EQ(conf.candidate(), ActuatorFault::kStuckAtMinimum);
  EXPECT_EQ(conf.Step(p.min, true, false), ActuatorFault::kStuckAtMinimum);  // third in a row
}

TYPED_TEST(FdiLogicTest, ConfirmationWaitsForFactAndItsHoldOff) {
  using T = TypeParam;
  const Patterns<T> p;
  FaultConfirmation<T> conf(ConfirmationConfig{2, 5});
  for (int k = 0; k < 20; ++k) EXPECT_EQ(conf.Step(p.min, false, false), ActuatorFault::kNone);
  EXPECT_EQ(conf.samples_since_f_act(), 0u);
  EXPECT_EQ(conf.candidate(), ActuatorFault::kStuckAtMinimum);
  for (int k = 1; k <= 6; ++k) {
    EXPECT_EQ(conf.Step(p.min, true, false), ActuatorFault::kNone) << k;
    EXPECT_EQ(conf.samples_since_f_act(), std::uint32_t(k));
  }
  EXPECT_EQ(conf.Step(p.min, true, false), ActuatorFault::kStuckAtMinimum);

  // The hold-off counts from F_ACT's first sample even if F_ACT drops; no alarm while it is down.
  FaultConfirmation<T> again(ConfirmationConfig{2, 5});
  for (int k = 0; k < 3; ++k) again.Step(p.none, true, false);
  for (int k = 0; k < 10; ++k) EXPECT_EQ(again.Step(p.last, false, false), ActuatorFault::kNone);
  EXPECT_EQ(again.samples_since_f_act(), 13u);
  EXPECT_EQ(again.Step(p.last, true, false), ActuatorFault::kNone);
  EXPECT_EQ(again.Step(p.last, true, false), ActuatorFault::kStuckAtLastPosition);
}

TYPED_TEST(FdiLogicTest, ConfirmationNeedsAllThreeMmosToAgree) {
  using T = TypeParam;
  const Patterns<T> p;
  MmoDecision<T> one_invalid[3] = {p.min[0], p.min[1], p.nan[2]};
  MmoDecision<T> one_healthy[3] = {p.min[0], p.none[1], p.min[2]};
  FaultConfirmation<T> conf(ConfirmationConfig{1, 0});
  for (int k = 0; k < 50; ++k) {
    EXPECT_EQ(conf.Step(p.split, true, false), ActuatorFault::kNone);
    EXPECT_EQ(conf.Step(one_invalid, true, false), ActuatorFault::kNone);
    EXPECT_EQ(conf.Step(one_healthy, true, false), ActuatorFault::kNone);
    EXPECT_EQ(conf.Step(p.none, true, false), ActuatorFault::kNone);
  }
  EXPECT_EQ(conf.Step(p.max, true, false), ActuatorFault::kStuckAtMaximum);
}

TYPED_TEST(FdiLogicTest, ConfirmationLatchesTheFirstAlarmUntilReset) {
  using T = TypeParam;
  const Patterns<T> p;
  FaultConfirmation<T> conf(ConfirmationConfig{1, 0});
  EXPECT_EQ(conf.Step(p.min, true, false), ActuatorFault::kStuckAtMinimum);
  for (int k = 0; k < 10; ++k) {
    EXPECT_EQ(conf.Step(p.last, true, false), ActuatorFault::kStuckAtMinimum);
    EXPECT_EQ(conf.Step(p.nan, true, true), ActuatorFault::kStuckAtMinimum);
    EXPECT_EQ(conf.Step(p.none, false, false), ActuatorFault::kStuckAtMinimum);
    EXPECT_EQ(conf.Step(p.min, true, true), ActuatorFault::kStuckAtMinimum);  // U candidate now
  }
  conf.Reset();
  EXPECT_EQ(conf.alarm(), ActuatorFault::kNone);
  EXPECT_EQ(conf.samples_since_f_act(), 0u);
  EXPECT_EQ(conf.Step(p.last, true, false), ActuatorFault::kStuckAtLastPosition);
}

TYPED_TEST(FdiLogicTest, ConfirmationIsSafeAgainstNaN) {
  using T = TypeParam;
  const Patterns<T> p;
  ASSERT_FALSE(p.nan[0].valid);
  FaultConfirmation<T> conf(ConfirmationConfig{3, 0});
  using Decisions = MmoDecision<T>[3];
  const Decisions* seq[] = {&p.min, &p.min, &p.nan, &p.min, &p.min};
  for (const Decisions* d : seq) EXPECT_EQ(conf.Step(*d, true, false), ActuatorFault::kNone);
  EXPECT_EQ(conf.Step(p.min, true, false), ActuatorFault::kStuckAtMinimum);

  // An invalid decision confirms nothing whatever its other fields say, with the loop alive or
  // lost.
  MmoDecision<T> forged[3] = {p.min[0], p.min[1], p.min[2]};
  for (auto& d : forged) d.valid = false;
  FaultConfirmation<T> other(ConfirmationConfig{1, 0});
  for (int k = 0; k < 20; ++k) {
    EXPECT_EQ(other.Step(forged, true, false), ActuatorFault::kNone);
    EXPECT_EQ(other.Step(forged, true, true), ActuatorFault::kNone);
    EXPECT_EQ(other.Step(p.nan, true, true), ActuatorFault::kNone);
  }
}

TYPED_TEST(FdiLogicTest, ConfirmationWithTheLoopLostOnlyGivesControllerFailure) {
  using T = TypeParam;
  const Patterns<T> p;
  FaultConfirmation<T> conf(ConfirmationConfig{2, 0});
  for (int k = 0; k < 20; ++k) {
    EXPECT_EQ(conf.Step(p.last, true, true), ActuatorFault::kNone);  // b_A = 1
    EXPECT_EQ(conf.Step(p.max, true, true), ActuatorFault::kNone);   // b_B = 0
  }
  EXPECT_EQ(conf.Step(p.min, true, true), ActuatorFault::kNone);
  EXPECT_EQ(conf.Step(p.min, true, true), ActuatorFault::kControllerFailure);
}

TEST(FdiCounters, ConfirmationCountersSaturateInsteadOfWrapping) {
  const Patterns<double> p;
  FaultConfirmation<double, std::uint8_t> conf(ConfirmationConfig{1, 250});
  for (int k = 0; k < 1000; ++k) ASSERT_EQ(conf.Step(p.none, true, false), ActuatorFault::kNone);
  EXPECT_EQ(conf.samples_since_f_act(), 255u);  // wrapped: 1000 mod 256 = 232 <= 250
  EXPECT_EQ(conf.Step(p.min, true, false), ActuatorFault::kStuckAtMinimum);

  // A hold-off beyond the counter's range is clamped to 254 so it can still end.
  FaultConfirmation<double, std::uint8_t> long_hold(ConfirmationConfig{1, 100000});
  for (int k = 0; k < 254; ++k) ASSERT_EQ(long_hold.Step(p.min, true, false), ActuatorFault::kNone);
  EXPECT_EQ(long_hold.Step(p.min, true, false), ActuatorFault::kStuckAtMinimum);
}

TEST(FdiConfig, ValidationAndZeroPersistence) {
  EXPECT_FALSE((ConfirmationConfig{0, 0}.IsValid()));
  EXPECT_FALSE((ActuatorDetectorConfig<double>{-1.0, 1, 0}.IsValid()));
  EXPECT_FALSE(
      (ActuatorDetectorConfig<float>{std::numeric_limits<float>::infinity(), 1, 0}.IsValid()));
  EXPECT_FALSE((LiveZeroConfig<double>{std::nan(""), 1}.IsValid()));
  SensorAlarmConfig<double> sa;
  sa.threshold[1][2] = -1;
  EXPECT_FALSE(sa.IsValid());
  // persistence 0 behaves as 1 rather than firing with no sample at all.
  const Patterns<double> p;
  FaultConfirmation<double> conf(ConfirmationConfig{0, 0});
  EXPECT_EQ(conf.Step(p.none, true, false), ActuatorFault::kNone);
  EXPECT_EQ(conf.Step(p.max, true, false), ActuatorFault::kStuckAtMaximum);
}

// The configs' IsValid() are the field list's rules (fdi_fields.h), the same as the loader's and
// FdiSystem::Init's: thresholds > 0, persistence >= 1, hold-off <= 2^32 - 2, 1 ... 3 MMOs.
TEST(FdiConfig, ValidationIsTheFieldListsRules) {
  EXPECT_FALSE((ActuatorDetectorConfig<double>{0.0, 1, 0}.IsValid()));
  EXPECT_FALSE((ActuatorDetectorConfig<double>{6000.0, 0, 0}.IsValid()));
  EXPECT_FALSE((ActuatorDetectorConfig<double>{6000.0, 1, 0xffffffffu}.IsValid()));
  EXPECT_TRUE((ActuatorDetectorConfig<double>{6000.0, 0xffffffffu, 0xfffffffeu}.IsValid()));
  SensorAlarmConfig<float> sa;
  EXPECT_TRUE(sa.IsValid());
  sa.threshold[2][0] = 0;
  EXPECT_FALSE(sa.IsValid());
  sa = SensorAlarmConfig<float>{};
  sa.hold_off = 0xffffffffu;
  EXPECT_FALSE(sa.IsValid());
  EXPECT_FALSE((LiveZeroConfig<double>{4.5, 1}.IsValid()));
  EXPECT_FALSE((LiveZeroConfig<double>{3.6, 0}.IsValid()));
  EXPECT_TRUE((LiveZeroConfig<double>{4.0, 1}.IsValid()));
  EXPECT_FALSE((ConfirmationConfig{1, 0xffffffffu, 3}.IsValid()));
  EXPECT_FALSE((ConfirmationConfig{1, 0, 0}.IsValid()));
  EXPECT_FALSE((ConfirmationConfig{1, 0, 4}.IsValid()));
  EXPECT_TRUE((ConfirmationConfig{1, 0, 1}.IsValid()));
}

// The FDI system holds these by value, default-constructs them and assigns configured ones.
static_assert(std::is_trivially_copyable<ActuatorDetector<float>>::value, "plain data");
static_assert(std::is_trivially_copyable<SensorAlarms<double>>::value, "plain data");
static_assert(std::is_trivially_copyable<LiveZeroMonitor<float>>::value, "plain data");
static_assert(std::is_trivially_copyable<FaultConfirmation<double>>::value, "plain data");

TEST(FdiConfig, DefaultConstructedBlocksUseThePapersValues) {
  SensorDecision<double> below[3];
  SensorDecision<double> above[3];
  ActuatorPattern(18.0, below);  // 5832 < 6000 cm^6
  ActuatorPattern(20.0, above);  // 8000 cm^6
  ActuatorDetector<double> det;
  EXPECT_FALSE(det.Step(below, nullptr));
  EXPECT_TRUE(det.Step(above, nullptr));
  det = ActuatorDetector<double>({6000.0, 2, 0});
  EXPECT_FALSE(det.f_act());
  EXPECT_FALSE(det.Step(above, nullptr));
  EXPECT_TRUE(det.Step(above, nullptr));

  SensorDecision<double> h1[3];
  const double meas_err[3] = {6.5, 0, 0};  // 42.25 > 40 cm^2 in state 0
  const double est_err[3] = {6.0, 0, 0};   // 36 > 35 in states 1 and 2
  BuildSensorDecisions<double>(meas_err, est_err, 0.0, h1);
  SensorAlarms<double> alarms;
  EXPECT_TRUE(alarms.Step(h1));
  EXPECT_EQ(alarms.failed_sensor(), 0);

  LiveZeroMonitor<double> loop;
  EXPECT_FALSE(loop.Step(3.6));
  EXPECT_TRUE(loop.Step(3.5));

  const Patterns<double> p;
  FaultConfirmation<double> conf;
  EXPECT_EQ(conf.Step(p.last, true, false), ActuatorFault::kStuckAtLastPosition);
}

}  // namespace
}  // namespace anfis::runtime
