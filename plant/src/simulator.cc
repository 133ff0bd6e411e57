#include "anfis/plant/simulator.h"

#include <cmath>
#include <string>

#include "anfis/core/util/error.h"
#include "anfis/core/util/number_format.h"

namespace anfis::plant {

namespace {

double ClampPct(double v) { return v < 0 ? 0.0 : (v > 100 ? 100.0 : v); }

// Position of a first-order actuator `tau_s` after the sample start, driven from `p0_pct`
// towards a constant `target_pct`: the exact solution, so RK4 sees no integration error in it.
double LaggedPosition(double p0_pct, double target_pct, double lag_s, double tau_s) {
  if (lag_s <= 0) return target_pct;
  return target_pct + (p0_pct - target_pct) * std::exp(-tau_s / lag_s);
}

bool IsFrozen(ValveFault f) {
  return f == ValveFault::kStuckAtMinimum || f == ValveFault::kStuckAtMaximum ||
         f == ValveFault::kStuckAtLastPosition;
}

// Level rates (cm/s) and the tanks' total inflow and outflow (cm^3/s) at one RK4 stage.
struct Derivative {
  Levels dh{0, 0, 0};
  double in_cm3_s = 0;
  double out_cm3_s = 0;
};

Derivative Evaluate(const PlantParameters& p, const Levels& h, const PlantInput& in) {
  const TankFlows f = ComputeFlows(p, h, in);
  Derivative d;
  d.dh = LevelRates(p, f);
  d.in_cm3_s = f.inflow[0] + f.inflow[1] + f.inflow[2];
  d.out_cm3_s = f.q3 + f.drain[0] + f.drain[1] + f.drain[2];
  return d;
}

void CheckIndex(int i, const char* what) {
  ANFIS_CHECK(i >= 0 && i < 3) << what << " index " << i << " is outside 0..2";
}

}  // namespace

const char* ValveFaultName(ValveFault f) {
  switch (f) {
    case ValveFault::kNone:
      return "none";
    case ValveFault::kStuckAtMinimum:
      return "stuck_at_minimum";
    case ValveFault::kStuckAtMaximum:
      return "stuck_at_maximum";
    case ValveFault::kStuckAtLastPosition:
      return "stuck_at_last_position";
    case ValveFault::kControllerFailure:
      return "controller_failure";
  }
  return "none";
}

ValveFault ParseValveFault(const std::string& name) {
  for (ValveFault f : {ValveFault::kNone, ValveFault::kStuckAtMinimum, ValveFault::kStuckAtMaximum,
                       ValveFault::kStuckAtLastPosition, ValveFault::kControllerFailure}) {
    if (name == ValveFaultName(f)) return f;
  }
  throw Error("valve fault", "unknown fault \"" + name +
                                 "\" (expected none, stuck_at_minimum, stuck_at_maximum, "
                                 "stuck_at_last_position or controller_failure)");
}

int ValveFaultCode(ValveFault f) { return static_cast<int>(f); }

const char* SensorFaultName(SensorFault f) {
  switch (f) {
    case SensorFault::kNone:
      return "none";
    case SensorFault::kBias:
      return "bias";
    case SensorFault::kStuck:
      return "stuck";
    case SensorFault::kDrift:
      return "drift";
  }
  return "none";
}

SensorFault ParseSensorFault(const std::string& name) {
  for (SensorFault f :
       {SensorFault::kNone, SensorFault::kBias, SensorFault::kStuck, SensorFault::kDrift}) {
    if (name == SensorFaultName(f)) return f;
  }
  throw Error("sensor fault",
              "unknown fault \"" + name + "\" (expected none, bias, stuck or drift)");
}

bool SimulatorOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& what) {
    if (error) *error = what;
    return false;
  };
  if (!(std::isfinite(sample_time_s) && sample_time_s > 0))
    return fail("sample_time_s must be > 0");
  if (substeps < 1) return fail("substeps must be >= 1");
  for (const ValveOptions* v : {&cv1, &cv2}) {
    if (!(std::isfinite(v->lag_time_constant_s) && v->lag_time_constant_s >= 0)) {
      return fail("valve lag_time_constant_s must be >= 0");
    }
  }
  for (const SensorOptions& s : sensors) {
    if (!(std::isfinite(s.noise_std_cm) && s.noise_std_cm >= 0)) {
      return fail("sensor noise_std_cm must be >= 0");
    }
    if (!std::isfinite(s.bias_cm)) return fail("sensor bias_cm must be finite");
    if (s.adc_bits < 1 || s.adc_bits > 24) return fail("sensor adc_bits must be in 1..24");
    if (!(std::isfinite(s.span_cm) && s.span_cm > 0)) return fail("sensor span_cm must be > 0");
  }
  return true;
}

Simulator::Simulator(const PlantParameters& params, const SimulatorOptions& options,
                     const Levels& initial, double cv1_position_pct, double cv2_position_pct)
    : params_(params), options_(options), h_(initial) {
  std::string error;
  if (!params_.IsValid(&error)) throw Error("simulator", "plant parameters: " + error);
  if (!options_.IsValid(&error)) throw Error("simulator", "options: " + error);
  for (int i = 0; i < 3; ++i) {
    if (!(std::isfinite(h_[i]) && h_[i] >= 0 && h_[i] <= params_.tank_height_cm)) {
      throw Error("simulator", "initial level h" + std::to_string(i + 1) + " = " +
                                   FormatFixedPrintf(h_[i], 6) + " cm is outside the tank");
    }
  }
  for (double pos : {cv1_position_pct, cv2_position_pct}) {
    if (!(std::isfinite(pos) && pos >= 0 && pos <= 100)) {
      throw Error("simulator", "initial valve position " + FormatFixedPrintf(pos, 6) +
                                   " % is outside [0, 100] %");
    }
  }
  cv1_pos_ = cv1_position_pct;
  cv2_pos_ = cv2_position_pct;
  for (int i = 0; i < 3; ++i) {
    noise_[i] = Random(Random::Derive(options_.seed, static_cast<std::uint64_t>(i)));
    last_reading_[i] = ReadSensor(i, 0.0);
  }
}

double Simulator::StoredVolume() const {
  return params_.tank_area_cm2[0] * h_[0] + params_.tank_area_cm2[1] * h_[1] +
         params_.tank_area_cm2[2] * h_[2];
}

double Simulator::U1Seen(double u1_cmd_pct) const {
  return fault_ == ValveFault::kControllerFailure ? 0.0 : ClampPct(u1_cmd_pct);
}

double Simulator::U1LoopCurrentMa(double u1_cmd_pct) const {
  return fault_ == ValveFault::kControllerFailure ? 0.0 : 4.0 + 16.0 * ClampPct(u1_cmd_pct) / 100;
}

PlantInput Simulator::InputAt(double tau_s, double cv1_target_pct, double cv2_target_pct) const {
  PlantInput in = disturbance_;
  const double pos1 = IsFrozen(fault_) ? cv1_frozen_
                                       : LaggedPosition(cv1_pos_, cv1_target_pct,
                                                        options_.cv1.lag_time_constant_s, tau_s);
  const double pos2 =
      LaggedPosition(cv2_pos_, cv2_target_pct, options_.cv2.lag_time_constant_s, tau_s);
  in.cv1_flow_cm3_s = pump1_on_ ? params_.k1_cm3_per_pct_s * pos1 : 0.0;
  in.cv2_flow_cm3_s = params_.k2_cm3_per_pct_s * pos2;
  return in;
}

Sample Simulator::Step(double u1_cmd_pct, double u2_cmd_pct) {
  ANFIS_CHECK(std::isfinite(u1_cmd_pct) && std::isfinite(u2_cmd_pct))
      << "valve commands must be finite (u1 = " << u1_cmd_pct << ", u2 = " << u2_cmd_pct << ")";
  Sample s;
  s.u1_cmd_pct = ClampPct(u1_cmd_pct);
  s.u2_cmd_pct = ClampPct(u2_cmd_pct);
  s.u1_seen_pct = U1Seen(s.u1_cmd_pct);
  s.u1_loop_ma = U1LoopCurrentMa(s.u1_cmd_pct);
  // A lost signal leaves the actuator working but driven to its minimum.
  const double cv1_target = fault_ == ValveFault::kControllerFailure ? 0.0 : s.u1_cmd_pct;
  const double cv2_target = s.u2_cmd_pct;

  const double dt = options_.sample_time_s / options_.substeps;
  const auto& area = params_.tank_area_cm2;
  for (int k = 0; k < options_.substeps; ++k) {
    const double tau = k * dt;
    const PlantInput in0 = InputAt(tau, cv1_target, cv2_target);
    const PlantInput in_half = InputAt(tau + 0.5 * dt, cv1_target, cv2_target);
    const PlantInput in1 = InputAt(tau + dt, cv1_target, cv2_target);

    auto shifted = [&](const Derivative& d, double w) {
      return Levels{h_[0] + w * d.dh[0], h_[1] + w * d.dh[1], h_[2] + w * d.dh[2]};
    };
    const Derivative d1 = Evaluate(params_, h_, in0);
    const Derivative d2 = Evaluate(params_, shifted(d1, 0.5 * dt), in_half);
    const Derivative d3 = Evaluate(params_, shifted(d2, 0.5 * dt), in_half);
    const Derivative d4 = Evaluate(params_, shifted(d3, dt), in1);
    for (int i = 0; i < 3; ++i) {
      h_[i] += dt / 6 * (d1.dh[i] + 2 * d2.dh[i] + 2 * d3.dh[i] + d4.dh[i]);
    }
    ledger_.inflow_cm3 += dt / 6 * (d1.in_cm3_s + 2 * d2.in_cm3_s + 2 * d3.in_cm3_s + d4.in_cm3_s);
    ledger_.outflow_cm3 +=
        dt / 6 * (d1.out_cm3_s + 2 * d2.out_cm3_s + 2 * d3.out_cm3_s + d4.out_cm3_s);
    for (int i = 0; i < 3; ++i) {
      if (h_[i] > params_.tank_height_cm) {
        const double v = (h_[i] - params_.tank_height_cm) * area[i];
        ledger_.spill_cm3 += v;
        ledger_.spill_per_tank_cm3[i] += v;
        h_[i] = params_.tank_height_cm;
      } else if (h_[i] < 0) {
        ledger_.dry_clamp_cm3 += -h_[i] * area[i];
        h_[i] = 0;
      }
    }
  }

  const double ts = options_.sample_time_s;
  cv1_pos_ = IsFrozen(fault_)
                 ? cv1_frozen_
                 : LaggedPosition(cv1_pos_, cv1_target, options_.cv1.lag_time_constant_s, ts);
  cv2_pos_ = LaggedPosition(cv2_pos_, cv2_target, options_.cv2.lag_time_constant_s, ts);
  ++steps_;
  t_s_ = static_cast<double>(steps_) * ts;

  s.t_s = t_s_;
  s.h = h_;
  s.y = Measure();
  s.cv1_position_pct = cv1_pos_;
  s.cv2_position_pct = cv2_pos_;
  s.pump1_on = pump1_on_;
  s.cv1_fault = fault_;
  s.flows = ComputeFlows(params_, h_, InputAt(0.0, cv1_pos_, cv2_pos_));
  return s;
}

double Simulator::ReadSensor(int i, double noise) const {
  const SensorOptions& o = options_.sensors[i];
  double r = h_[i] + o.bias_cm + o.noise_std_cm * noise;
  if (sensor_fault_[i] == SensorFault::kBias) r += sensor_fault_value_[i];
  if (sensor_fault_[i] == SensorFault::kDrift) {
    // Elapsed time from the sample count, so that hours of drift carry no summed rounding.
    const double elapsed_s =
        static_cast<double>(steps_ - sensor_fault_step_[i]) * options_.sample_time_s;
    r += sensor_fault_value_[i] * elapsed_s;
  }
  if (o.quantize) {
    // The transmitter's 4-20 mA covers 0..span; the ADC resolves it in 2^bits - 1 steps.
    const double step = o.span_cm / (std::ldexp(1.0, o.adc_bits) - 1.0);
    const double clamped = r < 0 ? 0.0 : (r > o.span_cm ? o.span_cm : r);
    r = std::round(clamped / step) * step;
  }
  return r;
}

Levels Simulator::Measure() {
  for (int i = 0; i < 3; ++i) {
    const double noise = noise_[i].Normal();  // drawn even when stuck: faults never shift noise
    if (sensor_fault_[i] != SensorFault::kStuck) last_reading_[i] = ReadSensor(i, noise);
  }
  return last_reading_;
}

void Simulator::InjectValveFault(ValveFault fault) {
  fault_ = fault;
  switch (fault) {
    case ValveFault::kStuckAtMinimum:
      cv1_frozen_ = 0.0;
      break;
    case ValveFault::kStuckAtMaximum:
      cv1_frozen_ = 100.0;
      break;
    case ValveFault::kStuckAtLastPosition:
      cv1_frozen_ = cv1_pos_;
      break;
    case ValveFault::kNone:
    case ValveFault::kControllerFailure:
      break;
  }
  if (IsFrozen(fault)) cv1_pos_ = cv1_frozen_;
}

void Simulator::SetInterlock(bool isolate_cv1) { pump1_on_ = !isolate_cv1; }

void Simulator::SetDrain(int tank, bool open) {
  CheckIndex(tank, "drain");
  disturbance_.drain_open[tank] = open;
}

void Simulator::SetExtraInflow(int tank, double q_cm3_s) {
  CheckIndex(tank, "inflow");
  ANFIS_CHECK(std::isfinite(q_cm3_s) && q_cm3_s >= 0)
      << "extra inflow must be finite and >= 0, got " << q_cm3_s;
  disturbance_.extra_inflow_cm3_s[tank] = q_cm3_s;
}

void Simulator::InjectSensorFault(int sensor, SensorFault fault, double value) {
  CheckIndex(sensor, "sensor");
  ANFIS_CHECK(std::isfinite(value)) << "sensor fault bias or drift rate must be finite";
  sensor_fault_[sensor] = fault;
  const bool sized = fault == SensorFault::kBias || fault == SensorFault::kDrift;
  sensor_fault_value_[sensor] = sized ? value : 0.0;
  sensor_fault_step_[sensor] = steps_;
}

}  // namespace anfis::plant
