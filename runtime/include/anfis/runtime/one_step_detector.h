// Actuator fault detection on one-step residuals: a windowed change detector on the level of
// tank 1, bounded by the sensor noise rather than by the observers' free-run bias (docs/fdi.md,
// "At the noise limit: the one-step forms"; a departure from eq. (19), selected by
// "actuator_detection": {"function": "one_step"}).
//
// Why one-step. A free-run estimate x^ (eqs. (10)-(15) fed its own output) drifts from the level
// by 0.1-0.3 cm in fault-free operation, so a residual |h - x^| can only be trusted above that.
// The one-step (series-parallel) prediction h^1[k|k-1] of the same observer reads the measured
// h1 where the free run reads its estimate (DedicatedObserver::PredictOneStep): it carries no
// drift, and its residual r[k] = h1[k] - h^1[k|k-1] is the sensor noise e[k] - e[k-1] plus the
// model's one-step error, a slowly varying bias. Summed over n samples the noise telescopes
// (e[k] - e[k-n]: the sum of n residuals has the noise of two readings, not of n), while a valve
// fault adds its flow error every sample: the sum grows as n times the fault's level rate.
//
// clang-format off
// | quantity | formula | member |
// | --- | --- | --- |
// | residual (cm) | r[k] = h1[k] - h^1[k|k-1], the caller's | Step(r) |
// | local bias (cm/sample) | b_n[k] = (1/L) sum_{j=k-n-L+1}^{k-n} r[j]: the L samples before the window | - |
// | window deviation (cm) | D_n[k] = sum_{j=k-n+1}^{k} (r[j] - b_n[k]), n = 1 ... W | deviation(n) |
// | its fault-free scale (cm) | s_n = sqrt(v + n^2 drift^2), v = noise_cm^2 or its running estimate (below) | config, variance() |
// | statistic (-) | z[k] = max_n |D_n[k]| / s_n | Step's return |
// | change time (samples back) | n*[k] = argmax_n: the window starts after sample k - n* | change_samples() |
// clang-format on
//
// z is a generalised likelihood ratio for a level change of unknown time within W samples:
// under fault-free Gaussian noise each |D_n| / s_n is |N(0, 1)|, so a threshold z_a gives a
// two-sided false-alarm probability 2 (1 - Phi(z_a)) per sample and window length (anfis
// calibrate sets noise and drift from its fault-free runs and z_a from the stated rate). n* is
// the window that sees the change best, i.e. the estimated onset for the MMO replay
// (fdi_system.h). A window is used only once its L bias samples exist: z = 0 for the first L + 1
// samples after Reset.
//
// The noise is the rig's, not the calibration's. The scale s_n reads the one-sample noise from a
// running estimate v[k] (cm^2) when noise_window_samples N > 0: v starts at noise_cm^2 and, on
// every sample the caller marks as quiet (no F_ACT, no MMO), moves by 1/N towards
// min((r[k] - b_1[k])^2, 9 v) / 0.99501 (the residual less its local bias, winsorised at 3 sigma
// so that a transient or an outlier moves it little; 0.99501 = E min(X^2, 9) for a standard
// normal X makes it unbiased), and stays within [1/4, 4] noise_cm^2 (a stuck or dead sensor
// cannot shrink the scale without bound, a disturbance cannot blind the detector). The scale of
// sample k uses v[k-1]: a change never raises its own threshold. The same variance sets the
// one-step MMOs' reading noise (fdi_system.h). N = 0 keeps noise_cm fixed.
//
// Memory: a ring of kOneStepMaxWindow + kOneStepMaxBias residuals of T in the object; no heap,
// exceptions or I/O; Step is O(W + L). A non-finite residual is stored as 0 (no evidence) and a
// finite one clamped to +-kOneStepMaxResidualCm, so z and every deviation are finite for every
// input, and Step costs W square roots more with N > 0. Instantiated for float and double.
#pragma once

#include <cstddef>
#include <cstdint>

#include "anfis/runtime/scalar_math.h"

namespace anfis::runtime {

// Capacity of every detector (fdi_fields.h bounds the configuration by these).
constexpr std::uint32_t kOneStepMaxWindow = 30;  // W, samples
constexpr std::uint32_t kOneStepMaxBias = 120;   // L, samples
// Residuals are clamped to +-this before they are stored (a level error beyond it is no level),
// so that no window sum overflows, in float either.
constexpr double kOneStepMaxResidualCm = 1000.0;
constexpr std::uint32_t kOneStepMaxNoiseWindow = 1000000;  // N, samples (11.6 days at 1 Hz)

template <typename T>
struct OneStepDetectorConfig {
  std::uint32_t window_samples;        // W, 1 ... kOneStepMaxWindow
  std::uint32_t bias_samples;          // L, 1 ... kOneStepMaxBias
  T noise_cm;                          // s_1 without drift: the noise of a one-sample window, > 0
  T drift_cm;                          // growth of s_n per sample of window, >= 0
  std::uint32_t noise_window_samples;  // N of the running noise estimate, 0 = noise_cm fixed
};

template <typename T>
constexpr bool OneStepDetectorConfigValid(const OneStepDetectorConfig<T>& c) {
  return c.window_samples >= 1 && c.window_samples <= kOneStepMaxWindow && c.bias_samples >= 1 &&
         c.bias_samples <= kOneStepMaxBias && IsFinite(c.noise_cm) && c.noise_cm > T(0) &&
         IsFinite(c.drift_cm) && c.drift_cm >= T(0) &&
         c.noise_window_samples <= kOneStepMaxNoiseWindow;
}

template <typename T>
class OneStepDetector {
 public:
  OneStepDetector() = default;  // unconfigured: Step returns 0

  // Takes the configuration and resets; an invalid one leaves a detector whose Step returns 0.
  // Configured in place (the object is W + L residuals: no temporary copy on the stack).
  void Configure(const OneStepDetectorConfig<T>& config) {
    config_ = config;
    valid_ = OneStepDetectorConfigValid(config);
    Reset();
  }

  void Reset() {
    for (T& r : ring_) r = T(0);
    for (T& d : deviation_) d = T(0);
    head_ = 0;
    count_ = 0;
    change_ = 0;
    z_ = T(0);
    variance_ = valid_ ? config_.noise_cm * config_.noise_cm : T(0);
    Rescale();
  }

  // Adds r[k] (cm) and returns z[k]; `quiet`: this sample may update the noise estimate.
  T Step(T residual, bool quiet = true) {
    if (!valid_) return T(0);
    head_ = head_ + 1 == kRing ? 0 : head_ + 1;
    const T limit = static_cast<T>(kOneStepMaxResidualCm);
    ring_[head_] = !IsFinite(residual) ? T(0)
                   : residual > limit  ? limit
                   : residual < -limit ? -limit
                                       : residual;
    if (count_ < kRing) ++count_;
    const std::uint32_t w = config_.window_samples;
    const std::uint32_t l = config_.bias_samples;
    z_ = T(0);
    change_ = 0;
    T sum = T(0);  // sum of the n newest residuals
    T bias_sum = T(0);
    for (std::uint32_t j = 1; j <= l; ++j) bias_sum += At(j);  // samples k-1 ... k-L: n = 1
    const T newest = At(0) - bias_sum / static_cast<T>(l);     // r[k] - b_1[k]
    for (std::uint32_t n = 1; n <= w; ++n) {
      if (n > 1) bias_sum += At(n + l - 1) - At(n - 1);  // slide the bias window one back
      sum += At(n - 1);
      if (n + l > count_) {
        deviation_[n - 1] = T(0);
        continue;
      }
      const T d = sum - static_cast<T>(n) * bias_sum / static_cast<T>(l);
      deviation_[n - 1] = d;
      const T z = (d < T(0) ? -d : d) * inv_scale_[n - 1];
      if (z > z_) {
        z_ = z;
        change_ = n;
      }
    }
    if (quiet && config_.noise_window_samples > 0 && 1 + l <= count_) UpdateNoise(newest);
    return z_;
  }

  // The change time as a knee of the deviations of the last Step: the n0 in 1 ... W that fits
  // D_n = c + q min(n, n0) (n = 1 ... W; c absorbs the newest reading's noise, which every D_n
  // shares) best in least squares. A valve fault adds its flow error every sample since the
  // change, so D_n grows with n up to the change and stays flat beyond it; the argmax of z, by
  // contrast, may pick any longer window the noise happens to favour. O(W^2); called once, at
  // F_ACT. 0 before any window exists.
  std::uint32_t EstimateChangeSamples() const {
    std::uint32_t w = 0;  // windows with their bias samples (the newest ones)
    while (w < config_.window_samples && w + 1 + config_.bias_samples <= count_) ++w;
    if (w < 2) return w;
    T sum_d = T(0);
    for (std::uint32_t n = 1; n <= w; ++n) sum_d += deviation_[n - 1];
    const T count = static_cast<T>(w);
    T best = T(-1);
    std::uint32_t best_n0 = w;
    for (std::uint32_t n0 = 1; n0 <= w; ++n0) {
      // Regressor m_n = min(n, n0), centred: the explained sum of squares of the 2-parameter fit
      // is (sum (m - mean m) D)^2 / sum (m - mean m)^2.
      T sum_m = T(0), sum_mm = T(0), sum_md = T(0);
      for (std::uint32_t n = 1; n <= w; ++n) {
        const T m = static_cast<T>(n < n0 ? n : n0);
        sum_m += m;
        sum_mm += m * m;
        sum_md += m * deviation_[n - 1];
      }
      const T sxx = sum_mm - sum_m * sum_m / count;
      const T sxy = sum_md - sum_m * sum_d / count;
      if (!(sxx > T(0))) continue;
      const T explained = sxy * sxy / sxx;
      if (explained > best) {
        best = explained;
        best_n0 = n0;
      }
    }
    return best_n0;
  }

  T z() const { return z_; }
  // The one-sample window's noise variance now (cm^2): noise_cm^2, or the running estimate.
  T variance() const { return variance_; }
  // n* of the last Step (0 before any window exists).
  std::uint32_t change_samples() const { return change_; }
  // Signed D_n of the last Step (cm), n = 1 ... W; 0 for a window without its bias samples.
  T deviation(std::uint32_t n) const {
    return n >= 1 && n <= kOneStepMaxWindow ? deviation_[n - 1] : T(0);
  }
  const OneStepDetectorConfig<T>& config() const { return config_; }

 private:
  static constexpr std::uint32_t kRing = kOneStepMaxWindow + kOneStepMaxBias;

  void UpdateNoise(T newest) {
    const T squared = newest * newest;
    const T cap = T(9) * variance_;
    const T target = (squared < cap ? squared : cap) / T(0.99501);
    variance_ += (target - variance_) / static_cast<T>(config_.noise_window_samples);
    const T nominal = config_.noise_cm * config_.noise_cm;
    if (variance_ < T(0.25) * nominal) variance_ = T(0.25) * nominal;
    if (variance_ > T(4) * nominal) variance_ = T(4) * nominal;
    Rescale();
  }

  // 1 / s_n for n = 1 ... W from the current variance.
  void Rescale() {
    if (!valid_) return;
    for (std::uint32_t n = 1; n <= config_.window_samples; ++n) {
      const T nd = static_cast<T>(n) * config_.drift_cm;
      inv_scale_[n - 1] = T(1) / std::sqrt(variance_ + nd * nd);
    }
  }
  // The residual `back` samples before the newest (0 = newest); back < kRing.
  T At(std::uint32_t back) const {
    return ring_[head_ >= back ? head_ - back : head_ + kRing - back];
  }

  OneStepDetectorConfig<T> config_{};
  bool valid_ = false;
  T ring_[kRing] = {};
  T inv_scale_[kOneStepMaxWindow] = {};
  T deviation_[kOneStepMaxWindow] = {};
  std::uint32_t head_ = 0;
  std::uint32_t count_ = 0;
  std::uint32_t change_ = 0;
  T z_ = T(0);
  T variance_ = T(0);
};

}  // namespace anfis::runtime
