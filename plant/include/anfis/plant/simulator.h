// The simulated rig: eq. (1) integrated by RK4, control valves CV1/CV2 with faults, pump P1's
// interlock, level sensors L1-L3, drain and inflow disturbances, and an exact volume ledger.
//
// Time advances in samples of `sample_time_s` (default 1 s): each Step() holds the valve
// commands for one sample (zero-order hold, as the rig's interface does), integrates
// `substeps` RK4 steps, clamps levels to [0, tank height] after each RK4 step and books what the
// clamp removed as spill (overflow) or added as dry-clamp correction. The cumulative inflow and
// outflow are integrated as two extra RK4 states with the same stage weights as the levels, so
//   stored volume change = inflow - outflow - spill + dry_clamp
// holds to rounding (cm^3). A valve's first-order lag is integrated exactly (the position is a
// known exponential between samples and enters every RK4 stage at its stage time).
//
// Faults and disturbances act from the next Step() on. Stuck faults freeze CV1's position at
// once (0 %, 100 % or where it is); a controller failure (the u1 signal lost, paper section VI)
// leaves the valve working but commanded to 0 %, so it closes through its lag, the u1 that the
// observers see is 0 and the loop current reads 0 mA. With pump P1 off (interlock) nothing flows
// through CV1 whatever its position.
//
// Sensors: reading = level + bias (+ a fault's bias or drift offset) + seeded Gaussian noise (one
// anfis::Random stream per sensor, Random::Derive(seed, sensor)), optionally quantised by the
// 4-20 mA / ADC chain: rounded to the ADC step span/(2^bits - 1) and clamped to [0, span]. Every
// Measure() draws one normal per sensor whatever the faults, so a fault never shifts the noise of
// later samples. A run is reproducible bit for bit. Tanks and sensors are indexed 0..2 here.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "anfis/core/util/random.h"
#include "anfis/plant/plant_parameters.h"
#include "anfis/plant/three_tank_model.h"

namespace anfis::plant {

// Faults of control valve CV1 and of its control signal (paper section VI).
enum class ValveFault {
  kNone,
  kStuckAtMinimum,       // position frozen at 0 %
  kStuckAtMaximum,       // position frozen at 100 %
  kStuckAtLastPosition,  // position frozen where it was at the fault instant
  kControllerFailure,    // u1 signal lost: CV1 goes to 0 % and the u1 that observers see is 0
};
const char* ValveFaultName(ValveFault f);             // "none", "stuck_at_minimum", ...
ValveFault ParseValveFault(const std::string& name);  // throws Error on an unknown name
// Numeric code for logs: the enumerator's position (none 0, stuck_at_minimum 1, ...).
int ValveFaultCode(ValveFault f);

enum class SensorFault {
  kNone,
  kBias,   // an extra offset from the fault instant on
  kStuck,  // the reading holds its last value
  kDrift,  // an extra offset growing linearly from 0 at the fault instant (a drifting transmitter)
};
const char* SensorFaultName(SensorFault f);             // "none", "bias", "stuck", "drift"
SensorFault ParseSensorFault(const std::string& name);  // throws Error on an unknown name

struct ValveOptions {
  double lag_time_constant_s = 0.0;  // first-order actuator lag; 0 = position follows command
};

// A differential-pressure level transmitter on a 4-20 mA loop read by an ADC.
struct SensorOptions {
  double noise_std_cm = 0.0;  // Gaussian measurement noise (standard deviation)
  double bias_cm = 0.0;       // constant calibration offset
  bool quantize = false;      // model the 4-20 mA / ADC chain
  int adc_bits = 12;          // ADC resolution over the 4-20 mA span (0..span_cm), 1..24
  double span_cm = 60.0;      // level that reads 20 mA
};

struct SimulatorOptions {
  double sample_time_s = 1.0;  // output, control and logging sample time
  int substeps = 10;           // RK4 steps per sample
  ValveOptions cv1;
  ValveOptions cv2;
  std::array<SensorOptions, 3> sensors{};
  std::uint64_t seed = 1;  // sensor noise

  bool IsValid(std::string* error) const;
};

// Cumulative volumes since the start (cm^3).
struct VolumeLedger {
  double inflow_cm3 = 0;     // CV1 + CV2 + inflow disturbances
  double outflow_cm3 = 0;    // through V3 and the drains V5-V7
  double spill_cm3 = 0;      // removed by the clamp at the tank top (overflow)
  double dry_clamp_cm3 = 0;  // added by the clamp at 0 cm (integration undershoot)
  std::array<double, 3> spill_per_tank_cm3{0, 0, 0};
};

// What one sample produced.
struct Sample {
  double t_s = 0;         // time at the end of the step
  Levels h{0, 0, 0};      // true levels at t_s, cm
  Levels y{0, 0, 0};      // measured levels at t_s (sensors), cm
  double u1_cmd_pct = 0;  // command given to Step(), clamped to 0-100 %
  double u2_cmd_pct = 0;
  double u1_seen_pct = 0;       // the u1 signal as the observers see it (0 on controller failure)
  double u1_loop_ma = 4;        // CV1 signal loop current: 4-20 mA, 0 mA when the signal is lost
  double cv1_position_pct = 0;  // actual valve positions at t_s
  double cv2_position_pct = 0;
  bool pump1_on = true;
  ValveFault cv1_fault = ValveFault::kNone;
  TankFlows flows;  // at t_s
};

class Simulator {
 public:
  // Starts at `initial` levels with the valves at the given positions. Throws Error when the
  // parameters or options are invalid, a level is outside [0, tank height] or a position
  // outside [0, 100] %.
  Simulator(const PlantParameters& params, const SimulatorOptions& options, const Levels& initial,
            double cv1_position_pct, double cv2_position_pct);

  // Advances one sample with the valve commands (clamped to 0-100 %) held constant; the
  // returned sample carries one fresh Measure() at the new time. Throws Error on a non-finite
  // command.
  Sample Step(double u1_cmd_pct, double u2_cmd_pct);

  // Measured levels at the current time (one noise draw per sensor per call).
  Levels Measure();

  void InjectValveFault(ValveFault fault);        // on CV1, effective now; kNone repairs the valve
  void SetInterlock(bool isolate_cv1);            // true: pump P1 off, no flow through CV1
  void SetDrain(int tank, bool open);             // tank 0..2 (V5..V7)
  void SetExtraInflow(int tank, double q_cm3_s);  // >= 0, replaces the previous value
  // Sensor 0..2, from now on (time t0 = time_s()); a new fault replaces the sensor's previous one.
  // `value` (finite) is the fault's size: kBias adds `value` cm; kDrift adds value * (t - t0) cm,
  // `value` in cm/s of either sign, with t - t0 counted in whole samples (no accumulated
  // rounding); kStuck holds the last reading and kNone clears (both ignore `value`).
  void InjectSensorFault(int sensor, SensorFault fault, double value = 0.0);

  // What the observers see of a u1 command and the loop current that carries it, given the
  // current fault state (also reported in Sample for the command of each Step()).
  double U1Seen(double u1_cmd_pct) const;
  double U1LoopCurrentMa(double u1_cmd_pct) const;

  double time_s() const { return t_s_; }
  const Levels& levels() const { return h_; }
  double cv1_position_pct() const { return cv1_pos_; }
  double cv2_position_pct() const { return cv2_pos_; }
  ValveFault cv1_fault() const { return fault_; }
  bool pump1_on() const { return pump1_on_; }
  const PlantInput& disturbance() const { return disturbance_; }
  // The last reading of each sensor (before the first Measure(): the noise-free reading of the
  // initial levels).
  const Levels& last_reading() const { return last_reading_; }
  const VolumeLedger& ledger() const { return ledger_; }
  // Water stored in the three tanks now (cm^3).
  double StoredVolume() const;
  const PlantParameters& params() const { return params_; }
  const SimulatorOptions& options() const { return options_; }

 private:
  // Flows into the tanks at time `tau_s` into the current sample.
  PlantInput InputAt(double tau_s, double cv1_target_pct, double cv2_target_pct) const;
  double ReadSensor(int i, double noise) const;

  PlantParameters params_;
  SimulatorOptions options_;
  long long steps_ = 0;  // samples taken; t_s_ = steps_ * sample_time_s without drift
  double t_s_ = 0;
  Levels h_{0, 0, 0};
  double cv1_pos_ = 0, cv2_pos_ = 0;
  double cv1_frozen_ = 0;  // position of a stuck CV1
  ValveFault fault_ = ValveFault::kNone;
  bool pump1_on_ = true;
  PlantInput disturbance_;
  VolumeLedger ledger_;
  std::array<Random, 3> noise_{Random(1), Random(2), Random(3)};
  std::array<SensorFault, 3> sensor_fault_{SensorFault::kNone, SensorFault::kNone,
                                           SensorFault::kNone};
  std::array<double, 3> sensor_fault_value_{0, 0, 0};    // kBias: cm; kDrift: cm/s; else 0
  std::array<long long, 3> sensor_fault_step_{0, 0, 0};  // steps_ at the fault instant
  Levels last_reading_{0, 0, 0};
};

}  // namespace anfis::plant
