// The runtime control law (runtime/state_feedback.h): valve range, anti-windup, bumpless reset,
// robustness to non-finite and huge inputs, for float and double.
//
// The loop under test is a first-order tank y[k+1] = a y[k] + (1 - a) G u[k] (the three levels
// fed to the controller are (0, 0, y), so only K3 and K_I act); its gains are placed by hand at
// a double pole z = 0.95 from the characteristic polynomial of the augmented loop
//   z^2 - (1 + a - c K3) z + (a - c K3) + c K_I Ts,   c = (1 - a) G.
#include "anfis/runtime/state_feedback.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace anfis::runtime {
namespace {

constexpr double kTs = 1.0;     // s
constexpr double kTau = 50.0;   // s, tank time constant
constexpr double kGain = 0.5;   // cm per % at steady state
constexpr double kPole = 0.95;  // desired double closed-loop pole (z)

struct TestPlant {
  double a = std::exp(-kTs / kTau);
  double c = (1 - std::exp(-kTs / kTau)) * kGain;
  double y = 0;
  void Step(double u_applied) { y = a * y + c * u_applied; }
};

template <typename T>
StateFeedbackConfig<T> Config(T tracking_time_s) {
  const TestPlant p;
  const double k3 = (1 + p.a - 2 * kPole) / p.c;
  const double ki = (kPole * kPole - (p.a - p.c * k3)) / (p.c * kTs);
  StateFeedbackConfig<T> cfg{};
  cfg.gains = {{T(0), T(0), T(k3)}, T(ki)};
  cfg.sample_time_s = T(kTs);
  cfg.u_min_pct = T(0);
  cfg.u_max_pct = T(100);
  cfg.tracking_time_s = tracking_time_s;
  return cfg;
}

// The same law with a plain integrator (no anti-windup), for comparison.
struct NaiveController {
  double k3, ki, xi = 0;
  double Step(double y, double r) {
    const double v = -k3 * y + ki * xi;
    xi += kTs * (r - y);
    return v < 0 ? 0 : (v > 100 ? 100 : v);
  }
};

template <typename T>
class StateFeedbackTest : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(StateFeedbackTest, Scalars);

TYPED_TEST(StateFeedbackTest, ConfigValidation) {
  using T = TypeParam;
  StateFeedbackConfig<T> cfg = Config<T>(T(0));
  EXPECT_TRUE(cfg.IsValid());
  auto bad = cfg;
  bad.sample_time_s = T(0);
  EXPECT_FALSE(bad.IsValid());
  bad = cfg;
  bad.u_max_pct = bad.u_min_pct;
  EXPECT_FALSE(bad.IsValid());
  bad = cfg;
  bad.tracking_time_s = T(-1);
  EXPECT_FALSE(bad.IsValid());
  bad = cfg;
  bad.gains.k[1] = std::numeric_limits<T>::quiet_NaN();
  EXPECT_FALSE(bad.IsValid());
}

TYPED_TEST(StateFeedbackTest, TracksSetPointWithZeroSteadyStateError) {
  using T = TypeParam;
  StateFeedbackController<T> ctl(Config<T>(T(10)));
  TestPlant plant;
  plant.y = 10;
  T x[3] = {T(0), T(0), T(plant.y)};
  ctl.Reset(T(plant.y / kGain), x);  // the steady-state command for y = 10 cm
  for (int k = 0; k < 1500; ++k) {
    x[2] = T(plant.y);
    plant.Step(double(ctl.Step(x, T(12))));
  }
  EXPECT_NEAR(plant.y, 12.0, 1e-4);
  EXPECT_NEAR(double(ctl.last_command()), 12.0 / kGain, 1e-2);
}

TYPED_TEST(StateFeedbackTest, OutputClampedToValveRange) {
  using T = TypeParam;
  for (T tt : {T(0), T(5)}) {
    StateFeedbackController<T> ctl(Config<T>(tt));
    const T x0[3] = {T(0), T(0), T(0)};
    ctl.Reset(T(50), x0);
    const T low[3] = {T(0), T(0), T(55)};    // far above the set point: wants < 0 %
    const T high[3] = {T(0), T(0), T(-55)};  // far below: wants > 100 %
    for (int k = 0; k < 200; ++k) {
      const T u = ctl.Step(k < 100 ? low : high, T(0));
      EXPECT_GE(u, T(0));
      EXPECT_LE(u, T(100));
      if (k == 99) {
        EXPECT_EQ(u, T(0));
      }
      if (k == 199) {
        EXPECT_EQ(u, T(100));
      }
    }
  }
}

// The actuator delivers nothing for 1000 s (pump off) while the set point is far above the
// level, so the command sits at 100 %; then the actuator is restored. A plain integrator winds up
// and the level overshoots by many cm; both anti-windup modes keep the overshoot small.
TYPED_TEST(StateFeedbackTest, AntiWindupBoundsOvershootAfterLongSaturation) {
  using T = TypeParam;
  const double r = 30;  // cm; needs 60 % at steady state
  auto run = [&](auto&& step) {
    TestPlant plant;
    plant.y = 10;
    double peak = 0;
    for (int k = 0; k < 4000; ++k) {
      const double u = step(plant.y, r);
      EXPECT_TRUE(u >= 0 && u <= 100);
      plant.Step(k < 1000 ? 0.0 : u);
      if (k >= 1000) peak = std::max(peak, plant.y);
    }
    EXPECT_NEAR(plant.y, r, 0.05);  // settles after the release
    return peak - r;
  };
  const auto cfg = Config<double>(0);
  NaiveController naive{cfg.gains.k[2], cfg.gains.k_i};
  naive.xi = (20 + naive.k3 * 10) / naive.ki;  // bumpless at 20 %
  const double naive_overshoot = run([&](double y, double rr) { return naive.Step(y, rr); });
  EXPECT_GT(naive_overshoot, 10.0);

  for (T tt : {T(0), T(2), T(20)}) {
    StateFeedbackController<T> ctl(Config<T>(tt));
    const T x0[3] = {T(0), T(0), T(10)};
    ctl.Reset(T(20), x0);
    const double overshoot = run([&](double y, double rr) {
      const T x[3] = {T(0), T(0), T(y)};
      return double(ctl.Step(x, T(rr)));
    });
    EXPECT_LT(overshoot, 1.5) << "tracking time " << tt;
    EXPECT_LT(overshoot, 0.1 * naive_overshoot) << "tracking time " << tt;
  }
}

TYPED_TEST(StateFeedbackTest, ResetIsBumpless) {
  using T = TypeParam;
  for (T tt : {T(0), T(5)}) {
    StateFeedbackController<T> ctl(Config<T>(tt));
    const T x[3] = {T(23.3), T(21.9), T(20)};
    for (T u0 : {T(0), T(43.6), T(100)}) {
      ctl.Reset(u0, x);
      // r = x3: no error to integrate, so the first command is the reset value.
      EXPECT_NEAR(double(ctl.Step(x, x[2])), double(u0), 1e-4);
    }
    ctl.Reset(T(150), x);  // out of range: clamped
    EXPECT_NEAR(double(ctl.Step(x, x[2])), 100.0, 1e-4);
  }
}

TYPED_TEST(StateFeedbackTest, FiniteOutputForHugeAndNonFiniteInputs) {
  using T = TypeParam;
  const T nan = std::numeric_limits<T>::quiet_NaN();
  const T inf = std::numeric_limits<T>::infinity();
  const T big = std::numeric_limits<T>::max();
  for (T tt : {T(0), T(1), T(5)}) {
    StateFeedbackController<T> ctl(Config<T>(tt));
    const T x0[3] = {T(0), T(0), T(10)};
    ctl.Reset(T(20), x0);
    const T bad[] = {nan, inf, -inf, big, -big, T(1e30)};
    for (T b : bad) {
      const T xs[3][3] = {{b, T(0), T(10)}, {T(0), T(0), b}, {b, b, b}};
      for (const auto& x : xs) {
        const T u = ctl.Step(x, T(12));
        EXPECT_TRUE(IsFinite(u));
        EXPECT_GE(u, T(0));
        EXPECT_LE(u, T(100));
      }
      const T u = ctl.Step(x0, b);  // bad set point
      EXPECT_TRUE(IsFinite(u));
      EXPECT_TRUE(IsFinite(ctl.integrator()));
    }
    ctl.Reset(nan, x0);
    EXPECT_EQ(ctl.last_command(), T(0));
    const T xnan[3] = {nan, T(0), T(0)};
    ctl.Reset(T(20), xnan);
    EXPECT_TRUE(IsFinite(ctl.integrator()));
    // Recovers: with finite inputs again it regulates a plant as before.
    ctl.Reset(T(20), x0);
    TestPlant plant;
    plant.y = 10;
    for (int k = 0; k < 1500; ++k) {
      const T x[3] = {T(0), T(0), T(plant.y)};
      plant.Step(double(ctl.Step(x, T(12))));
    }
    EXPECT_NEAR(plant.y, 12.0, 1e-3);
  }
}

}  // namespace
}  // namespace anfis::runtime
