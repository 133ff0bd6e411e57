// Calibration of the FDI for the simulated plant (issue 4 section 1.7): our plant is not the
// paper's rig, so its thresholds (eta 40/35/25, eta_A 6000, the Gamma of eq. (22)) are derived
// from simulation runs with margins, and the state-feedback gains from pole placement at the
// design set point. The settings and the measured figures live in the "calibration" object of the
// FDI configuration itself (docs/fdi.md), so `anfis calibrate` rewrites models/fdi.json
// reproducibly from its own settings.
//
// The rule, in order:
//  1. Gains: DesignStateFeedback for u1 at the steady state of design_set_point_cm with u2 held,
//     and for u2 at the operating point of the same set point with u1 = 0 (eq. (24)).
//  2. Detection and sensor thresholds, with every alarm disabled. The one-step residual's noise
//     model (one_step_detector.h: s_n^2 = noise^2 + n^2 drift^2) is fitted by least squares to the
//     mean square of each window deviation D_n in the fault-free runs, whatever the detection
//     function. The one-step detection's threshold is z_a with 2 (1 - Phi(z_a)) =
//     detection_false_alarm_probability (a stated rate, not a margin); any other detection
//     function's threshold is detection_margin x its largest value after the hold-off in the
//     fault-free runs (early detection: a disturbance may set F_ACT, the MMOs reject it); each
//     sensor decision function's (eq. (18), a product of two errors) is sensor_margin^2 x its
//     largest in the fault-free and the perturbed runs (no confirmation stands behind a sensor
//     alarm).
//  3. MMO thresholds (eq. (22)): the fault runs with that detection; over mmo_window_s after F_ACT
//     (mmo_window_c_s for C),
//     the largest error of the model that matches the fault (A for stuck at minimum and for the
//     controller failure, where CV1 closes, B for stuck at maximum, C for stuck at last
//     position), per MMO; Gamma_X = mmo_margin x that. Gamma_U, the actual-input model's, which
//     keeps a false F_ACT in steady operation from being read as a fault, is mmo_margin x the
//     largest f_U the fault-free runs would give: U is the dedicated observer replayed with the
//     actual inputs, so over a window from t0 its error is |e(t) - e(t0)|, e = x - x_hat, taken
//     over every start t0 of the fault-free traces. (A
//     disturbance that sets F_ACT is rejected by the exclusive rule: none of A, B, C alone
//     explains it; the perturbed runs serve the sensor thresholds and the 24 h campaign checks it.)
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "anfis/core/fdi/fdi_config.h"
#include "anfis/validation/fdi_validation.h"

namespace anfis::validation {

struct CalibrationFaultRun {
  std::string scenario_path;
  plant::Scenario scenario;
  runtime::ActuatorFault fault = runtime::ActuatorFault::kNone;
};

struct FdiCalibrationSettings {
  std::vector<std::string> fault_free_paths;  // set point changes, no disturbance
  std::vector<plant::Scenario> fault_free;
  std::vector<std::string> perturbed_paths;  // fault-free with process disturbances (for Gamma_U)
  std::vector<plant::Scenario> perturbed;
  std::vector<CalibrationFaultRun> faults;
  double design_set_point_cm = 20;
  double detection_margin = 1.5;
  double sensor_margin = 1.5;
  double mmo_margin = 1.5;
  double mmo_window_s = 30;
  // C's window (default mmo_window_s): a frozen valve is named only once the command has moved
  // (c_min_move_pct), so C's matching error is taken over the time that takes.
  double mmo_window_c_s = 30;
  // The one-step detection (runtime/one_step_detector.h): its threshold z_a is the two-sided
  // Gaussian quantile of this false-alarm probability per sample and window length.
  double detection_false_alarm_probability = 1e-7;

  // From config.calibration["settings"]; errors name the config's source and the JSON path.
  static FdiCalibrationSettings FromConfig(const FdiConfig& config);
  nlohmann::json ToJson() const;
};

// Builds a fresh FDI over the configuration being calibrated.
class CalibrationFdiFactory {
 public:
  virtual ~CalibrationFdiFactory() = default;
  virtual std::unique_ptr<LoopFdi> Make(const FdiConfig& config) const = 0;
};

struct FdiCalibrationSummary {
  FdiConfig config;        // the calibrated configuration
  nlohmann::json figures;  // what was measured (also in config.calibration["measured"])
  std::string BriefReport() const;
};

FdiCalibrationSummary CalibrateFdi(const FdiConfig& start, const FdiCalibrationSettings& settings,
                                   const CalibrationFdiFactory& factory);

}  // namespace anfis::validation
