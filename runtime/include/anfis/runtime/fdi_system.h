// The whole FDI of the paper (sections VI-VII) in one object with one Step() per sample: the six
// dedicated observers, the sensor decision functions (eqs. (17)-(18)) and sensor alarms, actuator
// fault detection (eq. (19)), three multiple-model observers (eqs. (20)-(21)) with thresholding and
// confirmation (eqs. (22)-(23)), and the control law with its reconfiguration (eq. (24)).
//
// Per sample k the caller passes the measured levels h[k] (cm), the u1 and u2 signals the valves
// received during the last sample (k-1, k] (u1 read back at the valve: 0 % when the signal is lost;
// the observers are trained on what they see), the u1 loop current (mA) and the h3 set point (cm).
// Step() returns every estimate, error and decision function, flag and alarm, and the commands u1,
// u2 (%) to hold until k+1 plus the CV1 interlock request. The observers' u regressors must have
// lag >= 1 (Init() refuses a lag-0 input: the command of sample k is computed from the estimates
// of k).
//
// Detection. F_ACT is set by the detection function (eq. (19)'s eta_A, or eta_11 of eq. (18):
// DetectionFunction) above its threshold for `persistence` samples, or by the loss of the u1
// signal (4-20 mA live zero): a lost signal closes CV1 exactly as the observers, fed u1 = 0,
// predict, so no residual ever sees it. The threshold is low (early detection, as the paper says);
// a false F_ACT in a process perturbation is rejected by the confirmation, and after
// `rearm_samples` without an alarm, with the detection function back below its threshold and the
// loop alive, the detection re-arms (F_ACT off, MMOs stopped).
//
// Multiple-model observers. MMO i (i = 0, 1, 2) runs four copies of the dedicated observer in slot
// FdiParameters::mmo_observer[i] once F_ACT is set: A with u1 = 0 %, B with u1 = 100 %, C with u1
// frozen, U with the actual u1, each compared with the measurement of the state that observer
// estimates (docs/fdi.md: which observers can tell the four inputs apart). When F_ACT rises the
// plant has been under the fault for a while, so the copies are re-simulated: a twin of the
// observer runs `mmo_rewind_samples` = W samples behind (fed from a ring of the complete past
// samples); at the rising edge the twin is brought forward to the estimated onset (the last sample
// at which the detection function was below onset_fraction x its threshold, or the loop was alive;
// at most W back) and the four copies replay the samples since with their own u1 (C frozen at u1 at
// the onset). That one sample costs at most W + 4 W observer evaluations per MMO (bounded). With
// `mmo_offset_correction` every error function is taken relative to its value at the onset, so a
// steady observer bias does not eat the thresholds of eq. (22). With `mmo_elimination` a model
// whose error has exceeded its threshold once since the start can no longer be identified: a
// valve fault is explained by its model from the onset on, while a disturbance that the loop
// compensates (a drain in tank 1 looks like a valve stuck at its last position once the loop has
// made up for it) is not, during the transient; and C is identified only once the command has
// moved at least c_min_move_pct from the frozen value (the detectability condition) while h3 is
// at least c_min_control_error_cm off the set point in force at the onset: a disturbance the loop
// has compensated leaves h3 at its set point with the command elsewhere, the same levels as a
// stuck valve (and a set point changed after the onset would fake the loop's failure to follow).
// The same holds for A and B when the command is near 0 % or 100 %: a healthy valve then gives
// the levels of a closed or open one, and the models' small errors decide between them; with
// ab_min_move_pct > 0, A is identified only while the command is at least that far above 0 %
// and B only while it is that far below 100 % (a stuck valve moves the loop's command away from
// its position, so a fault soon meets the condition; a fault at a command within it stays
// unnamed until then).
// With mmo_separation_cm = S > 0, eq. (22)'s "b_Y = 1" for the other models Y of model X = A or B
// is also met while f_Y >= f_X + S: X is identified as soon as it explains the measurement and
// every other model explains it worse by S, not only once the others have crossed their
// thresholds, which are sized for the worst error of a matching model and are reached late.
//
// The one-step forms (docs/fdi.md, "At the noise limit"), each a setting beside the paper's:
// DetectionFunction::kOneStep sets F_ACT from the one-step change detector on h1
// (one_step_detector.h: x12 and x13 fed the measured h1), whose change time is also where the
// MMOs start; MmoForm::kOneStep replaces the free-run copies by one-step predictions of each MMO's
// observer under A, B, C and U since that change, tested as paths (one_step_mmo.h; at F_ACT at
// most bias_samples + 4 x W predictions per MMO, bounded by the rewind), restarted when the
// detector rises again after a quiet spell (restart_quiet_samples, by default a window) or once
// they have reached their horizon, from the loss of the u1 loop when it is lost while they run,
// with refine_samples R, on each of the R samples after the start where the detector's change
// time has moved, and, with restart_later_knee_samples K, when every valve hypothesis is out
// while the detector's knee lies K or more samples after their start. Both predict from the FDI's
// ring of past samples, with each slot's one-step predictor where FdiTables::predictors gives one
// (a model trained for one-step accuracy: docs/fdi.md) and the observer's own table otherwise.
// Neither runs (and the residual output is 0) unless selected.
//
// Reconfiguration, eq. (24): when an actuator alarm is confirmed (and reconfiguration is enabled),
// u1 stops (0 %), the interlock isolates CV1, and h3 passes to the u2 state feedback with integral
// action, started bumpless from the u2 command in force. A confirmed sensor alarm (eqs.
// (17)-(18), or a reading frozen for SensorAlarmConfig::frozen_samples) makes the feedback take
// the mean of the failed state's two estimates instead of the failed measurement and, with
// exclude_failed_sensor, the valve FDI leave out what reads that sensor (ExcludeFailedSensor).
//
// Memory: fixed at compile time by Capacity (dedicated_observer.h) and MaxRewind; the object is
// 21 observers plus a ring of MaxRewind + 1 samples (with their h3 set points). No heap, no
// exceptions, no I/O. Every output is finite for every finite input (observers clamp to their band;
// controllers clamp to the valve range).
#pragma once

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "anfis/runtime/dedicated_observer.h"
#include "anfis/runtime/fdi_fields.h"
#include "anfis/runtime/fdi_logic.h"
#include "anfis/runtime/one_step_detector.h"
#include "anfis/runtime/one_step_mmo.h"
#include "anfis/runtime/scalar_math.h"
#include "anfis/runtime/state_feedback.h"

namespace anfis::runtime {

// Observer slots in the paper's order; slot 2i and 2i+1 estimate state i (0-based) from the lower
// and the higher of the two other sensors (ComputeSensorDecision's est_lo, est_hi).
enum ObserverSlot : std::uint8_t { kX12 = 0, kX13, kX21, kX23, kX31, kX32 };
constexpr std::size_t kNumObserverSlots = 6;
constexpr int ObserverSlotState(std::size_t slot) { return static_cast<int>(slot / 2); }
constexpr int ObserverSlotSensor(std::size_t slot) {
  // x12 -> 1, x13 -> 2, x21 -> 0, x23 -> 2, x31 -> 0, x32 -> 1 (0-based sensors).
  return slot == kX12   ? 1
         : slot == kX13 ? 2
         : slot == kX21 ? 0
         : slot == kX23 ? 2
         : slot == kX31 ? 0
                        : 1;
}

// What F_ACT looks at.
enum class DetectionFunction : std::uint8_t {
  kPaper = 0,          // eq. (19): eta_A = eta_21 eta_22 eta_23 (cm^6)
  kTank1Residual = 1,  // eta_11 = f_21 f_31 of eq. (18): both estimates of h1 against h1 (cm^2)
  kOneStep = 2,        // z of one_step_detector.h on the one-step residual of x12 and x13 (-)
};

// How the MMO copies predict (eq. (20)).
enum class MmoForm : std::uint8_t {
  kFreeRun = 0,  // the paper's: copies of the observer in free run, replayed from the onset
  kOneStep = 1,  // one-step predictions under each hypothesis, tested as paths (one_step_mmo.h)
};

// Everything of the FDI configuration (models/fdi.json) but the observers.
template <typename T>
struct FdiParameters {
  SensorAlarmConfig<T> sensor_alarms;  // eqs. (17)-(18) thresholds, persistence, hold-off
  ActuatorDetectorConfig<T> actuator;  // eq. (19)
  std::uint8_t mmo_observer[3];        // observer slots of the three MMOs (distinct)
  MmoForm mmo_form;                    // free-run copies (the paper) or one-step hypotheses
  OneStepMmoConfig<T> one_step_mmo;    // the one-step form's tests (one_step_mmo.h)
  bool mmo_offset_correction;          // error functions relative to the replay start
  bool mmo_elimination;                // a model once above its threshold is out until re-arm
  T c_min_move_pct;                    // C needs |u1 - frozen u1| >= this (detectability), %
  T c_min_control_error_cm;            // C needs |r(onset) - h3| >= this: loop not in control
  T ab_min_move_pct;                   // A needs u1 >= this, B u1 <= 100 - this; 0 = off, %
  T mmo_separation_cm;                 // S: the others are out when S worse than X; 0 = off, cm
  std::uint32_t rearm_samples;         // re-arm after this long without alarm; 0 = never
  DetectionFunction detection;         // eq. (19), the tank-1 residual or the one-step change
  OneStepDetectorConfig<T> one_step;   // the one-step detector (DetectionFunction::kOneStep)
  T onset_fraction;                    // MMO replay starts where detection was < this x threshold
  MmoThresholds<T> mmo_thresholds[3];  // eq. (22), cm, per MMO
  FuMode fu_mode;                      // eq. (20)'s f_U: the paper's or the residual
  bool exclusive;                      // identification needs the matching model to match
  bool live_zero_enabled;              // the u1 loop current is wired to the FDI
  LiveZeroConfig<T> live_zero;         // 4-20 mA signal-loss check (the F_U fix)
  ConfirmationConfig confirmation;     // eq. (23)
  std::uint32_t mmo_rewind_samples;    // W, <= MaxRewind
  StateFeedbackConfig<T> u1_control;   // the normal loop (Fig. 3)
  StateFeedbackConfig<T> u2_control;   // the reconfigured loop, eq. (24)
  T u2_held_pct;                       // CV2 command while u1 controls h3
  bool reconfigure_on_alarm;           // eq. (24) hand-over on a confirmed actuator alarm
  bool sensor_reconfiguration;         // feedback takes the estimate of a failed sensor
  // After a sensor alarm the valve FDI leaves out what reads the failed sensor: the MMOs whose
  // observer reads it (eq. (23) counts the others) and, in the one-step detector, the tank-1
  // predictions that read it (see ExcludeFailedSensor).
  bool exclude_failed_sensor;
};

// The members of FdiParameters by the field list (fdi_fields.h): element (i, j) of field `id` as a
// double (a count, flag, enum or slot converts exactly), and its assignment from one.
template <typename T>
double FdiParamValue(const FdiParameters<T>& p, FdiParam id, std::size_t i = 0, std::size_t j = 0) {
  switch (id) {
#define ANFIS_FDI_X(id, path, member, ...) \
  case FdiParam::id:                       \
    return static_cast<double>(p.member);
    ANFIS_FDI_PARAMETER_FIELDS(ANFIS_FDI_X)
#undef ANFIS_FDI_X
    case FdiParam::kNone:
      break;
  }
  return 0.0;
}

namespace fdi_internal {

template <typename M>
void AssignFromDouble(M* m, double v) {
  if constexpr (std::is_enum<M>::value) {
    *m = static_cast<M>(static_cast<int>(v));
  } else if constexpr (std::is_same<M, bool>::value) {
    *m = v != 0.0;
  } else {
    *m = static_cast<M>(v);
  }
}

// The type a member is range-checked in: its own for reals (a float FDI compares in float, so
// firmware needs no software double arithmetic), a 64-bit integer for counts and slots, int for
// flags and enums. Every bound of the list converts exactly (small integers, or infinity for a
// real).
template <typename M, typename = void>
struct CompareAs {
  using type = M;
};
template <typename M>
struct CompareAs<M, std::enable_if_t<std::is_enum<M>::value>> {
  using type = int;
};
template <typename M>
struct CompareAs<M, std::enable_if_t<std::is_integral<M>::value && !std::is_same<M, bool>::value>> {
  using type = long long;
};
template <>
struct CompareAs<bool> {
  using type = int;
};

template <typename M, typename C>
FdiParamProblem ValueProblem(M v, C lo, C hi, bool lo_open) {
  if constexpr (std::is_floating_point<M>::value) {
    if (!IsFinite(v)) return FdiParamProblem::kNotFinite;
  }
  const C c = static_cast<C>(v);
  if (lo_open ? !(c > lo) : !(c >= lo)) return FdiParamProblem::kBelowMin;
  if (!(c <= hi)) return FdiParamProblem::kAboveMax;
  return FdiParamProblem::kOk;
}

// A real parameter in the FDI's own scalar type (the "above" checks compare reals only).
template <typename T>
T RealParamValue(const FdiParameters<T>& p, FdiParam id, std::size_t i, std::size_t j) {
  (void)i;
  (void)j;
  switch (id) {
#define ANFIS_FDI_X(id, path, member, d0, d1, kind, ...)                      \
  case FdiParam::id:                                                          \
    if constexpr (FdiFieldKind::kind == FdiFieldKind::kReal) return p.member; \
    break;
    ANFIS_FDI_PARAMETER_FIELDS(ANFIS_FDI_X)
#undef ANFIS_FDI_X
    case FdiParam::kNone:
      break;
  }
  return T(0);
}

constexpr FdiParamCheck Refused(FdiParam id, std::size_t i, std::size_t j, FdiParamProblem why,
                                std::size_t other = 0) {
  FdiParamCheck c;
  c.field = id;
  c.i = static_cast<std::uint8_t>(i);
  c.j = static_cast<std::uint8_t>(j);
  c.problem = why;
  c.other = static_cast<std::uint8_t>(other);
  return c;
}

}  // namespace fdi_internal

template <typename T>
void SetFdiParamValue(FdiParameters<T>* p, FdiParam id, std::size_t i, std::size_t j, double v) {
  switch (id) {
#define ANFIS_FDI_X(id, path, member, ...)         \
  case FdiParam::id:                               \
    fdi_internal::AssignFromDouble(&p->member, v); \
    return;
    ANFIS_FDI_PARAMETER_FIELDS(ANFIS_FDI_X)
#undef ANFIS_FDI_X
    case FdiParam::kNone:
      break;
  }
}

// The one validation of the parameters (the loader, FdiSystem::Init and the tests use it): every
// element of every field in its range (fdi_fields.h), the MMO slots distinct, u_max above u_min,
// and the rewind within max_rewind (the FdiSystem's MaxRewind). Returns the first refused element,
// in the order of the list; ok() when there is none.
// The repeated-slot check below reads mmo_observer, the one slot field of the list.
#define ANFIS_FDI_X(id, path, member, d0, d1, kind, ...) \
  +(FdiFieldKind::kind == FdiFieldKind::kSlot ? 1 : 0)
static_assert(0 ANFIS_FDI_PARAMETER_FIELDS(ANFIS_FDI_X) == 1,
              "CheckFdiParameters knows one slot field, mmo_observer");
#undef ANFIS_FDI_X

template <typename T>
FdiParamCheck CheckFdiParameters(const FdiParameters<T>& p,
                                 std::size_t max_rewind = kFdiMaxRewindSamples) {
  using fdi_internal::Refused;
#define ANFIS_FDI_X(id, path, member, d0, d1, kind, lo, hi, flags, def, above, comment) \
  for (std::size_t i = 0; i < (d0); ++i) {                                              \
    for (std::size_t j = 0; j < (d1); ++j) {                                            \
      using M = std::decay_t<decltype(p.member)>;                                       \
      using C = typename fdi_internal::CompareAs<M>::type;                              \
      constexpr C kLo = static_cast<C>(lo);                                             \
      constexpr C kHi = static_cast<C>(hi);                                             \
      const FdiParamProblem why =                                                       \
          fdi_internal::ValueProblem(p.member, kLo, kHi, ((flags)&kFdiLoOpen) != 0);    \
      if (why != FdiParamProblem::kOk) return Refused(FdiParam::id, i, j, why);         \
      if constexpr (FdiFieldKind::kind == FdiFieldKind::kSlot) {                        \
        for (std::size_t k = 0; k < i; ++k) {                                           \
          if (p.mmo_observer[k] == p.mmo_observer[i]) {                                 \
            return Refused(FdiParam::id, i, j, FdiParamProblem::kRepeated, k);          \
          }                                                                             \
        }                                                                               \
      }                                                                                 \
      if constexpr (FdiParam::above != FdiParam::kNone) {                               \
        if (!(static_cast<T>(p.member) >                                                \
              fdi_internal::RealParamValue(p, FdiParam::above, i, j))) {                \
          return Refused(FdiParam::id, i, j, FdiParamProblem::kNotAbove);               \
        }                                                                               \
      }                                                                                 \
    }                                                                                   \
  }
  ANFIS_FDI_PARAMETER_FIELDS(ANFIS_FDI_X)
#undef ANFIS_FDI_X
  if (p.mmo_rewind_samples > max_rewind) {
    return Refused(FdiParam::kRewind, 0, 0, FdiParamProblem::kAboveMax);
  }
  return FdiParamCheck{};
}

// What generated code instantiates: the six observer tables (slot order) and the parameters.
template <typename T>
struct FdiTables {
  const ObserverTable<T>* observers[kNumObserverSlots];
  FdiParameters<T> params;
  // Optional one-step predictors (docs/fdi.md, "One-step predictors"): where set, the one-step
  // forms take slot s's one-step predictions from this table instead of the observer's (same x_ij,
  // same rules as an observer table); nullptr: the observer's own.
  const ObserverTable<T>* predictors[kNumObserverSlots] = {};
};

template <typename T>
struct FdiInput {
  T h_cm[3];      // measured levels at sample k
  T u1_seen_pct;  // u1 as the valve received it during (k-1, k]
  T u2_seen_pct;  // u2 applied during (k-1, k]
  T u1_loop_ma;   // u1 loop current (4-20 mA); not read unless live_zero_enabled
  T h3_ref_cm;    // set point
};

template <typename T>
struct FdiOutput {
  T x_hat[kNumObserverSlots];  // x12 ... x32, cm
  ObserverStatus observer_status[kNumObserverSlots];
  SensorDecision<T> sensor[3];  // eqs. (17)-(18) per state
  int failed_sensor;            // confirmed sensor alarm, 0..2, or -1
  T eta_a;                      // eq. (19)
  T detection;                  // what F_ACT compares: eta_A, eta_11 or z (DetectionFunction)
  T one_step_residual_cm;       // r = h1 - the one-step prediction of h1 (one_step_detector.h)
  bool f_act;
  bool mmo_active;                   // the MMO copies run (F_ACT has been set)
  T mmo_estimate[3][kMmoNumModels];  // x_A, x_B, x_C, x_U per MMO (0 while inactive)
  MmoDecision<T> mmo[3];             // eqs. (20)-(22)
  bool loop_lost;
  ActuatorFault candidate;  // this sample's agreed fault, eq. (23) before persistence
  ActuatorFault alarm;      // confirmed, latched
  bool reconfigured;
  bool isolate_cv1;    // interlock request (pump P1 off)
  T x_feedback_cm[3];  // levels the control law used
  T u1_cmd_pct;
  T u2_cmd_pct;
};

// Element (i, j) of output field `id` (fdi_fields.h) as a double: a flag 0 or 1, a code its value.
template <typename T>
double FdiOutValue(const FdiOutput<T>& o, FdiOut id, std::size_t i = 0, std::size_t j = 0) {
  switch (id) {
#define ANFIS_FDI_X(id, member, ...) \
  case FdiOut::id:                   \
    return static_cast<double>(o.member);
    ANFIS_FDI_OUTPUT_FIELDS(ANFIS_FDI_X)
#undef ANFIS_FDI_X
    case FdiOut::kNone:
      break;
  }
  return 0.0;
}

// The same output in another scalar type (host tools compare float firmware with the double
// interpreter).
template <typename To, typename From>
FdiOutput<To> ConvertFdiOutput(const FdiOutput<From>& o) {
  FdiOutput<To> r{};
#define ANFIS_FDI_X(id, member, d0, d1, kind, ...)           \
  for (std::size_t i = 0; i < (d0); ++i) {                   \
    for (std::size_t j = 0; j < (d1); ++j) {                 \
      if constexpr (FdiOutKind::kind == FdiOutKind::kReal) { \
        r.member = static_cast<To>(o.member);                \
      } else {                                               \
        r.member = o.member;                                 \
      }                                                      \
    }                                                        \
  }
  ANFIS_FDI_OUTPUT_FIELDS(ANFIS_FDI_X)
#undef ANFIS_FDI_X
  return r;
}

// Init() failures, for firmware start-up diagnostics.
enum class FdiInitStatus : std::uint8_t {
  kOk = 0,
  kBadObserver,    // null, does not fit Capacity, invalid, declares another x_ij than the
                   // slot's (ObserverTable::state/sensor), reads a level other than the slot's
                   // sensor, or a u lag of 0; or, with change_slack_samples > 0, an MMO's
                   // one-step model reads u1 at a lag above 1
  kBadParameters,  // thresholds, MMO slots, rewind, controllers or levels invalid
};

template <typename T, typename Capacity, std::size_t MaxRewind>
class FdiSystem {
 public:
  using Observer = DedicatedObserver<T, Capacity>;

  // Binds the tables (which must outlive the object), starts every observer from the measured
  // levels (steady-state history) and the u1 loop bumpless at u1_pct.
  FdiInitStatus Init(const FdiTables<T>& tables, const T h_cm[3], T u1_pct, T u2_pct) {
    initialised_ = false;
    mmo_active_ = false;
    reconfigured_ = false;
    samples_ = 0;
    f_act_samples_ = 0;
    since_low_ = 0;
    since_loop_ok_ = 0;
    excluded_sensor_ = -1;
    excluded_frozen_ = false;
    ring_head_ = 0;
    ring_count_ = 0;
    for (std::size_t s = 0; s < kNumObserverSlots; ++s) {
      // Slot kX21 takes x21 only: state 2 from sensor 1 (1-based in the table, 0-based here), so
      // that eq. (17) compares every estimate with the level it estimates. The twins and MMO
      // copies are copies of these observers and take no table of their own.
      const ObserverTable<T>* table = tables.observers[s];
      const ObserverTable<T>* predictor = tables.predictors[s];
      if (!TableFitsSlot(table, s) || !observers_[s].Bind(table) ||
          (predictor != nullptr && !TableFitsSlot(predictor, s))) {
        return FdiInitStatus::kBadObserver;
      }
      predictors_[s] = predictor != nullptr ? predictor : table;
    }
    if (!ParametersValid(tables.params) || !LevelsFinite(h_cm) || !IsFinite(u1_pct) ||
        !IsFinite(u2_pct)) {
      return FdiInitStatus::kBadParameters;
    }
    // The change time's slack takes a hypothesis's residual after any candidate change from the
    // earliest one's, which is exact only when u1 enters at lag 1 (one_step_mmo.h).
    for (int i = 0; tables.params.one_step_mmo.change_slack_samples > 0 && i < 3; ++i) {
      if (ObserverU1MaxLag(*predictors_[tables.params.mmo_observer[i]]) > 1) {
        return FdiInitStatus::kBadObserver;
      }
    }
    params_ = tables.params;
    actuator_ = ActuatorDetector<T>(params_.actuator);
    one_step_.Configure(params_.one_step);
    sensor_alarms_ = SensorAlarms<T>(params_.sensor_alarms);
    live_zero_ = LiveZeroMonitor<T>(params_.live_zero);
    confirmation_ = FaultConfirmation<T>(params_.confirmation);
    u1_loop_ = StateFeedbackController<T>(params_.u1_control);
    u2_loop_ = StateFeedbackController<T>(params_.u2_control);
    u1_loop_.Reset(u1_pct, h_cm);
    u1_cmd_ = u1_loop_.last_command();
    u2_cmd_ = u2_pct;

    T sample[kNumObserverSignals];
    MakeSample(h_cm, u1_pct, u2_pct, sample);
    for (std::size_t s = 0; s < kNumObserverSlots; ++s) {
      observers_[s].Push(sample, h_cm[ObserverSlotState(s)]);
    }
    for (int i = 0; i < 3; ++i) twins_[i] = observers_[params_.mmo_observer[i]];
    StoreRing(sample, h_cm[2]);  // no set point yet: h3 at its steady state
    initialised_ = true;
    return FdiInitStatus::kOk;
  }

  bool initialised() const { return initialised_; }
  const FdiParameters<T>& params() const { return params_; }

  // One sample (see the top of the file). Before a successful Init() it returns all zeros and
  // commands 0 %.
  FdiOutput<T> Step(const FdiInput<T>& in) {
    FdiOutput<T> out{};
    out.failed_sensor = -1;
    if (!initialised_) return out;
    if (samples_ < kSampleCountLimit) ++samples_;

    // Complete sample k-1 with the inputs the valves actually received, then add sample k.
    const T u1_seen = IsFinite(in.u1_seen_pct) ? in.u1_seen_pct : u1_cmd_;
    const T u2_seen = IsFinite(in.u2_seen_pct) ? in.u2_seen_pct : u2_cmd_;
    for (auto& o : observers_) PatchInputs(&o, u1_seen, u2_seen);
    if (mmo_active_) {
      for (int i = 0; i < 3; ++i) {
        for (int m = 0; m < kMmoNumModels; ++m) {
          PatchInputs(&mmo_[i][m], MmoInput(i, m, u1_seen), u2_seen);
        }
      }
    }
    PatchRing(u1_seen, u2_seen);
    T sample[kNumObserverSignals];
    MakeSample(in.h_cm, u1_cmd_, u2_cmd_, sample);  // u slots provisional until the next sample
    StoreRing(sample, in.h3_ref_cm);
    AdvanceTwins();

    // Dedicated observers and the sensor decision functions, eqs. (17)-(18).
    for (std::size_t s = 0; s < kNumObserverSlots; ++s) {
      out.observer_status[s] = observers_[s].Step(sample, &out.x_hat[s]);
    }
    for (int i = 0; i < 3; ++i) {
      out.sensor[i] = ComputeSensorDecision(in.h_cm[i], out.x_hat[2 * i], out.x_hat[2 * i + 1]);
    }
    sensor_alarms_.ObserveReadings(in.h_cm);
    sensor_alarms_.Step(out.sensor);
    out.failed_sensor = sensor_alarms_.failed_sensor();
    if (params_.exclude_failed_sensor && out.failed_sensor >= 0 && excluded_sensor_ < 0) {
      ExcludeFailedSensor(out.failed_sensor, sensor_alarms_.frozen());
    }
    bool eq19 = false;
    T detection;
    // The one-step residual and its detector, when a one-step form uses them (0 otherwise).
    T z = T(0);
    if (params_.detection == DetectionFunction::kOneStep || params_.mmo_form == MmoForm::kOneStep) {
      out.one_step_residual_cm = OneStepResidual(in.h_cm[0]);
      // The noise estimate learns while no MMO runs (normal operation).
      z = one_step_.Step(out.one_step_residual_cm, !mmo_active_);
    }
    if (params_.detection != DetectionFunction::kPaper) {
      using fdi_internal::SaturatingProduct;
      out.eta_a = SaturatingProduct(SaturatingProduct(out.sensor[0].eta[1], out.sensor[1].eta[1]),
                                    out.sensor[2].eta[1]);  // eq. (19), reported
      detection = params_.detection == DetectionFunction::kOneStep ? z : out.sensor[0].eta[0];
      eq19 = actuator_.StepValue(detection);
    } else {
      eq19 = actuator_.Step(out.sensor, &out.eta_a);  // eq. (19)
      detection = out.eta_a;
    }
    out.detection = detection;
    out.loop_lost = params_.live_zero_enabled && live_zero_.Step(in.u1_loop_ma);
    // Samples since the detection function and the loop were last quiet: the fault's onset.
    const bool low = detection < params_.onset_fraction * params_.actuator.eta_a_threshold;
    since_low_ = low ? 0 : (since_low_ < kSampleCountLimit ? since_low_ + 1 : since_low_);
    const bool loop_ok =
        !(params_.live_zero_enabled && !(in.u1_loop_ma >= params_.live_zero.live_zero_ma));
    since_loop_ok_ =
        loop_ok ? 0 : (since_loop_ok_ < kSampleCountLimit ? since_loop_ok_ + 1 : since_loop_ok_);
    out.f_act = eq19 || out.loop_lost;
    if (out.f_act && confirmation_.alarm() == ActuatorFault::kNone && params_.rearm_samples > 0) {
      if (f_act_samples_ < kSampleCountLimit) ++f_act_samples_;
      const bool quiet = !(detection > params_.actuator.eta_a_threshold) && !out.loop_lost;
      if (f_act_samples_ > params_.rearm_samples && quiet) {
        Rearm();
        out.f_act = false;
      }
    }

    // Multiple-model observers, eqs. (20)-(22), from the first sample with F_ACT on.
    const bool one_step_mmo = params_.mmo_form == MmoForm::kOneStep;
    if (out.f_act && !mmo_active_) {
      if (one_step_mmo) {
        StartOneStepMmo(out.loop_lost);
      } else {
        StartMmo(sample, in.h_cm, out.loop_lost);
      }
    } else if (mmo_active_) {
      if (one_step_mmo) {
        // A new change while the paths run (the detector above its threshold after a quiet
        // spell of restart_quiet_samples, by default a whole window, or once the paths have
        // reached their horizon and see nothing new): the paths restart from it, so a fault that
        // follows a disturbance is tested from its own onset. The loss of the u1 loop restarts
        // them from that loss; while it lasts a rise restarts them only after a whole window.
        const bool above = z > params_.actuator.eta_a_threshold;
        const bool stale = os_since_ >= params_.one_step_mmo.horizon_samples;
        const std::uint32_t quiet_needed =
            params_.one_step_mmo.restart_quiet_samples > 0 && !os_loop_lost_
                ? params_.one_step_mmo.restart_quiet_samples
                : params_.one_step.window_samples;
        if (out.loop_lost && !os_loop_lost_) {
          StartOneStepMmo(true);
        } else if (above && (os_quiet_samples_ >= quiet_needed || stale) &&
                   params_.detection == DetectionFunction::kOneStep) {
          StartOneStepMmo(false);
        } else if (os_refine_left_ > 0) {
          // The change time as the detector now sees it (a few samples of the fault tell the
          // knee far better than the first one): the paths restart from it when it moved.
          --os_refine_left_;
          const std::uint32_t change = OneStepChange();
          if (change != os_since_ + 1 - os_slack_) {
            BeginOneStepPaths(change, params_.one_step_mmo.change_slack_samples);
          } else {
            StepOneStepMmo();
          }
        } else {
          // Every valve hypothesis is out along paths from an earlier change (a disturbance, a
          // set point step) while the detector sees a later one: a fault within that change
          // is tested from its own onset.
          const std::uint32_t knee = above && os_unexplained_ ? LaterKnee() : 0u;
          if (knee > 0) {
            StartOneStepMmo(false, knee);
          } else {
            StepOneStepMmo();
          }
        }
        os_quiet_samples_ =
            above ? 0u : os_quiet_samples_ + (os_quiet_samples_ < kSampleCountLimit ? 1u : 0u);
      } else {
        StepMmo(sample);
      }
    }
    out.mmo_active = mmo_active_;
    if (mmo_active_ && one_step_mmo) {
      for (int i = 0; i < 3; ++i) {
        for (int m = 0; m < kMmoNumModels; ++m) out.mmo_estimate[i][m] = os_prediction_[i][m];
        out.mmo[i] = os_mmo_[i].Decide(params_.mmo_thresholds[i], params_.one_step_mmo);
        ApplyDetectability(i, u1_seen, in.h_cm[2], &out.mmo[i]);
      }
      os_unexplained_ = params_.one_step_mmo.restart_later_knee_samples > 0 && Unexplained(out.mmo);
    } else if (mmo_active_) {
      for (int i = 0; i < 3; ++i) {
        for (int m = 0; m < kMmoNumModels; ++m) {
          out.mmo_estimate[i][m] = mmo_[i][m].estimate();
        }
        const T* e = out.mmo_estimate[i];
        const int state = ObserverSlotState(params_.mmo_observer[i]);
        // With offset correction x - x_X - offset is compared, i.e. x with x_X + offset.
        const T off = params_.mmo_offset_correction ? mmo_offset_[i] : T(0);
        out.mmo[i] = ComputeMmoDecision(
            in.h_cm[state], e[kMmoModelA] + off, e[kMmoModelB] + off, e[kMmoModelC] + off,
            e[kMmoModelU] + off, params_.mmo_thresholds[i], params_.fu_mode, params_.exclusive);
        if (params_.mmo_elimination) {
          for (int m = 0; m < kMmoNumModels; ++m) {
            if (out.mmo[i].b[m]) mmo_rejected_[i][m] = true;
            if (mmo_rejected_[i][m]) out.mmo[i].identified[m] = false;
          }
        }
        if (params_.mmo_separation_cm > T(0)) ApplySeparation(i, &out.mmo[i]);
        ApplyDetectability(i, u1_seen, in.h_cm[2], &out.mmo[i]);
      }
    }
    out.alarm = confirmation_.Step(out.mmo, mmo_active_ && out.f_act, out.loop_lost);  // eq. (23)
    out.candidate = confirmation_.candidate();

    // Control law: the measured levels, a failed sensor's state from its two estimates.
    for (int i = 0; i < 3; ++i) out.x_feedback_cm[i] = in.h_cm[i];
    if (params_.sensor_reconfiguration && out.failed_sensor >= 0) {
      const int f = out.failed_sensor;
      out.x_feedback_cm[f] = T(0.5) * (out.x_hat[2 * f] + out.x_hat[2 * f + 1]);
    }
    if (!reconfigured_ && params_.reconfigure_on_alarm && out.alarm != ActuatorFault::kNone) {
      reconfigured_ = true;  // eq. (24): bumpless hand-over to u2
      u2_loop_.Reset(u2_cmd_, out.x_feedback_cm);
    }
    if (reconfigured_) {
      u1_cmd_ = T(0);
      u2_cmd_ = u2_loop_.Step(out.x_feedback_cm, in.h3_ref_cm);
    } else {
      u1_cmd_ = u1_loop_.Step(out.x_feedback_cm, in.h3_ref_cm);
      u2_cmd_ = params_.u2_held_pct;
    }
    out.reconfigured = reconfigured_;
    out.isolate_cv1 = reconfigured_;
    out.u1_cmd_pct = u1_cmd_;
    out.u2_cmd_pct = u2_cmd_;
    return out;
  }

 private:
  static bool LevelsFinite(const T h[3]) {
    return IsFinite(h[0]) && IsFinite(h[1]) && IsFinite(h[2]);
  }

  static void MakeSample(const T h[3], T u1, T u2, T sample[kNumObserverSignals]) {
    sample[static_cast<std::size_t>(ObserverSignal::kH1)] = h[0];
    sample[static_cast<std::size_t>(ObserverSignal::kH2)] = h[1];
    sample[static_cast<std::size_t>(ObserverSignal::kH3)] = h[2];
    sample[static_cast<std::size_t>(ObserverSignal::kU1)] = u1;
    sample[static_cast<std::size_t>(ObserverSignal::kU2)] = u2;
  }

  // A table for slot `slot`: its inputs (ObserverFitsSlot), its x_ij and this build's capacity.
  static bool TableFitsSlot(const ObserverTable<T>* table, std::size_t slot) {
    return ObserverFitsSlot(table, slot) &&
           ObserverTableIsFor(*table, ObserverSlotState(slot) + 1, ObserverSlotSensor(slot) + 1) &&
           ObserverTableFits<T, Capacity>(*table);
  }
  // The observer in `slot` must estimate the slot's state from the slot's sensor only (plus u and
  // itself), and read u1/u2 with a lag of at least one sample.
  static bool ObserverFitsSlot(const ObserverTable<T>* table, std::size_t slot) {
    if (table == nullptr || table->regressors == nullptr) return false;
    const int sensor = ObserverSlotSensor(slot);
    for (std::size_t r = 0; r < table->model.num_inputs; ++r) {
      const ObserverRegressorRef& ref = table->regressors[r];
      const auto signal = static_cast<std::size_t>(ref.signal);
      if (ref.signal == ObserverSignal::kSelf) continue;
      if (ref.signal == ObserverSignal::kU1 || ref.signal == ObserverSignal::kU2) {
        if (ref.lag < 1) return false;
        continue;
      }
      if (static_cast<int>(signal) != sensor) return false;
    }
    return true;
  }

  // The one validation of the field list (CheckFdiParameters), with this object's MaxRewind.
  static bool ParametersValid(const FdiParameters<T>& p) {
    return CheckFdiParameters(p, MaxRewind).ok();
  }

  // Identifies model A or B of MMO i when it explains the measurement (f_X <= Gamma_X, not
  // eliminated) and every other model is out: above its threshold, eliminated, or worse than X by
  // at least the separation. Two models within the separation stay ambiguous. Not for C: a tank-1
  // drain opening while the loop moves u1 looks like a valve frozen at that moment for tens of
  // seconds (C explains it better than U), so C keeps the thresholds (docs/fdi.md).
  void ApplySeparation(int i, MmoDecision<T>* d) const {
    if (!d->valid) return;
    for (int x = kMmoModelA; x <= kMmoModelB; ++x) {
      if (d->identified[x] || d->b[x] || mmo_rejected_[i][x]) continue;
      bool others_out = true;
      for (int y = 0; y < kMmoNumModels; ++y) {
        if (y == x) continue;
        const bool out =
            d->b[y] || mmo_rejected_[i][y] || d->f[y] >= d->f[x] + params_.mmo_separation_cm;
        others_out = others_out && out;
      }
      d->identified[x] = others_out;
    }
  }

  // r = h1 - the mean of x12's and x13's one-step predictions of h1 (the two observers of tank 1's
  // level, or their predictors; free-run estimates are not used); 0 when a prediction fails.
  // After an excluded sensor alarm (ExcludeFailedSensor): the one of the two that does not read
  // the failed sensor; both read L1: both, as before the alarm, unless L1's reading is frozen
  // (then 0: nothing is tested).
  T OneStepResidual(T h1_cm) const {
    const T* h[kHistory];
    HistoryAt(0, h);
    std::size_t slots[2] = {kX12, kX13};
    std::size_t n = 0;
    for (const std::size_t s : {kX12, kX13}) {
      if (!SlotReads(s, excluded_sensor_)) slots[n++] = s;
    }
    if (n == 0) {
      if (excluded_frozen_) return T(0);
      n = 2;
      slots[1] = kX13;
    }
    T sum = T(0);
    for (std::size_t k = 0; k < n; ++k) {
      T p = T(0);
      const ObserverStatus st =
          ObserverPredict<T, Capacity>(*predictors_[slots[k]], h, ObserverSignal::kH1, T(0), 0,
                                       observers_[slots[k]].estimate(), &p);
      if (st != ObserverStatus::kOk && st != ObserverStatus::kSaturated) return T(0);
      sum += p;
    }
    const T r = IsFinite(h1_cm) ? h1_cm - sum / static_cast<T>(n) : T(0);
    return IsFinite(r) ? r : T(0);
  }

  // Observer slot x_ij reads sensor i (its state's measurement, in the one-step forms and the
  // error functions) and sensor j (its input); -1 reads nothing.
  static bool SlotReads(std::size_t slot, int sensor) {
    return sensor >= 0 && (ObserverSlotState(slot) == sensor || ObserverSlotSensor(slot) == sensor);
  }

  // The first sensor alarm with exclude_failed_sensor: the MMOs whose observer reads the sensor no
  // longer count in eq. (23), the one-step detector restarts on the residual without it
  // (OneStepResidual; its bias window refills first), and MMOs that run from before the alarm,
  // on the failed readings, stop (unless an actuator alarm is already confirmed). Only the
  // observers of tank 1's level see the valve within seconds; when every MMO on tank 1 reads the
  // sensor (L1: it measures that level), none is left out, and only the restarts remain, unless
  // the reading is frozen (it carries nothing): then none counts, and no valve fault is named
  // (the remaining observers do not see the valve soon or surely enough to name it alone).
  void ExcludeFailedSensor(int sensor, bool frozen) {
    excluded_sensor_ = sensor;
    excluded_frozen_ = frozen;
    bool usable[3];
    bool tank1_left = false;
    for (int i = 0; i < 3; ++i) {
      usable[i] = !SlotReads(params_.mmo_observer[i], sensor);
      tank1_left = tank1_left || (usable[i] && ObserverSlotState(params_.mmo_observer[i]) == 0);
    }
    for (int i = 0; i < 3 && !tank1_left; ++i) usable[i] = !frozen;
    confirmation_.SetUsable(usable);
    one_step_.Reset();
    if (confirmation_.alarm() == ActuatorFault::kNone) Rearm();
  }

  // A valve stuck where the loop holds it is indistinguishable from a disturbance the loop
  // compensates until the command has left the frozen value, and a valve stuck closed or open
  // from a healthy one at a command near that end (docs/fdi.md).
  void ApplyDetectability(int i, T u1_seen, T h3_cm, MmoDecision<T>* d) const {
    const T move = u1_seen - frozen_u1_[i];
    const T control_error = onset_ref_cm_ - h3_cm;
    if (!(move >= params_.c_min_move_pct || -move >= params_.c_min_move_pct) ||
        !(control_error >= params_.c_min_control_error_cm ||
          -control_error >= params_.c_min_control_error_cm)) {
      RuleOut(kMmoModelC, d);
    }
    const T ab = params_.ab_min_move_pct;
    if (ab > T(0)) {
      if (!(u1_seen >= ab)) RuleOut(kMmoModelA, d);
      if (!(T(100) - u1_seen >= ab)) RuleOut(kMmoModelB, d);
    }
  }
  static void RuleOut(int model, MmoDecision<T>* d) {
    d->identified[model] = false;
    d->eta[model] = false;
  }

  // Whether A, B and C are each out by eq. (22) in every MMO that counts (and one counts).
  bool Unexplained(const MmoDecision<T> (&mmo)[3]) const {
    int counting = 0;
    for (int i = 0; i < 3; ++i) {
      if (!confirmation_.usable(i)) continue;
      const bool* b = mmo[i].b;
      if (!mmo[i].valid || !(b[kMmoModelA] && b[kMmoModelB] && b[kMmoModelC])) return false;
      ++counting;
    }
    return counting > 0;
  }

  // restart_later_knee_samples K: the detector's knee (samples back) when it lies inside its
  // window and at least K samples after the running paths' start (their knee), the u1 loop
  // alive; 0 otherwise. Costs one change-time estimate (what a refined sample costs), only on
  // samples where every hypothesis is out; the restart from that knee costs a start.
  std::uint32_t LaterKnee() const {
    const std::uint32_t k = params_.one_step_mmo.restart_later_knee_samples;
    if (k == 0 || os_loop_lost_ || params_.detection != DetectionFunction::kOneStep) return 0;
    const std::uint32_t knee = OneStepChange();
    const bool later =
        knee < params_.one_step.window_samples && knee + k <= os_since_ + 1 - os_slack_;
    return later ? knee : 0u;
  }

  // The one-step detector's change time of the last sample, at least one sample back.
  std::uint32_t OneStepChange() const {
    const std::uint32_t n = one_step_.EstimateChangeSamples();
    return n > 0 ? n : 1u;
  }

  // ---- The one-step form of the MMOs (one_step_mmo.h).
  static constexpr std::size_t kHistory = Observer::kHistory;

  // How far back the one-step forms may read the ring: the samples stored, within the configured
  // rewind (not the ring's capacity, so that a build with a longer ring, the host's, reads what
  // the generated code reads and every build of a configuration decides alike).
  std::size_t RingReach() const {
    const std::size_t stored = ring_count_ > 0 ? ring_count_ - 1 : 0;
    return params_.mmo_rewind_samples < stored ? params_.mmo_rewind_samples : stored;
  }

  // Pointers to the signals of ring sample `back` and the kMaxLag samples before it (the oldest
  // one within RingReach() repeated where they reach further: the steady-state start).
  void HistoryAt(std::size_t back, const T* (&h)[kHistory]) const {
    const std::size_t oldest = RingReach();
    for (std::size_t lag = 0; lag < kHistory; ++lag) {
      std::size_t b = back + lag;
      if (b > oldest) b = oldest;
      h[lag] = RingAt(b);
    }
  }

  // MMO i's one-step prediction of ring sample `back` under model m, the change `since` samples
  // before it (0: no u1 regressor is replaced). A failed prediction gives the reading.
  T OneStepPrediction(int i, int m, std::size_t back, std::size_t since) const {
    const T* h[kHistory];
    HistoryAt(back, h);
    const std::uint8_t slot = params_.mmo_observer[i];
    const auto state = static_cast<ObserverSignal>(ObserverSlotState(slot));
    T y = T(0);
    ObserverPredict<T, Capacity>(*predictors_[slot], h, state, MmoInput(i, m, T(0)),
                                 m == kMmoModelU ? std::size_t{0} : since,
                                 observers_[slot].estimate(), &y);
    return y;
  }

  // At F_ACT: the change time (the one-step detector's knee, or where the loop was last alive),
  // then per MMO the bias and the anchor over the samples before it and the path since (at most
  // rewind + kMaxLag samples of the ring). Cost: at most MaxRewind + 4 x kOneStepMaxWindow
  // predictions per MMO.
  // `knee`: the change time already estimated on this sample (0: estimate it here).
  void StartOneStepMmo(bool loop_lost_at_start, std::uint32_t knee = 0) {
    mmo_active_ = true;
    f_act_samples_ = 0;
    os_quiet_samples_ = 0;
    // The loop was last alive `since_loop_ok_` samples back: the change is there (and known).
    os_loop_lost_ = loop_lost_at_start;
    os_refine_left_ = loop_lost_at_start || params_.detection != DetectionFunction::kOneStep
                          ? 0u
                          : params_.one_step_mmo.refine_samples;
    if (loop_lost_at_start) {
      BeginOneStepPaths(since_loop_ok_, 0);
    } else {
      BeginOneStepPaths(knee > 0 ? knee : OneStepChange(),
                        params_.one_step_mmo.change_slack_samples);
    }
  }

  // The paths from a change `change` samples back, known to +-slack samples: they start `slack`
  // samples before it (see StartOneStepMmo), within the ring's reach.
  void BeginOneStepPaths(std::uint32_t change, std::uint32_t slack) {
    const std::size_t reach = RingReach();
    if (change > reach) change = static_cast<std::uint32_t>(reach);
    const std::uint32_t start =
        change + slack <= reach ? change + slack : static_cast<std::uint32_t>(reach);
    os_slack_ = start - change;
    os_unexplained_ = false;
    os_since_ = start;
    onset_ref_cm_ = ring_ref_[(ring_head_ + kRing - change) % kRing];
    // A reading's variance: half the one-sample window's (the detector's running estimate).
    const T variance = T(0.5) * one_step_.variance();
    for (int i = 0; i < 3; ++i) {
      const int state = ObserverSlotState(params_.mmo_observer[i]);
      // The valve position at the change: the u1 of the interval before it.
      const std::size_t before = change + 1 <= reach ? change + 1 : change;
      frozen_u1_[i] = RingAt(before)[static_cast<std::size_t>(ObserverSignal::kU1)];
      // Bias and anchor in one pass over the residuals e_j of the actual-input prediction of
      // samples tau - j, j = 0 ... n - 1: b = S_n / n with S_j = sum_{l < j} e_l, and the path
      // before tau E(tau - j) = -(S_j - j b), whose mean is the anchor c (E(tau) = 0).
      T sum = T(0);
      T sum_of_partials = T(0);
      std::size_t n = 0;
      const std::size_t lag = ObserverMaxLag(*predictors_[params_.mmo_observer[i]]);
      for (std::size_t back = start; back + lag <= reach && n < params_.one_step.bias_samples;
           ++back, ++n) {
        sum_of_partials += sum;
        sum += RingAt(back)[state] - OneStepPrediction(i, kMmoModelU, back, 0);
      }
      const T count = static_cast<T>(n);
      const T bias = n > 0 ? sum / count : T(0);
      const T anchor =
          n > 0 ? -(sum_of_partials - bias * count * (count - T(1)) / T(2)) / count : T(0);
      os_mmo_[i].Start(anchor, bias, variance, os_slack_);
      for (std::size_t back = start; back-- > 0;) AddOneStepSample(i, back, start - back);
    }
  }

  void StepOneStepMmo() {
    if (os_since_ < kSampleCountLimit) ++os_since_;
    for (int i = 0; i < 3; ++i) AddOneStepSample(i, 0, os_since_);
  }

  // Ring sample `back`, `since` samples after the paths' start, into MMO i's paths (C's change
  // is at the knee, os_slack_ samples after the start).
  void AddOneStepSample(int i, std::size_t back, std::size_t since) {
    const int state = ObserverSlotState(params_.mmo_observer[i]);
    const T h = RingAt(back)[state];
    T residual[kMmoNumModels];
    for (int m = 0; m < kMmoNumModels; ++m) {
      const std::size_t since_m =
          m != kMmoModelC ? since : (since > os_slack_ ? since - os_slack_ : 0);
      os_prediction_[i][m] = OneStepPrediction(i, m, back, since_m);
      residual[m] = h - os_prediction_[i][m];
    }
    os_mmo_[i].Add(residual, params_.one_step_mmo.horizon_samples);
  }

  // u1 of MMO model m: A 0 %, B 100 %, C frozen, U the actual signal.
  T MmoInput(int i, int m, T u1_actual) const {
    switch (m) {
      case kMmoModelA:
        return T(0);
      case kMmoModelB:
        return T(100);
      case kMmoModelC:
        return frozen_u1_[i];
      default:
        return u1_actual;
    }
  }

  static void PatchInputs(Observer* o, T u1, T u2) {
    o->PatchLatest(ObserverSignal::kU1, u1);
    o->PatchLatest(ObserverSignal::kU2, u2);
  }

  // Ring of the last MaxRewind + 1 samples; ring_count_ saturates at MaxRewind + 1.
  static constexpr std::size_t kRing = MaxRewind + 1;
  void StoreRing(const T sample[kNumObserverSignals], T h3_ref_cm) {
    ring_head_ = (ring_head_ + 1) % kRing;
    for (std::size_t j = 0; j < kNumObserverSignals; ++j) ring_[ring_head_][j] = sample[j];
    ring_ref_[ring_head_] = h3_ref_cm;
    if (ring_count_ < kRing) ++ring_count_;
  }
  void PatchRing(T u1, T u2) {
    ring_[ring_head_][static_cast<std::size_t>(ObserverSignal::kU1)] = u1;
    ring_[ring_head_][static_cast<std::size_t>(ObserverSignal::kU2)] = u2;
  }
  // The sample `back` samples before the newest (0 = newest); requires back < ring_count_.
  const T* RingAt(std::size_t back) const { return ring_[(ring_head_ + kRing - back) % kRing]; }

  // Twins lag W samples behind: after sample k they have consumed sample k - W (when it exists).
  // Sample k - W is complete (its u slots patched) as soon as k - W < k, i.e. for W >= 1.
  void AdvanceTwins() {
    const std::size_t w = params_.mmo_rewind_samples;
    if (w == 0 || samples_ <= w) return;  // the twin stays at sample 0 while k - W <= 0
    T estimate;
    for (int i = 0; i < 3; ++i) twins_[i].Step(RingAt(w), &estimate);
  }

  // Stops the MMOs and re-arms the detection (no start-up hold-off this time).
  void Rearm() {
    ActuatorDetectorConfig<T> c = params_.actuator;
    c.hold_off = 0;
    actuator_ = ActuatorDetector<T>(c);
    confirmation_.Reset();  // keeps the MMOs that count (ExcludeFailedSensor)
    mmo_active_ = false;
    f_act_samples_ = 0;
  }

  void StartMmo(const T sample[kNumObserverSignals], const T h_cm[3], bool loop_lost_at_start) {
    mmo_active_ = true;
    for (auto& row : mmo_rejected_) {
      for (bool& r : row) r = false;
    }
    f_act_samples_ = 0;
    const std::size_t w = params_.mmo_rewind_samples;
    T estimate;
    // The one-step detector's change time, estimated once (O(W^2)) for the three MMOs.
    const std::uint32_t knee =
        params_.detection == DetectionFunction::kOneStep && !loop_lost_at_start ? OneStepChange()
                                                                                : 1u;
    for (int i = 0; i < 3; ++i) {
      if (w == 0) {
        // No rewind: the copies start from the dedicated observer at k.
        const Observer& o = observers_[params_.mmo_observer[i]];
        frozen_u1_[i] = sample[static_cast<std::size_t>(ObserverSignal::kU1)];
        onset_ref_cm_ = ring_ref_[ring_head_];
        mmo_offset_[i] = h_cm[ObserverSlotState(params_.mmo_observer[i])] - o.estimate();
        for (int m = 0; m < kMmoNumModels; ++m) mmo_[i][m] = o;
        continue;
      }
      // Replay from the estimated onset: back to the last quiet sample (of the loop current when
      // the loop is lost, of the detection function otherwise), at most W and at most k samples.
      // The one-step detector estimates the change time itself: its window starts after the
      // sample n* back, which is where the copies start.
      const std::uint32_t onset = loop_lost_at_start ? since_loop_ok_ + 1u
                                  : params_.detection == DetectionFunction::kOneStep
                                      ? knee
                                      : since_low_ + 1u;
      std::size_t back0 = samples_ <= w ? samples_ : w;
      if (onset < back0) back0 = onset;
      // Bring a copy of the twin (at k - W) forward with the actual inputs to k - back0.
      Observer start_state = twins_[i];
      for (std::size_t back = (samples_ <= w ? samples_ : w); back-- > back0;) {
        start_state.Step(RingAt(back), &estimate);
      }
      const T* start = RingAt(back0);
      frozen_u1_[i] = start[static_cast<std::size_t>(ObserverSignal::kU1)];
      onset_ref_cm_ = ring_ref_[(ring_head_ + kRing - back0) % kRing];
      mmo_offset_[i] = start[ObserverSlotState(params_.mmo_observer[i])] - start_state.estimate();
      for (int m = 0; m < kMmoNumModels; ++m) {
        mmo_[i][m] = start_state;
        PatchInputs(&mmo_[i][m], MmoInput(i, m, frozen_u1_[i]),
                    RingAt(back0)[static_cast<std::size_t>(ObserverSignal::kU2)]);
        for (std::size_t back = back0; back-- > 0;) {
          T s[kNumObserverSignals];
          const T* src = RingAt(back);
          for (std::size_t j = 0; j < kNumObserverSignals; ++j) s[j] = src[j];
          const std::size_t u1 = static_cast<std::size_t>(ObserverSignal::kU1);
          s[u1] = MmoInput(i, m, s[u1]);
          mmo_[i][m].Step(s, &estimate);
        }
      }
    }
  }

  void StepMmo(const T sample[kNumObserverSignals]) {
    T estimate;
    for (int i = 0; i < 3; ++i) {
      for (int m = 0; m < kMmoNumModels; ++m) {
        T s[kNumObserverSignals];
        for (std::size_t j = 0; j < kNumObserverSignals; ++j) s[j] = sample[j];
        const std::size_t u1 = static_cast<std::size_t>(ObserverSignal::kU1);
        s[u1] = MmoInput(i, m, s[u1]);
        mmo_[i][m].Step(s, &estimate);
      }
    }
  }

  FdiParameters<T> params_{};
  bool initialised_ = false;
  bool mmo_active_ = false;
  bool reconfigured_ = false;
  // Samples stepped since Init, saturating: only compared with W <= MaxRewind.
  static constexpr std::uint32_t kSampleCountLimit = 0xffffffffu;
  std::uint32_t samples_ = 0;
  Observer observers_[kNumObserverSlots];
  // Per slot the table of its one-step predictions: FdiTables::predictors or the observer's.
  const ObserverTable<T>* predictors_[kNumObserverSlots] = {};
  Observer twins_[3];
  Observer mmo_[3][kMmoNumModels];
  T frozen_u1_[3] = {T(0), T(0), T(0)};
  T mmo_offset_[3] = {T(0), T(0), T(0)};      // x - x_hat at the replay start, cm
  bool mmo_rejected_[3][kMmoNumModels] = {};  // the model's error exceeded its threshold
  OneStepMmo<T> os_mmo_[3];                   // the one-step form's paths
  T os_prediction_[3][kMmoNumModels] = {};    // their newest predictions, cm
  std::uint32_t os_since_ = 0;                // samples since the paths' start (one-step form)
  std::uint32_t os_slack_ = 0;                // samples from the paths' start to the knee
  bool os_unexplained_ = false;               // the last sample's: A, B, C out in every MMO
  std::uint32_t os_quiet_samples_ = 0;        // samples the detector has been below threshold
  std::uint32_t os_refine_left_ = 0;          // samples left to re-estimate the change time
  bool os_loop_lost_ = false;                 // the paths started at the loss of the u1 loop
  std::uint32_t f_act_samples_ = 0;           // samples with F_ACT on and no alarm, saturating
  std::uint32_t since_low_ = 0;               // samples since the detection function was quiet
  std::uint32_t since_loop_ok_ = 0;           // samples since the u1 loop current was alive
  T ring_[kRing][kNumObserverSignals] = {};
  T ring_ref_[kRing] = {};        // h3 set point of each ring sample, cm
  T onset_ref_cm_ = T(0);         // h3 set point at the replay start, cm
  int excluded_sensor_ = -1;      // the failed sensor the valve FDI leaves out
  bool excluded_frozen_ = false;  // ... found frozen (SensorAlarms::frozen)
  std::size_t ring_head_ = 0;
  std::size_t ring_count_ = 0;
  ActuatorDetector<T> actuator_{};
  OneStepDetector<T> one_step_{};
  SensorAlarms<T> sensor_alarms_{};
  LiveZeroMonitor<T> live_zero_{};
  FaultConfirmation<T> confirmation_{};
  StateFeedbackController<T> u1_loop_;
  StateFeedbackController<T> u2_loop_;
  T u1_cmd_ = T(0);
  T u2_cmd_ = T(0);
};

}  // namespace anfis::runtime
