// The stateful half of the paper's FDI, stepped once per sample (1 s): it turns the decision
// functions of fdi_decision.h into latched alarms.
//
//   ActuatorDetector   Eq. (19): eta_A = eta_21 eta_22 eta_23 (cm^6) > threshold (the paper's rig:
//                      6000) sets F_ACT.
//   SensorAlarms       sensor s failed when, in all three states, the decision function pointing at
//                      s exceeds its threshold (the paper's rig: 40, 35, 25 cm^2).
//   LiveZeroMonitor    the 4-20 mA loop of u1 is lost below live zero (NAMUR NE 43: 3.6 mA) or when
//                      not finite; the check that makes F_U decidable.
//   FaultConfirmation  Eq. (23): the three MMOs must agree; F_U comes from the loop check, because
//                      with u1 read as 0 the models A, C and U coincide and Eq. (21) cannot give
//                      it.
//
// Every alarm needs its condition on `persistence` consecutive samples after a `hold_off` (samples
// for the observers or models to settle), and latches until Reset(); the loop state is not an
// alarm and is debounced both ways instead. A non-finite decision function counts as "not above
// threshold" and an invalid MMO decision as "no candidate": a NaN restarts a run, never confirms
// a fault and never clears a latched one.
//
// Counters are of the unsigned type Counter (default std::uint32_t: 136 years at 1 Hz) and
// saturate instead of wrapping. The configs' IsValid() apply the rules of the field list
// (fdi_fields.h, the same ones as the loader and FdiSystem::Init): persistence >= 1, hold_off <=
// 2^32 - 2, required_mmos 1 ... 3; a configuration outside them is refused there, not clamped. A
// block constructed from an unchecked config, or with a Counter narrower than 32 bits, still
// limits persistence to [1, max] and hold_off to max - 1 of Counter, so that a saturated counter
// satisfies them. Objects own only their few scalars;
// no heap, no exceptions. Instantiated for float and double.
#pragma once

#include <cstdint>
#include <limits>
#include <type_traits>

#include "anfis/runtime/fdi_decision.h"
#include "anfis/runtime/fdi_fields.h"
#include "anfis/runtime/scalar_math.h"

namespace anfis::runtime {
namespace fdi_internal {

template <typename C>
constexpr C SaturatingIncrement(C c) {
  return c == std::numeric_limits<C>::max() ? c : static_cast<C>(c + 1u);
}

template <typename C>
constexpr C EffectivePersistence(std::uint32_t n) {
  constexpr std::uint32_t kMax = std::numeric_limits<C>::max();
  return static_cast<C>(n < 1u ? 1u : (n > kMax ? kMax : n));
}

template <typename C>
constexpr C EffectiveHoldOff(std::uint32_t n) {
  constexpr std::uint32_t kMax = std::numeric_limits<C>::max() - 1u;
  return static_cast<C>(n > kMax ? kMax : n);
}

// Consecutive samples of one same candidate (>= 0); a sample with none (< 0) or another one
// restarts the run.
template <typename C>
class CandidateRun {
 public:
  bool Step(int candidate, C persistence) {
    if (candidate < 0) {
      Reset();
      return false;
    }
    if (candidate != last_) {
      run_ = 0;
      last_ = candidate;
    }
    run_ = SaturatingIncrement(run_);
    return run_ >= persistence;
  }
  void Reset() {
    run_ = 0;
    last_ = -1;
  }
  C run() const { return run_; }

 private:
  C run_ = 0;
  int last_ = -1;
};

template <typename C>
constexpr bool IsCounterType() {
  return std::is_integral<C>::value && std::is_unsigned<C>::value &&
         !std::is_same<C, bool>::value && sizeof(C) <= sizeof(std::uint32_t);
}

}  // namespace fdi_internal

// ---- Eq. (19).
template <typename T>
struct ActuatorDetectorConfig {
  T eta_a_threshold = T(6000);    // cm^6, the paper's rig
  std::uint32_t persistence = 1;  // consecutive samples above the threshold
  std::uint32_t hold_off = 0;     // samples after start/Reset() that never count

  bool IsValid() const {
    return FdiRealValid(FdiParam::kEtaAThreshold, eta_a_threshold) &&
           FdiCountValid(FdiParam::kActuatorPersistence, persistence) &&
           FdiCountValid(FdiParam::kActuatorHoldOff, hold_off);
  }
};

template <typename T, typename Counter = std::uint32_t>
class ActuatorDetector {
  static_assert(fdi_internal::IsCounterType<Counter>(), "Counter: unsigned integer, <= 32 bits");

 public:
  ActuatorDetector() : ActuatorDetector(ActuatorDetectorConfig<T>{}) {}  // the paper's values
  explicit ActuatorDetector(const ActuatorDetectorConfig<T>& config)
      : threshold_(config.eta_a_threshold),
        persistence_(fdi_internal::EffectivePersistence<Counter>(config.persistence)),
        hold_off_(fdi_internal::EffectiveHoldOff<Counter>(config.hold_off)) {}

  // `states`: the sensor decisions of states 0, 1, 2. Writes eta_A (cm^6) to *eta_a unless null,
  // and returns F_ACT.
  bool Step(const SensorDecision<T> (&states)[3], T* eta_a) {
    using fdi_internal::SaturatingProduct;
    const T e =
        SaturatingProduct(SaturatingProduct(states[0].eta[1], states[1].eta[1]), states[2].eta[1]);
    if (eta_a != nullptr) *eta_a = e;
    return StepValue(e);
  }
  // The same on a detection function computed by the caller (another choice than eq. (19)).
  bool StepValue(T e) {
    samples_ = fdi_internal::SaturatingIncrement(samples_);
    const bool above = samples_ > hold_off_ && IsFinite(e) && e > threshold_;
    if (run_.Step(above ? 0 : -1, persistence_)) f_act_ = true;
    return f_act_;
  }
  bool f_act() const { return f_act_; }
  void Reset() {
    samples_ = 0;
    run_.Reset();
    f_act_ = false;
  }

 private:
  T threshold_;
  Counter persistence_;
  Counter hold_off_;
  Counter samples_ = 0;
  fdi_internal::CandidateRun<Counter> run_;
  bool f_act_ = false;
};

// ---- Sensor-fault alarms.
template <typename T>
struct SensorAlarmConfig {
  // threshold[state][m] for eta[m] (cm^2). The paper gives 40, 35, 25 for state 0 and says the
  // other states are "similar"; the same values are the default there.
  T threshold[3][3] = {{T(40), T(35), T(25)}, {T(40), T(35), T(25)}, {T(40), T(35), T(25)}};
  std::uint32_t persistence = 1;
  std::uint32_t hold_off = 0;
  // A frozen reading: a sensor whose reading above 0 cm stays within frozen_tolerance_cm of where
  // it was for frozen_samples samples is failed (a stuck transmitter holds its last value; a live
  // one carries noise). frozen_samples 0 = off; tolerance 0 = bit for bit. Set both for the rig's
  // noise and ADC (docs/fdi.md, "A frozen reading").
  std::uint32_t frozen_samples = 0;
  T frozen_tolerance_cm = T(0);

  bool IsValid() const {
    for (const auto& row : threshold) {
      for (T v : row) {
        if (!FdiRealValid(FdiParam::kSensorThreshold, v)) return false;
      }
    }
    return FdiCountValid(FdiParam::kSensorPersistence, persistence) &&
           FdiCountValid(FdiParam::kSensorHoldOff, hold_off) &&
           FdiCountValid(FdiParam::kSensorFrozen, frozen_samples) &&
           FdiRealValid(FdiParam::kSensorFrozenTolerance, frozen_tolerance_cm);
  }
};

template <typename T, typename Counter = std::uint32_t>
class SensorAlarms {
  static_assert(fdi_internal::IsCounterType<Counter>(), "Counter: unsigned integer, <= 32 bits");

 public:
  SensorAlarms() : SensorAlarms(SensorAlarmConfig<T>{}) {}  // the paper's values
  explicit SensorAlarms(const SensorAlarmConfig<T>& config)
      : config_(config),
        persistence_(fdi_internal::EffectivePersistence<Counter>(config.persistence)),
        hold_off_(fdi_internal::EffectiveHoldOff<Counter>(config.hold_off)) {}

  // Returns true once a sensor is failed (see failed_sensor()).
  bool Step(const SensorDecision<T> (&states)[3]) {
    samples_ = fdi_internal::SaturatingIncrement(samples_);
    const int candidate = samples_ > hold_off_ ? Candidate(states) : -1;
    if (run_.Step(candidate, persistence_) && failed_ < 0) failed_ = candidate;
    return failed_ >= 0;
  }
  int failed_sensor() const { return failed_; }  // 0..2, or -1 for none
  // The failed sensor was found by the frozen-reading test: its reading carries nothing.
  bool frozen() const { return frozen_; }
  // The readings of this sample, for the frozen-reading test (before Step; nothing when off).
  // A non-finite reading or one at or below 0 cm (an empty tank, a dead loop) restarts the count;
  // so does one that leaves the tolerance about the first reading of the run.
  void ObserveReadings(const T (&h_cm)[3]) {
    if (config_.frozen_samples == 0) return;
    for (int s = 0; s < kFdiNumSensors; ++s) {
      const T h = h_cm[s];
      const bool live = IsFinite(h) && h > T(0);
      const T d = h - held_[s];
      const bool held = live && frozen_count_[s] > 0 && d <= config_.frozen_tolerance_cm &&
                        -d <= config_.frozen_tolerance_cm;
      if (held) {
        frozen_count_[s] = fdi_internal::SaturatingIncrement(frozen_count_[s]);
      } else {
        frozen_count_[s] = live ? Counter(1) : Counter(0);
        held_[s] = live ? h : T(0);
      }
      if (failed_ < 0 && frozen_count_[s] >= config_.frozen_samples) {
        failed_ = s;
        frozen_ = true;
      }
    }
  }
  void Reset() {
    samples_ = 0;
    run_.Reset();
    failed_ = -1;
    frozen_ = false;
    for (int s = 0; s < kFdiNumSensors; ++s) {
      frozen_count_[s] = 0;
      held_[s] = T(0);
    }
  }

 private:
  // The one sensor every state points at; -1 for none or for more than one.
  int Candidate(const SensorDecision<T> (&states)[3]) const {
    int found = -1;
    for (int s = 0; s < kFdiNumSensors; ++s) {
      bool all = true;
      for (int i = 0; i < kFdiNumStates; ++i) {
        const int m = DecisionFunctionFor(i, s);
        const T v = states[i].eta[m];
        all = all && IsFinite(v) && v > config_.threshold[i][m];
      }
      if (!all) continue;
      if (found >= 0) return -1;
      found = s;
    }
    return found;
  }

  SensorAlarmConfig<T> config_;
  Counter persistence_;
  Counter hold_off_;
  Counter samples_ = 0;
  fdi_internal::CandidateRun<Counter> run_;
  int failed_ = -1;
  bool frozen_ = false;
  Counter frozen_count_[3] = {0, 0, 0};  // samples the reading has held, this one included
  T held_[3] = {T(0), T(0), T(0)};       // the first reading of that run, cm
};

// ---- Live zero of the u1 signal loop.
template <typename T>
struct LiveZeroConfig {
  T live_zero_ma = T(3.6);        // mA; NAMUR NE 43 failure limit of a 4-20 mA loop
  std::uint32_t persistence = 1;  // consecutive samples to change state, either way

  bool IsValid() const {
    return FdiRealValid(FdiParam::kLiveZeroThreshold, live_zero_ma) &&
           FdiCountValid(FdiParam::kLiveZeroPersistence, persistence);
  }
};

// Not latched: the loop state is a measurement, debounced both ways by `persistence`, so a
// reconnected loop reads alive again (the FaultConfirmation alarm itself stays latched).
template <typename T, typename Counter = std::uint32_t>
class LiveZeroMonitor {
  static_assert(fdi_internal::IsCounterType<Counter>(), "Counter: unsigned integer, <= 32 bits");

 public:
  LiveZeroMonitor() : LiveZeroMonitor(LiveZeroConfig<T>{}) {}
  explicit LiveZeroMonitor(const LiveZeroConfig<T>& config)
      : live_zero_ma_(config.live_zero_ma),
        persistence_(fdi_internal::EffectivePersistence<Counter>(config.persistence)) {}

  // `loop_ma`: the u1 loop current (mA). Returns lost().
  bool Step(T loop_ma) {
    const bool bad = !IsFinite(loop_ma) || !(loop_ma >= live_zero_ma_);
    if (bad == lost_) {
      run_ = 0;
    } else {
      run_ = fdi_internal::SaturatingIncrement(run_);
      if (run_ >= persistence_) {
        lost_ = bad;
        run_ = 0;
      }
    }
    return lost_;
  }
  bool lost() const { return lost_; }
  void Reset() {
    run_ = 0;
    lost_ = false;
  }

 private:
  T live_zero_ma_;
  Counter persistence_;
  Counter run_ = 0;
  bool lost_ = false;
};

// ---- Eq. (23) with the loop check.
struct ConfirmationConfig {
  std::uint32_t persistence = 1;  // consecutive samples of the same candidate
  std::uint32_t hold_off = 0;     // samples after F_ACT is first set before candidates count
  // MMOs that must identify the fault, 1 ... 3; eq. (23) as printed: all 3. With fewer, no other
  // MMO may identify a different model (docs/fdi.md: on this plant only the observers of h1 see
  // u1).
  std::uint32_t required_mmos = 3;

  bool IsValid() const {
    return FdiCountValid(FdiParam::kConfirmationPersistence, persistence) &&
           FdiCountValid(FdiParam::kConfirmationHoldOff, hold_off) &&
           FdiCountValid(FdiParam::kRequiredMmos, required_mmos);
  }
};

template <typename T, typename Counter = std::uint32_t>
class FaultConfirmation {
  static_assert(fdi_internal::IsCounterType<Counter>(), "Counter: unsigned integer, <= 32 bits");

 public:
  FaultConfirmation() : FaultConfirmation(ConfirmationConfig{}) {}
  explicit FaultConfirmation(const ConfirmationConfig& config)
      : persistence_(fdi_internal::EffectivePersistence<Counter>(config.persistence)),
        hold_off_(fdi_internal::EffectiveHoldOff<Counter>(config.hold_off)),
        required_(config.required_mmos < 1
                      ? 1
                      : (config.required_mmos > 3 ? 3 : static_cast<int>(config.required_mmos))) {}

  // `mmo`: the decisions of the MMOs of states 0, 1, 2. Returns alarm().
  ActuatorFault Step(const MmoDecision<T> (&mmo)[3], bool f_act, bool loop_lost) {
    if (f_act || since_f_act_ > 0) since_f_act_ = fdi_internal::SaturatingIncrement(since_f_act_);
    candidate_ = Candidate(mmo, usable_, loop_lost, required_);
    const bool eligible = f_act && since_f_act_ > hold_off_ && candidate_ != ActuatorFault::kNone;
    if (run_.Step(eligible ? static_cast<int>(candidate_) : -1, persistence_) &&
        alarm_ == ActuatorFault::kNone) {
      alarm_ = candidate_;
    }
    return alarm_;
  }
  ActuatorFault alarm() const { return alarm_; }
  // The MMOs that count (all by default): the others neither identify nor contradict, and the
  // number required is at most the number that count (none counting: no candidate).
  void SetUsable(const bool (&usable)[3]) {
    for (int i = 0; i < 3; ++i) usable_[i] = usable[i];
  }
  // This sample's candidate, before persistence, F_ACT and hold-off (for diagnostics).
  ActuatorFault candidate() const { return candidate_; }
  // Whether MMO i counts in eq. (23) (SetUsable; all three by default).
  bool usable(int i) const { return i >= 0 && i < 3 && usable_[i]; }
  // Samples stepped since F_ACT was first seen set, that one included; 0 before.
  std::uint32_t samples_since_f_act() const { return since_f_act_; }
  // Back to the state after construction, but for the MMOs that count (SetUsable).
  void Reset() {
    since_f_act_ = 0;
    run_.Reset();
    candidate_ = ActuatorFault::kNone;
    alarm_ = ActuatorFault::kNone;
  }

 private:
  static ActuatorFault Candidate(const MmoDecision<T> (&mmo)[3], const bool (&usable)[3],
                                 bool loop_lost, int required) {
    int counting = 0;
    for (int i = 0; i < 3; ++i) {
      if (!usable[i]) continue;
      if (!mmo[i].valid) return ActuatorFault::kNone;
      ++counting;
    }
    if (counting == 0) return ActuatorFault::kNone;
    if (required > counting) required = counting;
    if (loop_lost) {
      // The valve behaves as closed: only the u1 = 0 % model explains the levels.
      int closed = 0;
      for (int i = 0; i < 3; ++i) {
        closed += usable[i] && !mmo[i].b[kMmoModelA] && mmo[i].b[kMmoModelB] ? 1 : 0;
      }
      return closed >= required ? ActuatorFault::kControllerFailure : ActuatorFault::kNone;
    }
    ActuatorFault found = ActuatorFault::kNone;
    int found_model = -1;
    for (int model = kMmoModelA; model <= kMmoModelC; ++model) {
      int count = 0;
      for (int i = 0; i < 3; ++i) count += usable[i] && mmo[i].identified[model] ? 1 : 0;
      if (count < required) continue;
      if (found != ActuatorFault::kNone) return ActuatorFault::kNone;  // ambiguous
      found = FaultOfModel(model);
      found_model = model;
    }
    // No MMO may identify another of A, B, C (with all three required this cannot happen).
    for (int i = 0; i < 3; ++i) {
      for (int model = kMmoModelA; usable[i] && found_model >= 0 && model <= kMmoModelC; ++model) {
        if (model != found_model && mmo[i].identified[model]) return ActuatorFault::kNone;
      }
    }
    return found;
  }

  Counter persistence_;
  Counter hold_off_;
  int required_;
  bool usable_[3] = {true, true, true};
  Counter since_f_act_ = 0;
  fdi_internal::CandidateRun<Counter> run_;
  ActuatorFault candidate_ = ActuatorFault::kNone;
  ActuatorFault alarm_ = ActuatorFault::kNone;
};

}  // namespace anfis::runtime
