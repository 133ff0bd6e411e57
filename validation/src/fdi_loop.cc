#include "anfis/validation/fdi_loop.h"

#include <algorithm>
#include <cmath>

#include "anfis/core/util/error.h"
#include "anfis/core/util/number_format.h"
#include "anfis/plant/three_tank_model.h"

namespace anfis::validation {

namespace {

using runtime::ActuatorFault;

// What the closed loop knows of one sample besides the FDI's output.
struct LoopSample {
  double t_s, u1_seen_pct, u2_pct, y_cm[3], r_h3_cm, h_true_cm[3], u1_loop_ma, cv1_pos_pct;
  double cv1_fault, spill_cm3;
};

// One trace column group: a quantity of the loop, or an output field of the FDI (its columns and
// values from runtime/fdi_fields.h).
struct TraceEntry {
  const char* name;  // the loop's column, or nullptr for an FDI field
  double (*loop)(const LoopSample&);
  runtime::FdiOut fdi;
};

using runtime::FdiOut;
// clang-format off
const TraceEntry kTrace[] = {
    {"t_s", [](const LoopSample& s) { return s.t_s; }, FdiOut::kNone},
    {"u1_pct", [](const LoopSample& s) { return s.u1_seen_pct; }, FdiOut::kNone},
    {"u2_pct", [](const LoopSample& s) { return s.u2_pct; }, FdiOut::kNone},
    {"h1_cm", [](const LoopSample& s) { return s.y_cm[0]; }, FdiOut::kNone},
    {"h2_cm", [](const LoopSample& s) { return s.y_cm[1]; }, FdiOut::kNone},
    {"h3_cm", [](const LoopSample& s) { return s.y_cm[2]; }, FdiOut::kNone},
    {"r_h3_cm", [](const LoopSample& s) { return s.r_h3_cm; }, FdiOut::kNone},
    {"h1_true_cm", [](const LoopSample& s) { return s.h_true_cm[0]; }, FdiOut::kNone},
    {"h2_true_cm", [](const LoopSample& s) { return s.h_true_cm[1]; }, FdiOut::kNone},
    {"h3_true_cm", [](const LoopSample& s) { return s.h_true_cm[2]; }, FdiOut::kNone},
    {nullptr, nullptr, FdiOut::kU1Cmd},
    {"u1_loop_ma", [](const LoopSample& s) { return s.u1_loop_ma; }, FdiOut::kNone},
    {"cv1_pos_pct", [](const LoopSample& s) { return s.cv1_pos_pct; }, FdiOut::kNone},
    {nullptr, nullptr, FdiOut::kXHat},
    {nullptr, nullptr, FdiOut::kSensorEta},
    {nullptr, nullptr, FdiOut::kEtaA},
    {nullptr, nullptr, FdiOut::kDetectionValue},
    {nullptr, nullptr, FdiOut::kOneStepResidual},
    {nullptr, nullptr, FdiOut::kFAct},
    {nullptr, nullptr, FdiOut::kMmoEstimate},
    {nullptr, nullptr, FdiOut::kMmoF},
    {nullptr, nullptr, FdiOut::kLoopLost},
    {nullptr, nullptr, FdiOut::kCandidate},
    {nullptr, nullptr, FdiOut::kAlarm},
    {nullptr, nullptr, FdiOut::kFailedSensor},
    {nullptr, nullptr, FdiOut::kReconfigured},
    {"cv1_fault", [](const LoopSample& s) { return s.cv1_fault; }, FdiOut::kNone},
    {"spill_cm3", [](const LoopSample& s) { return s.spill_cm3; }, FdiOut::kNone},
};
// clang-format on

// The column of element (i, j) of an FDI output by its trace pattern (runtime/fdi_fields.h).
std::string TraceName(const runtime::FdiOutField& f, std::size_t i, std::size_t j) {
  std::string s;
  for (const char* c = f.trace; *c != '\0'; ++c) {
    switch (*c) {
      case '@':
        s += runtime::kFdiObserverSlotNames[i];
        break;
      case '#':
        s += std::to_string(i + 1);
        break;
      case '$':
        s += std::to_string(j + 1);
        break;
      case '%':
        s += runtime::kFdiMmoModelLetters[j];
        break;
      default:
        s += *c;
    }
  }
  return s;
}

// Calls emit(entry, i, j) for every column of the trace, in order: the columns and the rows
// come from this one walk.
template <typename Emit>
void ForEachTraceColumn(Emit&& emit) {
  for (const TraceEntry& e : kTrace) {
    if (e.name != nullptr) {
      emit(e, 0, 0);
      continue;
    }
    const runtime::FdiOutField& f = runtime::FdiOutFieldOf(e.fdi);
    for (std::size_t i = 0; i < f.dims[0]; ++i) {
      for (std::size_t j = 0; j < f.dims[1]; ++j) emit(e, i, j);
    }
  }
}

std::vector<std::string> MakeColumns() {
  std::vector<std::string> c;
  ForEachTraceColumn([&c](const TraceEntry& e, std::size_t i, std::size_t j) {
    c.push_back(e.name != nullptr ? std::string(e.name)
                                  : TraceName(runtime::FdiOutFieldOf(e.fdi), i, j));
  });
  return c;
}

}  // namespace

const std::vector<std::string>& FdiTraceColumns() {
  static const std::vector<std::string> columns = MakeColumns();
  return columns;
}

const char* ActuatorFaultName(ActuatorFault fault) {
  switch (fault) {
    case ActuatorFault::kNone:
      return "none";
    case ActuatorFault::kStuckAtMinimum:
      return "stuck_at_minimum";
    case ActuatorFault::kStuckAtMaximum:
      return "stuck_at_maximum";
    case ActuatorFault::kStuckAtLastPosition:
      return "stuck_at_last_position";
    case ActuatorFault::kControllerFailure:
      return "controller_failure";
  }
  return "unknown";
}

ActuatorFault ExpectedAlarm(plant::ValveFault fault) {
  switch (fault) {
    case plant::ValveFault::kNone:
      return ActuatorFault::kNone;
    case plant::ValveFault::kStuckAtMinimum:
      return ActuatorFault::kStuckAtMinimum;
    case plant::ValveFault::kStuckAtMaximum:
      return ActuatorFault::kStuckAtMaximum;
    case plant::ValveFault::kStuckAtLastPosition:
      return ActuatorFault::kStuckAtLastPosition;
    case plant::ValveFault::kControllerFailure:
      return ActuatorFault::kControllerFailure;
  }
  return ActuatorFault::kNone;
}

bool FdiRunOptions::IsValid(std::string* error) const {
  if (!(std::isfinite(iae_window_s) && iae_window_s > 0)) {
    *error = "iae_window_s must be > 0";
    return false;
  }
  if (!(std::isfinite(settle_tolerance_cm) && settle_tolerance_cm > 0)) {
    *error = "settle_tolerance_cm must be > 0";
    return false;
  }
  return true;
}

FdiRunSummary RunFdiScenario(const plant::Scenario& s, LoopFdi* fdi, const FdiRunOptions& options,
                             Log* trace, FdiSampleObserver* observer) {
  std::string why;
  if (!s.IsValid(&why)) throw Error("scenario " + s.name, why);
  if (!options.IsValid(&why)) throw Error("FDI run options", why);
  if (s.control.mode != plant::ControlMode::kClosedLoop) {
    throw Error("scenario " + s.name, "the FDI validation needs a closed-loop scenario");
  }
  const double ts = s.sim.sample_time_s;
  const plant::PlantParameters& p = s.plant;

  FdiRunSummary sum;
  sum.name = s.name;
  for (const plant::ScenarioEvent& e : s.events) {
    if (e.type == plant::EventType::kValveFault && e.valve_fault != plant::ValveFault::kNone &&
        sum.fault_at_s < 0) {
      sum.fault = e.valve_fault;
      sum.fault_at_s = e.t_s;
    }
    if (e.type == plant::EventType::kSensorFault && e.sensor_fault != plant::SensorFault::kNone) {
      sum.sensor_fault_injected = true;
    }
  }
  sum.iae_from_s = sum.fault_at_s >= 0 ? sum.fault_at_s : 0.0;
  sum.iae_to_s = std::min(s.duration_s, sum.iae_from_s + options.iae_window_s);

  const double u2_held = fdi->u2_held_pct();
  if (std::fabs(u2_held - s.control.u2_held_pct) > 1e-9) {
    throw Error("scenario " + s.name + ": /control/u2_held_pct",
                "holds u2 at " + FormatShortest(s.control.u2_held_pct) + " %, the FDI at " +
                    FormatShortest(u2_held) + " % (its /control/u2_held_pct): they must agree");
  }
  plant::OperatingPoint start;
  if (s.initial.steady_state) {
    start = plant::SolveOperatingPointForH3(p, s.control.set_points[0].h3_cm, u2_held);
  } else {
    start.h = s.initial.levels_cm;
    start.u1_pct = s.initial.u1_pct;
    start.u2_pct = u2_held;
  }
  plant::Simulator sim(p, s.sim, start.h, start.u1_pct, start.u2_pct);
  plant::Levels y = sim.Measure();
  if (!fdi->Init(y.data(), start.u1_pct, start.u2_pct)) {
    throw Error("scenario " + s.name, "the FDI refused to start (invalid tables or parameters)");
  }

  if (trace != nullptr) {
    trace->columns = options.keep_trace ? FdiTraceColumns() : std::vector<std::string>{};
    trace->values.assign(trace->columns.size(), {});
  }
  const long long n = static_cast<long long>(std::llround(s.duration_s / ts));
  double u1_seen = start.u1_pct, u2_prev = start.u2_pct,
         loop_ma = sim.U1LoopCurrentMa(start.u1_pct);
  bool isolated = false;
  double last_outside_s = -1;  // last sample with |h3 - r| > tolerance
  std::size_t next_event = 0;
  bool alarm_seen = false, sensor_alarm_seen = false, f_act_before = false;
  for (long long k = 0; k <= n; ++k) {
    const double t = static_cast<double>(k) * ts;
    const double r = plant::SetPointAt(s.control, t);
    while (next_event < s.events.size() && plant::Reached(t, s.events[next_event].t_s, ts)) {
      plant::ApplyPlantEvent(s.events[next_event++],
                             &sim);  // "reconfigure" events: the FDI decides
    }
    runtime::FdiInput<double> in{};
    for (int i = 0; i < 3; ++i) in.h_cm[i] = y[static_cast<std::size_t>(i)];
    in.u1_seen_pct = u1_seen;
    in.u2_seen_pct = u2_prev;
    in.u1_loop_ma = loop_ma;
    in.h3_ref_cm = r;
    const runtime::FdiOutput<double> out = fdi->Step(in);
    if (observer != nullptr) observer->OnSample(t, in, out);

    const bool fault_active = sum.fault_at_s >= 0 && plant::Reached(t, sum.fault_at_s, ts);
    if (!fault_active && t >= options.ignore_first_s) {
      sum.max_detection_fault_free = std::max(sum.max_detection_fault_free, out.detection);
      if (out.f_act && !f_act_before) ++sum.f_act_rises_fault_free;
    }
    f_act_before = out.f_act;
    if (out.f_act && sum.detection_s < 0) {
      sum.detection_s = t;
      if (!fault_active) sum.false_detection_s = t;
    }
    if (out.candidate != ActuatorFault::kNone && sum.candidate_s < 0) sum.candidate_s = t;
    if (out.alarm != ActuatorFault::kNone && !alarm_seen) {
      alarm_seen = true;
      sum.alarm_s = t;
      sum.alarm = out.alarm;
      sum.alarm_correct = fault_active && out.alarm == ExpectedAlarm(sum.fault);
      if (!sum.alarm_correct) ++sum.false_alarms;
    }
    if (out.failed_sensor >= 0 && !sensor_alarm_seen) {
      sensor_alarm_seen = true;
      sum.sensor_alarm = out.failed_sensor;
      sum.sensor_alarm_s = t;
      if (!sum.sensor_fault_injected) ++sum.false_alarms;
    }
    if (out.reconfigured && sum.reconfigured_s < 0) sum.reconfigured_s = t;
    if (out.isolate_cv1 != isolated) {
      isolated = out.isolate_cv1;
      sim.SetInterlock(isolated);
    }

    const plant::Levels& h = sim.levels();
    if (k < n && t >= sum.iae_from_s - 1e-9 * ts && t < sum.iae_to_s - 1e-9 * ts) {
      sum.iae_h3_cm_s += ts * std::fabs(r - h[2]);
    }
    if (std::fabs(h[2] - r) > options.settle_tolerance_cm) last_outside_s = t;
    for (int i = 0; i < 3; ++i) {
      sum.peak_levels_cm[static_cast<std::size_t>(i)] =
          std::max(sum.peak_levels_cm[static_cast<std::size_t>(i)], h[static_cast<std::size_t>(i)]);
    }
    if (trace != nullptr && options.keep_trace) {
      const LoopSample ls = {t,
                             u1_seen,
                             u2_prev,
                             {y[0], y[1], y[2]},
                             r,
                             {h[0], h[1], h[2]},
                             loop_ma,
                             sim.cv1_position_pct(),
                             static_cast<double>(plant::ValveFaultCode(sim.cv1_fault())),
                             sim.ledger().spill_cm3};
      std::size_t c = 0;
      ForEachTraceColumn([&](const TraceEntry& e, std::size_t i, std::size_t j) {
        trace->values[c++].push_back(e.name != nullptr ? e.loop(ls)
                                                       : runtime::FdiOutValue(out, e.fdi, i, j));
      });
    }
    if (k == n) break;
    const plant::Sample sample = sim.Step(out.u1_cmd_pct, out.u2_cmd_pct);
    y = sample.y;
    u1_seen = sample.u1_seen_pct;
    u2_prev = sample.u2_cmd_pct;
    loop_ma = sample.u1_loop_ma;
    ++sum.samples;
  }
  const double end_s = static_cast<double>(n) * ts;
  if (last_outside_s < 0) {
    sum.settled_s = 0;
  } else if (last_outside_s < end_s - 1e-9 * ts) {
    sum.settled_s = last_outside_s + ts;
  }  // else: outside the tolerance at the end, never settled (-1)
  sum.overflowed = sim.ledger().spill_cm3 > 0;
  sum.total_spill_cm3 = sim.ledger().spill_cm3;
  return sum;
}

}  // namespace anfis::validation
