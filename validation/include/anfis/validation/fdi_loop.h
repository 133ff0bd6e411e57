// The FDI runtime in closed loop with the simulated rig (issue 4, paper section VII): the
// scenario's plant, sensors, set points, faults and disturbances, with the runtime's control
// outputs driving the valves and its interlock request isolating CV1. The scenario's own control
// settings (gains, hand-triggered "reconfigure" events) are not used: the FDI decides.
//
// Timing per sample t_k = k Ts: events at t_k act first; the FDI gets the levels measured at t_k,
// the u1 signal as CV1 received it during the last sample (the simulator's u1_seen: 0 % once the
// signal is lost), the u2 command of the last sample, the u1 loop current and the set point; it
// returns the commands held during [t_k, t_k+1). The run starts at the steady state of the first
// set point with u2 at the FDI's held value, and the FDI is initialised there.
//
// The loop works with any FDI that has the runtime's Step(): the host interpreter
// (anfis::HostFdiSystem over the JSON models) or generated code, through FdiInLoop.
#pragma once

#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "anfis/core/log/log.h"
#include "anfis/plant/scenario.h"
#include "anfis/runtime/fdi_system.h"

namespace anfis::validation {

// An FDI in the loop, in double whatever its own scalar type.
class LoopFdi {
 public:
  virtual ~LoopFdi() = default;
  // Starts at the measured levels with the commands in force; false when the FDI refuses.
  virtual bool Init(const double h_cm[3], double u1_pct, double u2_pct) = 0;
  virtual runtime::FdiOutput<double> Step(const runtime::FdiInput<double>& in) = 0;
  virtual double u2_held_pct() const = 0;
};

// Adapts runtime::FdiSystem<T, ...> (or any System with the same Init/Step/params) over tables.
template <typename System, typename T>
class FdiInLoop : public LoopFdi {
 public:
  explicit FdiInLoop(const runtime::FdiTables<T>* tables)
      : tables_(tables), system_(std::make_unique<System>()) {}
  bool Init(const double h_cm[3], double u1_pct, double u2_pct) override {
    const T h[3] = {T(h_cm[0]), T(h_cm[1]), T(h_cm[2])};
    return system_->Init(*tables_, h, T(u1_pct), T(u2_pct)) == runtime::FdiInitStatus::kOk;
  }
  runtime::FdiOutput<double> Step(const runtime::FdiInput<double>& in) override;
  double u2_held_pct() const override { return static_cast<double>(tables_->params.u2_held_pct); }

 private:
  const runtime::FdiTables<T>* tables_;
  std::unique_ptr<System> system_;  // large: held on the heap
};

// An FdiInLoop that owns a copy of its FdiTables (the observer tables they point at must outlive
// it): a run with edited parameters, e.g. the reconfiguration switched off.
template <typename System, typename T>
class OwnedFdiInLoop : public LoopFdi {
 public:
  explicit OwnedFdiInLoop(const runtime::FdiTables<T>& tables)
      : tables_(tables), inner_(&tables_) {}
  OwnedFdiInLoop(const OwnedFdiInLoop&) = delete;  // inner_ points into this object
  OwnedFdiInLoop& operator=(const OwnedFdiInLoop&) = delete;
  bool Init(const double h_cm[3], double u1_pct, double u2_pct) override {
    return inner_.Init(h_cm, u1_pct, u2_pct);
  }
  runtime::FdiOutput<double> Step(const runtime::FdiInput<double>& in) override {
    return inner_.Step(in);
  }
  double u2_held_pct() const override { return inner_.u2_held_pct(); }

 private:
  runtime::FdiTables<T> tables_;
  FdiInLoop<System, T> inner_;
};

// `tables` with the eq. (24) reconfiguration kept (if configured) or switched off: the two runs
// of a validation scenario (validation/fdi_validation.h).
template <typename T>
runtime::FdiTables<T> WithReconfiguration(runtime::FdiTables<T> tables, bool reconfigure) {
  tables.params.reconfigure_on_alarm = tables.params.reconfigure_on_alarm && reconfigure;
  return tables;
}

// What one closed-loop run with the FDI produced. Times in s, -1 when it did not happen.
struct FdiRunSummary {
  std::string name;
  plant::ValveFault fault =
      plant::ValveFault::kNone;  // the CV1 fault of the scenario (the first one)
  double fault_at_s = -1;
  double detection_s = -1;  // first F_ACT
  double candidate_s = -1;  // first sample the three MMOs agreed
  double alarm_s = -1;      // confirmed actuator alarm
  runtime::ActuatorFault alarm = runtime::ActuatorFault::kNone;
  bool alarm_correct = false;  // the alarm names the injected fault
  int sensor_alarm = -1;       // confirmed sensor alarm, sensor 0..2
  double sensor_alarm_s = -1;
  bool sensor_fault_injected = false;
  int false_alarms = 0;           // alarms with no fault, before it, or of the wrong kind
  double false_detection_s = -1;  // F_ACT before any fault (or with none)
  double reconfigured_s = -1;
  double iae_from_s = 0;  // IAE window of h3 (true level vs set point)
  double iae_to_s = 0;
  double iae_h3_cm_s = 0;
  double settled_s = -1;  // from then on |h3 - r| <= tolerance until the end
  plant::Levels peak_levels_cm{0, 0, 0};
  bool overflowed = false;
  double total_spill_cm3 = 0;
  std::size_t samples = 0;
  // Before the fault (the whole run without one), after FdiRunOptions::ignore_first_s: the
  // largest detection function (what F_ACT compares) and how often F_ACT rose.
  double max_detection_fault_free = 0;
  int f_act_rises_fault_free = 0;
};

struct FdiRunOptions {
  double iae_window_s = 600;  // IAE of h3 over [fault, fault + window] (from 0 without fault)
  double settle_tolerance_cm = 0.5;
  bool keep_trace = true;       // fill the trace log
  double ignore_first_s = 120;  // start-up left out of max_detection_fault_free

  bool IsValid(std::string* error) const;
};

// The trace columns: t_s, the rig columns (u1_pct as seen, u2_pct, h*_cm measured, r_h3_cm,
// h*_true_cm), u1_cmd_pct, u1_loop_ma, cv1_pos_pct, the six estimates x12..x32, the nine sensor
// decision functions eta_<m><i>, eta_a, f_act, the MMO estimates and error functions
// (mmo<i>_x_<A|B|C|U>, mmo<i>_f_<A|B|C|U>), loop_lost, candidate, alarm (ActuatorFault code),
// failed_sensor, reconfigured, cv1_fault, spill_cm3.
const std::vector<std::string>& FdiTraceColumns();

// Sees every sample of a run, after the FDI's step: its time, what the FDI got (the measured
// levels, u1 and u2 as the valves received them, the loop current, the set point) and its output.
class FdiSampleObserver {
 public:
  virtual ~FdiSampleObserver() = default;
  virtual void OnSample(double t_s, const runtime::FdiInput<double>& in,
                        const runtime::FdiOutput<double>& out) = 0;
};

// Runs the scenario with `fdi` in the loop. Throws Error when the scenario is invalid, open loop,
// holds u2 at another value than the FDI does (the FDI commands CV2: its u2_held_pct is the
// scenario's), its operating point does not exist, or the FDI refuses to start.
FdiRunSummary RunFdiScenario(const plant::Scenario& scenario, LoopFdi* fdi,
                             const FdiRunOptions& options = {}, Log* trace = nullptr,
                             FdiSampleObserver* observer = nullptr);

const char* ActuatorFaultName(runtime::ActuatorFault fault);  // "none", "stuck_at_minimum", ...
// The alarm that names a valve fault (kNone for kNone).
runtime::ActuatorFault ExpectedAlarm(plant::ValveFault fault);

template <typename System, typename T>
runtime::FdiOutput<double> FdiInLoop<System, T>::Step(const runtime::FdiInput<double>& in) {
  runtime::FdiInput<T> x{};
  for (int i = 0; i < 3; ++i) x.h_cm[i] = T(in.h_cm[i]);
  x.u1_seen_pct = T(in.u1_seen_pct);
  x.u2_seen_pct = T(in.u2_seen_pct);
  x.u1_loop_ma = T(in.u1_loop_ma);
  x.h3_ref_cm = T(in.h3_ref_cm);
  if constexpr (std::is_same_v<T, double>) {
    return system_->Step(x);
  } else {
    const runtime::FdiOutput<T> o = system_->Step(x);
    return runtime::ConvertFdiOutput<double, T>(o);
  }
}

}  // namespace anfis::validation
