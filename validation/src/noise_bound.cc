#include "anfis/validation/noise_bound.h"

#include <algorithm>
#include <cmath>

#include "anfis/core/util/error.h"
#include "anfis/core/util/number_format.h"

namespace anfis::validation {

double OneSidedQuantile(double alpha) {
  if (!(alpha > 0 && alpha <= 0.5)) {
    throw Error("noise bound",
                "the false-alarm probability " + FormatShortest(alpha) + " is outside (0, 0.5]");
  }
  // P(N > z) = erfc(z / sqrt(2)) / 2 falls with z: bisection to the last bit.
  double lo = 0, hi = 40;
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    if (0.5 * std::erfc(mid / std::sqrt(2.0)) > alpha) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

double ReadingSigmaCm(const plant::Scenario& s, int sensor) {
  const plant::SensorOptions& o = s.sim.sensors[static_cast<std::size_t>(sensor)];
  double var = o.noise_std_cm * o.noise_std_cm;
  if (o.quantize) {
    const double q = o.span_cm / (std::ldexp(1.0, o.adc_bits) - 1.0);
    var += q * q / 12.0;
  }
  return std::sqrt(var);
}

double NoiseLimitedDelay(const plant::Scenario& s, const std::vector<std::array<double, 3>>& faulty,
                         const std::vector<std::array<double, 3>>& twin, double alpha) {
  const double z = OneSidedQuantile(alpha);
  double threshold[3];
  for (int i = 0; i < 3; ++i) threshold[i] = z * ReadingSigmaCm(s, i);
  const std::size_t n = std::min(faulty.size(), twin.size());
  for (std::size_t k = 0; k < n; ++k) {
    for (std::size_t i = 0; i < 3; ++i) {
      const double d = std::fabs(faulty[k][i] - twin[k][i]);
      if (threshold[i] > 0 ? d >= threshold[i] : d > 0) {
        return static_cast<double>(k) * s.sim.sample_time_s;
      }
    }
  }
  return -1;
}

double FirstFaultOnset(const plant::Scenario& s) {
  for (const plant::ScenarioEvent& e : s.events) {
    const bool valve =
        e.type == plant::EventType::kValveFault && e.valve_fault != plant::ValveFault::kNone;
    const bool sensor =
        e.type == plant::EventType::kSensorFault && e.sensor_fault != plant::SensorFault::kNone;
    if (valve || sensor) return e.t_s;
  }
  return -1;
}

namespace {

plant::Scenario WithoutEvents(const plant::Scenario& s, bool sensor_faults_too) {
  plant::Scenario twin = s;
  twin.events.clear();
  for (const plant::ScenarioEvent& e : s.events) {
    const bool dropped = e.type == plant::EventType::kValveFault ||
                         (sensor_faults_too && e.type == plant::EventType::kSensorFault);
    if (!dropped) twin.events.push_back(e);
  }
  return twin;
}

}  // namespace

plant::Scenario WithoutFaults(const plant::Scenario& s) { return WithoutEvents(s, true); }
plant::Scenario WithoutValveFaults(const plant::Scenario& s) { return WithoutEvents(s, false); }

bool ControllerFailureAt(const plant::Scenario& s, double t_s) {
  for (const plant::ScenarioEvent& e : s.events) {
    if (e.type == plant::EventType::kValveFault &&
        e.valve_fault == plant::ValveFault::kControllerFailure && e.t_s == t_s) {
      return true;
    }
  }
  return false;
}

void ReadingsRecorder::OnSample(double t_s, const runtime::FdiInput<double>& in,
                                const runtime::FdiOutput<double>& out) {
  if (t_s >= onset_ - 1e-9 * ts_ && !alarm_up_) {
    readings_.push_back({in.h_cm[0], in.h_cm[1], in.h_cm[2]});
  }
  alarm_up_ = out.alarm != runtime::ActuatorFault::kNone || out.failed_sensor >= 0;
}

double ScenarioNoiseBound(const plant::Scenario& s,
                          const std::vector<std::array<double, 3>>& faulty, LoopFdi* twin_fdi,
                          const FdiRunOptions& options, double alpha) {
  const double onset = FirstFaultOnset(s);
  if (onset < 0) return -1;
  if (ControllerFailureAt(s, onset)) return s.sim.sample_time_s;
  const plant::Scenario twin = WithoutFaults(s);
  ReadingsRecorder recorder(onset, twin.sim.sample_time_s);
  FdiRunOptions o = options;
  o.keep_trace = false;
  RunFdiScenario(twin, twin_fdi, o, nullptr, &recorder);
  return NoiseLimitedDelay(s, faulty, recorder.readings(), alpha);
}

}  // namespace anfis::validation
