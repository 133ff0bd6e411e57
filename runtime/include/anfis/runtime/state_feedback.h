// State feedback with integral action (paper Fig. 3 and eq. (24)), for one valve.
//
//   v[k]      = -(K1 x1 + K2 x2 + K3 x3) + K_I xi[k]           (% valve command, unsaturated)
//   u[k]      = sat(v[k])                                        (clamped to [u_min, u_max] %)
//   xi[k + 1] = xi[k] + Ts (r[k] - x3[k]) + min(Ts / T_t, 1) (u[k] - v[k]) / K_I
//
// where x are the tank levels in cm (measured or estimated, absolute, not deviations: the
// integrator absorbs the operating point), r the h3 set point in cm and T_t the anti-windup
// tracking time (back-calculation): while the valve saturates the integrator is pulled back so
// that v approaches the limit with time constant T_t instead of winding up. The factor is capped
// at 1 (T_t < Ts snaps v onto the limit in one sample; a larger factor would overshoot and, above
// 2, diverge). T_t = 0 selects conditional integration instead (the integrator holds while
// saturated and the error would push further). The integrator update is the forward-Euler one
// that anfis::plant::DesignStateFeedback assumes for the sampled design. Reset() makes the output
// equal a given command at the current state (bumpless start and bumpless hand-over on
// reconfiguration).
//
// Freestanding: no heap, no exceptions, no I/O. The output is always finite and inside the valve
// range: a non-finite or overflowing command (huge or NaN levels) holds the last command, and a
// non-finite set point or integrator update leaves the integrator unchanged, so the controller
// recovers as soon as the inputs are finite again. Instantiated for float and double.
#pragma once

#include "anfis/runtime/scalar_math.h"

namespace anfis::runtime {

template <typename T>
struct StateFeedbackGains {
  T k[3];  // state gains K1, K2, K3 in %/cm
  T k_i;   // integral gain K_I in %/(cm.s)
};

template <typename T>
struct StateFeedbackConfig {
  StateFeedbackGains<T> gains;
  T sample_time_s;  // Ts
  T u_min_pct;      // valve command range
  T u_max_pct;
  T tracking_time_s;  // T_t for back-calculation; 0 = conditional integration

  // Finite gains, Ts > 0, u_min < u_max (both finite), T_t >= 0.
  bool IsValid() const {
    for (T k : gains.k) {
      if (!IsFinite(k)) return false;
    }
    return IsFinite(gains.k_i) && IsFinite(sample_time_s) && sample_time_s > T(0) &&
           IsFinite(u_min_pct) && IsFinite(u_max_pct) && u_min_pct < u_max_pct &&
           IsFinite(tracking_time_s) && tracking_time_s >= T(0);
  }
};

template <typename T>
class StateFeedbackController {
 public:
  StateFeedbackController() = default;
  explicit StateFeedbackController(const StateFeedbackConfig<T>& config) : config_(config) {
    u_ = config_.u_min_pct;
  }

  const StateFeedbackConfig<T>& config() const { return config_; }
  T integrator() const { return xi_; }
  T last_command() const { return u_; }

  // Sets the integrator so that Step() at state x would command `u_pct` (clamped to the valve
  // range) before any set point error is integrated: bumpless transfer. A non-finite `u_pct`
  // counts as u_min; a non-finite x (or K_I = 0) leaves the integrator at 0.
  void Reset(T u_pct, const T x[3]) {
    const auto& g = config_.gains;
    u_ = IsFinite(u_pct) ? Clamp(u_pct, config_.u_min_pct, config_.u_max_pct) : config_.u_min_pct;
    xi_ = T(0);
    if (g.k_i == T(0)) return;
    const T xi = (u_ + g.k[0] * x[0] + g.k[1] * x[1] + g.k[2] * x[2]) / g.k_i;
    if (IsFinite(xi)) xi_ = xi;
  }

  // One sample: returns the clamped command in %.
  T Step(const T x[3], T r) {
    const auto& g = config_.gains;
    const T v = -(g.k[0] * x[0] + g.k[1] * x[1] + g.k[2] * x[2]) + g.k_i * xi_;
    if (!IsFinite(v)) return u_;  // hold the last command on a non-finite input
    const T u = Clamp(v, config_.u_min_pct, config_.u_max_pct);
    const T e = r - x[2];
    T xi = xi_;
    if (config_.tracking_time_s > T(0) && g.k_i != T(0)) {
      T factor = config_.sample_time_s / config_.tracking_time_s;
      if (factor > T(1)) factor = T(1);
      xi += config_.sample_time_s * e + factor * (u - v) / g.k_i;
    } else {
      const bool pushes_up = v > config_.u_max_pct && g.k_i * e > T(0);
      const bool pushes_down = v < config_.u_min_pct && g.k_i * e < T(0);
      if (!pushes_up && !pushes_down) xi += config_.sample_time_s * e;
    }
    if (IsFinite(xi)) xi_ = xi;
    u_ = u;
    return u;
  }

 private:
  static T Clamp(T v, T lo, T hi) { return v < lo ? lo : (v > hi ? hi : v); }

  StateFeedbackConfig<T> config_{};
  T xi_ = T(0);
  T u_ = T(0);
};

}  // namespace anfis::runtime
