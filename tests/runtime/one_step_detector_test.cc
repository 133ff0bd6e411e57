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
OneStepDetectorConfig<T> Config(std::uint32_t w, std::uint32_t l, T noise, T drift,
                                std::uint32_t noise_window = 0) {
  return {w, l, noise, drift, noise_window};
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

// The running noise estimate: it converges to the residual's variance when the rig is noisier or
// quieter than calibrated (so z keeps its stated scale), learns only from quiet samples, is
// bounded to [1/4, 4] x noise_cm^2, and a spike moves it by at most 9 v / N.
TYPED_TEST(OneStepDetectorTest, TheNoiseScaleFollowsTheRigsNoise) {
  using T = TypeParam;
  const T nominal = T(0.07);
  for (const double factor : {0.6, 1.5}) {
    OneStepDetector<T> d;
    d.Configure(Config<T>(20, 60, nominal, T(0), 2000));
    EXPECT_EQ(d.variance(), nominal * nominal);
    // One-step residuals of noisy readings, e[k] - e[k-1], with sqrt(2) sigma_e = factor x 0.07.
    std::mt19937 rng(7);
    std::normal_distribution<double> noise(0.0, factor * 0.07 / std::sqrt(2.0));
    double z_sum = 0.0;
    int z_count = 0;
    double previous = noise(rng);
    for (int k = 0; k < 20000; ++k) {
      const double e = noise(rng);
      const T z = d.Step(static_cast<T>(e - previous));
      previous = e;
      if (k >= 15000) {
        z_sum += static_cast<double>(z);
        ++z_count;
      }
    }
    // The local bias of 60 samples adds 1/60 to the newest residual's variance.
    const double expected = factor * factor * 0.07 * 0.07 * (1.0 + 1.0 / 60.0);
    EXPECT_NEAR(static_cast<double>(d.variance()), expected, 0.08 * expected) << factor;
    // z is the max over 20 windows of |N(0, 1)|-like terms: its mean does not depend on the noise.
    EXPECT_GT(z_sum / z_count, 1.0);
    EXPECT_LT(z_sum / z_count, 3.0);
  }
  // Not quiet: no learning.
  OneStepDetector<T> frozen;
  frozen.Configure(Config<T>(20, 60, nominal, T(0), 10));
  for (int k = 0; k < 500; ++k) frozen.Step(T(k % 2 == 0 ? 0.5 : -0.5), false);
  EXPECT_EQ(frozen.variance(), nominal * nominal);
  // Bounded: a dead sensor (no noise) and a wild one stop at 1/4 and 4 x nominal.
  OneStepDetector<T> dead;
  dead.Configure(Config<T>(20, 60, nominal, T(0), 10));
  for (int k = 0; k < 2000; ++k) dead.Step(T(0));
  EXPECT_EQ(dead.variance(), T(0.25) * nominal * nominal);
  OneStepDetector<T> wild;
  wild.Configure(Config<T>(20, 60, nominal, T(0), 10));
  for (int k = 0; k < 2000; ++k) wild.Step(T(k % 2 == 0 ? 5 : -5));
  EXPECT_EQ(wild.variance(), T(4) * nominal * nominal);
  // A spike of 100 sigma moves it by at most (9 / 0.99501 - 1) v / N, and the spike's own z is
  // measured against the variance before it.
  OneStepDetector<T> spiked;
  spiked.Configure(Config<T>(20, 60, nominal, T(0), 100));
  for (int k = 0; k < 100; ++k) spiked.Step(T(0.07) * T(k % 2 == 0 ? 1 : -1));
  const T before = spiked.variance();
  const T z = spiked.Step(T(7));
  EXPECT_LE(static_cast<double>(spiked.variance()),
            static_cast<double>(before) * (1.0 + (9.0 / 0.99501 - 1.0) / 100.0) * (1 + 1e-6));
  EXPECT_NEAR(static_cast<double>(z), 7.0 / std::sqrt(static_cast<double>(before)), 0.3);
}

TYPED_TEST(OneStepDetectorTest, InvalidConfigurationsAndNonFiniteResidualsGiveFiniteZeros) {
  using T = TypeParam;
  const T inf = std::numeric_limits<T>::infinity();
  const OneStepDetectorConfig<T> bad[] = {
      Config<T>(0, 10, T(0.1), T(0)), Config<T>(kOneStepMaxWindow + 1, 10, T(0.1), T(0)),
      Config<T>(5, 0, T(0.1), T(0)),  Config<T>(5, kOneStepMaxBias + 1, T(0.1), T(0)),
      Config<T>(5, 10, T(0), T(0)),   Config<T>(5, 10, T(0.1), T(-1)),
      Config<T>(5, 10, inf, T(0)),    Config<T>(5, 10, T(0.1), T(0), kOneStepMaxNoiseWindow + 1),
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
  d.Configure(Config<T>(kOneStepMaxWindow, kOneStepMaxBias, T(0.07), T(0.01), 50));
  const T nan = std::numeric_limits<T>::quiet_NaN();
  const T huge = std::numeric_limits<T>::max();
  for (int k = 0; k < 400; ++k) {
    const T r = k % 3 == 0 ? nan : (k % 3 == 1 ? inf : huge / T(1e6));
    const T z = d.Step(r);
    EXPECT_TRUE(std::isfinite(static_cast<double>(z))) << k;
    EXPECT_TRUE(std::isfinite(static_cast<double>(d.variance()))) << k;
    for (std::uint32_t n = 1; n <= kOneStepMaxWindow; ++n) {
      EXPECT_TRUE(std::isfinite(static_cast<double>(d.deviation(n))));
    }
  }
}

}  // namespace
}  // namespace anfis::runtime
