// Scenarios are data: a JSON file (schema "anfis.scenario/1", docs/scenario-format.md) that
// says how long to run the simulated rig, with which plant, sensors and valve lags, from which
// initial condition, under which control (the state feedback with integral action of Fig. 3 on
// u1, or an open-loop input schedule), and which faults and disturbances happen when. Running it
// gives a rig log (anfis::Log, log.h) of every signal and a ScenarioSummary.
//
// Timing: the controller runs at the sample time Ts on the *measured* levels (x = y, as the
// rig's does). Row k of the trace (t_k = k Ts) holds the levels measured at t_k and the commands
// sent at t_k, which the valves hold during [t_k, t_k + Ts). Events scheduled at t_s act from
// the first sample t_k >= t_s on, before that sample's control law is evaluated (a sensor fault
// therefore shows in the readings from t_k + Ts on).
//
// Reconfiguration (paper section VII, "Reconfiguration of Control Law"), here triggered by hand
// at a time, as the later FDI will do automatically: the interlock isolates CV1 (pump P1 off),
// u1 stops (command 0 %), and h3 is handed to the u2 state feedback of eq. (24), started
// bumpless (StateFeedbackController::Reset with the u2 command in force).
//
// Gains: "designed" gains come from DesignStateFeedback (control_design.h): for u1 at the steady
// state of the first set point with u2 at its held value (SolveOperatingPointForH3), for u2 at
// the operating point that holds the set point in force at the reconfiguration with u1 = 0
// (SolveOperatingPointForH3WithU2; its levels are equal, which the design regularises with
// ControlDesignOptions::min_head_cm). Units: cm, %, s, cm^3.
#pragma once

#include <array>
#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "anfis/core/log/log.h"
#include "anfis/plant/control_design.h"
#include "anfis/plant/plant_parameters.h"
#include "anfis/plant/simulator.h"
#include "anfis/plant/three_tank_model.h"
#include "anfis/runtime/state_feedback.h"

namespace anfis {
class JsonCursor;
}

namespace anfis::plant {

enum class ControlMode { kClosedLoop, kOpenLoop };

enum class GainSource {
  kDesigned,  // pole placement for the plant in use
  kPaper,     // PaperGains(): K_I = 0.2, K = (3.7707, 3.5659, 3.1659), paper section III
  kExplicit,  // given in the scenario
};

struct GainSpec {
  GainSource source = GainSource::kDesigned;
  runtime::StateFeedbackGains<double> gains{{0, 0, 0}, 0};  // used when source == kExplicit
};

struct SetPoint {
  double t_s = 0;     // from this time on
  double h3_cm = 20;  // h3 set point
};

struct OpenLoopInput {
  double t_s = 0;  // from this time on
  double u1_pct = 0;
  double u2_pct = 0;
};

struct ControlSpec {
  ControlMode mode = ControlMode::kClosedLoop;
  // Piecewise constant, the first at t = 0. In open loop it only feeds the r_h3_cm column and
  // the IAE.
  std::vector<SetPoint> set_points{{0.0, 20.0}};
  double u2_held_pct = 10.0;  // CV2 command while u1 controls h3 (paper: 10 %)
  GainSpec u1_gains;          // the normal loop (Fig. 3)
  GainSpec u2_gains;          // the reconfigured loop (eq. (24))
  // Pole placement for "designed" gains (poles, discrete or continuous design); the run sets
  // `input` and `sample_time_s` itself.
  ControlDesignOptions u1_design;
  ControlDesignOptions u2_design;
  double tracking_time_s = 0;  // anti-windup back-calculation T_t; 0 = conditional integration
  std::vector<OpenLoopInput> open_loop;  // kOpenLoop: piecewise-constant commands, first at 0
};

enum class EventType {
  kValveFault,   // CV1 fault (ValveFault)
  kSensorFault,  // sensor fault (SensorFault) on one of L1-L3
  kDrain,        // drain valve V5-V7 opens or closes
  kInflow,       // inflow disturbance into one tank (0 cm^3/s switches it off)
  kInterlock,    // pump P1 on or off by hand, without touching the control law
  kReconfigure,  // interlock + u1 stops + u2 state feedback takes over h3, bumpless
};
const char* EventTypeName(EventType t);  // "cv1_fault", "sensor_fault", "drain", ...

struct ScenarioEvent {
  double t_s = 0;
  EventType type = EventType::kValveFault;
  ValveFault valve_fault = ValveFault::kNone;     // kValveFault
  SensorFault sensor_fault = SensorFault::kNone;  // kSensorFault
  int index = 0;         // tank (kDrain, kInflow) or sensor (kSensorFault), 0..2 (JSON: 1..3)
  double bias_cm = 0;    // kSensorFault with kBias
  double rate_cm_s = 0;  // kSensorFault with kDrift: the offset's growth rate, either sign
  bool on = true;        // kDrain: open; kInterlock: isolate CV1
  double q_cm3_s = 0;    // kInflow
};

struct InitialCondition {
  // true: the steady state at the first set point with u2 held (closed loop) or at the first
  // open-loop input (open loop), computed by the solvers of three_tank_model.h.
  bool steady_state = true;
  Levels levels_cm{0, 0, 0};  // otherwise: these levels,
  double u1_pct = 0;          // CV1's position and the u1 loop's bumpless starting command
};

// The scenario is the run's options struct.
struct Scenario {
  std::string name = "scenario";
  std::string description;
  std::string source;       // file it was read from ("" when built in code)
  double duration_s = 600;  // the trace covers t = 0 .. duration_s, a whole number of samples
  SimulatorOptions sim;     // sample time, RK4 substeps, valve lags, sensors, seed
  std::string plant_file = kDefaultPlantFile;  // where `plant` came from ("" when inline)
  PlantParameters plant;
  InitialCondition initial;
  ControlSpec control;
  std::vector<ScenarioEvent> events;  // in time order (ties act in this order)
  double iae_from_s = 0;              // IAE of h3 is summed from this time on
  bool stop_on_overflow = false;      // end the run at the first sample with spill

  bool IsValid(std::string* error) const;
};

// Reads and validates a scenario; errors name the JSON path ("<source>: /events/2/t_s"). A
// plant given as a path is read relative to the working directory (the repository root).
Scenario ParseScenario(const JsonCursor& json);
Scenario LoadScenario(const std::string& path);

// The file form of a scenario (plant/src/scenario_writer.cc): an "anfis.scenario/1" object that
// ParseScenario reads back to an equal Scenario in every field the run uses. Not written: `source`
// (the reader sets it) and `plant_file` (the plant is written inline as an anfis.plant/1 object,
// so the file stands alone and reads back with plant_file ""); fields the scenario does not use,
// which read back as their defaults: the levels and u1 of a steady-state start, the explicit
// gains of a designed or paper loop, the open-loop schedule in closed loop, the event fields
// that the event's type and fault do not use (a drain's bias_cm, a cv1_fault's index, ...), and
// the design options' `input` and `sample_time_s`, which the run sets. The sensors are one object
// when all three are equal, else an array of three. Every other key is written, defaults
// included, but the pole lists when empty (the design default). Doubles are written in their
// shortest round-trip form and read back to the same bits; keys come in a fixed order, so the same
// scenario gives the same text. Throws Error when the scenario is invalid (Scenario::IsValid) or
// holds what the format cannot say: design options besides the poles and one discrete flag for
// both loops (dominant_poles_per_s, min_head_cm), substeps > 10000, seed > 2^53 - 1 or
// iae_from_s > duration_s (the reader's limits).
nlohmann::ordered_json ScenarioToJson(const Scenario& scenario);
// Writes ScenarioToJson(scenario) to `path` as DumpJson does (2-space indent, final newline),
// atomically: on any failure an existing file is left as it was. Errors name `path`.
void WriteScenarioFile(const std::string& path, const Scenario& scenario);

enum class ScenarioTermination {
  kCompleted,          // ran to duration_s
  kStoppedOnOverflow,  // stop_on_overflow and a tank spilled
};
const char* ScenarioTerminationName(ScenarioTermination t);

struct ScenarioSummary {
  ScenarioTermination termination = ScenarioTermination::kCompleted;
  std::string message;
  std::string name;
  std::size_t samples = 0;  // rows in the trace
  double end_time_s = 0;
  Levels final_levels_cm{0, 0, 0};  // true levels at the last row
  Levels peak_levels_cm{0, 0, 0};   // true levels, maximum over the rows
  double total_spill_cm3 = 0;
  std::array<double, 3> spill_per_tank_cm3{0, 0, 0};
  bool overflowed = false;
  double first_overflow_s = -1;  // first row with spill, -1 if none
  double iae_from_s = 0;
  double iae_h3_cm_s = 0;  // sum over rows t_k >= iae_from_s (but the last) of Ts |r - h3_true|
  ValveFault cv1_fault = ValveFault::kNone;  // the last CV1 fault injected
  double cv1_fault_at_s = -1;                // when (-1: none)
  double reconfigured_at_s = -1;             // -1: never
  OperatingPoint initial_op;                 // the starting state and its valve commands
  runtime::StateFeedbackGains<double> u1_gains{{0, 0, 0}, 0};
  runtime::StateFeedbackGains<double> u2_gains{{0, 0, 0}, 0};  // set when reconfigured
  VolumeLedger ledger;
  double volume_balance_error_cm3 = 0;  // stored change - (in - out - spill + dry_clamp)

  // A few lines for people: termination, levels, fault, reconfiguration, overflow, IAE, volume
  // balance (no final newline).
  std::string BriefReport() const;
};

// The column names of a scenario trace: the rig log columns
// t_s,u1_pct,u2_pct,h1_cm,h2_cm,h3_cm (u1_pct as the observers see it, h*_cm measured), then
// r_h3_cm, u1_cmd_pct, u2_cmd_pct, cv1_pos_pct, cv2_pos_pct, u1_loop_ma, h1_true_cm,
// h2_true_cm, h3_true_cm, pump1_on (1/0), cv1_fault (ValveFaultCode), control_mode (0 = u1
// loop, 1 = reconfigured u2 loop, 2 = open loop), spill_cm3 (cumulative).
const std::vector<std::string>& ScenarioTraceColumns();

// Pieces of the run for other loops (the FDI validation, fdi_loop.h):
// an event at event_t_s acts at the first sample t_s it is reached at (within rounding of k Ts);
bool Reached(double t_s, double event_t_s, double ts);
// the h3 set point in force at t_s;
double SetPointAt(const ControlSpec& control, double t_s);
// applies a plant event (fault, drain, inflow, interlock) to the simulator and returns true, or
// returns false for kReconfigure, which is the control law's business.
bool ApplyPlantEvent(const ScenarioEvent& event, Simulator* sim);

// Runs the scenario; throws Error when it is invalid or its operating point does not exist.
Log RunScenario(const Scenario& scenario, ScenarioSummary* summary = nullptr);

}  // namespace anfis::plant
