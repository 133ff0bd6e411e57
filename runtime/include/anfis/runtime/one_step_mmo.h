// Multiple-model identification on one-step residuals: the MMOs of eqs. (20)-(22) with one-step
// (series-parallel) predictions instead of free-run copies (a departure selected by
// "mmo": {"form": "one_step"}; docs/fdi.md, "At the noise limit: the one-step forms").
//
// After a change detected at sample tau (the one-step detector's change time), MMO i's observer
// predicts its state's level one step ahead under each hypothesis X of eq. (20): A (u1 = 0 %), B
// (u1 = 100 %), C (u1 frozen at its value at tau) and U (the actual u1), the u1 regressors that
// reach past tau reading the hypothesis (fdi_system.h). Each hypothesis leaves the residual
// e_X[k] = h[k] - h^_X[k|k-1], whose path since tau is the level's deviation from the path the
// hypothesis predicts, step by step from the measurement (so with no free-run drift):
//
// clang-format off
// | quantity | formula | member |
// | --- | --- | --- |
// | path (cm) | E_X(m) = sum_{j=1}^{m} (e_X[tau + j] - b), m = 1 ... M | - |
// | anchor c, bias b | c: the mean path level over the samples before tau; b: the mean residual there (cm/sample) | Start |
// | error (cm^2) | SSE_X = sum_m (E_X(m) - c)^2 (C with rho below) | - |
// | error function (cm) | f_X = sqrt(SSE_X / m), reported as eq. (20)'s f_X | MmoDecision::f |
// | C's predicted difference (cm) | D_C(m) = sum_{j=1}^{m} (h^_C[tau + j] - h^_U[tau + j]) = E_U(m) - E_C(m) | - |
// | C's error, its difference known to +-rho (cm^2) | SSE_C = min_{|s| <= rho} sum_m (E_C(m) - c - s D_C(m))^2 (rho = 0: the plain sum) | - |
// | free step G (cm^2) | SSE_G = min_{|d| <= d_max, |s| <= rho} sum_m (E_U(m) - c - d m - s D_C(m))^2: a constant flow change (a drain or inflow) of at most d_max, the loop's moves since tau known to +-rho | - |
// | log-likelihood ratio | L(Y : X) = (SSE_Y - SSE_X) / (2 sigma^2), sigma^2 the variance of a reading | - |
// | change-time slack J | the paths start J samples before the knee; A, B: SSE_X = min over k = 0 ... 2J of the path with e_U up to sample k and e_X after; G: the same k in its ramp d max(0, m - k); C from the knee (k = J); J = 0: the knee alone | Start, Add |
// | rejection, eq. (22) | b_X = f_X > Gamma_X; b_B also when L(B : A) >= separation_llr (b_A when L(A : B) >=) | MmoDecision::b |
// clang-format on
//
// Eq. (22): b_X = 1 when f_X > Gamma_X (X does not explain the level); of A and B, when both
// explain it, the worse is out too once L(worse : better) >= separation_llr (after a loss of the
// u1 loop the confirmation reads only b_A and b_B: U is A there, and a valve closing with its lag
// leaves A an offset that a Gamma calibrated on another lag may not hold for long; docs/fdi.md).
// The identification below is the same with or without that rule. Eq. (21) becomes a test
// between the hypotheses: X in {A, B, C} is identified when b_X = 0, L(Y : X) >= separation_llr
// for every other Y in {A, B, C, U}, and L(G : X) >= disturbance_llr. A stuck valve and a
// disturbance of the same size in tank 1 give the same levels until the loop moves u1 (under the
// fault the valve does not follow; under the disturbance it does), so disturbance_llr trades
// identification delay for false alarms in such coincidences: 0 identifies as soon as the valve
// hypotheses are told apart, > 0 waits for the loop's reaction to tell X from a free step. The
// free step's size d (a level rate, cm per sample) may be bounded by disturbance_max_cm: the
// largest drain or inflow the rig's tank 1 can see. A stuck valve whose flow change exceeds it
// is then told from any disturbance by its size alone, within a few samples, and a saturated
// loop (after a valve stuck at maximum the command soon sits at 0 %) no longer hides it; a
// disturbance within it is still explained by G. 0 leaves d free.
// The effect of the command's moves since tau is known only so well (a predictor's sensitivity
// to u1 is 0.93-1.15 x the plant's, a rig's valve gain a few per cent off the model's), and it is
// what a frozen valve changes: C predicts the levels' departure D_C from the actual input's path
// (D_C is minus the predicted effect of the moves). With u1_move_tolerance rho > 0 the truth may
// be (1 + s) D_C for any |s| <= rho, so a frozen valve is still explained by C instead of
// drifting away from it (its path error would otherwise grow with the command's move at any
// fixed Gamma), and the free step G may take s D_C as well, so a drain the loop is compensating is
// not mistaken for a closed valve because U overstates the compensation. A and B keep the plain
// test: their departures are large, and a tolerance there lets a drain or inflow pass for a
// closed or open valve (docs/fdi.md). rho = 0 is the plain test. Every
// threshold is in units the noise defines (anfis calibrate: separation_llr = ln(1 / p) for the
// stated false-alarm probability p), Gamma as in eq. (22) from the calibration's fault runs.
//
// Memory: a few scalars per hypothesis; no heap, exceptions or I/O. The path uses at most
// horizon_samples samples after tau, and each E_X, the anchor and the bias are clamped to
// +-kOneStepMmoPathLimitCm, so every sum is finite; a non-finite residual is skipped. Instantiated
// for float and double.
#pragma once

#include <cmath>
#include <cstdint>

#include "anfis/runtime/fdi_decision.h"
#include "anfis/runtime/scalar_math.h"

namespace anfis::runtime {

constexpr std::uint32_t kOneStepMmoMaxHorizon = 600;  // samples
constexpr double kOneStepMmoPathLimitCm = 1000.0;
constexpr std::uint32_t kOneStepMmoMaxRefine = 30;                               // samples
constexpr std::uint32_t kOneStepMmoMaxSlack = 3;                                 // samples
constexpr std::uint32_t kOneStepMmoMaxCandidates = 2 * kOneStepMmoMaxSlack + 1;  // k = 0 ... 2J

template <typename T>
struct OneStepMmoConfig {
  T separation_llr;               // L(Y : X) every other hypothesis needs, >= 0
  T disturbance_llr;              // L(G : X) the free step needs, >= 0 (0 = no such test)
  T disturbance_max_cm;           // d_max: |d| of G, cm per sample, >= 0 (0 = unbounded)
  std::uint32_t horizon_samples;  // M, 1 ... kOneStepMmoMaxHorizon
  T u1_move_tolerance;            // rho: the relative uncertainty of D_C in C and G, 0 ... 1
  // R: on each of the R samples after the start the change time is estimated anew and the paths
  // restart from it when it moved (fdi_system.h), 0 ... kOneStepMmoMaxRefine (0 = never).
  std::uint32_t refine_samples;
  // Q: while the paths run, a rise of the detector after Q quiet samples is a new change and the
  // paths restart from it (fdi_system.h), 0 ... kOneStepMmoMaxHorizon (0 = the detector's window).
  std::uint32_t restart_quiet_samples;
  // K: while the paths run (not after a loss of the u1 loop) and every valve hypothesis A, B, C
  // is out by eq. (22) in every MMO that counts, a rise of the detector whose knee lies inside
  // its window and K or more samples after the paths' start is a new change, and the paths
  // restart from it (fdi_system.h), 0 ... kOneStepMmoMaxHorizon (0 = never).
  std::uint32_t restart_later_knee_samples;
  // J: the change time is known to +-J samples. The paths start J samples before the detector's
  // knee, and A, B and G each take the best of the 2J + 1 change times knee - J ... knee + J
  // (a generalised likelihood ratio over the change time; C keeps the knee), 0 ...
  // kOneStepMmoMaxSlack (0 = the knee alone).
  std::uint32_t change_slack_samples;
};

template <typename T>
class OneStepMmo {
 public:
  // A new path after a change: anchor c (cm), bias b (cm/sample), reading variance sigma^2 (cm^2,
  // > 0; a non-positive or non-finite one gives decisions that identify nothing), and the slack J
  // of the change time (the path starts J samples before the knee; 0 when the change is known,
  // at most kOneStepMmoMaxSlack).
  void Start(T anchor_cm, T bias_cm, T variance_cm2, std::uint32_t slack = 0) {
    slack_ = slack < kOneStepMmoMaxSlack ? slack : kOneStepMmoMaxSlack;
    // Both within the path's limit (a path is clamped to it), so every error stays finite.
    anchor_ = Limit(anchor_cm);
    bias_ = Limit(bias_cm);
    variance_ = variance_cm2;
    samples_ = 0;
    for (int x = 0; x < kMmoNumModels; ++x) {
      path_[x] = T(0);
      sse_[x] = T(0);
    }
    for (int x = 0; x < 2; ++x) {
      for (std::uint32_t k = 0; k < 2 * kOneStepMmoMaxSlack; ++k) {
        cand_path_[x][k] = T(0);
        cand_sse_[x][k] = T(0);
      }
    }
    for (std::uint32_t k = 0; k < kOneStepMmoMaxCandidates; ++k) {
      sum_r_dc_[k] = T(0);
      sum_r_u_[k] = T(0);
      sum_rr_[k] = T(0);
    }
    predicted_c_ = T(0);
    sum_ed_c_ = T(0);
    sum_dd_c_ = T(0);
  }

  // One sample's residuals e_X = h - h^_X (cm), X = A, B, C, U; ignored beyond the horizon.
  void Add(const T (&residual_cm)[kMmoNumModels], std::uint32_t horizon_samples) {
    if (samples_ >= horizon_samples || samples_ >= kOneStepMmoMaxHorizon) return;
    for (int x = 0; x < kMmoNumModels; ++x) {
      if (!IsFinite(residual_cm[x])) return;
    }
    ++samples_;
    const T e_u = residual_cm[kMmoModelU];
    // Up to the knee (the first J samples) C is the actual input; A and B: see below.
    const T e_c = samples_ <= slack_ ? e_u : residual_cm[kMmoModelC];
    const T e[kMmoNumModels] = {residual_cm[kMmoModelA], residual_cm[kMmoModelB], e_c, e_u};
    for (int x = 0; x < kMmoNumModels; ++x) {
      path_[x] = Limit(path_[x] + (e[x] - bias_));
      const T d = path_[x] - anchor_;
      sse_[x] += d * d;
    }
    // A and B from each later candidate change k = 1 ... 2J samples after the path's start (k = 0
    // is path_ itself; the knee is k = J): the actual input's residual up to it, the
    // hypothesis's after.
    const std::uint32_t candidates = 2 * slack_ + 1;
    for (int x = 0; x < 2; ++x) {
      for (std::uint32_t k = 1; k < candidates; ++k) {
        const T p = Limit(cand_path_[x][k - 1] + ((samples_ <= k ? e_u : e[x]) - bias_));
        cand_path_[x][k - 1] = p;
        cand_sse_[x][k - 1] += (p - anchor_) * (p - anchor_);
      }
    }
    // D_C = E_U - E_C: the difference of the two predictions, summed.
    const T q = Limit(predicted_c_ + (e_u - e_c));
    predicted_c_ = q;
    sum_ed_c_ += (path_[kMmoModelC] - anchor_) * q;
    sum_dd_c_ += q * q;
    // G's ramp from each candidate change: r = max(0, m - k).
    for (std::uint32_t k = 0; k < candidates; ++k) {
      const T r = samples_ > k ? static_cast<T>(samples_ - k) : T(0);
      sum_r_dc_[k] += r * q;
      sum_r_u_[k] += r * (path_[kMmoModelU] - anchor_);
      sum_rr_[k] += r * r;
    }
  }

  std::uint32_t samples() const { return samples_; }
  // E_X(m) - c of the newest sample (cm).
  T deviation(int model) const { return path_[model] - anchor_; }

  MmoDecision<T> Decide(const MmoThresholds<T>& gamma, const OneStepMmoConfig<T>& c) const {
    MmoDecision<T> d{};
    const T g[kMmoNumModels] = {gamma.gamma_a, gamma.gamma_b, gamma.gamma_c, gamma.gamma_u};
    d.valid = samples_ > 0 && IsFinite(variance_) && variance_ > T(0) &&
              IsFinite(c.separation_llr) && IsFinite(c.disturbance_llr) &&
              IsFinite(c.disturbance_max_cm);
    T sse[kMmoNumModels];
    for (int x = 0; x < kMmoNumModels; ++x) {
      sse[x] = x == kMmoModelC ? ToleratedCError(c.u1_move_tolerance)
                               : (x == kMmoModelU ? sse_[x] : BestCandidateError(x));
      d.f[x] = samples_ > 0 ? std::sqrt(sse[x] / static_cast<T>(samples_)) : T(0);
      d.b[x] = !(d.f[x] <= g[x]);
    }
    d.valid = d.valid && IsFinite(c.u1_move_tolerance);
    if (!d.valid) return d;
    const T two_var = T(2) * variance_;
    // A closed and a fully open valve: one is out once the other explains the level better by
    // the separation (what the confirmation reads after a loss of the loop, where U is A).
    const bool a_explains = !d.b[kMmoModelA], b_explains = !d.b[kMmoModelB];
    if (b_explains && a_explains) {
      const T llr_b = (sse[kMmoModelB] - sse[kMmoModelA]) / two_var;
      d.b[kMmoModelB] = llr_b >= c.separation_llr;
      d.b[kMmoModelA] = -llr_b >= c.separation_llr;
    }
    T sse_g = FreeStepError(0, c.disturbance_max_cm, c.u1_move_tolerance);
    for (std::uint32_t k = 1; k <= 2 * slack_; ++k) {
      const T v = FreeStepError(k, c.disturbance_max_cm, c.u1_move_tolerance);
      sse_g = v < sse_g ? v : sse_g;
    }
    for (int x = kMmoModelA; x <= kMmoModelC; ++x) {
      bool out = !d.b[x];
      for (int y = 0; y < kMmoNumModels && out; ++y) {
        if (y != x) out = (sse[y] - sse[x]) / two_var >= c.separation_llr;
      }
      if (out && c.disturbance_llr > T(0)) out = (sse_g - sse[x]) / two_var >= c.disturbance_llr;
      d.identified[x] = out;
      d.eta[x] = out;
    }
    return d;
  }

 private:
  // SSE of A or B at the best of the 2J + 1 change times (k = 0: sse_ itself).
  T BestCandidateError(int x) const {
    T best = sse_[x];
    for (std::uint32_t k = 1; k <= 2 * slack_; ++k) {
      best = cand_sse_[x][k - 1] < best ? cand_sse_[x][k - 1] : best;
    }
    return best;
  }

  // SSE_C with |s| <= rho (rho <= 0 or no D_C yet: the plain sum).
  T ToleratedCError(T rho) const {
    const T plain = sse_[kMmoModelC];
    if (!(rho > T(0)) || !(sum_dd_c_ > T(0))) return plain;
    T s = sum_ed_c_ / sum_dd_c_;
    s = s > rho ? rho : (s < -rho ? -rho : s);
    const T sse = plain - T(2) * s * sum_ed_c_ + s * s * sum_dd_c_;
    return sse > T(0) ? sse : T(0);
  }

  // SSE_G: U's path less the best d m with |d| <= d_max (d_max <= 0: unbounded) and, with
  // rho > 0, less s D_C with |s| <= rho (the loop's moves since the change, known to +-rho as
  // C's departure is): a convex quadratic in (d, s) minimised over the box, whose minimum is the
  // free one when inside it or else the best of the four edges' (each a clamped 1-D minimum).
  T FreeStepError(std::uint32_t k, T d_max, T rho) const {
    const T syy = sse_[kMmoModelU];
    if (!(sum_rr_[k] > T(0))) return syy;
    const bool bounded = d_max > T(0);
    const T smy = sum_r_u_[k], smm = sum_rr_[k];
    const bool scaled = rho > T(0) && sum_dd_c_ > T(0);
    const T sqq = scaled ? sum_dd_c_ : T(0);
    const T sqy = scaled ? sum_ed_c_ + sum_dd_c_ : T(0);  // sum (E_U - c) D_C, E_U = E_C + D_C
    const T smq = scaled ? sum_r_dc_[k] : T(0);
    const T s_lim = scaled ? rho : T(0);
    const auto clamp = [](T v, T lim) { return v > lim ? lim : (v < -lim ? -lim : v); };
    const auto clamp_d = [&](T d) { return bounded ? clamp(d, d_max) : d; };
    const auto q = [&](T d, T sc) {
      const T v = syy - T(2) * d * smy - T(2) * sc * sqy + d * d * smm + sc * sc * sqq +
                  T(2) * d * sc * smq;
      return v > T(0) ? v : T(0);
    };
    // s = 0 edge (the whole problem when not scaled).
    T best = q(clamp_d(smy / smm), T(0));
    if (!scaled) return best;
    const T det = smm * sqq - smq * smq;
    if (det > T(0)) {
      const T d = (smy * sqq - sqy * smq) / det;
      const T sc = (sqy * smm - smy * smq) / det;
      const bool d_inside = !bounded || (d >= -d_max && d <= d_max);
      if (d_inside && sc >= -s_lim && sc <= s_lim) return q(d, sc);
    }
    const T s_edges[2] = {s_lim, -s_lim};
    for (const T sc : s_edges) {
      const T v = q(clamp_d((smy - sc * smq) / smm), sc);
      best = v < best ? v : best;
    }
    if (bounded) {
      const T d_edges[2] = {d_max, -d_max};
      for (const T d : d_edges) {
        const T v = q(d, clamp((sqy - d * smq) / sqq, s_lim));
        best = v < best ? v : best;
      }
    }
    return best;
  }

  static T Limit(T v) {
    const T limit = static_cast<T>(kOneStepMmoPathLimitCm);
    if (!IsFinite(v)) return T(0);
    return v > limit ? limit : (v < -limit ? -limit : v);
  }

  T anchor_ = T(0);
  T bias_ = T(0);
  T variance_ = T(0);
  std::uint32_t slack_ = 0;  // J
  std::uint32_t samples_ = 0;
  T path_[kMmoNumModels] = {};  // A and B from the path's start, C from the knee, U
  T sse_[kMmoNumModels] = {};
  T cand_path_[2][2 * kOneStepMmoMaxSlack] = {};  // A, B from each later change k = 1 ... 2J
  T cand_sse_[2][2 * kOneStepMmoMaxSlack] = {};
  T predicted_c_ = T(0);                       // D_C(m), cm
  T sum_ed_c_ = T(0);                          // sum (E_C(m) - c) D_C(m)
  T sum_dd_c_ = T(0);                          // sum D_C(m)^2
  T sum_r_dc_[kOneStepMmoMaxCandidates] = {};  // sum r_k(m) D_C(m), r_k(m) = max(0, m - k)
  T sum_r_u_[kOneStepMmoMaxCandidates] = {};   // sum r_k(m) (E_U(m) - c)
  T sum_rr_[kOneStepMmoMaxCandidates] = {};    // sum r_k(m)^2
};

}  // namespace anfis::runtime
