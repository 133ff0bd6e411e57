// The one-step change detector (runtime/one_step_detector.h): its window deviations and statistic
// by hand, the local bias removed, the change time of a ramp, Gaussian false-alarm behaviour,
// invalid configurations and non-finite residuals, for float and double.
#include "anfis/runtime/one_step_detector.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace anfis::runtime {
namespace {

template <typename T>
OneStepDetectorConfig<T> Config(std::uint32_t w, std::uint32_t l, T noise, T drift) {
  return {w, l, noise, drift};
}

template <typename T>
class OneStepDetectorTest : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(OneStepDetectorTest, Scalars);

TYPED_TEST(OneStepDetectorTest, DeviationsAndStatisticByHand) {
  using T = TypeParam;
  OneStepDetector<T> d;
  d.Configure(Config<T>(3, 2, T(0.1), T(0)));
  // Residuals 1, 2, 3, 4, 5, 6: after the sixth, D_1 = 6 - (5 + 4) / 2 = 1.5,
  // D_2 = 11 - 2 (4 + 3) / 2 = 4, D_3 = 15 - 3 (3 + 2) / 2 = 7.5.
  T z = T(0);
  for (int k = 1; k <= 6; ++k) z = d.Step(T(k));
  EXPECT_NEAR(d.deviation(1), 1.5, 1e-5);
  EXPECT_NEAR(d.deviation(2), 4.0, 1e-5);
  EXPECT_NEAR(d.deviation(3), 7.5, 1e-5);
  EXPECT_NEAR(z, 75.0, 1e-3);  // 7.5 / 0.1
  EXPECT_EQ(d.change_samples(), 3u);
  EXPECT_EQ(d.deviation(0), T(0));
  EXPECT_EQ(d.deviation(4), T(0));
}

TYPED_TEST(OneStepDetectorTest, NoStatisticBeforeTheBiasSamplesExist) {
  using T = TypeParam;
  OneStepDetector<T> d;
  d.Configure(Config<T>(4, 5, T(0.1), T(0)));
  for (int k = 0; k < 5; ++k) EXPECT_EQ(d.Step(T(1)), T(0)) << k;
  // Six samples: the one-sample window has its five bias samples.
  d.Step(T(2));
  EXPECT_NEAR(d.deviation(1), 1.0, 1e-6);
  EXPECT_EQ(d.deviation(2), T(0));
}

TYPED_TEST(OneStepDetectorTest, AConstantBiasIsNotAChange) {
  using T = TypeParam;
  OneStepDetector<T> d;
  d.Configure(Config<T>(20, 60, T(0.07), T(0.003)));
  T z_max = T(0);
  for (int k = 0; k < 500; ++k) {
    const T z = d.Step(T(0.04) + T(0.0001) * static_cast<T>(k % 7));
    if (k > 100 && z > z_max) z_max = z;
  }
  EXPECT_LT(z_max, T(0.2));
}

TYPED_TEST(OneStepDetectorTest, ARampIsDetectedAndItsChangeTimeFound) {
  using T = TypeParam;
  OneStepDetector<T> d;
  d.Configure(Config<T>(30, 60, T(0.07), T(0.003)));
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.05);
  double e_prev = noise(rng);
  for (int k = 0; k < 300; ++k) {  // fault-free: telescoped noise
    const double e = noise(rng);
    d.Step(T(e - e_prev));
    e_prev = e;
  }
  // A valve fault: 0.12 cm/sample of level error from now on. Detected within a few samples,
  // the change time to within a sample.
  int detected_after = -1;
  for (int n = 1; n <= 10 && detected_after < 0; ++n) {
    const double e = noise(rng);
    if (d.Step(T(e - e_prev + 0.12)) > T(5.3)) detected_after = n;
    e_prev = e;
  }
  ASSERT_GT(detected_after, 0);
  EXPECT_LE(detected_after, 6);
  const int estimate = static_cast<int>(d.EstimateChangeSamples());
  EXPECT_LE(std::abs(estimate - detected_after), 1) << estimate << " vs " << detected_after;
}

TYPED_TEST(OneStepDetectorTest, GaussianNoiseStaysBelowItsThreshold) {
  using T = TypeParam;
  // r = e[k] - e[k-1], e ~ N(0, 0.05): a one-sample window has sd 0.05 sqrt(2).
  OneStepDetector<T> d;
  d.Configure(Config<T>(10, 60, T(0.05 * std::sqrt(2.0)), T(0)));
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 0.05);
  double e_prev = 0.0;
  int above3 = 0;
  int above53 = 0;
  double sum_d1 = 0.0;
  const int n = 20000;
  for (int k = 0; k < n + 100; ++k) {
    const double e = noise(rng);
    const T z = d.Step(T(e - e_prev));
    e_prev = e;
    if (k < 100) continue;
    above3 += z > T(3) ? 1 : 0;
    above53 += z > T(5.3) ? 1 : 0;
    sum_d1 += double(d.deviation(1)) * double(d.deviation(1));
  }
  EXPECT_NEAR(std::sqrt(sum_d1 / n), 0.05 * std::sqrt(2.0), 0.004);
  // The max of ten correlated |N(0, 1)| (each a little wider than 1: the bias estimate adds
  // the noise of its end points).
  EXPECT_LT(above3, n / 20);
  EXPECT_EQ(above53, 0);
}

TYPED_TEST(OneStepDetectorTest, InvalidConfigurationsAndNonFiniteResidualsGiveFiniteZeros) {
  using T = TypeParam;
  const T inf = std::numeric_limits<T>::infinity();
  const OneStepDetectorConfig<T> bad[] = {
      Config<T>(0, 10, T(0.1), T(0)), Config<T>(kOneStepMaxWindow + 1, 10, T(0.1), T(0)),
      Config<T>(5, 0, T(0.1), T(0)),  Config<T>(5, kOneStepMaxBias + 1, T(0.1), T(0)),
      Config<T>(5, 10, T(0), T(0)),   Config<T>(5, 10, T(0.1), T(-1)),
      Config<T>(5, 10, inf, T(0)),
  };
  for (const auto& c : bad) {
    EXPECT_FALSE(OneStepDetectorConfigValid(c));
    OneStepDetector<T> d;
    d.Configure(c);
    for (int k = 0; k < 50; ++k) EXPECT_EQ(d.Step(T(k)), T(0));
  }
  OneStepDetector<T> unconfigured;
  EXPECT_EQ(unconfigured.Step(T(1)), T(0));
  OneStepDetector<T> d;
  d.Configure(Config<T>(kOneStepMaxWindow, kOneStepMaxBias, T(0.07), T(0.01)));
  const T nan = std::numeric_limits<T>::quiet_NaN();
  const T huge = std::numeric_limits<T>::max();
  for (int k = 0; k < 400; ++k) {
    const T r = k % 3 == 0 ? nan : (k % 3 == 1 ? inf : huge / T(1e6));
    const T z = d.Step(r);
    EXPECT_TRUE(std::isfinite(static_cast<double>(z))) << k;
    for (std::uint32_t n = 1; n <= kOneStepMaxWindow; ++n) {
      EXPECT_TRUE(std::isfinite(static_cast<double>(d.deviation(n))));
    }
  }
}

}  // namespace
}  // namespace anfis::runtime
