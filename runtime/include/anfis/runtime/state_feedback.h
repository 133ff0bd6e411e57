// State feedback with integral action (paper Fig. 3 and eq. (24)), for one valve.
//
//   u[k]      = sat( -(K1 x1 + K2 x2 + K3 x3) + K_I xi[k] )          (% valve command)
//   xi[k + 1] = xi[k] + Ts (r[k] - x3[k]) + Ts (u[k] - v[k]) / (K_I T_t)
//
// where x are the tank levels in cm (measured or estimated), r the h3 set point in cm, v the
// unsaturated command and T_t the anti-windup tracking time (back-calculation): while the valve
// saturates the integrator is pulled back so that it does not wind up. T_t = 0 selects
// conditional integration instead (the integrator holds while saturated and the error would
// push further). Reset() makes the output equal a given command at the current state
// (bumpless start and bumpless hand-over on reconfiguration).
//
// Freestanding: no heap, no exceptions; finite outputs for finite inputs (the command is
// clamped; a non-finite intermediate is replaced by the last command).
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
  T sample_time_s;    // Ts
  T u_min_pct;        // valve command range
  T u_max_pct;
  T tracking_time_s;  // T_t for back-calculation; 0 = conditional integration
};

template <typename T>
class StateFeedbackController {
 public:
  StateFeedbackController() = default;
  explicit StateFeedbackController(const StateFeedbackConfig<T>& config) : config_(config) {}

  const StateFeedbackConfig<T>& config() const { return config_; }
  T integrator() const { return xi_; }
  T last_command() const { return u_; }

  // Sets the integrator so that Step() at state x would command `u_pct` (before the set point
  // error is integrated): bumpless transfer.
  void Reset(T u_pct, const T x[3]) {
    const auto& g = config_.gains;
    u_ = Clamp(u_pct, config_.u_min_pct, config_.u_max_pct);
    xi_ = g.k_i != T(0) ? (u_ + g.k[0] * x[0] + g.k[1] * x[1] + g.k[2] * x[2]) / g.k_i : T(0);
  }

  // One sample: returns the clamped command in %.
  T Step(const T x[3], T r) {
    const auto& g = config_.gains;
    const T v = -(g.k[0] * x[0] + g.k[1] * x[1] + g.k[2] * x[2]) + g.k_i * xi_;
    if (!IsFinite(v)) return u_;  // hold the last command on a non-finite input
    const T u = Clamp(v, config_.u_min_pct, config_.u_max_pct);
    const T e = r - x[2];
    if (config_.tracking_time_s > T(0) && g.k_i != T(0)) {
      xi_ += config_.sample_time_s * (e + (u - v) / (g.k_i * config_.tracking_time_s));
    } else {
      const bool pushes_up = v > config_.u_max_pct && g.k_i * e > T(0);
      const bool pushes_down = v < config_.u_min_pct && g.k_i * e < T(0);
      if (!pushes_up && !pushes_down) xi_ += config_.sample_time_s * e;
    }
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
