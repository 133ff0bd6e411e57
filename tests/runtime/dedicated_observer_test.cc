// The firmware dedicated observer (runtime/dedicated_observer.h): bit-level agreement with the host
// free run (anfis::EvaluateObserver) on the six committed observers and two rig logs, float
// accuracy, the same for tables with the fast path's reciprocals (runtime/sugeno_fast.h),
// hand-computed recurrences, band clamping, non-finite and huge inputs, Bind's checks (the
// reciprocals included), zero heap use and copies of a running observer.
#include "anfis/runtime/dedicated_observer.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <new>
#include <string>
#include <type_traits>
#include <vector>

#include "anfis/core/log/log.h"
#include "anfis/core/model/anfis_model.h"
#include "anfis/core/model/model_json.h"
#include "anfis/core/model/observer_eval.h"
#include "anfis/core/util/random.h"
#include "support/heap_counter.h"

namespace anfis::runtime {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Room for every committed observer (x23: 7 inputs, 13 rules, 91 scatter MFs, lag 3).
using FdiCapacity = ObserverCapacity<8, 128, 16, 4>;

static_assert(std::is_trivially_copyable<DedicatedObserver<double, FdiCapacity>>::value,
              "multiple-model observers copy running observers with memcpy semantics");
static_assert(std::is_trivially_copyable<DedicatedObserver<float, FdiCapacity>>::value, "");

const char* const kModels[] = {"x12", "x13", "x21", "x23", "x31", "x32"};
const char* const kLogs[] = {"openloop-test-seed201", "closedloop-stuck-at-maximum"};
const char* const kSignalColumns[kNumObserverSignals] = {"h1_cm", "h2_cm", "h3_cm", "u1_pct",
                                                         "u2_pct"};

ObserverSignal SignalOf(const std::string& name) {
  if (name == kSelfSignal) return ObserverSignal::kSelf;
  for (std::size_t c = 0; c < kNumObserverSignals; ++c) {
    if (name == kSignalColumns[c]) return static_cast<ObserverSignal>(c);
  }
  ADD_FAILURE() << "no observer signal for column " << name;
  return ObserverSignal::kSelf;
}

// A committed observer with its table in scalar T: double points into the AnfisModel's own
// arrays (the zero-copy View()), float into rounded copies, as generated float code would hold.
// `fast` adds the reciprocals of runtime/sugeno_fast.h (float: the nearest floats of the double
// ones, as the emitter prints them), so that Step runs SugenoEvaluateFast.
template <typename T>
struct CommittedObserver {
  explicit CommittedObserver(const std::string& name, bool fast = false)
      : model(LoadModel(std::string(ANFIS_SOURCE_DIR) + "/models/observers/" + name + ".json")) {
    for (const ModelInput& in : model.inputs()) {
      regressors.push_back({SignalOf(in.signal), static_cast<std::uint32_t>(in.lag)});
      max_lag =
          static_cast<std::size_t>(in.lag) > max_lag ? static_cast<std::size_t>(in.lag) : max_lag;
    }
    const SugenoView<double> v = model.View();
    auto copy = [](const double* p, std::size_t n) { return std::vector<T>(p, p + n); };
    params = copy(v.mf_params, model.num_mfs() * kMembershipParamStride);
    offsets = copy(v.input_offsets, v.num_inputs);
    scales = copy(v.input_scales, v.num_inputs);
    consequents = copy(v.consequents, v.num_rules * SugenoConsequentStride(v.num_inputs));
    table.model = {v.partition,   v.num_inputs,   v.num_rules,   v.mf_counts,       v.mf_kinds,
                   params.data(), offsets.data(), scales.data(), consequents.data()};
    if constexpr (std::is_same<T, double>::value) table.model = v;
    table.regressors = regressors.data();
    table.band_min = T(-10);
    table.band_max = T(70);
    if (fast) {
      std::vector<double> inv_scales(v.num_inputs), inv_widths(model.num_mfs());
      EXPECT_TRUE(ComputeSugenoReciprocals(v, inv_scales.data(), inv_widths.data()));
      reciprocals = copy(inv_scales.data(), inv_scales.size());
      const std::vector<T> w = copy(inv_widths.data(), inv_widths.size());
      reciprocals.insert(reciprocals.end(), w.begin(), w.end());
      table.reciprocals = {reciprocals.data(), reciprocals.data() + v.num_inputs};
    }
  }
  AnfisModel model;
  std::vector<ObserverRegressorRef> regressors;
  std::size_t max_lag = 0;
  std::vector<T> params, offsets, scales, consequents;
  std::vector<T> reciprocals;  // fast: [n] 1 / scale, then [num_mfs] 1 / sigma
  ObserverTable<T> table{};
};

// A rig log as rows of the five observer signals.
struct SignalRows {
  explicit SignalRows(const Log& log) : rows(log.rows(), std::vector<double>(kNumObserverSignals)) {
    for (std::size_t c = 0; c < kNumObserverSignals; ++c) {
      const std::vector<double>& col = log.Column(kSignalColumns[c]);
      for (std::size_t r = 0; r < col.size(); ++r) rows[r][c] = col[r];
    }
  }
  std::vector<std::vector<double>> rows;
};

Log ReadRigLog(const std::string& name) {
  return ReadLogCsv(std::string(ANFIS_SOURCE_DIR) + "/data/" + name + ".csv");
}

// The host's free run in firmware form: Push rows < L with the measured level, Step the rest.
template <typename T>
std::vector<double> FirmwareFreeRun(const CommittedObserver<T>& obs, const Log& log,
                                    std::size_t* not_ok) {
  DedicatedObserver<T, FdiCapacity> observer;
  EXPECT_TRUE(observer.Bind(&obs.table));
  const SignalRows signals(log);
  const std::vector<double>& level = log.Column(obs.model.output());
  std::vector<double> out(log.rows());
  *not_ok = 0;
  for (std::size_t k = 0; k < log.rows(); ++k) {
    T s[kNumObserverSignals];
    for (std::size_t c = 0; c < kNumObserverSignals; ++c) s[c] = T(signals.rows[k][c]);
    T y = T(0);
    if (k < obs.max_lag) {
      observer.Push(s, T(level[k]));
      y = observer.estimate();
    } else if (observer.Step(s, &y) != ObserverStatus::kOk) {
      ++*not_ok;
    }
    out[k] = double(y);
  }
  return out;
}

TEST(DedicatedObserver, MatchesHostFreeRunOnCommittedModels) {
  double worst = 0.0;
  for (const char* log_name : kLogs) {
    const Log log = ReadRigLog(log_name);
    for (const char* name : kModels) {
      const CommittedObserver<double> obs(name);
      const ObserverEvalResult ref = EvaluateObserver(obs.model, log, log_name);
      ASSERT_FALSE(ref.diverged) << name << " on " << log_name << ": " << ref.BriefReport();
      std::size_t not_ok = 0;
      const std::vector<double> run = FirmwareFreeRun(obs, log, &not_ok);
      EXPECT_EQ(not_ok, 0u) << name << " on " << log_name;
      double max_diff = 0.0;
      for (std::size_t k = 0; k < log.rows(); ++k) {
        max_diff = std::fmax(max_diff, std::fabs(run[k] - ref.free_run[k]));
      }
      EXPECT_LE(max_diff, 1e-12) << name << " on " << log_name;
      worst = std::fmax(worst, max_diff);
    }
  }
  std::printf("worst |firmware - host| free-run difference (double): %.3g cm\n", worst);
  RecordProperty("worst_double_difference_cm", std::to_string(worst));
}

// PredictOneStep is the host's one-step form (self fed the measured level): the committed
// observers, stepped in free run along the log, predict each row from the measured history.
TEST(DedicatedObserver, OneStepPredictionMatchesTheHostOneStep) {
  for (const char* log_name : kLogs) {
    const Log log = ReadRigLog(log_name);
    const SignalRows signals(log);
    for (const char* name : kModels) {
      const CommittedObserver<double> obs(name);
      const ObserverEvalResult ref = EvaluateObserver(obs.model, log, log_name);
      ASSERT_FALSE(ref.one_step_failed) << name;
      const ObserverSignal level = SignalOf(obs.model.output());
      DedicatedObserver<double, FdiCapacity> observer;
      ASSERT_TRUE(observer.Bind(&obs.table));
      double max_diff = 0.0;
      for (std::size_t k = 0; k < log.rows(); ++k) {
        double s[kNumObserverSignals];
        for (std::size_t c = 0; c < kNumObserverSignals; ++c) s[c] = signals.rows[k][c];
        double y = 0.0;
        if (k < obs.max_lag) {
          observer.Push(s, s[static_cast<std::size_t>(level)]);
          continue;
        }
        observer.Step(s, &y);
        const double free_run = observer.estimate();
        double p = 0.0;
        ASSERT_EQ(observer.PredictOneStep(level, &p), ObserverStatus::kOk) << name << " row " << k;
        EXPECT_EQ(observer.estimate(), free_run);  // the free run is untouched
        max_diff = std::fmax(max_diff, std::fabs(p - ref.one_step[k]));
      }
      EXPECT_LE(max_diff, 1e-12) << name << " on " << log_name;
    }
  }
}

TEST(DedicatedObserver, OneStepPredictionOfAnUnboundObserverSaysSo) {
  DedicatedObserver<double, FdiCapacity> observer;
  double p = 1.0;
  EXPECT_EQ(observer.PredictOneStep(ObserverSignal::kH1, &p), ObserverStatus::kUnbound);
  EXPECT_EQ(p, 1.0);
  const CommittedObserver<double> obs("x12");
  ASSERT_TRUE(observer.Bind(&obs.table));
  EXPECT_EQ(observer.PredictOneStep(ObserverSignal::kH1, &p), ObserverStatus::kUnbound);
  double s[kNumObserverSignals] = {20, 18, 16, 40, 10};
  observer.Push(s, 20);
  EXPECT_EQ(observer.PredictOneStep(ObserverSignal::kSelf, &p), ObserverStatus::kUnbound);
  s[static_cast<std::size_t>(ObserverSignal::kH1)] = kNaN;
  double y = 0.0;
  observer.Step(s, &y);
  s[static_cast<std::size_t>(ObserverSignal::kH1)] = 21;
  observer.Step(s, &y);
  // h1 enters x12 only through self (lag 1): the NaN reading of the last sample makes the forward
  // pass fail, and the prediction falls back to the newest reading.
  EXPECT_EQ(observer.PredictOneStep(ObserverSignal::kH1, &p), ObserverStatus::kHeld);
  EXPECT_EQ(p, 21.0);
}

TEST(DedicatedObserver, FloatTablesTrackTheDoubleReference) {
  double worst = 0.0;
  for (const char* log_name : kLogs) {
    const Log log = ReadRigLog(log_name);
    for (const char* name : kModels) {
      const CommittedObserver<float> obs(name);
      const ObserverEvalResult ref = EvaluateObserver(obs.model, log, log_name);
      std::size_t not_ok = 0;
      const std::vector<double> run = FirmwareFreeRun(obs, log, &not_ok);
      EXPECT_EQ(not_ok, 0u) << name << " on " << log_name;
      double max_diff = 0.0;
      for (std::size_t k = 0; k < log.rows(); ++k) {
        max_diff = std::fmax(max_diff, std::fabs(run[k] - ref.free_run[k]));
      }
      std::printf("float %s on %s: max |float - double| %.3g cm\n", name, log_name, max_diff);
      // Measured worst: 3.5e-4 cm (x12, open loop); the bound leaves a factor of about 3.
      EXPECT_LE(max_diff, 1e-3) << name << " on " << log_name;
      worst = std::fmax(worst, max_diff);
    }
  }
  std::printf("worst float free-run error: %.3g cm\n", worst);
  RecordProperty("worst_float_error_cm", std::to_string(worst));
}

// The fast path (reciprocals in the table) over whole rig logs: the recurrence feeds every
// rounding difference back through the self input, and the free run still stays within 1e-12 cm
// of the host reference in double (the bound of the plain path above), 1e-3 cm in float.
TEST(DedicatedObserver, FastTablesTrackTheHostFreeRun) {
  double worst = 0.0, worst_float = 0.0;
  for (const char* log_name : kLogs) {
    const Log log = ReadRigLog(log_name);
    for (const char* name : kModels) {
      const CommittedObserver<double> obs(name, true);
      const CommittedObserver<float> obs_f(name, true);
      ASSERT_NE(obs.table.reciprocals.inv_widths, nullptr);
      const ObserverEvalResult ref = EvaluateObserver(obs.model, log, log_name);
      std::size_t not_ok = 0, not_ok_f = 0;
      const std::vector<double> run = FirmwareFreeRun(obs, log, &not_ok);
      const std::vector<double> run_f = FirmwareFreeRun(obs_f, log, &not_ok_f);
      EXPECT_EQ(not_ok, 0u) << name << " on " << log_name;
      EXPECT_EQ(not_ok_f, 0u) << name << " on " << log_name;
      double max_diff = 0.0, max_diff_f = 0.0;
      for (std::size_t k = 0; k < log.rows(); ++k) {
        max_diff = std::fmax(max_diff, std::fabs(run[k] - ref.free_run[k]));
        max_diff_f = std::fmax(max_diff_f, std::fabs(run_f[k] - ref.free_run[k]));
      }
      EXPECT_LE(max_diff, 1e-12) << name << " on " << log_name;
      EXPECT_LE(max_diff_f, 1e-3) << name << " on " << log_name;
      worst = std::fmax(worst, max_diff);
      worst_float = std::fmax(worst_float, max_diff_f);
    }
  }
  std::printf(
      "fast path: worst |firmware - host| free-run difference %.3g cm (double), %.3g cm "
      "(float)\n",
      worst, worst_float);
  RecordProperty("worst_fast_double_difference_cm", std::to_string(worst));
}

// Bind takes reciprocals only when they are the model's: both arrays, every MF Gaussian, every
// entry the reciprocal of its scale or width. Anything else would evaluate another model.
TEST(DedicatedObserver, BindChecksTheReciprocals) {
  auto binds = [](auto edit) {
    CommittedObserver<double> obs("x32", true);
    edit(&obs);
    DedicatedObserver<double, FdiCapacity> o;
    const bool bound = o.Bind(&obs.table);
    EXPECT_EQ(bound, (ObserverTableFits<double, FdiCapacity>(obs.table)));
    return bound;
  };
  using C = CommittedObserver<double>;
  EXPECT_TRUE(binds([](C*) {}));
  EXPECT_TRUE(binds([](C* c) { c->table.reciprocals = {nullptr, nullptr}; }));  // plain path
  EXPECT_FALSE(binds([](C* c) { c->table.reciprocals.inv_scales = nullptr; }));
  EXPECT_FALSE(binds([](C* c) { c->table.reciprocals.inv_widths = nullptr; }));
  EXPECT_FALSE(binds([](C* c) { c->reciprocals[0] *= 2; }));      // 1 / scale of another model
  EXPECT_FALSE(binds([](C* c) { c->reciprocals[9] *= 1.001; }));  // 1 / sigma
  EXPECT_FALSE(binds([](C* c) { c->reciprocals[9] = -c->reciprocals[9]; }));
  // A bell MF has no place on the fast path; the same table without reciprocals binds.
  std::vector<MembershipKind> kinds;
  std::vector<double> params;
  const auto bell = [&](C* c) {
    const SugenoView<double> v = c->model.View();
    kinds.assign(v.mf_kinds, v.mf_kinds + c->model.num_mfs());
    params.assign(v.mf_params, v.mf_params + c->model.num_mfs() * kMembershipParamStride);
    kinds[3] = MembershipKind::kGeneralizedBell;
    params[3 * kMembershipParamStride + kMfShape] = 2.0;
    c->table.model.mf_kinds = kinds.data();
    c->table.model.mf_params = params.data();
  };
  EXPECT_FALSE(binds(bell));
  EXPECT_TRUE(binds([&](C* c) {
    bell(c);
    c->table.reciprocals = {nullptr, nullptr};
  }));
}

TEST(DedicatedObserver, TablesSayWhichObserverTheyAre) {
  ObserverTable<double> t{};
  EXPECT_FALSE(ObserverTableIsFor(t, 2, 1));  // 0: not said
  t.state = 2;
  t.sensor = 1;
  EXPECT_TRUE(ObserverTableIsFor(t, 2, 1));  // x21
  EXPECT_FALSE(ObserverTableIsFor(t, 3, 1));
  EXPECT_FALSE(ObserverTableIsFor(t, 2, 3));
  EXPECT_FALSE(ObserverTableIsFor(t, 1, 2));  // x12: the transpose is another observer
}

// A hand-written observer over plain arrays: scatter rules, scaling the identity (z = x).
template <typename T>
struct HandObserver {
  HandObserver(std::vector<ObserverRegressorRef> refs, std::size_t rules, std::vector<T> mf,
               std::vector<T> cons, T lo, T hi)
      : regressors(std::move(refs)), params(std::move(mf)), consequents(std::move(cons)) {
    const std::size_t n = regressors.size();
    kinds.assign(n * rules, MembershipKind::kGaussian);
    offsets.assign(n, T(0));
    scales.assign(n, T(1));
    table.model = {Partition::kScatter,
                   n,
                   rules,
                   nullptr,
                   kinds.data(),
                   params.data(),
                   offsets.data(),
                   scales.data(),
                   consequents.data()};
    table.regressors = regressors.data();
    table.band_min = lo;
    table.band_max = hi;
  }
  std::vector<ObserverRegressorRef> regressors;
  std::vector<MembershipKind> kinds;
  std::vector<T> params, offsets, scales, consequents;
  ObserverTable<T> table{};
};

// y[k] = 0.5 h1[k] + 0.25 u1[k-2] + 0.5 x^[k-1] + 1: one rule, so wbar = 1 and y is that sum
// exactly; every value below is a short binary fraction, so the expectations are exact.
HandObserver<double> LinearHandObserver(double lo = -10.0, double hi = 70.0) {
  return HandObserver<double>(
      {{ObserverSignal::kH1, 0}, {ObserverSignal::kU1, 2}, {ObserverSignal::kSelf, 1}}, 1,
      {0.0, 1.0, 0.0, 50.0, 30.0, 0.0, 20.0, 10.0, 0.0}, {0.5, 0.25, 0.5, 1.0}, lo, hi);
}

using SmallCapacity = ObserverCapacity<3, 6, 2, 2>;

// Signals with h1 and u1 given, the rest 0.
struct Sample {
  Sample(double h1, double u1) : s{h1, 0.0, 0.0, u1, 0.0} {}
  double s[kNumObserverSignals];
};

TEST(DedicatedObserver, HandComputedRecurrenceFromAPushedStart) {
  const HandObserver<double> hand = LinearHandObserver();
  DedicatedObserver<double, SmallCapacity> obs;
  ASSERT_TRUE(obs.Bind(&hand.table));
  obs.Push(Sample(2, 4).s, 10.0);
  EXPECT_EQ(obs.samples(), 1u);
  EXPECT_EQ(obs.estimate(), 10.0);
  double y = 0.0;
  // u1[k-2] reaches before the first sample and reads sample 0's u1 = 4.
  EXPECT_EQ(obs.Step(Sample(4, 8).s, &y), ObserverStatus::kOk);
  EXPECT_EQ(y, 0.5 * 4 + 0.25 * 4 + 0.5 * 10 + 1);  // 9
  EXPECT_EQ(obs.Step(Sample(6, 12).s, &y), ObserverStatus::kOk);
  EXPECT_EQ(y, 0.5 * 6 + 0.25 * 4 + 0.5 * 9 + 1);  // 9.5
  EXPECT_EQ(obs.samples(), 3u);
  EXPECT_EQ(obs.Step(Sample(0, 0).s, &y), ObserverStatus::kOk);
  EXPECT_EQ(y, 0.25 * 8 + 0.5 * 9.5 + 1);  // 7.75
  EXPECT_EQ(obs.Step(Sample(2, 0).s, &y), ObserverStatus::kOk);
  EXPECT_EQ(y, 0.5 * 2 + 0.25 * 12 + 0.5 * 7.75 + 1);  // 8.875
  EXPECT_EQ(obs.estimate(), 8.875);
  EXPECT_EQ(obs.samples(), 3u);  // saturates at kMaxLag + 1
}

TEST(DedicatedObserver, HandComputedSteadyStateStartFromAStep) {
  const HandObserver<double> hand = LinearHandObserver();
  DedicatedObserver<double, SmallCapacity> obs;
  ASSERT_TRUE(obs.Bind(&hand.table));
  obs.Push(Sample(30, 30).s, 40.0);  // discarded by Reset
  obs.Reset();
  EXPECT_TRUE(obs.bound());
  EXPECT_EQ(obs.samples(), 0u);
  EXPECT_EQ(obs.estimate(), 0.0);
  double y = 0.0;
  // First sample: u1[k-2] reads this sample's u1 = 8, self reads estimate() = 0.
  EXPECT_EQ(obs.Step(Sample(4, 8).s, &y), ObserverStatus::kOk);
  EXPECT_EQ(y, 0.5 * 4 + 0.25 * 8 + 1);  // 5
  // u1[k-2] is before the first sample again: the ring holds sample 0 there.
  EXPECT_EQ(obs.Step(Sample(4, 0).s, &y), ObserverStatus::kOk);
  EXPECT_EQ(y, 0.5 * 4 + 0.25 * 8 + 0.5 * 5 + 1);  // 7.5
  EXPECT_EQ(obs.Step(Sample(0, 0).s, &y), ObserverStatus::kOk);
  EXPECT_EQ(y, 0.25 * 8 + 0.5 * 7.5 + 1);  // 6.75
  EXPECT_EQ(obs.Step(Sample(0, 0).s, &y), ObserverStatus::kOk);
  EXPECT_EQ(y, 0.25 * 0 + 0.5 * 6.75 + 1);  // 4.375
}

// Two rules on the self input: Gaussians at 0 and 10 (sigma 5) with constants 0 and 10, and
// identical MFs on the other inputs, so that y = 10 / (1 + exp(2 - 0.4 x^[k-1])) (eqs. (11)-(15)).
TEST(DedicatedObserver, HandComputedTwoRuleRecurrence) {
  for (int lag : {1, 2}) {
    const HandObserver<double> hand(
        {{ObserverSignal::kH3, 0}, {ObserverSignal::kSelf, static_cast<std::uint32_t>(lag)}}, 2,
        {3.0, 1.0, 0.0, 3.0, 1.0, 0.0, 0.0, 5.0, 0.0, 10.0, 5.0, 0.0},
        {0.0, 0.0, 0.0, 0.0, 0.0, 10.0}, -10.0, 70.0);
    DedicatedObserver<double, SmallCapacity> obs;
    ASSERT_TRUE(obs.Bind(&hand.table));
    const double s[kNumObserverSignals] = {0.0, 0.0, 1.0, 0.0, 0.0};
    obs.Push(s, 0.0);
    std::vector<double> expected = {0.0};
    for (int k = 1; k <= 6; ++k) {
      const double past = expected[static_cast<std::size_t>(k > lag ? k - lag : 0)];
      expected.push_back(10.0 / (1.0 + std::exp(2.0 - 0.4 * past)));
      double y = kNaN;
      ASSERT_EQ(obs.Step(s, &y), ObserverStatus::kOk);
      EXPECT_NEAR(y, expected.back(), 1e-13) << "lag " << lag << " step " << k;
    }
    // The fixed point x^ = 5 (equal firing strengths) is kept exactly.
    obs.Reset();
    obs.Push(s, 5.0);
    double y = 0.0;
    EXPECT_EQ(obs.Step(s, &y), ObserverStatus::kOk);
    EXPECT_EQ(y, 5.0);
  }
}

TEST(DedicatedObserver, ClampsToTheBandAndReportsSaturation) {
  const HandObserver<double> hand = LinearHandObserver(-2.0, 8.0);
  DedicatedObserver<double, SmallCapacity> obs;
  ASSERT_TRUE(obs.Bind(&hand.table));
  obs.Push(Sample(2, 4).s, 10.0);  // a start-up reading above the band is clamped too
  EXPECT_EQ(obs.estimate(), 8.0);
  double y = 0.0;
  EXPECT_EQ(obs.Step(Sample(6, 8).s, &y), ObserverStatus::kSaturated);  // F = 3 + 1 + 4 + 1 = 9
  EXPECT_EQ(y, 8.0);
  EXPECT_EQ(obs.Step(Sample(6, 12).s, &y), ObserverStatus::kSaturated);  // F = 9 again
  EXPECT_EQ(y, 8.0);
  EXPECT_EQ(obs.Step(Sample(0, 0).s, &y), ObserverStatus::kOk);  // F = 2 + 4 + 1 = 7
  EXPECT_EQ(y, 7.0);
  EXPECT_EQ(obs.Step(Sample(-40, 0).s, &y), ObserverStatus::kSaturated);  // -20 + 3 + 3.5 + 1
  EXPECT_EQ(y, -2.0);
  EXPECT_EQ(obs.estimate(), -2.0);
}

TEST(DedicatedObserver, NonFiniteSignalsHoldTheEstimateAndRecover) {
  const HandObserver<double> hand = LinearHandObserver();
  DedicatedObserver<double, SmallCapacity> obs;
  ASSERT_TRUE(obs.Bind(&hand.table));
  obs.Push(Sample(2, 4).s, 10.0);
  double y = 0.0;
  ASSERT_EQ(obs.Step(Sample(4, 8).s, &y), ObserverStatus::kOk);  // 9
  for (double bad : {kNaN, kInf, -kInf}) {
    // h1 is read at lag 0 only: the bad sample is held, the next finite one recovers.
    y = -123.0;
    EXPECT_EQ(obs.Step(Sample(bad, 8).s, &y), ObserverStatus::kHeld);
    EXPECT_EQ(y, 9.0);
    EXPECT_EQ(obs.estimate(), 9.0);
    EXPECT_EQ(obs.Step(Sample(4, 8).s, &y), ObserverStatus::kOk);
    EXPECT_EQ(y, 0.5 * 4 + 0.25 * 8 + 0.5 * 9 + 1);  // the held 9 is the next self input: 9.5
    ASSERT_EQ(obs.Step(Sample(2, 8).s, &y), ObserverStatus::kOk);
    EXPECT_EQ(y, 1 + 2 + 4.75 + 1);  // 8.75
    ASSERT_EQ(obs.Step(Sample(4, 8).s, &y), ObserverStatus::kOk);
    EXPECT_EQ(y, 9.0 + 0.375);
    ASSERT_EQ(obs.Step(Sample(2.625, 8).s, &y), ObserverStatus::kOk);
    ASSERT_EQ(y, 9.0);  // 1.3125 + 2 + 4.6875 + 1: back at 9 for the next round
  }
  // u1 is read at lag 2: a bad u1 is harmless now and holds the estimate two samples later.
  EXPECT_EQ(obs.Step(Sample(4, kNaN).s, &y), ObserverStatus::kOk);
  EXPECT_EQ(y, 9.5);
  EXPECT_EQ(obs.Step(Sample(4, 8).s, &y), ObserverStatus::kOk);
  EXPECT_EQ(y, 2 + 2 + 4.75 + 1);  // 9.75
  EXPECT_EQ(obs.Step(Sample(4, 8).s, &y), ObserverStatus::kHeld);
  EXPECT_EQ(y, 9.75);
  EXPECT_EQ(obs.Step(Sample(4, 8).s, &y), ObserverStatus::kOk);
  EXPECT_EQ(y, 2 + 2 + 4.875 + 1);
  // A signal the model does not read (h2, u2) never matters.
  const double unread[kNumObserverSignals] = {4.0, kNaN, kInf, 8.0, -kInf};
  EXPECT_EQ(obs.Step(unread, &y), ObserverStatus::kOk);
  EXPECT_TRUE(std::isfinite(y));
  // A non-finite start-up reading keeps the last estimate.
  const double last = obs.estimate();
  obs.Push(Sample(4, 8).s, kNaN);
  EXPECT_EQ(obs.estimate(), last);
  // A first Step on a bad sample holds estimate() = 0 (inside the band) and recovers.
  obs.Reset();
  EXPECT_EQ(obs.Step(Sample(kNaN, 8).s, &y), ObserverStatus::kHeld);
  EXPECT_EQ(y, 0.0);
  EXPECT_EQ(obs.Step(Sample(4, 8).s, &y), ObserverStatus::kOk);
  EXPECT_EQ(y, 2 + 2 + 0 + 1);
}

// Random signals in random signs: 10^[-3, log10(limit)], [0, 100] or exactly the limit.
template <typename T>
void ExpectFiniteInsideTheBand(const char* model_name, double limit, std::uint64_t seed,
                               bool fast) {
  const CommittedObserver<T> committed(model_name, fast);
  DedicatedObserver<T, FdiCapacity> obs;
  ASSERT_TRUE(obs.Bind(&committed.table));
  Random rng(seed);
  const double top = std::log10(limit);
  long saturated = 0;
  for (int k = 0; k < 100000; ++k) {
    T s[kNumObserverSignals];
    for (T& v : s) {
      // Mostly beyond any tank or valve, sometimes in the plausible range, sometimes the limit.
      const double pick = rng.Uniform();
      const double magnitude = pick < 0.1   ? limit
                               : pick < 0.5 ? rng.Uniform(0.0, 100.0)
                                            : std::pow(10.0, rng.Uniform(-3, top));
      v = T(rng.Uniform() < 0.5 ? -magnitude : magnitude);
    }
    T y = T(kNaN);
    const ObserverStatus status = obs.Step(s, &y);
    // Finite inputs never fail the forward pass (sugeno.h saturates the scaled inputs).
    ASSERT_TRUE(status == ObserverStatus::kOk || status == ObserverStatus::kSaturated) << k;
    if (status == ObserverStatus::kSaturated) ++saturated;
    ASSERT_TRUE(std::isfinite(double(y))) << k;
    ASSERT_GE(y, T(-10)) << k;
    ASSERT_LE(y, T(70)) << k;
    ASSERT_EQ(y, obs.estimate());
  }
  std::printf("%s (%s, %s): %ld of 100000 random samples saturated\n", model_name,
              sizeof(T) == sizeof(double) ? "double" : "float", fast ? "fast" : "plain", saturated);
}

TEST(DedicatedObserver, HugeFiniteInputsGiveFiniteEstimatesInsideTheBand) {
  for (const bool fast : {false, true}) {
    SCOPED_TRACE(fast ? "fast path" : "plain path");
    ExpectFiniteInsideTheBand<double>("x23", 1e300, 31, fast);
    ExpectFiniteInsideTheBand<double>("x12", 1e300, 32, fast);
    ExpectFiniteInsideTheBand<float>("x23", 1e38, 33, fast);
    ExpectFiniteInsideTheBand<float>("x31", 1e38, 34, fast);
  }
}

template <typename Capacity>
bool Fits(const HandObserver<double>& hand) {
  DedicatedObserver<double, Capacity> obs;
  const bool bound = obs.Bind(&hand.table);
  EXPECT_EQ(bound, obs.bound());
  return bound;
}

TEST(DedicatedObserver, BindRejectsTablesThatDoNotFit) {
  const HandObserver<double> good = LinearHandObserver();
  EXPECT_TRUE(Fits<SmallCapacity>(good));
  // Sizes against the capacity, one bound at a time.
  EXPECT_FALSE((Fits<ObserverCapacity<2, 6, 2, 2>>(good)));  // 3 inputs
  EXPECT_FALSE((Fits<ObserverCapacity<3, 6, 2, 1>>(good)));  // lag 2
  const HandObserver<double> two_rules(good.regressors, 2, std::vector<double>(18, 1.0),
                                       std::vector<double>(8, 0.5), -10, 70);
  EXPECT_TRUE(Fits<SmallCapacity>(two_rules));                    // 6 MFs, 2 rules
  EXPECT_FALSE((Fits<ObserverCapacity<3, 5, 2, 2>>(two_rules)));  // 6 MFs
  EXPECT_FALSE((Fits<ObserverCapacity<3, 6, 1, 2>>(two_rules)));  // 2 rules
  const HandObserver<double> four_inputs({{ObserverSignal::kH1, 0},
                                          {ObserverSignal::kH2, 0},
                                          {ObserverSignal::kU2, 1},
                                          {ObserverSignal::kSelf, 1}},
                                         1, std::vector<double>(12, 1.0),
                                         std::vector<double>(5, 0.5), -10, 70);
  EXPECT_FALSE(Fits<SmallCapacity>(four_inputs));
  EXPECT_TRUE((Fits<ObserverCapacity<4, 6, 2, 2>>(four_inputs)));

  auto variant = [&](auto edit) {
    HandObserver<double> h = LinearHandObserver();
    edit(h);
    return Fits<SmallCapacity>(h);
  };
  using H = HandObserver<double>;
  EXPECT_FALSE(variant([](H& h) { h.regressors[2].lag = 0; }));  // self at lag 0
  EXPECT_FALSE(variant([](H& h) { h.regressors[0].lag = 3; }));  // beyond kMaxLag
  EXPECT_FALSE(variant([](H& h) { h.regressors[1].signal = static_cast<ObserverSignal>(6); }));
  EXPECT_FALSE(variant([](H& h) { h.table.band_min = h.table.band_max = 5.0; }));
  EXPECT_FALSE(variant([](H& h) { h.table.band_min = 80.0; }));
  EXPECT_FALSE(variant([](H& h) { h.table.band_min = kNaN; }));
  EXPECT_FALSE(variant([](H& h) { h.table.band_max = kInf; }));
  EXPECT_FALSE(variant([](H& h) { h.params[kMfWidth] = 0.0; }));  // MF width 0
  EXPECT_FALSE(variant([](H& h) { h.params[3 + kMfWidth] = -1.0; }));
  EXPECT_FALSE(variant([](H& h) { h.params[6 + kMfCentre] = kNaN; }));
  EXPECT_FALSE(variant([](H& h) { h.consequents[3] = kInf; }));
  EXPECT_FALSE(variant([](H& h) { h.scales[1] = 0.0; }));
  EXPECT_FALSE(variant([](H& h) { h.table.regressors = nullptr; }));
  EXPECT_FALSE(variant([](H& h) { h.table.model.mf_params = nullptr; }));
  EXPECT_FALSE(variant([](H& h) { h.table.model.num_inputs = 0; }));
  EXPECT_TRUE(variant([](H& h) { h.regressors[1].signal = ObserverSignal::kU2; }));

  // A failed Bind unbinds; an unbound observer writes nothing and keeps no history.
  const HandObserver<double> bad = [] {
    HandObserver<double> h = LinearHandObserver();
    h.params[kMfWidth] = 0.0;
    return h;
  }();
  for (const ObserverTable<double>* table :
       {&bad.table, static_cast<const ObserverTable<double>*>(nullptr)}) {
    DedicatedObserver<double, SmallCapacity> obs;
    ASSERT_TRUE(obs.Bind(&good.table));
    obs.Push(Sample(2, 4).s, 10.0);
    EXPECT_FALSE(obs.Bind(table));
    EXPECT_FALSE(obs.bound());
    EXPECT_EQ(obs.samples(), 0u);
    obs.Push(Sample(2, 4).s, 10.0);
    EXPECT_EQ(obs.samples(), 0u);
    double y = -123.0;
    EXPECT_EQ(obs.Step(Sample(2, 4).s, &y), ObserverStatus::kUnbound);
    EXPECT_EQ(y, -123.0);
    EXPECT_EQ(obs.estimate(), 0.0);
    EXPECT_EQ(obs.samples(), 0u);
  }
  DedicatedObserver<double, SmallCapacity> never_bound;
  double y = -7.0;
  EXPECT_EQ(never_bound.Step(Sample(2, 4).s, &y), ObserverStatus::kUnbound);
  EXPECT_EQ(y, -7.0);
}

TEST(DedicatedObserver, StepsDoNotAllocateAndCopiesContinueBitIdentically) {
  const Log log = ReadRigLog("closedloop-stuck-at-maximum");
  const SignalRows rows(log);
  const CommittedObserver<double> committed("x23");
  const CommittedObserver<float> committed_f("x23");
  std::vector<double> flat;
  std::vector<float> flat_f;
  for (const std::vector<double>& r : rows.rows) {
    for (double v : r) {
      flat.push_back(v);
      flat_f.push_back(float(v));
    }
  }
  const std::size_t n = rows.rows.size();
  DedicatedObserver<double, FdiCapacity> obs;
  DedicatedObserver<float, FdiCapacity> obs_f;
  ASSERT_TRUE(obs.Bind(&committed.table));
  ASSERT_TRUE(obs_f.Bind(&committed_f.table));
  const std::vector<double>& level = log.Column("h2_cm");
  for (std::size_t k = 0; k < committed.max_lag; ++k) {
    obs.Push(&flat[k * kNumObserverSignals], level[k]);
    obs_f.Push(&flat_f[k * kNumObserverSignals], float(level[k]));
  }
  double y = 0.0;
  float yf = 0.0f;
  long not_ok = 0;
  test::ResetHeapCount();
  test::SetHeapCounting(true);
  for (std::size_t k = 0; k < 100000; ++k) {
    const std::size_t row = (committed.max_lag + k) % n;
    if (obs.Step(&flat[row * kNumObserverSignals], &y) != ObserverStatus::kOk) ++not_ok;
    if (obs_f.Step(&flat_f[row * kNumObserverSignals], &yf) != ObserverStatus::kOk) ++not_ok;
  }
  test::SetHeapCounting(false);
  EXPECT_EQ(test::HeapCount(), 0);
  EXPECT_EQ(not_ok, 0);
  EXPECT_TRUE(std::isfinite(y) && std::isfinite(yf));
  test::SetHeapCounting(true);  // the counter counts
  std::vector<double>* probe = new std::vector<double>(4);
  test::SetHeapCounting(false);
  delete probe;
  EXPECT_GE(test::HeapCount(), 2);

  // A copy of the running observer, continued with the same inputs, is the same observer.
  DedicatedObserver<double, FdiCapacity> copy = obs;
  DedicatedObserver<double, FdiCapacity> mmo_b = obs;  // a multiple-model branch at u1 = 100 %
  std::size_t differing = 0;
  for (std::size_t k = 0; k < 2000; ++k) {
    const double* s = &flat[(k % n) * kNumObserverSignals];
    double a = 0.0;
    double b = 1.0;
    ASSERT_EQ(obs.Step(s, &a), copy.Step(s, &b));
    ASSERT_EQ(std::memcmp(&a, &b, sizeof a), 0) << k;
    double forced[kNumObserverSignals] = {s[0], s[1], s[2], 100.0, s[4]};
    double c = 0.0;
    mmo_b.Step(forced, &c);
    if (c != a) ++differing;
  }
  EXPECT_EQ(obs.samples(), copy.samples());
  EXPECT_GT(differing, 1000u);  // the branch is independent of the original
}

}  // namespace
}  // namespace anfis::runtime
