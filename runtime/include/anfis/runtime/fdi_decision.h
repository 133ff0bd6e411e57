// The memoryless decision functions of the paper's FDI, evaluated once per sample (1 s) on scalars.
//
// Sensor decision functions, Eq. (17) and Eq. (18), for one state i (0-based: state 0 = tank 1):
// x_i measured (cm), est_lo = x^_ij and est_hi = x^_ik (cm), the dedicated-observer estimates of
// state i from the two other sensors j < k.
//   f[0] = |est_hi - est_lo|   f[1] = |est_hi - x_i|   f[2] = |est_lo - x_i|      (cm)
//   eta[0] = f[1] f[2]         eta[1] = f[0] f[2]      eta[2] = f[0] f[1]         (cm^2)
// eta[m] is large when the one signal common to both of its factors is wrong, so it points at one
// sensor (SuspectedSensor).
//
// Multiple-model observer (MMO) decision of one state, Eq. (20) to Eq. (22): the measured state x
// and four model estimates (cm): x_a fed u1 = 0 %, x_b fed u1 = 100 %, x_c fed u1 frozen, x_u fed
// the actual u1 (the dedicated observer itself). Error functions f_X (cm), binarised b_X = f_X >
// Gamma_X, and the binary decision functions of Eq. (21): eta_X = product of the three other b's.
//
// Non-finite inputs: NaN propagates through Eq. (17)-(18) (the stateful alarms treat a NaN as "not
// above threshold"); an MMO decision with any non-finite input or threshold is marked invalid and
// identifies nothing. Every finite input gives finite f and eta: differences and products saturate
// at the largest finite T instead of overflowing. Pure functions on values: no memory is owned, no
// heap, no exceptions. Instantiated for float and double.
#pragma once

#include <limits>

#include "anfis/runtime/scalar_math.h"

namespace anfis::runtime {

constexpr int kFdiNumStates = 3;   // tank levels x1, x2, x3
constexpr int kFdiNumSensors = 3;  // level sensors h1, h2, h3

namespace fdi_internal {

template <typename T>
constexpr T Abs(T v) {
  return v < T(0) ? -v : v;
}

// |a - b| for finite a, b without overflow: a - b of two huge opposite values would be inf.
template <typename T>
constexpr T SaturatingAbsDiff(T a, T b) {
  constexpr T kMax = std::numeric_limits<T>::max();
  if (Abs(a * T(0.5) - b * T(0.5)) > kMax * T(0.5)) return kMax;
  const T d = Abs(a - b);
  return d > kMax ? kMax : d;
}

// a * b clamped to [-max, max] for finite a, b; NaN propagates.
template <typename T>
constexpr T SaturatingProduct(T a, T b) {
  constexpr T kMax = std::numeric_limits<T>::max();
  const T ma = Abs(a);
  const T mb = Abs(b);
  if (ma > T(1) && mb > kMax / ma) return (a < T(0)) != (b < T(0)) ? -kMax : kMax;
  return a * b;
}

}  // namespace fdi_internal

// ---- Eq. (17) and Eq. (18).
template <typename T>
struct SensorDecision {
  T f[3];    // error functions f_1i, f_2i, f_3i (cm)
  T eta[3];  // decision functions eta_1i, eta_2i, eta_3i (cm^2)
};

template <typename T>
constexpr SensorDecision<T> ComputeSensorDecision(T x_measured, T est_lo, T est_hi) {
  using fdi_internal::SaturatingAbsDiff;
  using fdi_internal::SaturatingProduct;
  SensorDecision<T> d{};
  d.f[0] = SaturatingAbsDiff(est_hi, est_lo);
  d.f[1] = SaturatingAbsDiff(est_hi, x_measured);
  d.f[2] = SaturatingAbsDiff(est_lo, x_measured);
  d.eta[0] = SaturatingProduct(d.f[1], d.f[2]);
  d.eta[1] = SaturatingProduct(d.f[0], d.f[2]);
  d.eta[2] = SaturatingProduct(d.f[0], d.f[1]);
  return d;
}

// The sensor (0..2) that eta[m] of `state` points at: m = 0 the state's own sensor i, m = 1 the
// lower other sensor j, m = 2 the higher other sensor k. -1 for indices out of range.
constexpr int SuspectedSensor(int state, int m) {
  if (state < 0 || state >= kFdiNumStates || m < 0 || m > 2) return -1;
  if (m == 0) return state;
  if (m == 1) return state == 0 ? 1 : 0;
  return state == 2 ? 1 : 2;
}

// The inverse of SuspectedSensor: which eta[m] of `state` points at `sensor`; -1 out of range.
constexpr int DecisionFunctionFor(int state, int sensor) {
  for (int m = 0; m < 3; ++m) {
    if (SuspectedSensor(state, m) == sensor) return m;
  }
  return -1;
}

// ---- Eq. (20) to Eq. (22).
enum class FuMode : unsigned char {
  kPaper = 0,     // f_U = |x_a - x_u|, as Eq. (20) is printed
  kResidual = 1,  // f_U = |x - x_u|, the residual of the actual-input model
};

enum class ActuatorFault : unsigned char {
  kNone = 0,
  kStuckAtMinimum = 1,       // F_A
  kStuckAtMaximum = 2,       // F_B
  kStuckAtLastPosition = 3,  // F_C
  kControllerFailure = 4,    // F_U
};

// Indices of the four models in MmoDecision's arrays.
constexpr int kMmoModelA = 0;  // u1 = 0 %
constexpr int kMmoModelB = 1;  // u1 = 100 %
constexpr int kMmoModelC = 2;  // u1 frozen at its last value
constexpr int kMmoModelU = 3;  // actual u1
constexpr int kMmoNumModels = 4;

// The fault that model `model` (kMmoModelA..U) represents.
constexpr ActuatorFault FaultOfModel(int model) {
  return model >= 0 && model < kMmoNumModels ? static_cast<ActuatorFault>(model + 1)
                                             : ActuatorFault::kNone;
}

template <typename T>
struct MmoThresholds {
  T gamma_a, gamma_b, gamma_c, gamma_u;  // Gamma_X of Eq. (22), cm

  bool IsValid() const {
    const T g[4] = {gamma_a, gamma_b, gamma_c, gamma_u};
    for (T v : g) {
      if (!IsFinite(v) || v < T(0)) return false;
    }
    return true;
  }
};

template <typename T>
struct MmoDecision {
  T f[4];              // error functions f_A, f_B, f_C, f_U (cm), Eq. (20)
  bool b[4];           // f_X > Gamma_X, Eq. (22); true ("not explained") for a NaN f
  bool eta[4];         // Eq. (21) on the b's
  bool identified[4];  // model X explains the measurement (eta_X, and b_X = 0 if exclusive)
  bool valid;          // every input and threshold finite; an invalid decision identifies nothing
};

// `exclusive` demands b_X = 0 besides eta_X = 1: with b_X = 1 too, all four models fail to explain
// the measurement and every eta is 1, which the paper's rule would read as four faults at once.
template <typename T>
MmoDecision<T> ComputeMmoDecision(T x, T x_a, T x_b, T x_c, T x_u, const MmoThresholds<T>& gamma,
                                  FuMode mode = FuMode::kResidual, bool exclusive = true) {
  using fdi_internal::SaturatingAbsDiff;
  MmoDecision<T> d{};
  d.f[kMmoModelA] = SaturatingAbsDiff(x, x_a);
  d.f[kMmoModelB] = SaturatingAbsDiff(x, x_b);
  d.f[kMmoModelC] = SaturatingAbsDiff(x, x_c);
  d.f[kMmoModelU] =
      mode == FuMode::kPaper ? SaturatingAbsDiff(x_a, x_u) : SaturatingAbsDiff(x, x_u);
  const T g[4] = {gamma.gamma_a, gamma.gamma_b, gamma.gamma_c, gamma.gamma_u};
  for (int m = 0; m < kMmoNumModels; ++m) d.b[m] = !(d.f[m] <= g[m]);
  d.valid = IsFinite(x) && IsFinite(x_a) && IsFinite(x_b) && IsFinite(x_c) && IsFinite(x_u) &&
            gamma.IsValid();
  if (!d.valid) return d;  // eta and identified stay false
  for (int m = 0; m < kMmoNumModels; ++m) {
    bool eta = true;
    for (int other = 0; other < kMmoNumModels; ++other) {
      if (other != m) eta = eta && d.b[other];
    }
    d.eta[m] = eta;
    d.identified[m] = eta && (!exclusive || !d.b[m]);
  }
  return d;
}

}  // namespace anfis::runtime
