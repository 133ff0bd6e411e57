// The FDI evaluation campaign spec (JSON, schema "anfis.campaign/1", docs/campaign.md): a
// distribution of closed-loop scenarios (fault runs over fault classes, onset times, operating
// points, set point steps, concurrent disturbances, sensor noise, valve lags, ADC resolution and
// a plant mismatch) plus random fault-free days, and the pass criteria of the campaign report.
//
// Every value is validated on load; an error names the file and the JSON pointer of the first
// problem (anfis::Error). Paths inside the spec are relative to the spec file. A parameter is a
// number (fixed) or a pair [lo, hi] (uniform in that range). Units: s, cm, %, cm^3/s, cm/s.
//
// Scenario indices: 0 .. fault_runs.count - 1 are fault runs, then the fault-free days; scenario
// i is a pure function of (spec, i) (campaign_scenario.h).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "anfis/plant/scenario.h"
#include "anfis/validation/fault_free_day.h"

namespace anfis::validation {

inline constexpr char kCampaignSpecSchema[] = "anfis.campaign/1";

// A scenario parameter: fixed (lo == hi) or uniform in [lo, hi].
struct ParamRange {
  double lo = 0;
  double hi = 0;
  bool fixed() const { return lo == hi; }
};

// The true class of a fault run: the four CV1 faults, a fault of one level sensor, or none.
enum class CampaignFault {
  kStuckAtMinimum,
  kStuckAtMaximum,
  kStuckAtLastPosition,
  kControllerFailure,
  kSensorBias,
  kSensorStuck,
  kSensorDrift,
  kNone,
};
inline constexpr int kCampaignFaultCount = 8;
const char* CampaignFaultName(CampaignFault f);  // "stuck_at_minimum", ..., "sensor_bias", "none"
bool IsSensorFault(CampaignFault f);
bool IsValveFault(CampaignFault f);

// A set point step relative to the fault onset: with `probability`, at onset - time (before) or
// onset + time (after), by a size drawn from size_cm with a fair-coin sign (the other sign when
// the first would leave the set point range).
struct StepSpec {
  double probability = 0;
  ParamRange time_s;
  ParamRange size_cm{1, 1};
};

// One concurrent disturbance: with `probability`, a drain (share drain_share) or an inflow of
// inflow_cm3_s into a tank drawn uniformly from 1-3, starting at onset + start_s (start_s may be
// negative) and lasting length_s.
struct DisturbanceSpec {
  double probability = 0;
  ParamRange start_s;
  ParamRange length_s{300, 300};
  ParamRange inflow_cm3_s{10, 10};
  double drain_share = 0.5;
};

struct FaultClassSpec {
  CampaignFault fault = CampaignFault::kNone;
  bool own_step_after = false;  // this class replaces the common step_after
  StepSpec step_after;
};

struct FaultRunsSpec {
  int count = 0;
  std::vector<FaultClassSpec> classes;  // run i has class classes[i mod classes.size()]
  ParamRange onset_s{300, 300};
  double after_onset_s = 900;             // each run ends this long after its onset
  ParamRange h3_cm{20, 20};               // the operating point: set point at t = 0
  ParamRange set_point_range_cm{12, 28};  // steps keep the set point inside
  ParamRange u2_held_pct{10, 10};
  StepSpec step_before;  // time_s: lead before the onset
  StepSpec step_after;   // time_s: delay after the onset
  DisturbanceSpec disturbance;
  ParamRange sensor_bias_cm{5, 5};           // magnitude, fair-coin sign
  ParamRange sensor_drift_cm_s{0.02, 0.02};  // magnitude, fair-coin sign
};

// How each run's rig differs from the base scenario's: drawn per run (and per day with
// vary_rig). plant_mismatch f: each of A1-A3, beta12, beta23, beta3, k1, k2 is multiplied by
// 1 + U[-f, f].
struct RigVariationSpec {
  bool noise = false, cv1_lag = false, cv2_lag = false, adc_bits = false;
  ParamRange noise_std_cm;
  ParamRange cv1_lag_s;
  ParamRange cv2_lag_s;
  ParamRange adc_bits_range;  // whole numbers
  double plant_mismatch = 0;
};

struct FaultFreeDaysSpec {
  int count = 0;
  std::uint64_t seed = 1;  // day j has seed + j (RandomFaultFreeDay)
  bool vary_rig = false;   // draw the rig of each day like a fault run's
  RandomDayOptions day;
};

// Pass criteria of the report (-1 = not checked).
struct ClassCriteria {
  double min_detection_rate = -1;
  double min_identification_rate = -1;
  double max_p95_alarm_delay_s = -1;
};

struct CampaignCriteria {
  ClassCriteria per_class[kCampaignFaultCount];
  double max_false_alarms_per_1000h = -1;
  double min_overall_identification_rate = -1;
};

struct CampaignSpec {
  std::string source;  // the file, as given
  std::string description;
  std::string models_dir;  // resolved against the spec's folder
  std::string fdi_path;
  std::string rig_path;
  plant::Scenario rig;  // the base scenario: plant, sensors, valve lags, sample time
  std::uint64_t seed = 1;
  RigVariationSpec rig_variation;
  FaultRunsSpec fault_runs;
  FaultFreeDaysSpec days;
  CampaignCriteria criteria;
  // The false-alarm probability per sample of the noise bound (noise_bound.h).
  double noise_false_alarm_rate = 1e-7;
  std::string fingerprint;  // of the spec's text: results of different specs never merge

  int scenario_count() const { return fault_runs.count + days.count; }
};

CampaignSpec LoadCampaignSpec(const std::string& path);

// The 16 hex digits of the 64-bit FNV-1a hash of `bytes` (fingerprints of the spec, the models
// and the FDI configuration in a results file).
std::string Fingerprint(const std::string& bytes);

}  // namespace anfis::validation
