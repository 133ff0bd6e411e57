// The one list of the FDI's parameters (runtime::FdiParameters, models/fdi.json) and of its outputs
// (runtime::FdiOutput), from which everything that names them is derived: the loader and the
// writer of models/fdi.json (core/fdi/fdi_config), the emitted MakeFdiParameters()
// (codegen/emitter), the C interface's output struct and copy (codegen/c_interface), the
// closed-loop trace columns (validation/fdi_loop), ConvertFdiOutput and the validation that
// FdiSystem::Init and the component configs of fdi_confirmation.h apply (fdi_system.h:
// CheckFdiParameters).
//
// Parameters, ANFIS_FDI_PARAMETER_FIELDS(X), in the order of the file: one X(...) per member of
// FdiParameters (an array member is one entry with its dimensions):
//   id       FdiParam enumerator, the field's index in kFdiParamFields
//   path     JSON pointer in models/fdi.json, one '#' per index (i, then j)
//   member   the member of FdiParameters, indexed by i and j (the emitter prints it)
//   d0, d1   dimensions (1 for a scalar)
//   kind     real (T), count (std::uint32_t, samples), flag (bool), choice (an enum), slot
//            (an observer slot)
//   lo, hi   the valid range (inclusive unless kFdiLoOpen)
//   flags    kFdiOptional (the key may be missing: `def`), kFdiDerived (not a key of its own: read
//            from `path`, written once there by the host), kFdiLoOpen (> lo)
//   def      default of an optional field (a choice: the index into its names)
//   above    a field of the same object this one must exceed, or kNone
//   comment  emitter section comment before this field, or nullptr
// Counts are refused, not clamped: persistence >= 1, and a hold-off at most 2^32 - 2 samples, so
// that a saturated 32-bit counter still passes it (fdi_confirmation.h).
//
// Outputs, ANFIS_FDI_OUTPUT_FIELDS(X), in the order of FdiOutput (and of the C struct):
//   id, member, d0, d1 as above; kind: real (T), flag (bool), code (an enum, uint8 in C), index
//   (int, int32 in C); c_name: the C field (nullptr: not in C); c_comment ('~' = the C macro
//   prefix); trace: the column name pattern of the field in validation/src/fdi_loop.cc's trace
//   (nullptr: not traced; '@' the observer slot name of i, '#' i + 1, '$' j + 1, '%' the MMO model
//   letter of j).
//
// Descriptors are constexpr data (string literals and numbers); no heap, no exceptions, no I/O.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>

#include "anfis/runtime/one_step_detector.h"
#include "anfis/runtime/one_step_mmo.h"
#include "anfis/runtime/scalar_math.h"

namespace anfis::runtime {

enum class FdiFieldKind : std::uint8_t { kReal, kCount, kFlag, kChoice, kSlot };
enum class FdiOutKind : std::uint8_t { kReal, kFlag, kCode, kIndex };

constexpr std::uint8_t kFdiOptional = 1;
constexpr std::uint8_t kFdiDerived = 2;
constexpr std::uint8_t kFdiLoOpen = 4;

// Largest MMO rewind window a configuration may ask for (samples).
constexpr std::uint32_t kFdiMaxRewindSamples = 600;
// Counters are 32-bit and saturate: a hold-off must stay below the largest count.
constexpr double kFdiMaxCount = 4294967295.0;
constexpr double kFdiMaxHoldOff = 4294967294.0;
constexpr double kFdiInf = std::numeric_limits<double>::infinity();

// Observer slot names in slot order (fdi_system.h: ObserverSlot) and the MMO model letters.
constexpr const char* kFdiObserverSlotNames[6] = {"x12", "x13", "x21", "x23", "x31", "x32"};
constexpr const char* kFdiMmoModelLetters[4] = {"A", "B", "C", "U"};

// The names of an enum parameter in the file and in C++ (index = the enumerator's value).
constexpr std::size_t kFdiMaxChoices = 3;
struct FdiChoices {
  const char* type;                         // "::anfis::runtime::DetectionFunction"
  std::size_t count;                        // names in use, 2 ... kFdiMaxChoices
  const char* names[kFdiMaxChoices];        // in models/fdi.json
  const char* enumerators[kFdiMaxChoices];  // in C++
};
constexpr FdiChoices kFdiDetectionChoices = {"::anfis::runtime::DetectionFunction",
                                             3,
                                             {"paper", "tank1_residual", "one_step"},
                                             {"kPaper", "kTank1Residual", "kOneStep"}};
constexpr FdiChoices kFdiMmoFormChoices = {"::anfis::runtime::MmoForm",
                                           2,
                                           {"free_run", "one_step", nullptr},
                                           {"kFreeRun", "kOneStep", nullptr}};
constexpr FdiChoices kFdiFuModeChoices = {"::anfis::runtime::FuMode",
                                          2,
                                          {"paper", "residual", nullptr},
                                          {"kPaper", "kResidual", nullptr}};

// clang-format off
#define ANFIS_FDI_PARAMETER_FIELDS(X) \
  X(kSensorThreshold, "/sensor_alarms/thresholds/#/#", sensor_alarms.threshold[i][j], 3, 3, kReal, 0, kFdiInf, kFdiLoOpen, 0, kNone, "Sensor decision functions, eqs. (17)-(18).") \
  X(kSensorPersistence, "/sensor_alarms/persistence_samples", sensor_alarms.persistence, 1, 1, kCount, 1, kFdiMaxCount, 0, 0, kNone, nullptr) \
  X(kSensorHoldOff, "/sensor_alarms/hold_off_samples", sensor_alarms.hold_off, 1, 1, kCount, 0, kFdiMaxHoldOff, 0, 0, kNone, nullptr) \
  X(kSensorFrozen, "/sensor_alarms/frozen_samples", sensor_alarms.frozen_samples, 1, 1, kCount, 0, kFdiMaxCount, kFdiOptional, 0, kNone, nullptr) \
  X(kSensorFrozenTolerance, "/sensor_alarms/frozen_tolerance_cm", sensor_alarms.frozen_tolerance_cm, 1, 1, kReal, 0, kFdiInf, kFdiOptional, 0, kNone, nullptr) \
  X(kDetection, "/actuator_detection/function", detection, 1, 1, kChoice, 0, 2, kFdiOptional, 0, kNone, "Actuator fault detection, eq. (19).") \
  X(kEtaAThreshold, "/actuator_detection/eta_a_threshold", actuator.eta_a_threshold, 1, 1, kReal, 0, kFdiInf, kFdiLoOpen, 0, kNone, nullptr) \
  X(kActuatorPersistence, "/actuator_detection/persistence_samples", actuator.persistence, 1, 1, kCount, 1, kFdiMaxCount, 0, 0, kNone, nullptr) \
  X(kActuatorHoldOff, "/actuator_detection/hold_off_samples", actuator.hold_off, 1, 1, kCount, 0, kFdiMaxHoldOff, 0, 0, kNone, nullptr) \
  X(kRearm, "/actuator_detection/rearm_samples", rearm_samples, 1, 1, kCount, 0, kFdiMaxCount, kFdiOptional, 0, kNone, nullptr) \
  X(kOnsetFraction, "/actuator_detection/onset_fraction", onset_fraction, 1, 1, kReal, 0, 1, kFdiOptional, 0.1, kNone, nullptr) \
  X(kOneStepWindow, "/actuator_detection/one_step/window_samples", one_step.window_samples, 1, 1, kCount, 1, kOneStepMaxWindow, kFdiOptional, 20, kNone, nullptr) \
  X(kOneStepBias, "/actuator_detection/one_step/bias_samples", one_step.bias_samples, 1, 1, kCount, 1, kOneStepMaxBias, kFdiOptional, 60, kNone, nullptr) \
  X(kOneStepNoise, "/actuator_detection/one_step/noise_cm", one_step.noise_cm, 1, 1, kReal, 0, kFdiInf, kFdiLoOpen | kFdiOptional, 0.07, kNone, nullptr) \
  X(kOneStepDrift, "/actuator_detection/one_step/drift_cm", one_step.drift_cm, 1, 1, kReal, 0, kFdiInf, kFdiOptional, 0, kNone, nullptr) \
  X(kOneStepNoiseWindow, "/actuator_detection/one_step/noise_window_samples", one_step.noise_window_samples, 1, 1, kCount, 0, kOneStepMaxNoiseWindow, kFdiOptional, 600, kNone, nullptr) \
  X(kMmoObserver, "/mmo/observers/#", mmo_observer[i], 3, 1, kSlot, 0, 5, 0, 0, kNone, "Multiple-model observers, eqs. (20)-(22).") \
  X(kMmoForm, "/mmo/form", mmo_form, 1, 1, kChoice, 0, 1, kFdiOptional, 0, kNone, nullptr) \
  X(kMmoSeparationLlr, "/mmo/one_step/separation_llr", one_step_mmo.separation_llr, 1, 1, kReal, 0, kFdiInf, kFdiOptional, 16.1, kNone, nullptr) \
  X(kMmoDisturbanceLlr, "/mmo/one_step/disturbance_llr", one_step_mmo.disturbance_llr, 1, 1, kReal, 0, kFdiInf, kFdiOptional, 0, kNone, nullptr) \
  X(kMmoDisturbanceMax, "/mmo/one_step/disturbance_max_cm", one_step_mmo.disturbance_max_cm, 1, 1, kReal, 0, kFdiInf, kFdiOptional, 0, kNone, nullptr) \
  X(kMmoHorizon, "/mmo/one_step/horizon_samples", one_step_mmo.horizon_samples, 1, 1, kCount, 1, kOneStepMmoMaxHorizon, kFdiOptional, 120, kNone, nullptr) \
  X(kMmoU1MoveTolerance, "/mmo/one_step/u1_move_tolerance", one_step_mmo.u1_move_tolerance, 1, 1, kReal, 0, 1, kFdiOptional, 0, kNone, nullptr) \
  X(kMmoRefine, "/mmo/one_step/refine_samples", one_step_mmo.refine_samples, 1, 1, kCount, 0, kOneStepMmoMaxRefine, kFdiOptional, 0, kNone, nullptr) \
  X(kMmoRestartQuiet, "/mmo/one_step/restart_quiet_samples", one_step_mmo.restart_quiet_samples, 1, 1, kCount, 0, kOneStepMmoMaxHorizon, kFdiOptional, 0, kNone, nullptr) \
  X(kMmoRestartLaterKnee, "/mmo/one_step/restart_later_knee_samples", one_step_mmo.restart_later_knee_samples, 1, 1, kCount, 0, kOneStepMmoMaxHorizon, kFdiOptional, 0, kNone, nullptr) \
  X(kMmoChangeSlack, "/mmo/one_step/change_slack_samples", one_step_mmo.change_slack_samples, 1, 1, kCount, 0, kOneStepMmoMaxSlack, kFdiOptional, 0, kNone, nullptr) \
  X(kGammaA, "/mmo/thresholds_cm/#/a", mmo_thresholds[i].gamma_a, 3, 1, kReal, 0, kFdiInf, kFdiLoOpen, 0, kNone, nullptr) \
  X(kGammaB, "/mmo/thresholds_cm/#/b", mmo_thresholds[i].gamma_b, 3, 1, kReal, 0, kFdiInf, kFdiLoOpen, 0, kNone, nullptr) \
  X(kGammaC, "/mmo/thresholds_cm/#/c", mmo_thresholds[i].gamma_c, 3, 1, kReal, 0, kFdiInf, kFdiLoOpen, 0, kNone, nullptr) \
  X(kGammaU, "/mmo/thresholds_cm/#/u", mmo_thresholds[i].gamma_u, 3, 1, kReal, 0, kFdiInf, kFdiLoOpen, 0, kNone, nullptr) \
  X(kFuMode, "/mmo/f_u", fu_mode, 1, 1, kChoice, 0, 1, kFdiOptional, 1, kNone, nullptr) \
  X(kExclusive, "/mmo/exclusive", exclusive, 1, 1, kFlag, 0, 1, kFdiOptional, 1, kNone, nullptr) \
  X(kOffsetCorrection, "/mmo/offset_correction", mmo_offset_correction, 1, 1, kFlag, 0, 1, kFdiOptional, 1, kNone, nullptr) \
  X(kElimination, "/mmo/elimination", mmo_elimination, 1, 1, kFlag, 0, 1, kFdiOptional, 1, kNone, nullptr) \
  X(kCMinMove, "/mmo/c_min_move_pct", c_min_move_pct, 1, 1, kReal, 0, 100, kFdiOptional, 0, kNone, nullptr) \
  X(kCMinControlError, "/mmo/c_min_control_error_cm", c_min_control_error_cm, 1, 1, kReal, 0, kFdiInf, kFdiOptional, 0, kNone, nullptr) \
  X(kAbMinMove, "/mmo/ab_min_move_pct", ab_min_move_pct, 1, 1, kReal, 0, 100, kFdiOptional, 0, kNone, nullptr) \
  X(kSeparation, "/mmo/separation_cm", mmo_separation_cm, 1, 1, kReal, 0, kFdiInf, kFdiOptional, 0, kNone, nullptr) \
  X(kRewind, "/mmo/rewind_samples", mmo_rewind_samples, 1, 1, kCount, 0, kFdiMaxRewindSamples, 0, 0, kNone, nullptr) \
  X(kLiveZeroEnabled, "/live_zero/enabled", live_zero_enabled, 1, 1, kFlag, 0, 1, 0, 0, kNone, nullptr) \
  X(kLiveZeroThreshold, "/live_zero/threshold_ma", live_zero.live_zero_ma, 1, 1, kReal, 0, 4, 0, 0, kNone, nullptr) \
  X(kLiveZeroPersistence, "/live_zero/persistence_samples", live_zero.persistence, 1, 1, kCount, 1, kFdiMaxCount, 0, 0, kNone, nullptr) \
  X(kConfirmationPersistence, "/confirmation/persistence_samples", confirmation.persistence, 1, 1, kCount, 1, kFdiMaxCount, 0, 0, kNone, "Confirmation, eq. (23).") \
  X(kConfirmationHoldOff, "/confirmation/hold_off_samples", confirmation.hold_off, 1, 1, kCount, 0, kFdiMaxHoldOff, 0, 0, kNone, nullptr) \
  X(kRequiredMmos, "/confirmation/required_mmos", confirmation.required_mmos, 1, 1, kCount, 1, 3, kFdiOptional, 3, kNone, nullptr) \
  X(kU1Gains, "/control/u1/k/#", u1_control.gains.k[i], 3, 1, kReal, -kFdiInf, kFdiInf, 0, 0, kNone, "Control (Fig. 3) and reconfiguration, eq. (24).") \
  X(kU1IntegralGain, "/control/u1/k_i", u1_control.gains.k_i, 1, 1, kReal, -kFdiInf, kFdiInf, 0, 0, kNone, nullptr) \
  X(kU1SampleTime, "/sample_time_s", u1_control.sample_time_s, 1, 1, kReal, 0, kFdiInf, kFdiLoOpen | kFdiDerived, 0, kNone, nullptr) \
  X(kU1Min, "/control/u1/u_min_pct", u1_control.u_min_pct, 1, 1, kReal, 0, 100, kFdiOptional, 0, kNone, nullptr) \
  X(kU1Max, "/control/u1/u_max_pct", u1_control.u_max_pct, 1, 1, kReal, 0, 100, kFdiOptional, 100, kU1Min, nullptr) \
  X(kU1TrackingTime, "/control/u1/tracking_time_s", u1_control.tracking_time_s, 1, 1, kReal, 0, kFdiInf, kFdiOptional, 0, kNone, nullptr) \
  X(kU2Gains, "/control/u2/k/#", u2_control.gains.k[i], 3, 1, kReal, -kFdiInf, kFdiInf, 0, 0, kNone, nullptr) \
  X(kU2IntegralGain, "/control/u2/k_i", u2_control.gains.k_i, 1, 1, kReal, -kFdiInf, kFdiInf, 0, 0, kNone, nullptr) \
  X(kU2SampleTime, "/sample_time_s", u2_control.sample_time_s, 1, 1, kReal, 0, kFdiInf, kFdiLoOpen | kFdiDerived, 0, kNone, nullptr) \
  X(kU2Min, "/control/u2/u_min_pct", u2_control.u_min_pct, 1, 1, kReal, 0, 100, kFdiOptional, 0, kNone, nullptr) \
  X(kU2Max, "/control/u2/u_max_pct", u2_control.u_max_pct, 1, 1, kReal, 0, 100, kFdiOptional, 100, kU2Min, nullptr) \
  X(kU2TrackingTime, "/control/u2/tracking_time_s", u2_control.tracking_time_s, 1, 1, kReal, 0, kFdiInf, kFdiOptional, 0, kNone, nullptr) \
  X(kU2Held, "/control/u2_held_pct", u2_held_pct, 1, 1, kReal, 0, 100, 0, 0, kNone, nullptr) \
  X(kReconfigureOnAlarm, "/reconfiguration/on_actuator_alarm", reconfigure_on_alarm, 1, 1, kFlag, 0, 1, 0, 0, kNone, nullptr) \
  X(kSensorReconfiguration, "/reconfiguration/on_sensor_alarm", sensor_reconfiguration, 1, 1, kFlag, 0, 1, 0, 0, kNone, nullptr) \
  X(kExcludeFailedSensor, "/reconfiguration/exclude_failed_sensor", exclude_failed_sensor, 1, 1, kFlag, 0, 1, kFdiOptional, 0, kNone, nullptr)

#define ANFIS_FDI_OUTPUT_FIELDS(X) \
  X(kXHat, x_hat[i], 6, 1, kReal, "x_hat_cm", "x12, x13, x21, x23, x31, x32: state i from sensor j", "@_cm") \
  X(kObserverStatus, observer_status[i], 6, 1, kCode, "observer_status", "~OBSERVER_*", nullptr) \
  X(kSensorF, sensor[i].f[j], 3, 3, kReal, "sensor_f_cm", "[state][m]: error functions f_mi, eqs. (17)-(18)", nullptr) \
  X(kSensorEta, sensor[i].eta[j], 3, 3, kReal, "sensor_eta", "[state][m]: decision functions eta_mi, cm^2", "eta_$#") \
  X(kFailedSensor, failed_sensor, 1, 1, kIndex, "failed_sensor", "confirmed sensor alarm: sensor 0..2, or -1", "failed_sensor") \
  X(kEtaA, eta_a, 1, 1, kReal, "eta_a", "eq. (19), cm^6", "eta_a") \
  X(kDetectionValue, detection, 1, 1, kReal, "detection", "what F_ACT compares with its threshold", "detection") \
  X(kOneStepResidual, one_step_residual_cm, 1, 1, kReal, "one_step_residual_cm", "h1 - its one-step prediction by x12 and x13, cm", "one_step_residual_cm") \
  X(kFAct, f_act, 1, 1, kFlag, "f_act", "actuator fault detected (F_ACT)", "f_act") \
  X(kMmoActive, mmo_active, 1, 1, kFlag, "mmo_active", "the multiple-model observers run", nullptr) \
  X(kMmoEstimate, mmo_estimate[i][j], 3, 4, kReal, "mmo_estimate_cm", "[MMO][A, B, C, U], eq. (20)", "mmo#_x_%") \
  X(kMmoF, mmo[i].f[j], 3, 4, kReal, "mmo_f_cm", "error functions f_A ... f_U, eq. (20)", "mmo#_f_%") \
  X(kMmoB, mmo[i].b[j], 3, 4, kFlag, nullptr, nullptr, nullptr) \
  X(kMmoEta, mmo[i].eta[j], 3, 4, kFlag, nullptr, nullptr, nullptr) \
  X(kMmoIdentified, mmo[i].identified[j], 3, 4, kFlag, "mmo_identified", "model explains the measurement, eqs. (21)-(22)", nullptr) \
  X(kMmoValid, mmo[i].valid, 3, 1, kFlag, nullptr, nullptr, nullptr) \
  X(kLoopLost, loop_lost, 1, 1, kFlag, "loop_lost", "u1 loop current below its live zero", "loop_lost") \
  X(kCandidate, candidate, 1, 1, kCode, "candidate", "this sample's agreed fault, ~ALARM_*", "candidate") \
  X(kAlarm, alarm, 1, 1, kCode, "alarm", "confirmed (latched) alarm, ~ALARM_*", "alarm") \
  X(kReconfigured, reconfigured, 1, 1, kFlag, "reconfigured", "h3 is controlled by u2, eq. (24)", "reconfigured") \
  X(kIsolateCv1, isolate_cv1, 1, 1, kFlag, "isolate_cv1", "interlock request: close CV1, pump P1 off", nullptr) \
  X(kXFeedback, x_feedback_cm[i], 3, 1, kReal, "x_feedback_cm", "levels the control law used, cm", nullptr) \
  X(kU1Cmd, u1_cmd_pct, 1, 1, kReal, "u1_cmd_pct", "CV1 command until the next sample, %", "u1_cmd_pct") \
  X(kU2Cmd, u2_cmd_pct, 1, 1, kReal, "u2_cmd_pct", "CV2 command until the next sample, %", nullptr)
// clang-format on

// ---- Parameters.

enum class FdiParam : std::uint8_t {
#define ANFIS_FDI_X(id, ...) id,
  ANFIS_FDI_PARAMETER_FIELDS(ANFIS_FDI_X)
#undef ANFIS_FDI_X
      kNone
};
constexpr std::size_t kNumFdiParams = static_cast<std::size_t>(FdiParam::kNone);

struct FdiParamField {
  FdiParam id;
  const char* path;    // JSON pointer, '#' per index
  const char* member;  // member of FdiParameters with indices i, j
  std::uint8_t dims[2];
  FdiFieldKind kind;
  double lo, hi;  // valid range (inclusive unless kFdiLoOpen)
  std::uint8_t flags;
  double default_value;  // optional fields; a choice: the index of its name
  FdiParam above;        // must exceed this field, or kNone
  const char* comment;   // emitter section comment before it, or nullptr

  constexpr bool optional() const { return (flags & kFdiOptional) != 0; }
  constexpr bool derived() const { return (flags & kFdiDerived) != 0; }
  constexpr bool lo_open() const { return (flags & kFdiLoOpen) != 0; }
  constexpr std::size_t size() const { return std::size_t{dims[0]} * dims[1]; }
};

constexpr FdiParamField kFdiParamFields[kNumFdiParams] = {
#define ANFIS_FDI_X(id, path, member, d0, d1, kind, lo, hi, flags, def, above, comment)       \
  {FdiParam::id, path, #member,         {d0, d1}, FdiFieldKind::kind, double(lo), double(hi), \
   flags,        def,  FdiParam::above, comment},
    ANFIS_FDI_PARAMETER_FIELDS(ANFIS_FDI_X)
#undef ANFIS_FDI_X
};

constexpr const FdiParamField& FdiParamFieldOf(FdiParam id) {
  return kFdiParamFields[static_cast<std::size_t>(id)];
}

// The choices of an enum parameter (kind kChoice), or nullptr.
constexpr const FdiChoices* FdiParamChoices(FdiParam id) {
  return id == FdiParam::kDetection ? &kFdiDetectionChoices
         : id == FdiParam::kMmoForm ? &kFdiMmoFormChoices
         : id == FdiParam::kFuMode  ? &kFdiFuModeChoices
                                    : nullptr;
}

// Why a parameter is refused.
enum class FdiParamProblem : std::uint8_t {
  kOk = 0,
  kNotFinite,  // NaN or infinite
  kBelowMin,   // < lo, or <= lo when the lower bound is open
  kAboveMax,   // > hi (for the rewind: also above the FdiSystem's MaxRewind)
  kRepeated,   // an observer slot already used by MMO `other`
  kNotAbove,   // not above the field `above` (u_max_pct <= u_min_pct)
};

// The first refused element of the parameters: the field, its indices, why (and for kRepeated the
// index of the MMO that has the slot already).
struct FdiParamCheck {
  FdiParam field = FdiParam::kNone;
  std::uint8_t i = 0, j = 0;
  FdiParamProblem problem = FdiParamProblem::kOk;
  std::uint8_t other = 0;
  constexpr bool ok() const { return problem == FdiParamProblem::kOk; }
};

namespace fdi_internal {

// The range rule of a field on one value; the value as double (counts and slots convert exactly,
// float widens exactly). Finiteness is checked by the caller for reals.
constexpr FdiParamProblem RangeProblem(const FdiParamField& f, double v) {
  if (f.lo_open() ? !(v > f.lo) : !(v >= f.lo)) return FdiParamProblem::kBelowMin;
  if (!(v <= f.hi)) return FdiParamProblem::kAboveMax;
  return FdiParamProblem::kOk;
}

}  // namespace fdi_internal

// One value of a real field (for fdi_confirmation.h's configs, which hold copies of the fields).
template <typename T>
bool FdiRealValid(FdiParam id, T v) {
  return IsFinite(v) && fdi_internal::RangeProblem(FdiParamFieldOf(id), static_cast<double>(v)) ==
                            FdiParamProblem::kOk;
}
inline constexpr bool FdiCountValid(FdiParam id, std::uint32_t v) {
  return fdi_internal::RangeProblem(FdiParamFieldOf(id), static_cast<double>(v)) ==
         FdiParamProblem::kOk;
}

// ---- Outputs.

enum class FdiOut : std::uint8_t {
#define ANFIS_FDI_X(id, ...) id,
  ANFIS_FDI_OUTPUT_FIELDS(ANFIS_FDI_X)
#undef ANFIS_FDI_X
      kNone
};
constexpr std::size_t kNumFdiOuts = static_cast<std::size_t>(FdiOut::kNone);

struct FdiOutField {
  FdiOut id;
  const char* member;  // member of FdiOutput with indices i, j
  std::uint8_t dims[2];
  FdiOutKind kind;
  const char* c_name;     // field of the C output struct, or nullptr
  const char* c_comment;  // '~' = the C macro prefix
  const char* trace;      // trace column pattern, or nullptr
  constexpr std::size_t size() const { return std::size_t{dims[0]} * dims[1]; }
};

constexpr FdiOutField kFdiOutFields[kNumFdiOuts] = {
#define ANFIS_FDI_X(id, member, d0, d1, kind, c_name, c_comment, trace) \
  {FdiOut::id, #member, {d0, d1}, FdiOutKind::kind, c_name, c_comment, trace},
    ANFIS_FDI_OUTPUT_FIELDS(ANFIS_FDI_X)
#undef ANFIS_FDI_X
};

constexpr const FdiOutField& FdiOutFieldOf(FdiOut id) {
  return kFdiOutFields[static_cast<std::size_t>(id)];
}

}  // namespace anfis::runtime
