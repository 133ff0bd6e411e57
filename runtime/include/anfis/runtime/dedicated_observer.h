// A dedicated observer x^_ij (paper sections V-VI) in firmware form: the recurrent first-order
// Sugeno model that estimates the level of tank i (cm) from sensor j, the residual source of
// Eq. (17) (f_11 = |x^_13 - x^_12| ...) and, copied and fed another u1, of the multiple-model
// observers of Eq. (20).
//
// Every sample k the observer forms its regressors x_i[k] = s_i[k - lag_i] from a history of the
// measured signals h1, h2, h3 (cm) and u1, u2 (%), where the "self" signal is its own estimate
// (lag >= 1), and runs the one forward pass of runtime/sugeno.h (eqs. (10)-(15)):
//   x^[k] = clamp(F(x[k]), band_min, band_max)          (cm)
// A table with reciprocals (sugeno_fast.h: 1 / scale per input, 1 / sigma per Gaussian MF) runs
// F as SugenoEvaluateFast, the same eqs. (10)-(15) without per-sample divisions; one without
// them (e.g. bell MFs) runs SugenoEvaluate. Bind checks that the reciprocals are those of the
// model, so the fast path keeps every guarantee below.
// This is the free run of the host reference anfis::EvaluateObserver (core/model/observer_eval.h):
// Push the first L = max lag samples with a sensor reading as the estimate, then Step. The host
// stops at a divergence; the firmware cannot, so it clamps to the band (kSaturated) instead.
//
// History: a ring of the last kMaxLag + 1 samples (5 signals and the estimate each). The first
// Push or Step after Bind/Reset fills the whole ring with its sample (a steady-state start), so a
// lag reaching before the first sample reads the first sample. On a first Step, self inputs read
// estimate() = 0 clamped to the band (start with Push when a reading is at hand).
// Non-finite signals are stored as they come: every Step whose regressors read one (the forward
// pass fails) holds the last estimate (kHeld), until the sample leaves the regressor window.
// Every estimate stored or returned is finite and, once a sample is in, inside the band.
//
// Memory: the table and every array it points at belong to the caller (constexpr tables in
// generated code) and must outlive the binding. The observer itself is plain arrays and one
// pointer, trivially copyable. Step uses a stack workspace of ObserverWorkspaceSize scalars. No
// heap, no exceptions, no virtuals; loops are bounded by the capacity. Instantiated for float and
// double.
#pragma once

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "anfis/runtime/scalar_math.h"
#include "anfis/runtime/sugeno.h"
#include "anfis/runtime/sugeno_fast.h"

namespace anfis::runtime {

enum class ObserverSignal : unsigned char {
  kH1 = 0,
  kH2 = 1,
  kH3 = 2,
  kU1 = 3,
  kU2 = 4,
  kSelf = 5
};

// Measured signals per sample, indexed by ObserverSignal: h1, h2, h3 (cm), u1, u2 (%).
constexpr std::size_t kNumObserverSignals = 5;

struct ObserverRegressorRef {
  ObserverSignal signal;
  std::uint32_t lag;  // samples; >= 1 for kSelf
};

// Constant data of one observer: generated code writes these as constexpr tables.
// `state` and `sensor` say which x_ij the table is, 1-based as in the paper's names: x21 (the
// level of tank 2 estimated from sensor 1) has state 2 and sensor 1; 0 means "not said". The
// observer itself does not read them; FdiSystem::Init refuses a table in a slot of another x_ij.
template <typename T>
struct ObserverTable {
  SugenoView<T> model;                     // the trained ANFIS (sugeno.h)
  const ObserverRegressorRef* regressors;  // [model.num_inputs], in model input order
  T band_min;                              // plausible estimate band, cm (e.g. -10 and 70)
  T band_max;
  std::uint8_t state;                // i of x_ij: the tank whose level is estimated, 1 ... 3
  std::uint8_t sensor;               // j of x_ij: the level sensor read, 1 ... 3
  SugenoReciprocals<T> reciprocals;  // optional fast path; {nullptr, nullptr}: SugenoEvaluate
};

// True when `table` says it is x_ij for i = state, j = sensor (1-based).
template <typename T>
constexpr bool ObserverTableIsFor(const ObserverTable<T>& table, int state, int sensor) {
  return static_cast<int>(table.state) == state && static_cast<int>(table.sensor) == sensor;
}

// Compile-time storage bounds shared by every observer of one FDI build.
template <std::size_t MaxInputs, std::size_t MaxMfs, std::size_t MaxRules, std::size_t MaxLag>
struct ObserverCapacity {
  static constexpr std::size_t kMaxInputs = MaxInputs;
  static constexpr std::size_t kMaxMfs = MaxMfs;
  static constexpr std::size_t kMaxRules = MaxRules;
  static constexpr std::size_t kMaxLag = MaxLag;
};

enum class ObserverStatus : unsigned char {
  kOk = 0,
  kSaturated = 1,  // F(x) left the band: the estimate is clamped to it
  kHeld = 2,       // the forward pass failed (e.g. a non-finite regressor): last estimate held
  kUnbound = 3,    // no valid table: nothing evaluated, nothing written
};

// Scalars of T the forward pass of any table fitting Capacity needs (sugeno.h's workspace).
template <typename T, typename Capacity>
constexpr std::size_t ObserverWorkspaceSize() {
  return SugenoWorkspaceSize(Capacity::kMaxInputs, Capacity::kMaxMfs, Capacity::kMaxRules);
}

// True when `table` can run in a DedicatedObserver<T, Capacity>: non-null pointers, sizes within
// the capacity, ValidateSugenoView ok, every lag <= kMaxLag, self lags >= 1, known signals, a
// finite band with band_min < band_max, and reciprocals either absent (both null) or
// SugenoReciprocalsMatch. Called once, at Bind.
template <typename T, typename Capacity>
bool ObserverTableFits(const ObserverTable<T>& table) {
  const SugenoView<T>& model = table.model;
  // Sizes before anything is read, so an oversized table is never walked.
  if (model.num_inputs == 0 || model.num_inputs > Capacity::kMaxInputs || model.num_rules == 0 ||
      model.num_rules > Capacity::kMaxRules) {
    return false;
  }
  if (CheckSugenoStructure(model) != SugenoStatus::kOk || SugenoNumMfs(model) > Capacity::kMaxMfs ||
      ValidateSugenoView(model) != SugenoStatus::kOk) {
    return false;
  }
  if (table.regressors == nullptr) return false;
  for (std::size_t i = 0; i < model.num_inputs; ++i) {
    const ObserverRegressorRef& ref = table.regressors[i];
    if (ref.lag > Capacity::kMaxLag) return false;
    if (ref.signal == ObserverSignal::kSelf) {
      if (ref.lag < 1) return false;  // x^[k] cannot be an input of itself
    } else if (static_cast<std::size_t>(ref.signal) >= kNumObserverSignals) {
      return false;
    }
  }
  const SugenoReciprocals<T>& rec = table.reciprocals;
  if ((rec.inv_scales != nullptr || rec.inv_widths != nullptr) &&
      !SugenoReciprocalsMatch(model, rec)) {
    return false;
  }
  return IsFinite(table.band_min) && IsFinite(table.band_max) && table.band_min < table.band_max;
}

// v clamped to `table`'s band.
template <typename T>
T ObserverClamp(const ObserverTable<T>& table, T v) {
  return v < table.band_min ? table.band_min : (v > table.band_max ? table.band_max : v);
}

// The largest lag of `table`'s regressors.
template <typename T>
std::size_t ObserverMaxLag(const ObserverTable<T>& table) {
  std::size_t m = 0;
  for (std::size_t i = 0; i < table.model.num_inputs; ++i) {
    if (table.regressors[i].lag > m) m = table.regressors[i].lag;
  }
  return m;
}

// The largest lag of `table`'s u1 regressors (0: u1 is not read).
template <typename T>
std::size_t ObserverU1MaxLag(const ObserverTable<T>& table) {
  std::size_t m = 0;
  for (std::size_t i = 0; i < table.model.num_inputs; ++i) {
    const ObserverRegressorRef& r = table.regressors[i];
    if (r.signal == ObserverSignal::kU1 && r.lag > m) m = r.lag;
  }
  return m;
}

// The one-step (series-parallel) prediction of sample k by `table`, on a history the caller
// keeps: history[lag] points at the kNumObserverSignals signals of sample k - lag, lag = 0 ...
// Capacity::kMaxLag, and every self regressor reads the measured signal `measured_self` (the level
// the table estimates) at its lag instead of an estimate, so the prediction starts from the
// measurement every sample and carries no free-run drift. The u1 regressors with lag 1 ...
// u1_override_lags read u1_override instead (a multiple-model hypothesis since a change that many
// samples back: 0 = none). A failed forward pass gives the newest measured `measured_self`
// clamped to the band, or `fallback` when that is not finite (kHeld); outside the band the
// prediction is clamped (kSaturated). `table` must satisfy ObserverTableFits<T, Capacity> (what
// Bind checks): stateless, so one table serves the observer and a one-step predictor alike.
template <typename T, typename Capacity>
ObserverStatus ObserverPredict(const ObserverTable<T>& table,
                               const T* const (&history)[Capacity::kMaxLag + 1],
                               ObserverSignal measured_self, T u1_override,
                               std::size_t u1_override_lags, T fallback, T* y) {
  const auto m = static_cast<std::size_t>(measured_self);
  if (m >= kNumObserverSignals) return ObserverStatus::kUnbound;
  const SugenoView<T>& model = table.model;
  T x[Capacity::kMaxInputs];
  for (std::size_t i = 0; i < model.num_inputs; ++i) {
    const ObserverRegressorRef& ref = table.regressors[i];
    if (ref.signal == ObserverSignal::kU1 && ref.lag >= 1 && ref.lag <= u1_override_lags) {
      x[i] = u1_override;
      continue;
    }
    const std::size_t c =
        ref.signal == ObserverSignal::kSelf ? m : static_cast<std::size_t>(ref.signal);
    x[i] = history[ref.lag][c];  // lag <= kMaxLag (ObserverTableFits)
  }
  T workspace[ObserverWorkspaceSize<T, Capacity>()];
  const T newest = history[0][m];
  T out = newest;
  const SugenoStatus forward =
      table.reciprocals.inv_widths != nullptr
          ? SugenoEvaluateFast(model, table.reciprocals, x, workspace, &out)
          : SugenoEvaluate(model, x, workspace, &out);
  if (forward != SugenoStatus::kOk || !IsFinite(out)) {
    *y = IsFinite(newest) ? ObserverClamp(table, newest) : fallback;
    return ObserverStatus::kHeld;
  }
  if (out < table.band_min || out > table.band_max) {
    *y = ObserverClamp(table, out);
    return ObserverStatus::kSaturated;
  }
  *y = out;
  return ObserverStatus::kOk;
}

template <typename T, typename Capacity>
class DedicatedObserver {
 public:
  static constexpr std::size_t kHistory = Capacity::kMaxLag + 1;  // ring length, samples
  static_assert(Capacity::kMaxInputs >= 1 && Capacity::kMaxInputs <= kMaxSugenoInputs,
                "an observer has 1 ... kMaxSugenoInputs inputs");
  static_assert(Capacity::kMaxMfs >= 1 && Capacity::kMaxRules >= 1, "empty capacity");
  static_assert(Capacity::kMaxLag < SIZE_MAX / 2, "ring index arithmetic must not wrap");

  DedicatedObserver() = default;  // unbound

  // Binds and clears the history; false (and unbound) unless ObserverTableFits.
  bool Bind(const ObserverTable<T>* table) {
    static_assert(std::is_trivially_copyable<DedicatedObserver>::value,
                  "multiple-model observers copy a running observer");
    table_ = table != nullptr && ObserverTableFits<T, Capacity>(*table) ? table : nullptr;
    Reset();
    return table_ != nullptr;
  }
  bool bound() const { return table_ != nullptr; }
  // The largest lag of the bound table's regressors (0 while unbound).
  std::size_t max_lag() const { return table_ == nullptr ? 0 : ObserverMaxLag(*table_); }

  // Appends one sample without evaluating; `estimate` (cm) is taken as the observer's output at it
  // (start-up from a sensor reading). It is clamped to the band; a non-finite one keeps the last
  // estimate. Ignored while unbound.
  void Push(const T signals[kNumObserverSignals], T estimate) {
    if (table_ == nullptr) return;
    Append(signals);
    Store(IsFinite(estimate) ? Clamp(estimate) : Clamp(estimate_));
  }

  // One sample k: appends signals[k], evaluates F on the history, clamps to the band, stores the
  // result as sample k's estimate and writes it to *estimate (cm). A failed forward pass holds and
  // stores the last estimate. Unbound: returns kUnbound and changes nothing.
  ObserverStatus Step(const T signals[kNumObserverSignals], T* estimate) {
    if (table_ == nullptr) return ObserverStatus::kUnbound;
    Append(signals);
    // A placeholder: self lags are >= 1, so it is read only as the estimate "before" a first Step
    // (the ring is then all sample 0); it is also the value held if F fails.
    Store(Clamp(estimate_));

    const SugenoView<T>& model = table_->model;
    T x[Capacity::kMaxInputs];
    for (std::size_t i = 0; i < model.num_inputs; ++i) {
      const ObserverRegressorRef& ref = table_->regressors[i];
      // lag <= kMaxLag < kHistory (Bind), so one wrap at most: no division per regressor.
      const std::size_t slot = head_ >= ref.lag ? head_ - ref.lag : head_ + kHistory - ref.lag;
      x[i] = ref.signal == ObserverSignal::kSelf
                 ? estimates_[slot]
                 : signals_[slot][static_cast<std::size_t>(ref.signal)];
    }
    T workspace[ObserverWorkspaceSize<T, Capacity>()];
    T y = estimates_[head_];
    ObserverStatus status = ObserverStatus::kOk;
    const SugenoStatus forward =
        table_->reciprocals.inv_widths != nullptr
            ? SugenoEvaluateFast(model, table_->reciprocals, x, workspace, &y)
            : SugenoEvaluate(model, x, workspace, &y);
    if (forward != SugenoStatus::kOk) {
      y = estimates_[head_];
      status = ObserverStatus::kHeld;
    } else if (y < table_->band_min || y > table_->band_max) {
      y = Clamp(y);
      status = ObserverStatus::kSaturated;
    }
    Store(y);
    *estimate = y;
    return status;
  }

  // The one-step (series-parallel) prediction of the newest sample: F on the same regressors as
  // the last Step, except that every self regressor reads the measured signal `measured_self` (the
  // level this observer estimates, e.g. kH1 for x12) at its lag instead of the estimate, so the
  // prediction starts from the measurement every sample and carries no free-run drift (the
  // residual source of runtime/one_step_detector.h). The estimate and the history are untouched.
  // On a failed forward pass *y is the newest measured value of `measured_self` and the status
  // kHeld; outside the band it is clamped (kSaturated); unbound or before any sample: kUnbound.
  ObserverStatus PredictOneStep(ObserverSignal measured_self, T* y) const {
    if (table_ == nullptr || samples_ == 0) return ObserverStatus::kUnbound;
    const T* history[kHistory];
    for (std::size_t lag = 0; lag < kHistory; ++lag) {
      history[lag] = signals_[head_ >= lag ? head_ - lag : head_ + kHistory - lag];
    }
    return PredictFrom(history, measured_self, T(0), 0, y);
  }

  // The same prediction on a history the caller keeps (ObserverPredict; history[lag] points at
  // the signals of sample k - lag, e.g. the FDI's ring of past samples): on a failed forward pass
  // with a non-finite newest reading, *y is the last estimate. Unbound: kUnbound.
  ObserverStatus PredictFrom(const T* const (&history)[kHistory], ObserverSignal measured_self,
                             T u1_override, std::size_t u1_override_lags, T* y) const {
    if (table_ == nullptr) return ObserverStatus::kUnbound;
    return ObserverPredict<T, Capacity>(*table_, history, measured_self, u1_override,
                                        u1_override_lags, estimate_, y);
  }

  // Replaces a measured signal of the newest sample: the FDI (fdi_system.h) completes sample k-1
  // with the inputs the valves actually received once they are known. While only one sample
  // exists it stands for the whole history, so every slot takes the value. Ignored while unbound,
  // before any sample, and for kSelf (estimates are the observer's own).
  void PatchLatest(ObserverSignal signal, T value) {
    const auto c = static_cast<std::size_t>(signal);
    if (table_ == nullptr || samples_ == 0 || c >= kNumObserverSignals) return;
    if (samples_ == 1) {
      for (std::size_t s = 0; s < kHistory; ++s) signals_[s][c] = value;
    } else {
      signals_[head_][c] = value;
    }
  }

  T estimate() const { return estimate_; }  // cm; 0 before any Push/Step
  // Samples pushed or stepped since Bind/Reset, saturating at kHistory.
  std::size_t samples() const { return samples_; }

  // Clears the history and the estimate; keeps the table.
  void Reset() {
    for (std::size_t s = 0; s < kHistory; ++s) {
      for (std::size_t c = 0; c < kNumObserverSignals; ++c) signals_[s][c] = T(0);
      estimates_[s] = T(0);
    }
    head_ = 0;
    samples_ = 0;
    estimate_ = T(0);
  }

 private:
  T Clamp(T v) const { return ObserverClamp(*table_, v); }

  // Advances the ring to a new sample holding `signals`; the first sample fills the whole ring.
  void Append(const T signals[kNumObserverSignals]) {
    const bool first = samples_ == 0;
    head_ = first || head_ + 1 == kHistory ? 0 : head_ + 1;
    for (std::size_t c = 0; c < kNumObserverSignals; ++c) signals_[head_][c] = signals[c];
    if (first) {
      for (std::size_t s = 1; s < kHistory; ++s) {
        for (std::size_t c = 0; c < kNumObserverSignals; ++c) signals_[s][c] = signals[c];
      }
    }
    if (samples_ < kHistory) ++samples_;
  }

  // Makes `y` the estimate of the newest sample; on the first sample, of the whole ring too (the
  // steady-state start: sample 0 stands for every sample before it).
  void Store(T y) {
    estimate_ = y;
    if (samples_ == 1) {
      for (std::size_t s = 0; s < kHistory; ++s) estimates_[s] = y;
    } else {
      estimates_[head_] = y;
    }
  }

  const ObserverTable<T>* table_ = nullptr;
  T signals_[kHistory][kNumObserverSignals] = {};  // signals_[slot][ObserverSignal]
  T estimates_[kHistory] = {};                     // cm
  std::size_t head_ = 0;                           // slot of the newest sample
  std::size_t samples_ = 0;
  T estimate_ = T(0);
};

}  // namespace anfis::runtime
