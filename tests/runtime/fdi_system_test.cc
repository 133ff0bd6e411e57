// The whole FDI (runtime/fdi_system.h) over the committed observers (models/observers, through
// anfis::FdiObserverSet) and the committed configuration (models/fdi.json), alone and in closed
// loop with the simulated rig (validation::RunFdiScenario): what Init() refuses, the quiet
// fault-free steady state, each of the paper's four faults raising its own alarm with the eq. (24)
// hand-over, the live-zero check that makes F_U decidable, the two f_U modes of Eq. (20), the
// MMO rewind, re-arming after a disturbance, finite outputs for any finite input, zero heap use,
// and the float build against the double one.
#include "anfis/runtime/fdi_system.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <limits>
#include <memory>
#include <new>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "anfis/core/fdi/fdi_config.h"
#include "anfis/core/fdi/fdi_observers.h"
#include "anfis/core/util/random.h"
#include "anfis/plant/scenario.h"
#include "anfis/plant/three_tank_model.h"
#include "anfis/validation/fdi_loop.h"
#include "support/heap_counter.h"

namespace anfis {
namespace {

using runtime::ActuatorFault;
using runtime::FdiInitStatus;
using runtime::FdiInput;
using runtime::FdiOutput;
using runtime::FdiParameters;
using runtime::FdiTables;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// The committed FDI, loaded once: six JSON models, their one-step predictors and the
// configuration; beside it the free-run variant (the paper's decision forms), whose own
// mechanisms (the f_U modes of eq. (20), the rewind, the separation) some tests below pin.
struct Committed {
  FdiConfig config = LoadFdiConfig("models/fdi.json");
  FdiConfig free_run = LoadFdiConfig("models/fdi-variants/free-run.json");
  FdiObserverSet set = FdiObserverSet::Load("models/observers", config.sample_time_s,
                                            config.band_min_cm, config.band_max_cm);
  FdiTables<double> Tables() const { return set.Tables(config); }
  FdiTables<double> FreeRunTables() const { return set.Tables(free_run); }
};
const Committed& TheFdi() {
  static const Committed* const fdi = new Committed();  // never destroyed: used by every test
  return *fdi;
}

using Edit = std::function<void(FdiParameters<double>*)>;

// The FDI in the loop, keeping every output (index k = sample t_k = k Ts).
class RecordingFdi : public validation::LoopFdi {
 public:
  explicit RecordingFdi(const FdiTables<double>& tables) : tables_(tables), inner_(&tables_) {}
  bool Init(const double h_cm[3], double u1_pct, double u2_pct) override {
    return inner_.Init(h_cm, u1_pct, u2_pct);
  }
  FdiOutput<double> Step(const FdiInput<double>& in) override {
    outputs_.push_back(inner_.Step(in));
    return outputs_.back();
  }
  double u2_held_pct() const override { return inner_.u2_held_pct(); }
  std::vector<FdiOutput<double>> TakeOutputs() { return std::move(outputs_); }

 private:
  FdiTables<double> tables_;
  validation::FdiInLoop<HostFdiSystem, double> inner_;
  std::vector<FdiOutput<double>> outputs_;
};

struct LoopRun {
  validation::FdiRunSummary summary;
  std::vector<FdiOutput<double>> out;
  // First sample at or after `from` where `pred` holds, or out.size().
  std::size_t First(const std::function<bool(const FdiOutput<double>&)>& pred,
                    std::size_t from = 0) const {
    for (std::size_t k = from; k < out.size(); ++k) {
      if (pred(out[k])) return k;
    }
    return out.size();
  }
};

enum class Form { kCommitted, kFreeRun };

LoopRun RunLoop(const plant::Scenario& scenario, const Edit& edit = {},
                Form form = Form::kCommitted) {
  FdiTables<double> tables = form == Form::kFreeRun ? TheFdi().FreeRunTables() : TheFdi().Tables();
  if (edit) edit(&tables.params);
  RecordingFdi fdi(tables);
  LoopRun run;
  validation::FdiRunOptions options;
  options.keep_trace = false;
  run.summary = validation::RunFdiScenario(scenario, &fdi, options);
  run.out = fdi.TakeOutputs();
  return run;
}

plant::Scenario FdiScenario(const std::string& name) {
  return plant::LoadScenario("models/scenarios/fdi/fdi-" + name + ".json");
}

struct FaultCase {
  const char* scenario;
  ActuatorFault alarm;
  int matching_model;  // the MMO model that represents the fault (A, B, C; A for the lost loop)
};
const FaultCase kFaults[] = {
    {"stuck-at-minimum", ActuatorFault::kStuckAtMinimum, runtime::kMmoModelA},
    {"stuck-at-maximum", ActuatorFault::kStuckAtMaximum, runtime::kMmoModelB},
    {"stuck-at-last-position", ActuatorFault::kStuckAtLastPosition, runtime::kMmoModelC},
    {"controller-failure", ActuatorFault::kControllerFailure, runtime::kMmoModelA},
};

std::size_t SampleAt(double t_s) { return static_cast<std::size_t>(std::llround(t_s)); }

// ---- Init.

FdiInitStatus InitWith(const FdiTables<double>& tables, HostFdiSystem* fdi) {
  const plant::Scenario s = FdiScenario("no-fault");
  const plant::OperatingPoint op = plant::SolveOperatingPointForH3(s.plant, 20.0, 10.0);
  return fdi->Init(tables, op.h.data(), op.u1_pct, op.u2_pct);
}

// A refused Init leaves the object inert: Step returns zeros and commands 0 %.
void ExpectInert(HostFdiSystem* fdi) {
  EXPECT_FALSE(fdi->initialised());
  FdiInput<double> in{{20, 20, 20}, 50, 10, 12, 20};
  const FdiOutput<double> out = fdi->Step(in);
  EXPECT_EQ(out.u1_cmd_pct, 0.0);
  EXPECT_EQ(out.u2_cmd_pct, 0.0);
  EXPECT_EQ(out.x_hat[0], 0.0);
  EXPECT_FALSE(out.f_act);
  EXPECT_FALSE(out.isolate_cv1);
  EXPECT_EQ(out.failed_sensor, -1);
  EXPECT_EQ(out.observer_status[0], runtime::ObserverStatus::kOk);  // zero-initialised
}

TEST(FdiSystemInitTest, AcceptsTheCommittedFdi) {
  auto fdi = std::make_unique<HostFdiSystem>();
  ASSERT_EQ(InitWith(TheFdi().Tables(), fdi.get()), FdiInitStatus::kOk);
  EXPECT_TRUE(fdi->initialised());
  EXPECT_EQ(fdi->params().actuator.eta_a_threshold,
            TheFdi().config.params.actuator.eta_a_threshold);
}

TEST(FdiSystemInitTest, RefusesAMissingObserver) {
  for (std::size_t slot = 0; slot < runtime::kNumObserverSlots; ++slot) {
    SCOPED_TRACE(FdiObserverNames()[slot]);
    FdiTables<double> t = TheFdi().Tables();
    t.observers[slot] = nullptr;
    auto fdi = std::make_unique<HostFdiSystem>();
    EXPECT_EQ(InitWith(t, fdi.get()), FdiInitStatus::kBadObserver);
    ExpectInert(fdi.get());
  }
}

// The slot fixes the sensor an observer may read (x12: h2 only), so that the residuals of
// eq. (17) stay independent of the sensor they check.
TEST(FdiSystemInitTest, RefusesAnObserverInTheWrongSlot) {
  const FdiObserverSet& set = TheFdi().set;
  struct Swap {
    std::size_t slot, table;
  };
  for (const Swap& s : {Swap{runtime::kX12, runtime::kX21}, Swap{runtime::kX12, runtime::kX13},
                        Swap{runtime::kX23, runtime::kX21}, Swap{runtime::kX31, runtime::kX32}}) {
    SCOPED_TRACE(FdiObserverNames()[s.table] + " in slot " + FdiObserverNames()[s.slot]);
    FdiTables<double> t = TheFdi().Tables();
    t.observers[s.slot] = &set.table(s.table);
    auto fdi = std::make_unique<HostFdiSystem>();
    EXPECT_EQ(InitWith(t, fdi.get()), FdiInitStatus::kBadObserver);
    ExpectInert(fdi.get());
  }
}

// The slot fixes the state too: x31 (h3 from sensor h1) reads slot x21's sensor, but estimates
// another level, so eq. (17) would compare an estimate of h3 with h2. The table says which x_ij
// it is (ObserverTable::state, ::sensor, 1-based), and Init compares that with the slot.
TEST(FdiSystemInitTest, RefusesAnObserverOfAnotherState) {
  FdiTables<double> t = TheFdi().Tables();
  t.observers[runtime::kX21] = &TheFdi().set.table(runtime::kX31);
  auto fdi = std::make_unique<HostFdiSystem>();
  EXPECT_EQ(InitWith(t, fdi.get()), FdiInitStatus::kBadObserver);
  ExpectInert(fdi.get());
  // The same table declared as x21 (a table that lies) passes the slot checks: Init relies on
  // what the table says, and every table says it (the set, the emitter).
  runtime::ObserverTable<double> relabelled = TheFdi().set.table(runtime::kX31);
  EXPECT_EQ(relabelled.state, 3);
  EXPECT_EQ(relabelled.sensor, 1);
  relabelled.state = 2;
  t.observers[runtime::kX21] = &relabelled;
  EXPECT_EQ(InitWith(t, fdi.get()), FdiInitStatus::kOk);
  // A table that does not say which observer it is (state and sensor 0) fits no slot.
  for (std::size_t slot = 0; slot < runtime::kNumObserverSlots; ++slot) {
    SCOPED_TRACE(FdiObserverNames()[slot]);
    runtime::ObserverTable<double> unnamed = TheFdi().set.table(slot);
    EXPECT_EQ(unnamed.state, runtime::ObserverSlotState(slot) + 1);
    EXPECT_EQ(unnamed.sensor, runtime::ObserverSlotSensor(slot) + 1);
    unnamed.state = 0;
    unnamed.sensor = 0;
    FdiTables<double> u = TheFdi().Tables();
    u.observers[slot] = &unnamed;
    EXPECT_EQ(InitWith(u, fdi.get()), FdiInitStatus::kBadObserver);
    ExpectInert(fdi.get());
    unnamed.sensor = static_cast<std::uint8_t>(runtime::ObserverSlotSensor(slot) + 1);
    EXPECT_EQ(InitWith(u, fdi.get()), FdiInitStatus::kBadObserver);  // the sensor alone
  }
}

// The change time's slack takes a hypothesis's residual after any candidate change from the
// earliest one's: exact only for MMO models reading u1 at lag 1 (one_step_mmo.h). An x23 reading
// u1[k-2] is refused with a slack, accepted without.
TEST(FdiSystemInitTest, TheChangeTimesSlackRefusesAnMmoModelReadingU1AtLagTwo) {
  const FdiObserverSet& set = TheFdi().set;
  std::vector<runtime::ObserverRegressorRef> regs = set.regressors(runtime::kX23);
  bool found = false;
  for (auto& r : regs) {
    if (r.signal == runtime::ObserverSignal::kU1) {
      EXPECT_EQ(r.lag, 1u);
      r.lag = 2;
      found = true;
    }
  }
  ASSERT_TRUE(found);
  runtime::ObserverTable<double> table = set.table(runtime::kX23);
  table.regressors = regs.data();
  EXPECT_EQ(runtime::ObserverU1MaxLag(table), 2u);
  FdiTables<double> t = TheFdi().Tables();
  ASSERT_EQ(t.params.mmo_observer[2], runtime::kX23);
  t.observers[runtime::kX23] = &table;
  t.params.one_step_mmo.change_slack_samples = 1;
  auto fdi = std::make_unique<HostFdiSystem>();
  EXPECT_EQ(InitWith(t, fdi.get()), FdiInitStatus::kBadObserver);
  ExpectInert(fdi.get());
  t.params.one_step_mmo.change_slack_samples = 0;
  EXPECT_EQ(InitWith(t, fdi.get()), FdiInitStatus::kOk);
  t.params.one_step_mmo.change_slack_samples = 1;
  t.observers[runtime::kX23] = &set.table(runtime::kX23);
  EXPECT_EQ(InitWith(t, fdi.get()), FdiInitStatus::kOk);
}

// u[k] is computed from the estimates of sample k: an observer reading u1[k] or u2[k] would be
// an algebraic loop.
TEST(FdiSystemInitTest, RefusesAnInputOfLagZero) {
  const FdiObserverSet& set = TheFdi().set;
  for (const runtime::ObserverSignal signal :
       {runtime::ObserverSignal::kU1, runtime::ObserverSignal::kU2}) {
    std::vector<runtime::ObserverRegressorRef> regs = set.regressors(runtime::kX23);
    bool found = false;
    for (auto& r : regs) {
      if (r.signal == signal) {
        r.lag = 0;
        found = true;
      }
    }
    ASSERT_TRUE(found);
    runtime::ObserverTable<double> table = set.table(runtime::kX23);
    table.regressors = regs.data();
    FdiTables<double> t = TheFdi().Tables();
    t.observers[runtime::kX23] = &table;
    auto fdi = std::make_unique<HostFdiSystem>();
    EXPECT_EQ(InitWith(t, fdi.get()), FdiInitStatus::kBadObserver);
    ExpectInert(fdi.get());
    // The same copy with the lags restored is accepted: the lag alone was refused.
    regs = set.regressors(runtime::kX23);
    table.regressors = regs.data();
    EXPECT_EQ(InitWith(t, fdi.get()), FdiInitStatus::kOk);
  }
}

TEST(FdiSystemInitTest, RefusesInvalidParameters) {
  struct Case {
    const char* what;
    Edit edit;
  };
  const Case cases[] = {
      {"MMO slots repeated",
       [](FdiParameters<double>* p) { p->mmo_observer[2] = p->mmo_observer[0]; }},
      {"MMO slot out of range", [](FdiParameters<double>* p) { p->mmo_observer[1] = 6; }},
      {"Gamma_B = 0", [](FdiParameters<double>* p) { p->mmo_thresholds[1].gamma_b = 0; }},
      {"Gamma_U < 0", [](FdiParameters<double>* p) { p->mmo_thresholds[2].gamma_u = -0.5; }},
      {"Gamma_C NaN", [](FdiParameters<double>* p) { p->mmo_thresholds[0].gamma_c = kNaN; }},
      {"Gamma_A inf", [](FdiParameters<double>* p) { p->mmo_thresholds[0].gamma_a = kInf; }},
      {"eta_A threshold 0", [](FdiParameters<double>* p) { p->actuator.eta_a_threshold = 0; }},
      {"eta_A threshold < 0",
       [](FdiParameters<double>* p) { p->actuator.eta_a_threshold = -6000; }},
      {"eta_A threshold NaN", [](FdiParameters<double>* p) { p->actuator.eta_a_threshold = kNaN; }},
      {"sensor threshold 0",
       [](FdiParameters<double>* p) { p->sensor_alarms.threshold[1][2] = 0; }},
      {"sensor threshold inf",
       [](FdiParameters<double>* p) { p->sensor_alarms.threshold[2][0] = kInf; }},
      {"rewind > MaxRewind",
       [](FdiParameters<double>* p) {
         p->mmo_rewind_samples = static_cast<std::uint32_t>(kFdiMaxRewindSamples) + 1;
       }},
      {"u1 range empty", [](FdiParameters<double>* p) { p->u1_control.u_min_pct = 100; }},
      {"u2 sample time 0", [](FdiParameters<double>* p) { p->u2_control.sample_time_s = 0; }},
      {"u1 gain NaN", [](FdiParameters<double>* p) { p->u1_control.gains.k[1] = kNaN; }},
      {"u2 tracking time < 0",
       [](FdiParameters<double>* p) { p->u2_control.tracking_time_s = -1; }},
      {"u2 held NaN", [](FdiParameters<double>* p) { p->u2_held_pct = kNaN; }},
      {"live zero NaN",
       [](FdiParameters<double>* p) {
         p->live_zero_enabled = true;
         p->live_zero.live_zero_ma = kNaN;
       }},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    FdiTables<double> t = TheFdi().Tables();
    c.edit(&t.params);
    auto fdi = std::make_unique<HostFdiSystem>();
    EXPECT_EQ(InitWith(t, fdi.get()), FdiInitStatus::kBadParameters);
    ExpectInert(fdi.get());
  }
  // The limits themselves are accepted.
  FdiTables<double> t = TheFdi().Tables();
  t.params.mmo_rewind_samples = static_cast<std::uint32_t>(kFdiMaxRewindSamples);
  auto fdi = std::make_unique<HostFdiSystem>();
  EXPECT_EQ(InitWith(t, fdi.get()), FdiInitStatus::kOk);
}

// Values the blocks would otherwise clamp (persistence 0 as 1, a 32-bit hold-off of 2^32 - 1 as
// 2^32 - 2, required_mmos into 1 ... 3) and values the loader refuses are refused by Init too:
// one validation (runtime::CheckFdiParameters) for both.
TEST(FdiSystemInitTest, RefusesWhatTheLoaderRefuses) {
  struct Case {
    const char* what;
    Edit edit;
    runtime::FdiParam field;
  };
  const Case cases[] = {
      {"sensor persistence 0", [](FdiParameters<double>* p) { p->sensor_alarms.persistence = 0; },
       runtime::FdiParam::kSensorPersistence},
      {"actuator persistence 0", [](FdiParameters<double>* p) { p->actuator.persistence = 0; },
       runtime::FdiParam::kActuatorPersistence},
      {"live zero persistence 0", [](FdiParameters<double>* p) { p->live_zero.persistence = 0; },
       runtime::FdiParam::kLiveZeroPersistence},
      {"confirmation persistence 0",
       [](FdiParameters<double>* p) { p->confirmation.persistence = 0; },
       runtime::FdiParam::kConfirmationPersistence},
      {"sensor hold-off 2^32 - 1",
       [](FdiParameters<double>* p) { p->sensor_alarms.hold_off = 0xffffffffu; },
       runtime::FdiParam::kSensorHoldOff},
      {"actuator hold-off 2^32 - 1",
       [](FdiParameters<double>* p) { p->actuator.hold_off = 0xffffffffu; },
       runtime::FdiParam::kActuatorHoldOff},
      {"confirmation hold-off 2^32 - 1",
       [](FdiParameters<double>* p) { p->confirmation.hold_off = 0xffffffffu; },
       runtime::FdiParam::kConfirmationHoldOff},
      {"no MMO required", [](FdiParameters<double>* p) { p->confirmation.required_mmos = 0; },
       runtime::FdiParam::kRequiredMmos},
      {"four MMOs required", [](FdiParameters<double>* p) { p->confirmation.required_mmos = 4; },
       runtime::FdiParam::kRequiredMmos},
      {"live zero above 4 mA", [](FdiParameters<double>* p) { p->live_zero.live_zero_ma = 4.5; },
       runtime::FdiParam::kLiveZeroThreshold},
      {"onset fraction above 1", [](FdiParameters<double>* p) { p->onset_fraction = 1.5; },
       runtime::FdiParam::kOnsetFraction},
      {"C move above 100 %", [](FdiParameters<double>* p) { p->c_min_move_pct = 101; },
       runtime::FdiParam::kCMinMove},
      {"u2 held above 100 %", [](FdiParameters<double>* p) { p->u2_held_pct = 101; },
       runtime::FdiParam::kU2Held},
      {"u1 max above 100 %", [](FdiParameters<double>* p) { p->u1_control.u_max_pct = 120; },
       runtime::FdiParam::kU1Max},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    FdiTables<double> t = TheFdi().Tables();
    c.edit(&t.params);
    EXPECT_EQ(runtime::CheckFdiParameters(t.params).field, c.field);
    auto fdi = std::make_unique<HostFdiSystem>();
    EXPECT_EQ(InitWith(t, fdi.get()), FdiInitStatus::kBadParameters);
    ExpectInert(fdi.get());
  }
}

TEST(FdiSystemInitTest, RefusesNonFiniteStartValues) {
  const FdiTables<double> t = TheFdi().Tables();
  auto fdi = std::make_unique<HostFdiSystem>();
  const double good[3] = {23, 22, 20};
  for (int i = 0; i < 3; ++i) {
    for (double bad : {kNaN, kInf, -kInf}) {
      double h[3] = {good[0], good[1], good[2]};
      h[i] = bad;
      EXPECT_EQ(fdi->Init(t, h, 40, 10), FdiInitStatus::kBadParameters) << i << " " << bad;
      ExpectInert(fdi.get());
    }
  }
  EXPECT_EQ(fdi->Init(t, good, kNaN, 10), FdiInitStatus::kBadParameters);
  EXPECT_EQ(fdi->Init(t, good, 40, kInf), FdiInitStatus::kBadParameters);
  ASSERT_EQ(fdi->Init(t, good, 40, 10), FdiInitStatus::kOk);
  // A refused re-Init of a running FDI stops it rather than leaving it half configured.
  EXPECT_EQ(fdi->Init(t, good, kNaN, 10), FdiInitStatus::kBadParameters);
  ExpectInert(fdi.get());
}

// ---- Fault-free steady state: the plant's steady state at h3 = 20 cm with u2 held, fed as
// noise-free constant measurements with the commands that hold it.
// Noise-free readings at the steady state: nothing rises. The frozen-reading test is off here: a
// reading held bit for bit is what it looks for (next test).
TEST(FdiSystemTest, FaultFreeSteadyStateIsQuiet) {
  FdiTables<double> t = TheFdi().Tables();
  t.params.sensor_alarms.frozen_samples = 0;
  const plant::Scenario s = FdiScenario("no-fault");
  const plant::OperatingPoint op = plant::SolveOperatingPointForH3(s.plant, 20.0, 10.0);
  ASSERT_EQ(t.params.u2_held_pct, 10.0);
  auto fdi = std::make_unique<HostFdiSystem>();
  ASSERT_EQ(fdi->Init(t, op.h.data(), op.u1_pct, op.u2_pct), FdiInitStatus::kOk);
  double worst_estimate_cm = 0, worst_u1_pct = 0, worst_detection = 0;
  for (int k = 0; k < 2000; ++k) {
    const FdiInput<double> in{
        {op.h[0], op.h[1], op.h[2]}, op.u1_pct, op.u2_pct, 4.0 + 16.0 * op.u1_pct / 100.0, 20.0};
    const FdiOutput<double> out = fdi->Step(in);
    ASSERT_FALSE(out.f_act) << "k " << k << " detection " << out.detection;
    ASSERT_FALSE(out.mmo_active) << k;
    ASSERT_EQ(out.alarm, ActuatorFault::kNone) << k;
    ASSERT_EQ(out.failed_sensor, -1) << k;
    ASSERT_FALSE(out.loop_lost) << k;
    ASSERT_FALSE(out.reconfigured) << k;
    for (std::size_t slot = 0; slot < runtime::kNumObserverSlots; ++slot) {
      ASSERT_EQ(out.observer_status[slot], runtime::ObserverStatus::kOk) << k;
      const double e = std::fabs(out.x_hat[slot] - op.h[runtime::ObserverSlotState(slot)]);
      worst_estimate_cm = std::max(worst_estimate_cm, e);
    }
    worst_u1_pct = std::max(worst_u1_pct, std::fabs(out.u1_cmd_pct - op.u1_pct));
    worst_detection = std::max(worst_detection, out.detection);
    ASSERT_EQ(out.u2_cmd_pct, 10.0) << k;
  }
  EXPECT_LT(worst_estimate_cm, 1.0);
  EXPECT_LE(worst_u1_pct, 0.005 * op.u1_pct);  // the loop holds the steady state it started at
  EXPECT_LT(worst_detection, t.params.actuator.eta_a_threshold);
}

// The committed frozen-reading test: a reading held bit for bit for frozen_samples samples is a
// stuck transmitter (the first of the three to get there is named); a reading that moves by a
// thousandth of a cm is live.
TEST(FdiSystemTest, AReadingHeldBitForBitIsAFrozenSensor) {
  const FdiTables<double> t = TheFdi().Tables();
  const std::uint32_t n = t.params.sensor_alarms.frozen_samples;
  ASSERT_GT(n, 1u);
  const plant::Scenario s = FdiScenario("no-fault");
  const plant::OperatingPoint op = plant::SolveOperatingPointForH3(s.plant, 20.0, 10.0);
  for (const bool held : {false, true}) {
    SCOPED_TRACE(held ? "held" : "live");
    auto fdi = std::make_unique<HostFdiSystem>();
    ASSERT_EQ(fdi->Init(t, op.h.data(), op.u1_pct, op.u2_pct), FdiInitStatus::kOk);
    int first_failed = -1;
    for (int k = 0; k < 200 && first_failed < 0; ++k) {
      FdiInput<double> in{
          {op.h[0], op.h[1], op.h[2]}, op.u1_pct, op.u2_pct, 4.0 + 16.0 * op.u1_pct / 100.0, 20.0};
      if (!held) {
        for (int i = 0; i < 3; ++i) in.h_cm[i] += 1e-3 * std::sin(0.9 * k + i);
      }
      if (fdi->Step(in).failed_sensor >= 0) first_failed = k;
    }
    if (held) {
      EXPECT_EQ(first_failed, static_cast<int>(n) - 1);
      EXPECT_EQ(
          fdi->Step({{op.h[0], op.h[1], op.h[2]}, op.u1_pct, op.u2_pct, 11.0, 20.0}).failed_sensor,
          0);
    } else {
      EXPECT_EQ(first_failed, -1);
    }
  }
}

// ---- The four faults in closed loop.
TEST(FdiSystemLoopTest, EachFaultRaisesItsOwnAlarmAndHandsOverBumpless) {
  const double u2_held = TheFdi().config.params.u2_held_pct;
  for (const FaultCase& f : kFaults) {
    SCOPED_TRACE(f.scenario);
    const LoopRun run = RunLoop(FdiScenario(f.scenario));
    const validation::FdiRunSummary& s = run.summary;
    ASSERT_GT(s.fault_at_s, 0);
    EXPECT_EQ(s.alarm, f.alarm) << validation::ActuatorFaultName(s.alarm);
    EXPECT_TRUE(s.alarm_correct);
    EXPECT_EQ(s.false_alarms, 0);
    EXPECT_EQ(s.sensor_alarm, -1);
    const std::size_t k_fault = SampleAt(s.fault_at_s);
    const std::size_t k_alarm =
        run.First([](const FdiOutput<double>& o) { return o.alarm != ActuatorFault::kNone; });
    ASSERT_LT(k_alarm, run.out.size());
    EXPECT_GT(k_alarm, k_fault);
    EXPECT_EQ(static_cast<double>(k_alarm), s.alarm_s);
    // Before the alarm: the u1 loop controls h3 and CV2 holds its command.
    for (std::size_t k = 0; k < k_alarm; ++k) {
      ASSERT_FALSE(run.out[k].isolate_cv1) << k;
      ASSERT_FALSE(run.out[k].reconfigured) << k;
      ASSERT_EQ(run.out[k].u2_cmd_pct, u2_held) << k;
    }
    // From the alarm on, eq. (24): CV1 isolated, u1 stopped, the alarm latched.
    for (std::size_t k = k_alarm; k < run.out.size(); ++k) {
      ASSERT_EQ(run.out[k].alarm, f.alarm) << k;
      ASSERT_TRUE(run.out[k].reconfigured) << k;
      ASSERT_TRUE(run.out[k].isolate_cv1) << k;
      ASSERT_EQ(run.out[k].u1_cmd_pct, 0.0) << k;
    }
    // Bumpless: the u2 loop starts from the command in force; afterwards it moves as a loop
    // does (several % per sample), so a bump would stand out.
    EXPECT_NEAR(run.out[k_alarm].u2_cmd_pct, run.out[k_alarm - 1].u2_cmd_pct, 1e-6);
    double largest_later_move = 0;
    for (std::size_t k = k_alarm + 1; k < run.out.size(); ++k) {
      largest_later_move = std::max(largest_later_move,
                                    std::fabs(run.out[k].u2_cmd_pct - run.out[k - 1].u2_cmd_pct));
    }
    EXPECT_GT(largest_later_move, 0.5);
    EXPECT_EQ(s.reconfigured_s, s.alarm_s);
    EXPECT_FALSE(s.overflowed);
  }
}

// ---- The live zero. With u1 lost the valve closes and the observers read u1 = 0 %: the plant
// behaves as the observers expect, so the residuals cannot tell a lost signal from a command of
// 0 % (the ambiguity of the paper's F_U, whose models A and U then coincide). The 4-20 mA loop
// current can.
TEST(FdiSystemLoopTest, LiveZeroMakesTheControllerFailureDecidable) {
  const plant::Scenario s = FdiScenario("controller-failure");
  const LoopRun with = RunLoop(s);
  EXPECT_EQ(with.summary.alarm, ActuatorFault::kControllerFailure);
  const std::size_t k_fault = SampleAt(with.summary.fault_at_s);
  const std::size_t k_lost = with.First([](const FdiOutput<double>& o) { return o.loop_lost; });
  EXPECT_GT(k_lost, k_fault);
  EXPECT_LE(k_lost, k_fault + TheFdi().config.params.live_zero.persistence + 1);

  const Edit no_live_zero = [](FdiParameters<double>* p) { p->live_zero_enabled = false; };
  for (const Form form : {Form::kCommitted, Form::kFreeRun}) {
    SCOPED_TRACE(form == Form::kFreeRun ? "free run" : "committed");
    const LoopRun without = RunLoop(s, no_live_zero, form);
    for (std::size_t k = 0; k < without.out.size(); ++k) {
      ASSERT_NE(without.out[k].candidate, ActuatorFault::kControllerFailure) << k;
      ASSERT_NE(without.out[k].alarm, ActuatorFault::kControllerFailure) << k;
      ASSERT_FALSE(without.out[k].loop_lost) << k;
    }
    // Measured: closed loop makes it worse than ambiguous. Nothing reconfigures and h3 is lost.
    // The free-run residuals of eq. (17) stay below the detection threshold, so F_ACT never
    // rises; the one-step detection sees the change, but A (u1 = 0 %) and U are the same
    // hypothesis, and no alarm follows.
    EXPECT_EQ(without.summary.alarm, ActuatorFault::kNone);
    if (form == Form::kFreeRun) {
      EXPECT_LT(without.summary.detection_s, 0);
    }
    EXPECT_LT(without.summary.reconfigured_s, 0);
    EXPECT_GT(without.summary.iae_h3_cm_s, 10 * with.summary.iae_h3_cm_s);
  }
}

// ---- f_U of eq. (20): the paper prints |x_A - x_U|, the residual mode uses |x - x_U|.
//
// Measured on stuck at maximum (the free-run form, models/fdi-variants/free-run.json, of this
// writing; the one-step MMOs have no f_U mode): both modes raise the alarm,
// and at the same sample. The MMOs identify B within a few samples of F_ACT, while the u1 loop
// still commands about 30 %, so x_U is still apart from x_A. What the paper's form cannot do is
// keep information once u1 is 0 % (here after the hand-over, or when the loop closes the valve
// on rising levels, or when the signal is lost): U and A are then the same observer fed the same
// input, x_U converges onto x_A and f_U = |x_A - x_U| decays to 0 whatever the plant does, while
// the residual |x - x_U| keeps measuring the plant.
TEST(FdiSystemLoopTest, PaperFuCarriesNoInformationOnceU1IsZero) {
  const plant::Scenario s = FdiScenario("stuck-at-maximum");
  const LoopRun residual = RunLoop(s, {}, Form::kFreeRun);
  const LoopRun paper = RunLoop(
      s, [](FdiParameters<double>* p) { p->fu_mode = runtime::FuMode::kPaper; }, Form::kFreeRun);
  EXPECT_EQ(residual.summary.alarm, ActuatorFault::kStuckAtMaximum);
  EXPECT_EQ(paper.summary.alarm, ActuatorFault::kStuckAtMaximum);
  EXPECT_EQ(paper.summary.detection_s, residual.summary.detection_s);  // the MMOs do not feed it
  EXPECT_NEAR(paper.summary.alarm_s, residual.summary.alarm_s, 3);

  // 100 samples after the hand-over (u1 = 0 % since): the paper's f_U is gone, the residual's
  // is not.
  ASSERT_EQ(paper.summary.alarm_s, residual.summary.alarm_s) << "compare at the same sample";
  const std::size_t k = SampleAt(paper.summary.alarm_s) + 100;
  ASSERT_LT(k, paper.out.size());
  const auto& gamma = TheFdi().free_run.params.mmo_thresholds;
  double paper_sum = 0, residual_sum = 0;
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(paper.out[k].u1_cmd_pct, 0.0);
    EXPECT_LT(paper.out[k].mmo[i].f[runtime::kMmoModelU], 0.05 * gamma[i].gamma_u) << i;
    paper_sum += paper.out[k].mmo[i].f[runtime::kMmoModelU];
    residual_sum += residual.out[k].mmo[i].f[runtime::kMmoModelU];
  }
  EXPECT_GT(residual_sum, 10 * paper_sum);
}

// ---- The MMO rewind of the free-run MMOs (the one-step MMOs start from the estimated change
// time instead). Without it (W = 0) the four copies start from the dedicated observer at
// F_ACT, so every error function is 0 there by construction; with W they replay from the onset
// of the fault and are already apart when F_ACT rises.
//
// Measured at F_ACT + 10 s (sum over the three MMOs of the matching model's f / Gamma): smaller
// with the rewind for stuck at minimum (1.82 -> 0.60) and stuck at maximum (2.46 -> 1.97), about
// equal for stuck at last position (1.08 -> 1.05), larger for the lost loop (0.48 -> 1.30, where
// A is compared over the whole transient since the onset instead of the last 10 s). What the
// rewind buys in every case is separation: the models that must not match are further above
// their thresholds, in the MMOs the confirmation needs, and the alarm comes no later; without
// it stuck at minimum and stuck at maximum are not identified at all.
TEST(FdiSystemLoopTest, RewindSeparatesTheModels) {
  const runtime::FdiParameters<double>& config = TheFdi().free_run.params;
  const std::uint32_t w = config.mmo_rewind_samples;
  ASSERT_GT(w, 0u);
  const int required = static_cast<int>(
      std::min<std::uint32_t>(3, std::max<std::uint32_t>(1, config.confirmation.required_mmos)));
  const auto& gamma = config.mmo_thresholds;
  for (const FaultCase& f : kFaults) {
    SCOPED_TRACE(f.scenario);
    const plant::Scenario s = FdiScenario(f.scenario);
    // No hand-over, so both runs see the very same plant trajectory.
    auto edit_for = [](std::uint32_t rewind) {
      return [rewind](FdiParameters<double>* p) {
        p->mmo_rewind_samples = rewind;
        p->reconfigure_on_alarm = false;
      };
    };
    const LoopRun none = RunLoop(s, edit_for(0), Form::kFreeRun);
    const LoopRun rewound = RunLoop(s, edit_for(w), Form::kFreeRun);
    ASSERT_GT(none.summary.detection_s, 0);
    ASSERT_EQ(none.summary.detection_s, rewound.summary.detection_s);
    const std::size_t k_det = SampleAt(none.summary.detection_s);
    for (int i = 0; i < 3; ++i) {
      for (int m = 0; m < runtime::kMmoNumModels; ++m) {
        EXPECT_NEAR(none.out[k_det].mmo[i].f[m], 0.0, 1e-9) << i << m;
      }
    }
    // Per MMO the smallest f / Gamma of the models that must not match, and of those the
    // `required`-th best over the MMOs (the confirmation needs that many). With the loop lost,
    // confirmation reads only b_A and b_B (fdi_confirmation.h): U coincides with A by
    // construction and C is not consulted.
    auto separation = [&](const FdiOutput<double>& o) {
      std::vector<double> per_mmo;
      for (int i = 0; i < 3; ++i) {
        const double g[4] = {gamma[i].gamma_a, gamma[i].gamma_b, gamma[i].gamma_c,
                             gamma[i].gamma_u};
        double smallest = kInf;
        for (int m = 0; m < runtime::kMmoNumModels; ++m) {
          const bool lost_loop_u = f.alarm == ActuatorFault::kControllerFailure &&
                                   (m == runtime::kMmoModelU || m == runtime::kMmoModelC);
          if (m == f.matching_model || lost_loop_u) continue;
          smallest = std::min(smallest, o.mmo[i].f[m] / g[m]);
        }
        per_mmo.push_back(smallest);
      }
      std::sort(per_mmo.begin(), per_mmo.end(), std::greater<double>());
      return per_mmo[static_cast<std::size_t>(required - 1)];
    };
    const std::size_t k10 = k_det + 10;
    EXPECT_GT(separation(rewound.out[k_det]), separation(none.out[k_det]));
    EXPECT_GT(separation(rewound.out[k10]), separation(none.out[k10]));
    if (f.alarm == ActuatorFault::kStuckAtMinimum || f.alarm == ActuatorFault::kStuckAtMaximum) {
      double sum_none = 0, sum_rewound = 0;
      for (int i = 0; i < 3; ++i) {
        sum_none += none.out[k10].mmo[i].f[f.matching_model];
        sum_rewound += rewound.out[k10].mmo[i].f[f.matching_model];
      }
      EXPECT_LT(sum_rewound, sum_none);
    }
    ASSERT_GT(rewound.summary.alarm_s, 0);
    EXPECT_EQ(rewound.summary.alarm, f.alarm);
    if (none.summary.alarm_s > 0) {
      EXPECT_LE(rewound.summary.alarm_s, none.summary.alarm_s);
    }
  }
}

plant::ScenarioEvent Event(double t_s, plant::EventType type) {
  plant::ScenarioEvent e;
  e.t_s = t_s;
  e.type = type;
  return e;
}

// ---- Re-arm: an inflow of 15 cm^3/s into tank 1 (as in cal-disturbances.json) sets F_ACT; the
// MMOs reject it, F_ACT re-arms after rearm_samples quiet samples, and a real fault later is
// detected afresh and identified.
TEST(FdiSystemLoopTest, DisturbanceReArmsBeforeALaterFault) {
  plant::Scenario s = FdiScenario("stuck-at-maximum");
  plant::ScenarioEvent on = Event(150, plant::EventType::kInflow);
  on.index = 0;
  on.q_cm3_s = 15;
  plant::ScenarioEvent off = Event(450, plant::EventType::kInflow);
  off.index = 0;
  off.q_cm3_s = 0;
  plant::ScenarioEvent fault = Event(1200, plant::EventType::kValveFault);
  fault.valve_fault = plant::ValveFault::kStuckAtMaximum;
  s.events = {on, off, fault};
  s.duration_s = 1800;
  const std::uint32_t rearm = TheFdi().config.params.rearm_samples;
  ASSERT_GT(rearm, 0u);

  const LoopRun run = RunLoop(s);
  const std::size_t k_rise = run.First([](const FdiOutput<double>& o) { return o.f_act; });
  ASSERT_LT(k_rise, 1200u) << "the disturbance no longer sets F_ACT: choose a larger inflow";
  EXPECT_GE(k_rise, 150u);
  const std::size_t k_rearm =
      run.First([](const FdiOutput<double>& o) { return !o.f_act; }, k_rise);
  ASSERT_LT(k_rearm, 1200u);
  EXPECT_GT(k_rearm - k_rise, static_cast<std::size_t>(rearm));
  EXPECT_FALSE(run.out[k_rearm].mmo_active);
  // F_ACT may rise again while the disturbance lasts, but it is off before the fault and no
  // alarm of any kind precedes the fault.
  const std::size_t k_fault = 1200;
  EXPECT_FALSE(run.out[k_fault - 1].f_act);
  for (std::size_t k = 0; k < k_fault; ++k) {
    ASSERT_EQ(run.out[k].alarm, ActuatorFault::kNone) << k;
    ASSERT_EQ(run.out[k].failed_sensor, -1) << k;
  }
  EXPECT_GE(run.summary.detection_s, 150);  // the first detection was the disturbance's
  EXPECT_EQ(run.summary.alarm, ActuatorFault::kStuckAtMaximum);
  EXPECT_GT(run.summary.alarm_s, 1200);
  EXPECT_EQ(run.summary.false_alarms, 0);
  const std::size_t k_again =
      run.First([](const FdiOutput<double>& o) { return o.f_act; }, k_fault);
  EXPECT_LT(k_again, SampleAt(run.summary.alarm_s));
}

// ---- Identification by separation (mmo_separation_cm, the free-run MMOs; the one-step MMOs
// separate by a likelihood ratio, one_step_mmo_test.cc): A or B is identified as soon as every
// other model is that much worse, before the others cross their thresholds of eq. (22). C keeps
// the thresholds (a tank-1 drain that opens while u1 moves looks like a valve frozen then).
TEST(FdiSystemLoopTest, SeparationIdentifiesTheExtremesEarlier) {
  ASSERT_GT(TheFdi().free_run.params.mmo_separation_cm, 0.0);
  const Edit no_separation = [](FdiParameters<double>* p) { p->mmo_separation_cm = 0; };
  for (const FaultCase& f : kFaults) {
    SCOPED_TRACE(f.scenario);
    const LoopRun with = RunLoop(FdiScenario(f.scenario), {}, Form::kFreeRun);
    const LoopRun without = RunLoop(FdiScenario(f.scenario), no_separation, Form::kFreeRun);
    EXPECT_EQ(with.summary.alarm, f.alarm);
    EXPECT_EQ(without.summary.alarm, f.alarm);
    EXPECT_EQ(with.summary.detection_s, without.summary.detection_s);  // F_ACT is not touched
    if (f.alarm == ActuatorFault::kStuckAtMinimum || f.alarm == ActuatorFault::kStuckAtMaximum) {
      // Measured: 5 s and 4 s earlier; the identification comes at F_ACT itself.
      EXPECT_LE(with.summary.alarm_s + 3, without.summary.alarm_s);
      const std::size_t k_identified = with.First(
          [](const FdiOutput<double>& o) { return o.candidate != ActuatorFault::kNone; });
      EXPECT_LE(static_cast<double>(k_identified), with.summary.detection_s + 1);
    } else {
      EXPECT_EQ(with.summary.alarm_s, without.summary.alarm_s);
    }
  }
}

// ---- Drains in tank 1: the fault-free scenario run for duration_s with the given h3 set points
// (s, cm) and the tank-1 drain opened at open_s and, when close_s >= 0, closed again at close_s.
plant::Scenario TankOneDrainScenario(double duration_s, std::vector<plant::SetPoint> set_points,
                                     double open_s, double close_s = -1) {
  plant::Scenario s = FdiScenario("no-fault");
  s.duration_s = duration_s;
  s.control.set_points = std::move(set_points);
  auto drain = [](double t_s, bool on) {
    plant::ScenarioEvent e = Event(t_s, plant::EventType::kDrain);
    e.index = 0;
    e.on = on;
    return e;
  };
  s.events = {drain(open_s, true)};
  if (close_s >= 0) s.events.push_back(drain(close_s, false));
  return s;
}

// A drain in tank 1 compensated by the loop for 14 min keeps F_ACT set (the detection function
// stays above its threshold, so it never re-arms) while the frozen-input copy C explains the
// levels; a set point step then opens a control error at once. The C condition measures that
// error against the set point in force at the onset, so the step alone does not make C (with
// the current set point this scenario raised a false "stuck at last position" 2 s after the
// step, for five noise seeds out of five).
TEST(FdiSystemLoopTest, SetPointStepDuringACompensatedDrainRaisesNoAlarm) {
  plant::Scenario s = TankOneDrainScenario(1800, {{0, 20}, {1140, 22}}, 300, 1200);
  for (const std::uint64_t seed : {4101u, 4102u, 4103u}) {
    SCOPED_TRACE(seed);
    s.sim.seed = seed;
    // The situation arose in the free-run form: the MMOs were running, C unrejected by the
    // move, at the step.
    const LoopRun run = RunLoop(s, {}, Form::kFreeRun);
    ASSERT_TRUE(run.out[1139].f_act);
    ASSERT_TRUE(run.out[1140].mmo_active);
    for (const LoopRun& r : {run, RunLoop(s)}) {
      EXPECT_EQ(r.summary.alarm, ActuatorFault::kNone)
          << validation::ActuatorFaultName(r.summary.alarm) << " at " << r.summary.alarm_s;
      EXPECT_EQ(r.summary.sensor_alarm, -1);
    }
  }
}

// The limit of the free-run FDI: a tank-1 drain that opens with a set point step makes the loop
// raise u1 while the drain takes the extra inflow away, which is what a valve stuck at that
// moment looks like to observers running free. This pins its known false alarm (docs/fdi.md).
// The committed one-step form tells the two apart: the drain is a flow step within
// disturbance_max_cm, and the loop's moves reach tank 1 as a healthy valve's do.
TEST(FdiSystemLoopTest, DrainAtASetPointStepLooksLikeAStuckValve) {
  plant::Scenario s = TankOneDrainScenario(900, {{0, 19}, {300, 22}}, 300);
  s.sim.seed = 4201;
  const LoopRun run = RunLoop(s, {}, Form::kFreeRun);
  EXPECT_EQ(run.summary.alarm, ActuatorFault::kStuckAtLastPosition)
      << validation::ActuatorFaultName(run.summary.alarm);
  EXPECT_GT(run.summary.alarm_s, 300);
  EXPECT_LT(run.summary.alarm_s, 360);
  const LoopRun committed = RunLoop(s);
  EXPECT_GT(committed.summary.detection_s, 300);
  EXPECT_EQ(committed.summary.alarm, ActuatorFault::kNone)
      << validation::ActuatorFaultName(committed.summary.alarm) << " at "
      << committed.summary.alarm_s;
  EXPECT_EQ(committed.summary.sensor_alarm, -1);
}

// ---- After a sensor alarm. A drifting L2 corrupts x12 (h1 from L2) and x23 (h2 from L2) and,
// through x12, the one-step detector's residual: without the exclusion F_ACT stays up on the
// drift and the stuck valve that follows the sensor alarm is never named. With it only x13's MMO
// counts, the detector restarts on x13's residual, and the valve is named within seconds.
TEST(FdiSystemLoopTest, AValveFaultAfterASensorAlarmIsNamedWithoutTheFailedSensor) {
  const plant::Scenario s = plant::LoadScenario(
      "models/scenarios/fdi/sensor-then-valve/l2-drift-then-stuck-at-maximum.json");
  ASSERT_TRUE(TheFdi().config.params.exclude_failed_sensor);
  const LoopRun run = RunLoop(s);
  EXPECT_EQ(run.summary.sensor_alarm, 1);
  EXPECT_LT(run.summary.sensor_alarm_s, 600);
  EXPECT_EQ(run.summary.alarm, ActuatorFault::kStuckAtMaximum)
      << validation::ActuatorFaultName(run.summary.alarm);
  EXPECT_GT(run.summary.alarm_s, 600);
  EXPECT_LT(run.summary.alarm_s, 615);
  // Before the sensor alarm every MMO counts; no actuator alarm comes from the drift itself.
  const std::size_t k_sensor = SampleAt(run.summary.sensor_alarm_s);
  for (std::size_t k = 0; k < SampleAt(600); ++k) {
    ASSERT_EQ(run.out[k].alarm, ActuatorFault::kNone) << k;
  }
  EXPECT_GT(k_sensor, 0u);
  const LoopRun without =
      RunLoop(s, [](FdiParameters<double>* p) { p->exclude_failed_sensor = false; });
  EXPECT_EQ(without.summary.sensor_alarm, 1);
  EXPECT_EQ(without.summary.alarm, ActuatorFault::kNone)
      << validation::ActuatorFaultName(without.summary.alarm);
}

// A failed L1 leaves no observer of tank 1's level that does not read it: nothing is left out
// (only the restarts), and a bias, which the one-step forms do not see, keeps the valve FDI whole.
TEST(FdiSystemLoopTest, AfterAnL1AlarmTheTankOneMmosStay) {
  const plant::Scenario s = plant::LoadScenario(
      "models/scenarios/fdi/sensor-then-valve/l1-bias-then-stuck-at-maximum.json");
  const LoopRun run = RunLoop(s);
  EXPECT_EQ(run.summary.sensor_alarm, 0);
  EXPECT_EQ(run.summary.alarm, ActuatorFault::kStuckAtMaximum)
      << validation::ActuatorFaultName(run.summary.alarm);
  EXPECT_LT(run.summary.alarm_s, 615);
}

// ---- Zero heap and finite outputs.
FdiInput<double> RandomInput(Random* rng, bool huge) {
  auto value = [&](double lo, double hi) {
    const double r = rng->Uniform();
    if (huge && r < 0.15) return rng->Uniform() < 0.5 ? 1e300 : -1e300;
    if (huge && r < 0.2) return rng->Uniform(-1e300, 1e300);
    return rng->Uniform(lo, hi);
  };
  FdiInput<double> in{};
  for (double& h : in.h_cm) h = value(-5, 70);
  in.u1_seen_pct = value(-10, 110);
  in.u2_seen_pct = value(-10, 110);
  in.u1_loop_ma = value(0, 22);
  in.h3_ref_cm = value(0, 60);
  return in;
}

bool AllFinite(const FdiOutput<double>& o, std::string* what) {
  auto check = [&](double v, const char* name) {
    if (std::isfinite(v)) return true;
    *what = name;
    return false;
  };
  for (double v : o.x_hat) {
    if (!check(v, "x_hat")) return false;
  }
  for (const auto& d : o.sensor) {
    for (int m = 0; m < 3; ++m) {
      if (!check(d.f[m], "sensor f") || !check(d.eta[m], "sensor eta")) return false;
    }
  }
  if (!check(o.eta_a, "eta_a") || !check(o.detection, "detection")) return false;
  for (int i = 0; i < 3; ++i) {
    for (int m = 0; m < runtime::kMmoNumModels; ++m) {
      if (!check(o.mmo_estimate[i][m], "mmo estimate") || !check(o.mmo[i].f[m], "mmo f")) {
        return false;
      }
    }
  }
  for (double v : o.x_feedback_cm) {
    if (!check(v, "x_feedback")) return false;
  }
  return check(o.u1_cmd_pct, "u1") && check(o.u2_cmd_pct, "u2") && o.u1_cmd_pct >= 0 &&
         o.u1_cmd_pct <= 100 && o.u2_cmd_pct >= 0 && o.u2_cmd_pct <= 100;
}

// The committed tables with the one-step detection and MMOs (docs/fdi.md, "At the noise limit"):
// the same firmware guarantees hold on their code paths. Their thresholds are the committed
// defaults (the guarantees do not depend on them).
FdiTables<double> OneStepTables() {
  FdiTables<double> t = TheFdi().Tables();
  t.params.detection = runtime::DetectionFunction::kOneStep;
  t.params.actuator.eta_a_threshold = 5.327;
  t.params.actuator.persistence = 1;
  t.params.one_step.window_samples = runtime::kOneStepMaxWindow;
  t.params.one_step.bias_samples = runtime::kOneStepMaxBias;
  t.params.mmo_form = runtime::MmoForm::kOneStep;
  return t;
}

TEST(FdiSystemTest, InitAndStepsAllocateNothing) {
  for (const bool one_step : {false, true}) {
    SCOPED_TRACE(one_step ? "one-step forms" : "committed forms");
    const FdiTables<double> t = one_step ? OneStepTables() : TheFdi().Tables();
    auto fdi = std::make_unique<HostFdiSystem>();
    const double h[3] = {23.3, 21.9, 20.0};
    Random rng(4242);
    FdiInput<double> in{};
    FdiOutput<double> out{};
    bool finite = true, mmo_ran = false;
    test::ResetHeapCount();
    test::SetHeapCounting(true);
    const FdiInitStatus status = fdi->Init(t, h, 43.5, 10);
    for (int k = 0; k < 10000; ++k) {
      in = RandomInput(&rng, false);
      out = fdi->Step(in);
      finite = finite && std::isfinite(out.u1_cmd_pct) && std::isfinite(out.u2_cmd_pct);
      mmo_ran = mmo_ran || out.mmo_active;
    }
    test::SetHeapCounting(false);
    EXPECT_EQ(status, FdiInitStatus::kOk);
    EXPECT_EQ(test::HeapCount(), 0);
    EXPECT_TRUE(finite);
    EXPECT_TRUE(mmo_ran);  // the replay and the MMO copies were counted too
  }
  // The accounting itself works: an allocation while watching is seen.
  test::ResetHeapCount();
  test::SetHeapCounting(true);
  auto probe = std::make_unique<std::vector<double>>(100);
  test::SetHeapCounting(false);
  EXPECT_GT(test::HeapCount(), 0);
}

TEST(FdiSystemTest, RandomAndHugeInputsGiveFiniteOutputs) {
  for (const bool one_step : {false, true}) {
    const FdiTables<double> t = one_step ? OneStepTables() : TheFdi().Tables();
    for (const bool huge : {false, true}) {
      SCOPED_TRACE(std::string(huge ? "with +-1e300" : "plausible ranges") +
                   (one_step ? ", one-step forms" : ""));
      auto fdi = std::make_unique<HostFdiSystem>();
      const double h[3] = {23.3, 21.9, 20.0};
      ASSERT_EQ(fdi->Init(t, h, 43.5, 10), FdiInitStatus::kOk);
      Random rng(huge ? 7 : 8);
      bool mmo_seen = false;
      for (int k = 0; k < 10000; ++k) {
        const FdiInput<double> in = RandomInput(&rng, huge);
        const FdiOutput<double> out = fdi->Step(in);
        std::string what;
        ASSERT_TRUE(AllFinite(out, &what)) << "sample " << k << ": " << what;
        mmo_seen = mmo_seen || out.mmo_active;
      }
      EXPECT_TRUE(mmo_seen);  // the MMO paths ran, not only the dedicated observers
    }
  }
}

// ---- The float build (what firmware may instantiate) against the double interpreter.
struct FloatFdi {
  // Rounded copies of every table array, as generated float code would hold them.
  struct Observer {
    std::vector<float> params, offsets, scales, consequents;
    runtime::ObserverTable<float> table;
  };
  std::vector<std::unique_ptr<Observer>> observers;
  FdiTables<float> tables{};

  // A float copy of `src`, owned here.
  const runtime::ObserverTable<float>* Convert(const runtime::ObserverTable<double>& src) {
    const runtime::SugenoView<double>& v = src.model;
    auto o = std::make_unique<Observer>();
    std::size_t mfs = runtime::SugenoNumMfs(v);
    auto copy = [](const double* p, std::size_t n) { return std::vector<float>(p, p + n); };
    o->params = copy(v.mf_params, mfs * runtime::kMembershipParamStride);
    o->offsets = copy(v.input_offsets, v.num_inputs);
    o->scales = copy(v.input_scales, v.num_inputs);
    o->consequents =
        copy(v.consequents, v.num_rules * runtime::SugenoConsequentStride(v.num_inputs));
    o->table.model = {v.partition,       v.num_inputs,     v.num_rules,
                      v.mf_counts,       v.mf_kinds,       o->params.data(),
                      o->offsets.data(), o->scales.data(), o->consequents.data()};
    o->table.regressors = src.regressors;
    o->table.band_min = float(src.band_min);
    o->table.band_max = float(src.band_max);
    o->table.state = src.state;
    o->table.sensor = src.sensor;
    observers.push_back(std::move(o));
    return &observers.back()->table;
  }

  explicit FloatFdi(const FdiTables<double>& d) {
    for (std::size_t s = 0; s < runtime::kNumObserverSlots; ++s) {
      tables.observers[s] = Convert(*d.observers[s]);
      tables.predictors[s] = d.predictors[s] != nullptr ? Convert(*d.predictors[s]) : nullptr;
    }
    // Every parameter by the field list (fdi_fields.h), so none is forgotten.
    for (const runtime::FdiParamField& f : runtime::kFdiParamFields) {
      for (std::size_t i = 0; i < f.dims[0]; ++i) {
        for (std::size_t j = 0; j < f.dims[1]; ++j) {
          runtime::SetFdiParamValue(&tables.params, f.id, i, j,
                                    runtime::FdiParamValue(d.params, f.id, i, j));
        }
      }
    }
  }
};

using FloatHostFdiSystem =
    runtime::FdiSystem<float, HostFdiCapacity, static_cast<std::size_t>(kFdiMaxRewindSamples)>;

TEST(FdiSystemFloatTest, FloatBuildRaisesTheSameAlarms) {
  const FloatFdi f(TheFdi().Tables());
  for (const FaultCase& c : kFaults) {
    SCOPED_TRACE(c.scenario);
    const plant::Scenario s = FdiScenario(c.scenario);
    validation::FdiInLoop<FloatHostFdiSystem, float> fdi(&f.tables);
    validation::FdiRunOptions options;
    options.keep_trace = false;
    const validation::FdiRunSummary in_float = validation::RunFdiScenario(s, &fdi, options);
    const LoopRun in_double = RunLoop(s);
    EXPECT_EQ(in_float.alarm, c.alarm);
    // Rounding to float moves the decisions by a few samples at most.
    EXPECT_NEAR(in_float.detection_s, in_double.summary.detection_s, 5);
    EXPECT_NEAR(in_float.alarm_s, in_double.summary.alarm_s, 10);
  }
}

// Every finite float input, up to +-3e38, gives finite float outputs.
TEST(FdiSystemFloatTest, HugeInputsGiveFiniteOutputs) {
  for (const bool one_step : {false, true}) {
    SCOPED_TRACE(one_step ? "one-step forms" : "committed forms");
    const FloatFdi f(one_step ? OneStepTables() : TheFdi().Tables());
    auto fdi = std::make_unique<FloatHostFdiSystem>();
    const float h[3] = {23.3f, 21.9f, 20.0f};
    ASSERT_EQ(fdi->Init(f.tables, h, 43.5f, 10.0f), FdiInitStatus::kOk);
    Random rng(9);
    auto value = [&rng](double lo, double hi) {
      const double r = rng.Uniform();
      if (r < 0.15) return rng.Uniform() < 0.5 ? 3e38f : -3e38f;
      return float(rng.Uniform(lo, hi));
    };
    bool mmo_seen = false;
    for (int k = 0; k < 10000; ++k) {
      runtime::FdiInput<float> in{};
      for (float& x : in.h_cm) x = value(-5, 70);
      in.u1_seen_pct = value(-10, 110);
      in.u2_seen_pct = value(-10, 110);
      in.u1_loop_ma = value(0, 22);
      in.h3_ref_cm = value(0, 60);
      const FdiOutput<double> out = runtime::ConvertFdiOutput<double, float>(fdi->Step(in));
      std::string what;
      ASSERT_TRUE(AllFinite(out, &what)) << "sample " << k << ": " << what;
      mmo_seen = mmo_seen || out.mmo_active;
    }
    EXPECT_TRUE(mmo_seen);
  }
}

// A float output with every field set to a distinct value.
FdiOutput<float> DistinctFloatOutput() {
  FdiOutput<float> o{};
  float v = 1.25f;
  auto next = [&v]() { return v += 0.5f; };
  for (std::size_t s = 0; s < runtime::kNumObserverSlots; ++s) {
    o.x_hat[s] = next();
    o.observer_status[s] = static_cast<runtime::ObserverStatus>(s % 3);
  }
  for (int i = 0; i < 3; ++i) {
    for (int m = 0; m < 3; ++m) {
      o.sensor[i].f[m] = next();
      o.sensor[i].eta[m] = next();
    }
    o.x_feedback_cm[i] = next();
    for (int m = 0; m < runtime::kMmoNumModels; ++m) {
      o.mmo_estimate[i][m] = next();
      o.mmo[i].f[m] = next();
      o.mmo[i].b[m] = (i + m) % 2 == 0;
      o.mmo[i].eta[m] = (i + m) % 3 == 0;
      o.mmo[i].identified[m] = m == i;
    }
    o.mmo[i].valid = i != 1;
  }
  o.failed_sensor = 2;
  o.eta_a = next();
  o.detection = next();
  o.f_act = true;
  o.mmo_active = true;
  o.loop_lost = true;
  o.candidate = ActuatorFault::kStuckAtLastPosition;
  o.alarm = ActuatorFault::kStuckAtMaximum;
  o.reconfigured = true;
  o.isolate_cv1 = true;
  o.u1_cmd_pct = next();
  o.u2_cmd_pct = next();
  return o;
}

// What the closed loop reads of a float FDI goes through ConvertFdiOutput (FdiInLoop).
TEST(FdiSystemFloatTest, ConvertFdiOutputKeepsTheFields) {
  const FdiOutput<float> o = DistinctFloatOutput();
  const FdiOutput<double> d = runtime::ConvertFdiOutput<double, float>(o);
  for (std::size_t s = 0; s < runtime::kNumObserverSlots; ++s) {
    EXPECT_EQ(d.x_hat[s], double(o.x_hat[s]));
    EXPECT_EQ(d.observer_status[s], o.observer_status[s]);
  }
  for (int i = 0; i < 3; ++i) {
    for (int m = 0; m < 3; ++m) {
      EXPECT_EQ(d.sensor[i].f[m], double(o.sensor[i].f[m]));
      EXPECT_EQ(d.sensor[i].eta[m], double(o.sensor[i].eta[m]));
    }
    EXPECT_EQ(d.x_feedback_cm[i], double(o.x_feedback_cm[i]));
    for (int m = 0; m < runtime::kMmoNumModels; ++m) {
      EXPECT_EQ(d.mmo_estimate[i][m], double(o.mmo_estimate[i][m]));
      EXPECT_EQ(d.mmo[i].f[m], double(o.mmo[i].f[m]));
      EXPECT_EQ(d.mmo[i].b[m], o.mmo[i].b[m]);
      EXPECT_EQ(d.mmo[i].eta[m], o.mmo[i].eta[m]);
      EXPECT_EQ(d.mmo[i].identified[m], o.mmo[i].identified[m]);
    }
    EXPECT_EQ(d.mmo[i].valid, o.mmo[i].valid);
  }
  EXPECT_EQ(d.failed_sensor, 2);
  EXPECT_EQ(d.eta_a, double(o.eta_a));
  EXPECT_TRUE(d.f_act);
  EXPECT_TRUE(d.mmo_active);
  EXPECT_TRUE(d.loop_lost);
  EXPECT_EQ(d.candidate, ActuatorFault::kStuckAtLastPosition);
  EXPECT_EQ(d.alarm, ActuatorFault::kStuckAtMaximum);
  EXPECT_TRUE(d.reconfigured);
  EXPECT_TRUE(d.isolate_cv1);
  EXPECT_EQ(d.u1_cmd_pct, double(o.u1_cmd_pct));
  EXPECT_EQ(d.u2_cmd_pct, double(o.u2_cmd_pct));
}

// Regression: ConvertFdiOutput once left FdiOutput::detection (what F_ACT compares) at 0, so
// a float FDI in the loop reported no detection function at all.
TEST(FdiSystemFloatTest, ConvertFdiOutputKeepsTheDetectionFunction) {
  const FdiOutput<float> o = DistinctFloatOutput();
  const FdiOutput<double> d = runtime::ConvertFdiOutput<double, float>(o);
  EXPECT_EQ(d.detection, double(o.detection));
  // The same seen from the loop: the float FDI's largest fault-free detection function.
  const FloatFdi f(TheFdi().Tables());
  validation::FdiInLoop<FloatHostFdiSystem, float> fdi(&f.tables);
  validation::FdiRunOptions options;
  options.keep_trace = false;
  const validation::FdiRunSummary in_float =
      validation::RunFdiScenario(FdiScenario("no-fault"), &fdi, options);
  EXPECT_GT(in_float.max_detection_fault_free, 0);
}

}  // namespace
}  // namespace anfis
